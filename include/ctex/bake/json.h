// SPDX-License-Identifier: MIT
// A small strict JSON reader (RFC 8259) for the baker's sidecar files (events.json), and the
// two writers every JSON the baker prints goes through (info --json, path --json, exports).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace ctex::bake {

struct JsonMember;

/// One JSON value as plain data. Only the member of its type is set.
struct JsonValue {
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };
  Type type = Type::kNull;
  bool boolean = false;
  double number = 0.0;
  std::string string;  ///< UTF-8, escapes decoded
  std::vector<JsonValue> array;
  /// Members in the order of the text; keys are unique (a repeated key is an error).
  /// (A vector of a struct declared below: a std::pair of the incomplete JsonValue does not
  /// compile with Clang's libstdc++ checks.)
  std::vector<JsonMember> object;
  int line = 0, column = 0;  ///< where the value starts in the text, 1-based (column in bytes)
};

/// One member of a JSON object.
struct JsonMember {
  std::string key;
  JsonValue value;
};

/// "null", "true or false", "number", "string", "array" or "object" (static).
const char* JsonTypeName(JsonValue::Type type);

/// Parses `text` as one JSON document (RFC 8259), strictly: no comments, no trailing commas, no
/// single quotes, no NaN or Infinity, no control characters inside strings, valid UTF-8 only
/// (\u escapes with surrogate pairs decoded to UTF-8; a lone surrogate is an error), a repeated
/// key in an object is an error, nesting at most 256 deep, nothing but white space after the
/// value. A UTF-8 byte order mark at the start is skipped. Throws Error "<name>:<line>:<column>:
/// <what is wrong>" (one line) at the first fault.
JsonValue ParseJson(std::string_view text, const std::string& name);

/// `text` as a JSON string literal, quotes included: '"' and '\\' escaped, control characters as
/// \u00XX, every other byte (UTF-8) as it is.
std::string JsonString(std::string_view text);

/// `value` as a JSON number with 9 significant digits (a float reads back exactly); "null" when
/// it is not finite, since JSON has no NaN or infinity (a reader sees the value is unknown).
std::string JsonNumber(double value);

/// The length (2 to 4) of the UTF-8 sequence starting at text[pos] (a byte >= 0x80), checked: no
/// overlongs, no surrogates, at most U+10FFFF. 0 when it is not valid UTF-8, -1 when it is cut
/// short by the end of `text`.
int Utf8SequenceLength(std::string_view text, std::size_t pos);

}  // namespace ctex::bake
