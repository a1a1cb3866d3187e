// SPDX-License-Identifier: MIT
// The JSON reader and writers (json.h): what RFC 8259 allows and nothing else, the writers'
// escaping and number rules, and that what they write reads back the same.
#include "ctex/bake/json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "ctex/bake/error.h"

namespace ctex::bake {
namespace {

// The message ParseJson throws for `text`, or "" when it parses.
std::string JsonError(const std::string& text) {
  try {
    ParseJson(text, "f.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(Json, ReadsWhatRfc8259Allows) {
  const JsonValue v = ParseJson(
      "\xEF\xBB\xBF {\"a\": [1, -2.5e3, 0, true, false, null], \"b\": {\"c\": \"x\\\"y\\\\z\\/"
      "\\n\\u00e9\\ud83d\\ude00\"},\n \"\": \"caf\xC3\xA9\"}",
      "f.json");
  ASSERT_EQ(v.type, JsonValue::Type::kObject);
  ASSERT_EQ(v.object.size(), 3u);
  EXPECT_EQ(v.object[0].key, "a");
  const JsonValue& a = v.object[0].value;
  ASSERT_EQ(a.array.size(), 6u);
  EXPECT_EQ(a.array[0].number, 1.0);
  EXPECT_EQ(a.array[1].number, -2500.0);
  EXPECT_EQ(a.array[3].type, JsonValue::Type::kBool);
  EXPECT_TRUE(a.array[3].boolean);
  EXPECT_FALSE(a.array[4].boolean);
  EXPECT_EQ(a.array[5].type, JsonValue::Type::kNull);
  EXPECT_EQ(v.object[1].value.object[0].value.string, "x\"y\\z/\n\xC3\xA9\xF0\x9F\x98\x80");
  EXPECT_EQ(v.object[2].key, "");
  EXPECT_EQ(v.object[2].value.string, "caf\xC3\xA9");
  EXPECT_EQ(v.object[2].value.line, 2);
  EXPECT_EQ(ParseJson("  \"s\"  ", "f").string, "s");
  EXPECT_EQ(ParseJson("[]", "f").array.size(), 0u);
  EXPECT_EQ(ParseJson("{}", "f").object.size(), 0u);
}

TEST(Json, RefusesEverythingElseNamingWhere) {
  struct Case {
    const char* text;
    const char* message;  // part of the message, after "f.json:<line>:<column>: "
  };
  const Case cases[] = {
      {"", "expected a value, got end of file"},
      {"{\"a\": 1,}", "expected a key in double quotes, got '}'"},
      {"[1, 2,]", "expected a value, got ']'"},
      {"{\"a\": 1 // no\n}", "expected ',' or '}' in an object, got '/'"},
      {"{'a': 1}", "expected a key in double quotes, got '''"},
      {"{\"a\": 1, \"a\": 2}", "key \"a\" appears twice"},
      {"\"\\x\"", "unknown escape \\'x'"},
      {"\"\\ud800\"", "a high surrogate alone"},
      {"\"\\udc00\"", "a low surrogate without a high one"},
      {"\"a\tb\"", "control character"},
      {"\"abc", "unterminated string"},
      {"01", "may not start with 0"},
      {"1.", "a digit must follow '.'"},
      {"-", "a number needs a digit"},
      {"NaN", "expected a value, got 'N'"},
      {"1e999", "out of range"},
      {"truex", "after true"},
      {"{} {}", "after the value"},
      {"\"\xC3\x28\"", "invalid UTF-8"},
      {"\"\xED\xA0\x80\"", "invalid UTF-8"},  // an encoded surrogate
      {"\"\xC0\xAF\"", "invalid UTF-8"},      // overlong
      {"{\"a\" 1}", "expected ':' after key \"a\""},
  };
  for (const Case& c : cases) {
    const std::string message = JsonError(c.text);
    EXPECT_EQ(message.rfind("f.json:", 0), 0u) << c.text << " -> " << message;
    EXPECT_NE(message.find(c.message), std::string::npos) << c.text << " -> " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
  // Line and column of the fault.
  EXPECT_NE(JsonError("{\n  \"a\": [1,\n    2 3]}").find("f.json:3:7:"), std::string::npos)
      << JsonError("{\n  \"a\": [1,\n    2 3]}");
  std::string deep(300, '[');
  EXPECT_NE(JsonError(deep).find("deeper than 256"), std::string::npos);
}

TEST(JsonString, EscapesQuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(JsonString(""), "\"\"");
  EXPECT_EQ(JsonString("plain"), "\"plain\"");
  EXPECT_EQ(JsonString("say \"hi\""), "\"say \\\"hi\\\"\"");
  EXPECT_EQ(JsonString("C:\\dir\\"), "\"C:\\\\dir\\\\\"");
  EXPECT_EQ(JsonString("a\nb\tc\rd"), "\"a\\u000ab\\u0009c\\u000dd\"");
  EXPECT_EQ(JsonString(std::string("\x00\x01\x1f", 3)), "\"\\u0000\\u0001\\u001f\"");
  // '/' and every byte of UTF-8 stay as they are.
  EXPECT_EQ(JsonString("a/b"), "\"a/b\"");
  EXPECT_EQ(JsonString("caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80"),
            "\"caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\x98\x80\"");
}

TEST(JsonString, ReadsBackAsTheSameText) {
  std::string every_ascii;
  for (int c = 0; c < 0x80; ++c) every_ascii.push_back(char(c));
  for (const std::string& text :
       {every_ascii, std::string("caf\xC3\xA9 \xF0\x9F\x98\x80 \"\\\""), std::string()}) {
    const JsonValue v = ParseJson(JsonString(text), "written");
    ASSERT_EQ(v.type, JsonValue::Type::kString);
    EXPECT_EQ(v.string, text);
  }
}

TEST(JsonNumber, NonFiniteIsNull) {
  EXPECT_EQ(JsonNumber(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(JsonNumber(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(JsonNumber(-std::numeric_limits<double>::infinity()), "null");
  // Inside an array, as the writers use it, a reader sees null.
  std::string array = "[";
  array += JsonNumber(std::nan(""));
  array += "]";
  EXPECT_EQ(ParseJson(array, "f").array.at(0).type, JsonValue::Type::kNull);
}

TEST(JsonNumber, NineSignificantDigits) {
  EXPECT_EQ(JsonNumber(0.0), "0");
  EXPECT_EQ(JsonNumber(1.0), "1");
  EXPECT_EQ(JsonNumber(-2.5), "-2.5");
  EXPECT_EQ(JsonNumber(1.0 / 3.0), "0.333333333");
  EXPECT_EQ(JsonNumber(123456789012.0), "1.23456789e+11");
  EXPECT_EQ(JsonNumber(1e-7), "1e-07");
}

TEST(JsonNumber, EveryFloatReadsBackExactly) {
  const float kFloats[] = {0.1f,
                           -0.3f,
                           1.0f / 3.0f,
                           3.14159274f,
                           16777217.0f,
                           1e-38f,
                           std::numeric_limits<float>::denorm_min(),
                           3.0e38f,
                           -2.5e-30f,
                           std::nextafter(1.0f, 2.0f)};
  for (const float f : kFloats) {
    const std::string text = JsonNumber(f);
    const JsonValue v = ParseJson(text, "f");
    ASSERT_EQ(v.type, JsonValue::Type::kNumber) << text;
    EXPECT_EQ(float(v.number), f) << text;
  }
}

TEST(Utf8SequenceLength, ChecksEachSequence) {
  using namespace std::string_view_literals;
  EXPECT_EQ(Utf8SequenceLength("\xC3\xA9"sv, 0), 2);
  EXPECT_EQ(Utf8SequenceLength("x\xE2\x82\xAC"sv, 1), 3);
  EXPECT_EQ(Utf8SequenceLength("\xF0\x9F\x98\x80"sv, 0), 4);
  EXPECT_EQ(Utf8SequenceLength("\xF4\x8F\xBF\xBF"sv, 0), 4);  // U+10FFFF, the last
  EXPECT_EQ(Utf8SequenceLength("\x80"sv, 0), 0);              // a continuation byte first
  EXPECT_EQ(Utf8SequenceLength("\xC0\xAF"sv, 0), 0);          // overlong '/'
  EXPECT_EQ(Utf8SequenceLength("\xE0\x80\xAF"sv, 0), 0);      // overlong, 3 bytes
  EXPECT_EQ(Utf8SequenceLength("\xED\xA0\x80"sv, 0), 0);      // U+D800, a surrogate
  EXPECT_EQ(Utf8SequenceLength("\xF4\x90\x80\x80"sv, 0), 0);  // past U+10FFFF
  EXPECT_EQ(Utf8SequenceLength("\xC3\x28"sv, 0), 0);          // not a continuation
  EXPECT_EQ(Utf8SequenceLength("\xE2\x82"sv, 0), -1);         // cut short
  EXPECT_EQ(Utf8SequenceLength("\xF0\x9F\x98"sv, 0), -1);
}

TEST(JsonTypeName, NamesEachType) {
  EXPECT_STREQ(JsonTypeName(JsonValue::Type::kNull), "null");
  EXPECT_STREQ(JsonTypeName(JsonValue::Type::kBool), "true or false");
  EXPECT_STREQ(JsonTypeName(JsonValue::Type::kNumber), "number");
  EXPECT_STREQ(JsonTypeName(JsonValue::Type::kString), "string");
  EXPECT_STREQ(JsonTypeName(JsonValue::Type::kArray), "array");
  EXPECT_STREQ(JsonTypeName(JsonValue::Type::kObject), "object");
}

}  // namespace
}  // namespace ctex::bake
