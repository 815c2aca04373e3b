#pragma once
/// \file
/// Machine-readable results: every `vigil` sub-command that reports a result can write it as JSON
/// (`--json FILE`), with a top-level `success` boolean and the build revision. Writes are atomic.

#include <nlohmann/json.hpp>
#include <string>

namespace vigil::out {

/// The git revision the binary was built from (`git describe --always --dirty`).
const char* BuildRevision();

/// Writes `doc` (pretty-printed) to `path` atomically, adding `vigil_revision`.
void WriteJson(const std::string& path, nlohmann::json doc);

/// Writes CSV text atomically (thin wrapper, so every writer shares the error handling).
void WriteText(const std::string& path, const std::string& text);

}  // namespace vigil::out
