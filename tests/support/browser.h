#pragma once
/// \file
/// A real browser for the tests of `vigil view`: Debian's headless Chromium loads the page, runs
/// its script for a while of virtual time and gives back the DOM (what the page shows, read as
/// text, never as pixels) or a screenshot. deploy/setup.sh installs chromium.

#include <regex>
#include <string>

#include "tests/support/test_support.h"

namespace vigil::test {

inline std::string Chromium() { return "chromium --headless --no-sandbox --disable-gpu"; }

/// Runs headless Chromium with `args` (a shell word list), bounded: a run that has not ended
/// after 90 s is killed and tried once more. A loaded CI machine once kept one `--dump-dom`
/// spinning until ctest's 600 s timeout (a virtual-time budget does not run out while a request
/// is pending), which also slowed every other test by minutes.
inline CommandResult RunChromium(const std::string& args) {
  CommandResult r;
  for (int attempt = 0; attempt < 2; ++attempt) {
    r = RunShell("timeout -k 5 90 " + Chromium() + " " + args);
    if (r.exit_code != 124 && r.exit_code != 137) break;
  }
  return r;
}

/// The DOM of `url` after `ms` of virtual time (the page polls the server meanwhile).
inline std::string PageDom(const std::string& url, int ms = 1500) {
  return RunChromium("--virtual-time-budget=" + std::to_string(ms) + " --dump-dom '" + url +
                     "' 2>/dev/null")
      .out;
}

/// Saves a screenshot of `url` to `png`; true when the file was written.
inline bool PageScreenshot(const std::string& url, const std::string& png, int ms = 1500) {
  return RunChromium("--virtual-time-budget=" + std::to_string(ms) +
                     " --window-size=1400,800 --screenshot='" + png + "' '" + url +
                     "' > /dev/null 2>&1")
                 .exit_code == 0 &&
         !ReadTextFile(png).empty();
}

/// How often `needle` occurs in `text`.
inline int Count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

/// The number the page shows in the element with id `id` (-1 when absent).
inline double Shown(const std::string& dom, const std::string& id) {
  std::smatch m;
  if (!std::regex_search(dom, m, std::regex("id=\"" + id + "\">(-?[0-9.]+)<"))) return -1;
  return std::stod(m[1].str());
}

/// The address `vigil view` printed in `log` ("vigil view: http://127.0.0.1:PORT/"), or "".
inline std::string ViewAddress(const std::string& log) {
  std::smatch m;
  if (!std::regex_search(log, m, std::regex("http://127[.]0[.]0[.]1:[0-9]+/"))) return "";
  return m[0].str();
}

}  // namespace vigil::test
