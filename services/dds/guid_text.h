#pragma once
/// \file
/// The text of a Fast DDS GUID and GUID prefix, as Fast DDS prints them: the identities the
/// transport keys its source check and the world its membership on (docs/protocol.md).
/// Every received sample needs its writer's, and Fast DDS prints them through an ostream with its
/// locale set-up (a fifth of the world's CPU when each sample's writer was printed): each thread
/// keeps the texts it has made, by the identity's bytes.

#include <fastdds/rtps/common/Guid.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <iterator>
#include <map>
#include <sstream>
#include <string>

namespace vigil::ddsbus {

/// The text of `id`, printed once per thread; `bytes` is its value.
template <typename Id, std::size_t N>
const std::string& CachedText(const Id& id, const std::array<std::uint8_t, N>& bytes) {
  thread_local std::map<std::array<std::uint8_t, N>, std::string> texts;
  auto it = texts.find(bytes);
  if (it == texts.end()) {
    std::ostringstream os;
    os << id;
    it = texts.emplace(bytes, os.str()).first;
  }
  return it->second;
}

/// A participant's identity ("01.0f.…"): the origin of its samples.
inline const std::string& PrefixText(const eprosima::fastrtps::rtps::GuidPrefix_t& p) {
  std::array<std::uint8_t, 12> bytes{};
  std::copy(std::begin(p.value), std::end(p.value), bytes.begin());
  return CachedText(p, bytes);
}

/// An endpoint's whole GUID: a writer's key in the source check.
inline const std::string& GuidText(const eprosima::fastrtps::rtps::GUID_t& guid) {
  std::array<std::uint8_t, 16> bytes{};
  std::copy(std::begin(guid.guidPrefix.value), std::end(guid.guidPrefix.value), bytes.begin());
  std::copy(std::begin(guid.entityId.value), std::end(guid.entityId.value), bytes.begin() + 12);
  return CachedText(guid, bytes);
}

}  // namespace vigil::ddsbus
