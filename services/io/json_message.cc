#include "services/io/json_message.h"

#include <google/protobuf/util/json_util.h>

#include <unistd.h>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "services/io/input_error.h"
#include "services/io/json_check.h"

namespace vigil::io {

std::string ReadFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(path, "", "is a directory (expected a file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", std::string("cannot read: ") + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path, "", "read error");
  return s.str();
}

void RequireXmlFile(const std::string& path) {
  const std::string text = ReadFile(path);
  const auto first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || text[first] != '<')
    throw InputError(path, "",
                     "not an XML file (expected a Fast DDS XML profile starting with '<')");
}

namespace {

// Protobuf 3.21 reports e.g. `(stationary[0].deadline): invalid value "x" for type TYPE_DOUBLE`
// or `Message type "vigil.pb.Scenario" has no field named "foo"` or `Unexpected token.\n...`.
void SplitProtobufError(const std::string& raw, std::string* field, std::string* message) {
  std::smatch m;
  // Protobuf 3.21 says `(path.to.field): invalid value ...`, `(path) name: Cannot find field.` for
  // an unknown nested field, `name: Cannot find field.` at the top level, or a bare parse error.
  static const std::regex kUnknownNested(R"(^\(([^)]*)\)\s+([A-Za-z0-9_]+): Cannot find field\.?)");
  static const std::regex kUnknownTop(R"(^([A-Za-z0-9_]+): Cannot find field\.?)");
  static const std::regex kPath(R"(^\(([^)]*)\):?\s*(.*)$)");
  const std::string text = raw;
  if (std::regex_search(text, m, kUnknownNested)) {
    *field = std::string(m[1]) + "." + std::string(m[2]);
    *message = "unknown field (not in the schema; check its spelling)";
  } else if (std::regex_search(text, m, kUnknownTop)) {
    *field = m[1];
    *message = "unknown field (not in the schema; check its spelling)";
  } else if (std::regex_search(text, m, kPath)) {
    *field = m[1];
    *message = m[2];
  } else {
    *field = "";
    *message = "malformed JSON: " + text;
  }
  for (char& c : *message) {
    if (c == '\n') c = ' ';
  }
  if (message->rfind("invalid value", 0) == 0) {
    if (message->find("TYPE_DOUBLE") != std::string::npos ||
        message->find("TYPE_FLOAT") != std::string::npos) {
      *message += " (expected a number)";
    } else if (message->find("TYPE_UINT") != std::string::npos ||
               message->find("TYPE_INT") != std::string::npos) {
      *message += " (expected an integer)";
    } else if (message->find("TYPE_BOOL") != std::string::npos) {
      *message += " (expected true or false)";
    }
  }
}

}  // namespace

void ParseJsonMessage(const std::string& json, const std::string& source,
                      google::protobuf::Message* msg) {
  msg->Clear();
  CheckJsonShape(json, source, msg->GetDescriptor());
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(json, msg, options);
  if (!status.ok()) {
    std::string field, message;
    SplitProtobufError(std::string(status.message()), &field, &message);
    msg->Clear();
    throw InputError(source, field, message.empty() ? "malformed JSON" : message);
  }
}

void LoadJsonMessage(const std::string& path, google::protobuf::Message* msg) {
  ParseJsonMessage(ReadFile(path), path, msg);
}

std::string ToJson(const google::protobuf::Message& msg) {
  google::protobuf::util::JsonPrintOptions options;
  options.add_whitespace = true;
  options.preserve_proto_field_names = true;
  options.always_print_primitive_fields = true;
  std::string out;
  const auto status = google::protobuf::util::MessageToJsonString(msg, &out, options);
  if (!status.ok())
    throw std::runtime_error("cannot print message: " + std::string(status.message()));
  return out;
}

void WriteFileAtomic(const std::string& path, const std::string& contents) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  // Every step is checked (a full disk shows at write, fsync or close, depending on the file
  // system); on any failure the temporary goes and nothing appears under the final name.
  auto fail = [&](const char* what) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": " + what + ": " + why);
  };
  std::size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail("write failed");
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 && errno != EINVAL) fail("write failed");
  if (::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": write failed: " + why);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw std::runtime_error(path + ": cannot write: " + why);
  }
}

}  // namespace vigil::io
