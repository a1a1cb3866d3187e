// SPDX-License-Identifier: MIT
// A recursive-descent JSON reader that refuses everything RFC 8259 does not allow, so a typo in
// a sidecar file is reported where it is instead of being read as something else.
#include "ctex/bake/json.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "ctex/bake/error.h"

namespace ctex::bake {
namespace {

constexpr int kMaxDepth = 256;

class Parser {
 public:
  Parser(std::string_view text, const std::string& name) : text_(text), name_(name) {
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") pos_ = line_start_ = 3;  // a byte order mark
  }

  JsonValue Document() {
    SkipSpace();
    JsonValue v = Value(0);
    SkipSpace();
    if (pos_ < text_.size()) Fail("unexpected " + Describe() + " after the value");
    return v;
  }

 private:
  // Line and column of pos_, 1-based (columns count bytes). A newline outside white space is
  // an error before it is passed, so SkipSpace alone keeps the line.
  [[noreturn]] void Fail(const std::string& what) const {
    throw Error(name_ + ":" + std::to_string(line_) + ":" + std::to_string(pos_ - line_start_ + 1) +
                ": " + what);
  }

  // The character at pos_ for a message.
  std::string Describe() const {
    if (pos_ >= text_.size()) return "end of file";
    const unsigned char c = static_cast<unsigned char>(text_[pos_]);
    if (c >= 0x20 && c < 0x7f) return std::string("'") + char(c) + "'";
    char buf[16];
    std::snprintf(buf, sizeof buf, "byte 0x%02x", c);
    return buf;
  }

  void SkipSpace() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' ||
                                   text_[pos_] == '\n' || text_[pos_] == '\r')) {
      if (text_[pos_] == '\n') {
        ++line_;
        line_start_ = pos_ + 1;
      }
      ++pos_;
    }
  }

  void Where(JsonValue& v) const {
    v.line = line_;
    v.column = int(pos_ - line_start_ + 1);
  }

  JsonValue Value(int depth) {
    if (depth >= kMaxDepth) Fail("nested deeper than 256 levels");
    JsonValue v;
    Where(v);
    if (pos_ >= text_.size()) Fail("expected a value, got end of file");
    const char c = text_[pos_];
    if (c == '{') {
      v.type = JsonValue::Type::kObject;
      Object(v, depth);
    } else if (c == '[') {
      v.type = JsonValue::Type::kArray;
      Array(v, depth);
    } else if (c == '"') {
      v.type = JsonValue::Type::kString;
      v.string = String();
    } else if (c == '-' || (c >= '0' && c <= '9')) {
      v.type = JsonValue::Type::kNumber;
      v.number = Number();
    } else if (Literal("true")) {
      v.type = JsonValue::Type::kBool;
      v.boolean = true;
    } else if (Literal("false")) {
      v.type = JsonValue::Type::kBool;
    } else if (Literal("null")) {
      v.type = JsonValue::Type::kNull;
    } else {
      Fail("expected a value, got " + Describe());
    }
    return v;
  }

  bool Literal(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) return false;
    pos_ += word.size();
    // "trueish" is not true followed by garbage but one bad word.
    if (pos_ < text_.size() && std::isalnum(static_cast<unsigned char>(text_[pos_]))) {
      Fail("unexpected " + Describe() + " after " + std::string(word));
    }
    return true;
  }

  void Object(JsonValue& v, int depth) {
    ++pos_;  // '{'
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == '}') {
      ++pos_;
      return;
    }
    for (;;) {
      SkipSpace();
      if (pos_ >= text_.size() || text_[pos_] != '"') {
        Fail("expected a key in double quotes, got " + Describe());
      }
      const std::size_t key_at = pos_;
      std::string key = String();
      for (const auto& member : v.object) {
        if (member.key == key) {
          pos_ = key_at;
          Fail("key \"" + key + "\" appears twice");
        }
      }
      SkipSpace();
      if (pos_ >= text_.size() || text_[pos_] != ':') {
        Fail("expected ':' after key \"" + key + "\", got " + Describe());
      }
      ++pos_;
      SkipSpace();
      JsonValue member = Value(depth + 1);
      v.object.push_back(JsonMember{std::move(key), std::move(member)});
      SkipSpace();
      if (pos_ < text_.size() && text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < text_.size() && text_[pos_] == '}') {
        ++pos_;
        return;
      }
      Fail("expected ',' or '}' in an object, got " + Describe());
    }
  }

  void Array(JsonValue& v, int depth) {
    ++pos_;  // '['
    SkipSpace();
    if (pos_ < text_.size() && text_[pos_] == ']') {
      ++pos_;
      return;
    }
    for (;;) {
      SkipSpace();
      v.array.push_back(Value(depth + 1));
      SkipSpace();
      if (pos_ < text_.size() && text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (pos_ < text_.size() && text_[pos_] == ']') {
        ++pos_;
        return;
      }
      Fail("expected ',' or ']' in an array, got " + Describe());
    }
  }

  unsigned Hex4() {
    if (pos_ + 4 > text_.size()) Fail("\\u needs four hex digits");
    unsigned value = 0;
    for (int i = 0; i < 4; ++i) {
      const char c = text_[pos_];
      value <<= 4;
      if (c >= '0' && c <= '9') {
        value |= unsigned(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        value |= unsigned(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        value |= unsigned(c - 'A' + 10);
      } else {
        Fail("\\u needs four hex digits, got " + Describe());
      }
      ++pos_;
    }
    return value;
  }

  static void AppendUtf8(std::string& out, std::uint32_t cp) {
    if (cp < 0x80) {
      out += char(cp);
    } else if (cp < 0x800) {
      out += char(0xC0 | (cp >> 6));
      out += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += char(0xE0 | (cp >> 12));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    } else {
      out += char(0xF0 | (cp >> 18));
      out += char(0x80 | ((cp >> 12) & 0x3F));
      out += char(0x80 | ((cp >> 6) & 0x3F));
      out += char(0x80 | (cp & 0x3F));
    }
  }

  // One UTF-8 sequence starting at pos_ (a byte >= 0x80), checked and copied.
  void Utf8(std::string& out) {
    const int length = Utf8SequenceLength(text_, pos_);
    if (length < 0) Fail("invalid UTF-8 (truncated sequence)");
    if (length == 0) Fail("invalid UTF-8 (" + Describe() + ")");
    out.append(text_.substr(pos_, std::size_t(length)));
    pos_ += std::size_t(length);
  }

  std::string String() {
    ++pos_;  // '"'
    std::string out;
    for (;;) {
      if (pos_ >= text_.size()) Fail("unterminated string");
      const unsigned char c = static_cast<unsigned char>(text_[pos_]);
      if (c == '"') {
        ++pos_;
        return out;
      }
      if (c < 0x20) Fail("control character (" + Describe() + ") in a string: escape it");
      if (c >= 0x80) {
        Utf8(out);
        continue;
      }
      if (c != '\\') {
        out += char(c);
        ++pos_;
        continue;
      }
      ++pos_;
      if (pos_ >= text_.size()) Fail("unterminated string");
      const char e = text_[pos_++];
      switch (e) {
        case '"':
        case '\\':
        case '/':
          out += e;
          break;
        case 'b':
          out += '\b';
          break;
        case 'f':
          out += '\f';
          break;
        case 'n':
          out += '\n';
          break;
        case 'r':
          out += '\r';
          break;
        case 't':
          out += '\t';
          break;
        case 'u': {
          std::uint32_t cp = Hex4();
          if (cp >= 0xDC00 && cp <= 0xDFFF) Fail("\\u escape: a low surrogate without a high one");
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            if (text_.substr(pos_, 2) != "\\u") Fail("\\u escape: a high surrogate alone");
            pos_ += 2;
            const std::uint32_t low = Hex4();
            if (low < 0xDC00 || low > 0xDFFF) Fail("\\u escape: a high surrogate alone");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
          }
          AppendUtf8(out, cp);
          break;
        }
        default:
          --pos_;
          Fail("unknown escape \\" + Describe());
      }
    }
  }

  double Number() {
    const std::size_t start = pos_;
    const auto digit = [&] {
      return pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9';
    };
    if (text_[pos_] == '-') ++pos_;
    if (!digit()) Fail("a number needs a digit, got " + Describe());
    if (text_[pos_] == '0') {
      ++pos_;
      if (digit()) Fail("a number may not start with 0");
    } else {
      while (digit()) ++pos_;
    }
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      if (!digit()) Fail("a digit must follow '.', got " + Describe());
      while (digit()) ++pos_;
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (!digit()) Fail("a digit must follow the exponent, got " + Describe());
      while (digit()) ++pos_;
    }
    const std::string number(text_.substr(start, pos_ - start));
    const double value = std::strtod(number.c_str(), nullptr);
    if (!std::isfinite(value)) {
      pos_ = start;
      Fail("number " + number + " is out of range");
    }
    return value;
  }

  std::string_view text_;
  const std::string& name_;
  std::size_t pos_ = 0;
  int line_ = 1;
  std::size_t line_start_ = 0;
};

}  // namespace

