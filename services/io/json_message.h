#pragma once
/// \file
/// Reading and writing Protobuf messages as JSON files (Protobuf's JSON mapping).
///
/// Reading is strict: unknown fields, wrong types, malformed JSON, duplicate keys, nulls and lists
/// given as objects are InputErrors that name the file and the field path (json_check.h). Writing
/// is atomic (temporary file, then rename), so a failed or interrupted write never leaves a
/// half-written file.

#include <string>

#include <google/protobuf/message.h>

namespace vigil::io {

/// Reads the whole file; throws InputError(path, "", "cannot read: ...") if it cannot (or it is a
/// directory).
std::string ReadFile(const std::string& path);

/// Throws InputError unless `path` is a readable file that starts (after white space) like XML,
/// i.e. with '<': for files such as Fast DDS profiles that vigil passes on without parsing.
void RequireXmlFile(const std::string& path);

/// Parses `json` into `msg` (cleared first). `source` names the input in errors.
/// Throws InputError naming the field when Protobuf reports one.
void ParseJsonMessage(const std::string& json, const std::string& source,
                      google::protobuf::Message* msg);

/// ReadFile + ParseJsonMessage.
void LoadJsonMessage(const std::string& path, google::protobuf::Message* msg);

/// The message as pretty JSON (field names as in the .proto, default values included).
std::string ToJson(const google::protobuf::Message& msg);

/// Writes `contents` to `path` atomically; throws std::runtime_error naming the path on failure.
void WriteFileAtomic(const std::string& path, const std::string& contents);

}  // namespace vigil::io
