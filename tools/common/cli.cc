#include "tools/common/cli.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace vigil::cli {

double ParseDouble(const std::string& text, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v)) {
    throw UsageError(what + ": expected a number, got '" + text + "'");
  }
  return v;
}

long long ParseInteger(const std::string& text, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(text.c_str(), &end, 10);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
    throw UsageError(what + ": expected an integer, got '" + text + "'");
  }
  return v;
}

namespace {
template <typename T>
std::string Show(const T& v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
template <typename T>
std::string ShowList(const std::vector<T>& v) {
  std::ostringstream s;
  for (std::size_t i = 0; i < v.size(); ++i) s << (i ? "," : "") << v[i];
  return s.str();
}
std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> parts;
  std::string cur;
  std::istringstream in(text);
  while (std::getline(in, cur, ',')) parts.push_back(cur);
  return parts;
}
}  // namespace

ArgParser::ArgParser(std::string command, std::string summary)
    : command_(std::move(command)), summary_(std::move(summary)) {}

void ArgParser::Add(Spec spec) {
  if (Find(spec.name)) throw std::logic_error("duplicate option --" + spec.name);
  specs_.push_back(std::move(spec));
}

ArgParser::Spec* ArgParser::Find(const std::string& name) {
  for (auto& s : specs_) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

void ArgParser::Positional(const std::string& name, const std::string& help, std::string* out,
                           bool required) {
  positionals_.push_back({name, help, out, required});
}

void ArgParser::Option(const std::string& name, const std::string& help, std::string* out) {
  Add({name, help, *out, "TEXT", false, false, {}, [out](const std::string& v) { *out = v; }});
}

void ArgParser::Option(const std::string& name, const std::string& help, double* out) {
  Add({name, help, Show(*out), "NUMBER", false, false, {}, [out, name](const std::string& v) {
         *out = ParseDouble(v, "--" + name);
       }});
}

void ArgParser::Option(const std::string& name, const std::string& help, int* out) {
  Add({name, help, Show(*out), "INT", false, false, {}, [out, name](const std::string& v) {
         const long long x = ParseInteger(v, "--" + name);
         if (x < INT32_MIN || x > INT32_MAX) throw UsageError("--" + name + ": out of range");
         *out = static_cast<int>(x);
       }});
}

void ArgParser::Option(const std::string& name, const std::string& help, std::uint64_t* out) {
  Add({name, help, Show(*out), "INT", false, false, {}, [out, name](const std::string& v) {
         const long long x = ParseInteger(v, "--" + name);
         if (x < 0) throw UsageError("--" + name + ": expected a non-negative integer");
         *out = static_cast<std::uint64_t>(x);
       }});
}

void ArgParser::Option(const std::string& name, const std::string& help, std::vector<double>* out) {
  Add({name, help, ShowList(*out), "LIST", false, false, {}, [out, name](const std::string& v) {
         out->clear();
         for (const auto& p : SplitCommas(v)) out->push_back(ParseDouble(p, "--" + name));
         if (out->empty()) throw UsageError("--" + name + ": expected a comma-separated list");
       }});
}

void ArgParser::Option(const std::string& name, const std::string& help, std::vector<int>* out) {
  Add({name, help, ShowList(*out), "LIST", false, false, {}, [out, name](const std::string& v) {
         out->clear();
         for (const auto& p : SplitCommas(v)) {
           out->push_back(static_cast<int>(ParseInteger(p, "--" + name)));
         }
         if (out->empty()) throw UsageError("--" + name + ": expected a comma-separated list");
       }});
}

void ArgParser::Switch(const std::string& name, const std::string& help, bool* out) {
  Add({name, help, "", "", true, false, {}, [out](const std::string&) { *out = true; }});
}

void ArgParser::Choices(const std::string& name, std::vector<std::string> allowed) {
  Spec* s = Find(name);
  if (!s) throw std::logic_error("Choices for unknown option --" + name);
  s->choices = std::move(allowed);
}

bool ArgParser::Given(const std::string& name) const {
  for (const auto& s : specs_) {
    if (s.name == name) return s.given;
  }
  return false;
}

void ArgParser::Parse(const std::vector<std::string>& args) {
  std::size_t next_pos = 0;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "--help" || a == "-h") {
      throw HelpRequested(Usage());
    }
    if (a.size() > 2 && a.rfind("--", 0) == 0) {
      std::string name = a.substr(2), value;
      bool inline_value = false;
      if (const auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        inline_value = true;
      }
      Spec* s = Find(name);
      if (!s) throw UsageError("unknown option --" + name);
      if (s->is_switch) {
        if (inline_value) throw UsageError("--" + name + " takes no value");
      } else if (!inline_value) {
        if (i + 1 >= args.size())
          throw UsageError("--" + name + " needs a value (" + s->type + ")");
        value = args[++i];
      }
      if (!s->choices.empty() &&
          std::find(s->choices.begin(), s->choices.end(), value) == s->choices.end()) {
        std::string all;
        for (const auto& c : s->choices) all += (all.empty() ? "" : "|") + c;
        throw UsageError("--" + name + ": expected one of " + all + ", got '" + value + "'");
      }
      s->set(value);
      s->given = true;
      continue;
    }
    if (next_pos >= positionals_.size()) throw UsageError("unexpected argument '" + a + "'");
    *positionals_[next_pos++].out = a;
  }
  for (std::size_t p = next_pos; p < positionals_.size(); ++p) {
    if (positionals_[p].required) throw UsageError("missing argument " + positionals_[p].name);
  }
}

std::string ArgParser::Usage() const {
  std::ostringstream s;
  s << "usage: " << command_;
  for (const auto& p : positionals_) s << ' ' << (p.required ? p.name : "[" + p.name + "]");
  if (!specs_.empty()) s << " [options]";
  s << "\n  " << summary_ << "\n";
  for (const auto& p : positionals_) s << "  " << p.name << "\n      " << p.help << "\n";
  for (const auto& o : specs_) {
    s << "  --" << o.name;
    if (!o.is_switch) {
      if (!o.choices.empty()) {
        std::string all;
        for (const auto& c : o.choices) all += (all.empty() ? "" : "|") + c;
        s << ' ' << all;
      } else {
        s << ' ' << o.type;
      }
    }
    s << "\n      " << o.help;
    if (!o.is_switch && !o.default_text.empty()) s << " (default: " << o.default_text << ")";
    s << "\n";
  }
  return s.str();
}

double PositiveOverride(const ArgParser& p, const std::string& name, double value,
                        double fallback) {
  if (!p.Given(name)) return fallback;
  if (!(value > 0.0) || !std::isfinite(value)) {
    std::ostringstream s;
    s << "--" << name << ": expected a number > 0, got " << value;
    throw UsageError(s.str());
  }
  return value;
}

}  // namespace vigil::cli
