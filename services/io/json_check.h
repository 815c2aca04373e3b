#pragma once
/// \file
/// A strict look at a JSON document before Protobuf's JSON parser reads it, for what that parser
/// accepts silently or reports unclearly:
/// - a UTF-8 byte-order mark, an empty file, a syntax error (reported with line and column);
/// - a key given twice in one object (Protobuf silently keeps the last);
/// - a `null` value (Protobuf silently takes the field's default, e.g. position (0,0));
/// - an object where the schema has a list, or the reverse (Protobuf then names a field inside,
///   e.g. `deadline` for `"stationary": {...}`).
/// Each is an InputError naming the file and the field path (`stationary[2].position`).

#include <string>
#include <string_view>

#include <google/protobuf/descriptor.h>

namespace vigil::io {

/// Throws InputError(source, field, what) for the first problem above; returns when `json` is a
/// well-formed JSON object without them. Unknown fields and scalar types are left to Protobuf,
/// which names them well. `root` is the schema of the document (nullptr: no shape checks).
void CheckJsonShape(std::string_view json, const std::string& source,
                    const google::protobuf::Descriptor* root);

}  // namespace vigil::io
