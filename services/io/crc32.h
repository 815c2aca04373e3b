#pragma once
/// \file
/// CRC-32 (zlib's, the ISO-HDLC polynomial) of a byte range: the checksum of `.vrec` frames and of
/// MCAP chunks and sections.

#include <zlib.h>

#include <cstddef>
#include <cstdint>

namespace vigil::io {

/// CRC-32 of `n` bytes at `p`; `crc` continues an earlier one (0 to start).
inline std::uint32_t Crc32(const char* p, std::size_t n, std::uint32_t crc = 0) {
  return static_cast<std::uint32_t>(
      ::crc32(crc, reinterpret_cast<const Bytef*>(p), static_cast<uInt>(n)));
}

}  // namespace vigil::io
