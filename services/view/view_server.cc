#include "services/view/view_server.h"

#include <chrono>
#include <filesystem>

#include <httplib.h>

namespace vigil::view {

ViewServer::ViewServer(std::string web_root)
    : web_root_(std::move(web_root)), server_(std::make_unique<httplib::Server>()) {}

ViewServer::~ViewServer() { Stop(); }

void ViewServer::SetMap(nlohmann::json map) {
  std::lock_guard<std::mutex> lock(mu_);
  map_ = map.dump();
}

void ViewServer::SetFrame(nlohmann::json frame) {
  std::lock_guard<std::mutex> lock(mu_);
  frame_ = std::move(frame);
}

void ViewServer::SetControl(Control control) {
  std::lock_guard<std::mutex> lock(mu_);
  control_ = std::move(control);
}

bool ViewServer::Start(int port, std::string* error) {
  if (!std::filesystem::exists(web_root_ + "/index.html")) {
    *error = "the page is missing: " + web_root_ + "/index.html";
    return false;
  }
  auto& s = *server_;
  s.set_mount_point("/", web_root_);
  s.Get("/map.json", [this](const httplib::Request&, httplib::Response& res) {
    std::lock_guard<std::mutex> lock(mu_);
    res.set_header("Cache-Control", "no-store");
    res.set_content(map_, "application/json");
  });
  s.Get("/frame.json", [this](const httplib::Request&, httplib::Response& res) {
    std::string text;
    {
      std::lock_guard<std::mutex> lock(mu_);
      frame_["served_wall_ns"] = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                     std::chrono::system_clock::now().time_since_epoch())
                                     .count();
      text = frame_.dump();
    }
    res.set_header("Cache-Control", "no-store");
    res.set_content(text, "application/json");
  });
  s.Post("/control", [this](const httplib::Request& req, httplib::Response& res) {
    Control control;
    {
      std::lock_guard<std::mutex> lock(mu_);
      control = control_;
    }
    if (!control) {
      res.status = 404;
      res.set_content(R"({"error":"a live view cannot be controlled"})", "application/json");
      return;
    }
    const std::string action = req.get_param_value("action");
    double value = 0;
    try {
      if (req.has_param("value")) value = std::stod(req.get_param_value("value"));
    } catch (const std::exception&) {
      res.status = 400;
      res.set_content(R"({"error":"value: expected a number"})", "application/json");
      return;
    }
    res.set_content(control(action, value).dump(), "application/json");
  });
  if (port == 0) {
    port_ = s.bind_to_any_port("127.0.0.1");
  } else {
    port_ = s.bind_to_port("127.0.0.1", port) ? port : -1;
  }
  if (port_ <= 0) {
    *error = "cannot listen on 127.0.0.1:" + std::to_string(port) + " (in use?)";
    return false;
  }
  thread_ = std::thread([&s] { s.listen_after_bind(); });
  return true;
}

void ViewServer::Stop() {
  if (server_) server_->stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace vigil::view
