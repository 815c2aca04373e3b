#include "services/io/json_check.h"

#include <cctype>
#include <set>

#include "services/io/input_error.h"

namespace vigil::io {

namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;

constexpr int kMaxDepth = 100;

/// The schema's expectation for one value: a message (object), a list of `field` or a map, or
/// anything (scalars, unknown fields, well-known types: Protobuf checks those itself).
struct Expect {
  const FieldDescriptor* field = nullptr;  ///< the field the value belongs to (nullptr: free)
  bool element = false;                    ///< the value is one element of field's list
};

bool IsWellKnown(const Descriptor* d) { return d->file()->package() == "google.protobuf"; }

/// A recursive-descent JSON reader (RFC 8259) that keeps only what CheckJsonShape reports.
class Checker {
 public:
  Checker(std::string_view json, const std::string& source) : j_(json), source_(source) {}

  void Run(const Descriptor* root) {
    if (j_.substr(0, 3) == "\xEF\xBB\xBF") {
      throw InputError(source_, "",
                       "the file starts with a UTF-8 byte-order mark (BOM): save it as UTF-8 "
                       "without a BOM");
    }
    SkipSpace();
    if (at_ == j_.size())
      throw InputError(source_, "", "the file is empty (expected a JSON object)");
    if (j_[at_] != '{') Syntax("expected a JSON object '{' at the start of the document");
    Object(root, "", 0);
    SkipSpace();
    if (at_ != j_.size()) Syntax("unexpected text after the end of the JSON object");
  }

 private:
  [[noreturn]] void Syntax(const std::string& what) const {
    std::size_t line = 1, column = 1;
    for (std::size_t k = 0; k < at_ && k < j_.size(); ++k) {
      if (j_[k] == '\n') {
        ++line, column = 1;
      } else {
        ++column;
      }
    }
    throw InputError(source_, "",
                     "malformed JSON at line " + std::to_string(line) + ", column " +
                         std::to_string(column) + ": " + what);
  }

  void SkipSpace() {
    while (at_ < j_.size() &&
           (j_[at_] == ' ' || j_[at_] == '\t' || j_[at_] == '\n' || j_[at_] == '\r'))
      ++at_;
  }

  static std::string Kind(char c) {
    switch (c) {
      case '{':
        return "an object {...}";
      case '[':
        return "a list [...]";
      case '"':
        return "a string";
      case 't':
      case 'f':
        return "true or false";
      case 'n':
        return "null";
      default:
        return "a number";
    }
  }

  void Value(const Expect& e, const std::string& path, int depth) {
    SkipSpace();
    if (at_ == j_.size()) Syntax("unexpected end of the file (expected a value)");
    if (depth > kMaxDepth) Syntax("nested deeper than " + std::to_string(kMaxDepth) + " levels");
    const char c = j_[at_];
    if (c == 'n') {
      Literal("null");
      throw InputError(source_, path,
                       "null is not a value: leave the field out for its default, or give a value");
    }
    const FieldDescriptor* f = e.field;
    if (f != nullptr && f->is_map() && !e.element) {
      if (c != '{') throw InputError(source_, path, "expected an object {...}, got " + Kind(c));
      Object(nullptr, path, depth + 1, f->message_type()->map_value());
      return;
    }
    if (f != nullptr && f->is_repeated() && !e.element) {
      if (c != '[') throw InputError(source_, path, "expected a list [...], got " + Kind(c));
      List(f, path, depth + 1);
      return;
    }
    if (f != nullptr && f->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE &&
        !IsWellKnown(f->message_type())) {
      if (c != '{') throw InputError(source_, path, "expected an object {...}, got " + Kind(c));
      Object(f->message_type(), path, depth + 1);
      return;
    }
    Any(path, depth);
  }

  /// A value the schema does not constrain here: only its syntax (and nulls inside) are checked.
  void Any(const std::string& path, int depth) {
    const char c = j_[at_];
    if (c == '{') return Object(nullptr, path, depth + 1);
    if (c == '[') return List(nullptr, path, depth + 1);
    if (c == '"') return (void)String();
    if (c == 't') return Literal("true");
    if (c == 'f') return Literal("false");
    if (c == '-' || (c >= '0' && c <= '9')) return Number();
    Syntax(std::string("expected a value, got '") + c + "'");
  }