const char* JsonTypeName(JsonValue::Type type) {
  switch (type) {
    case JsonValue::Type::kNull:
      return "null";
    case JsonValue::Type::kBool:
      return "true or false";
    case JsonValue::Type::kNumber:
      return "number";
    case JsonValue::Type::kString:
      return "string";
    case JsonValue::Type::kArray:
      return "array";
    case JsonValue::Type::kObject:
      return "object";
  }
  return "?";
}

JsonValue ParseJson(std::string_view text, const std::string& name) {
  return Parser(text, name).Document();
}

int Utf8SequenceLength(std::string_view text, std::size_t pos) {
  const unsigned char c = static_cast<unsigned char>(text[pos]);
  int extra = 0;
  std::uint32_t cp = 0, min = 0;
  if (c >= 0xC2 && c <= 0xDF) {
    extra = 1, cp = c & 0x1F, min = 0x80;
  } else if (c >= 0xE0 && c <= 0xEF) {
    extra = 2, cp = c & 0x0F, min = 0x800;
  } else if (c >= 0xF0 && c <= 0xF4) {
    extra = 3, cp = c & 0x07, min = 0x10000;
  } else {
    return 0;
  }
  if (pos + std::size_t(extra) >= text.size()) return -1;
  for (int i = 1; i <= extra; ++i) {
    const unsigned char d = static_cast<unsigned char>(text[pos + std::size_t(i)]);
    if ((d & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (d & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  return extra + 1;
}

std::string JsonString(std::string_view text) {
  std::string out = "\"";
  for (const char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
      out += buffer;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

std::string JsonNumber(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

}  // namespace ctex::bake
