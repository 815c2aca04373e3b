#pragma once
/// \file
/// The web server of `vigil view`: serves the page (static files of services/view/web/), the map
/// and the latest frame of a MissionView as JSON, and forwards the page's play / pause / speed /
/// seek requests (replay only) to a callback. Built on cpp-httplib (Debian's libcpp-httplib-dev): a
/// small, well-kept HTTP server in one header, which is all a page that polls needs (README).
/// Listens on 127.0.0.1 only: a viewer is for the person at that machine.

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

namespace httplib {
class Server;
}

namespace vigil::view {

class ViewServer {
 public:
  /// What the page asks of a replay: `action` play, pause, speed (value = times real time) or
  /// seek (value = step); returns the player's state ({playing, speed, step, steps}).
  using Control = std::function<nlohmann::json(const std::string& action, double value)>;

  /// `web_root`: the directory holding index.html, view.js and view.css.
  explicit ViewServer(std::string web_root);
  ~ViewServer();
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  void SetMap(nlohmann::json map);
  /// The frame /frame.json serves, with `served_wall_ns` (wall clock, ns) added at each request:
  /// the page measures its lag from it and the frame's newest sample (`wall_ns`).
  void SetFrame(nlohmann::json frame);
  /// Without one, /control answers 404 (a live view cannot be paused).
  void SetControl(Control control);

  /// Binds 127.0.0.1:`port` (0 = any free port) and serves in a thread of its own. False, with
  /// `error` saying why (port in use, web root missing), when it cannot.
  bool Start(int port, std::string* error);
  /// The port it listens on (after Start).
  int port() const { return port_; }
  void Stop();

 private:
  std::string web_root_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  int port_ = 0;
  std::mutex mu_;
  std::string map_ = "{}";
  nlohmann::json frame_ = nlohmann::json::object();
  Control control_;
};

}  // namespace vigil::view