  /// An object: with `d`, keys are fields of d; with `values`, every value is one of a map's.
  void Object(const Descriptor* d, const std::string& path, int depth,
              const FieldDescriptor* values = nullptr) {
    ++at_;  // '{'
    std::set<std::string> keys;
    SkipSpace();
    if (at_ < j_.size() && j_[at_] == '}') {
      ++at_;
      return;
    }
    for (;;) {
      SkipSpace();
      if (at_ == j_.size() || j_[at_] != '"') Syntax("expected a key in double quotes");
      const std::string key = String();
      const FieldDescriptor* f = nullptr;
      if (d != nullptr) {
        f = d->FindFieldByName(key);
        for (int k = 0; f == nullptr && k < d->field_count(); ++k)
          if (d->field(k)->json_name() == key) f = d->field(k);  // lowerCamelCase spelling
      }
      const std::string field_path = path.empty() ? key : path + "." + key;
      // `fuel_capacity` and `fuelCapacity` are one field: compare field numbers when known.
      const std::string id = f != nullptr ? "#" + std::to_string(f->number()) : key;
      if (!keys.insert(id).second) {
        throw InputError(source_, field_path,
                         "given twice in one object (remove one: otherwise the last would win "
                         "without a word)");
      }
      SkipSpace();
      if (at_ == j_.size() || j_[at_] != ':') Syntax("expected ':' after the key \"" + key + "\"");
      ++at_;
      Value(Expect{values != nullptr ? values : f, false}, field_path, depth);
      if (!More('}', "expected ',' or '}' in an object")) return;
    }
  }

  /// After a member or element: true on ',' (another follows), false on `close` (the end).
  bool More(char close, const char* what) {
    SkipSpace();
    if (at_ < j_.size() && (j_[at_] == ',' || j_[at_] == close)) return j_[at_++] == ',';
    Syntax(what);
  }

  void List(const FieldDescriptor* f, const std::string& path, int depth) {
    ++at_;  // '['
    SkipSpace();
    if (at_ < j_.size() && j_[at_] == ']') {
      ++at_;
      return;
    }
    for (std::size_t k = 0;; ++k) {
      Value(Expect{f, true}, path + "[" + std::to_string(k) + "]", depth);
      if (!More(']', "expected ',' or ']' in a list")) return;
    }
  }

  std::string String() {
    ++at_;  // '"'
    std::string s;
    while (at_ < j_.size()) {
      const char c = j_[at_++];
      if (c == '"') return s;
      if (static_cast<unsigned char>(c) < 0x20) Syntax("a control character inside a string");
      if (c != '\\') {
        s += c;
        continue;
      }
      if (at_ == j_.size()) break;
      const char x = j_[at_++];
      if (x == 'u') {
        for (int k = 0; k < 4; ++k, ++at_) {
          if (at_ == j_.size() || !std::isxdigit(static_cast<unsigned char>(j_[at_])))
            Syntax("expected four hex digits after \\u");
        }
        s += '?';  // the key is only compared, never shown decoded
      } else if (std::string_view("\"\\/bfnrt").find(x) != std::string_view::npos) {
        s += x;
      } else {
        Syntax(std::string("unknown escape \\") + x + " in a string");
      }
    }
    Syntax("unexpected end of the file inside a string (a missing '\"')");
  }

  void Literal(std::string_view word) {
    if (j_.substr(at_, word.size()) != word) Syntax("expected a value (true, false, null, ...)");
    at_ += word.size();
  }

  void Number() {
    auto digits = [&] {
      const std::size_t from = at_;
      while (at_ < j_.size() && j_[at_] >= '0' && j_[at_] <= '9') ++at_;
      return at_ > from;
    };
    if (j_[at_] == '-') ++at_;
    if (at_ < j_.size() && j_[at_] == '0') {
      ++at_;
    } else if (!digits()) {
      Syntax("expected digits in a number");
    }
    if (at_ < j_.size() && j_[at_] == '.') {
      ++at_;
      if (!digits()) Syntax("expected digits after the decimal point");
    }
    if (at_ < j_.size() && (j_[at_] == 'e' || j_[at_] == 'E')) {
      ++at_;
      if (at_ < j_.size() && (j_[at_] == '+' || j_[at_] == '-')) ++at_;
      if (!digits()) Syntax("expected digits in the exponent");
    }
  }

  std::string_view j_;
  const std::string& source_;
  std::size_t at_ = 0;
};

}  // namespace

void CheckJsonShape(std::string_view json, const std::string& source, const Descriptor* root) {
  Checker(json, source).Run(root);
}

}  // namespace vigil::io
