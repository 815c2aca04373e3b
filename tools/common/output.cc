#include "tools/common/output.h"

#include "services/io/json_message.h"

#ifndef VIGIL_BUILD_REVISION
#define VIGIL_BUILD_REVISION "unknown"
#endif

namespace vigil::out {

const char* BuildRevision() { return VIGIL_BUILD_REVISION; }

void WriteJson(const std::string& path, nlohmann::json doc) {
  doc["vigil_revision"] = BuildRevision();
  io::WriteFileAtomic(path, doc.dump(2) + "\n");
}

void WriteText(const std::string& path, const std::string& text) {
  io::WriteFileAtomic(path, text);
}

}  // namespace vigil::out
