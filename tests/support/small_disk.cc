#include "tests/support/small_disk.h"

#include <sys/mount.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace vigil::test {

SmallDisk::SmallDisk(const std::string& size) : dir_("enospc") {
  const std::string options = "size=" + size;
  if (::mount("tmpfs", dir_.path().c_str(), "tmpfs", 0, options.c_str()) != 0)
    why_ = "cannot mount a " + size + " tmpfs: " + std::strerror(errno) +
           " (the full-disk tests need root)";
}

SmallDisk::~SmallDisk() {
  if (why_.empty()) ::umount2(dir_.path().c_str(), MNT_DETACH);
}

std::vector<std::string> TemporaryFilesUnder(const std::string& dir) {
  std::vector<std::string> found;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos)
      found.push_back(e.path().string());
  return found;
}

}  // namespace vigil::test
