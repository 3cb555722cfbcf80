// Json: round trips (every double bit-identical), escapes and surrogate pairs, and parse errors that name the
// source, the line and the column.

#include <gtest/gtest.h>

#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "core/util/error.h"
#include "core/util/json.h"
#include "support/oracles.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {

std::string parseError(const std::string& text, const std::string& source = "session.json") {
  return test::errorOf([&] { Json::parse(text, source); });
}

// A finite double from 64 random bits: every exponent (subnormals included) and every mantissa are equally likely.
double randomDouble(test::Rng& rng) {
  while (true) {
    const uint64_t bits = (uint64_t(rng.raw()) << 32) | rng.raw();
    const double v = std::bit_cast<double>(bits);
    if (std::isfinite(v)) return v;
  }
}

// The doubles a %.9g writer, or one that drops trailing digits, subnormals or the sign of zero, would change.
std::vector<double> awkwardDoubles() {
  return {0.1,
          1.0 / 3.0,
          2.0 / 3.0,
          0.123456789012345678,
          -0.0,
          0.0,
          1.0,
          60.0,
          1e15 + 0.5,
          9007199254740993.0,  // 2^53 + 1 (rounds to 2^53: still a double to keep)
          std::nextafter(1.0, 2.0),
          std::nextafter(0.1, 1.0),
          std::numeric_limits<double>::denorm_min(),
          -std::numeric_limits<double>::denorm_min(),
          DBL_MIN,
          std::nextafter(DBL_MIN, 0.0),  // the largest subnormal
          DBL_MAX,
          -DBL_MAX,
          1e-300,
          1e300,
          6.02214076e23,
          -2.5e-7,
          123456789.0,
          std::ldexp(1.0, -1074),
          std::ldexp(1.0, 1023)};
}

// The byte sequence of one code point, written out from the UTF-8 table (RFC 3629), independent of the library.
std::string utf8(uint32_t cp) {
  std::string out;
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
  return out;
}

std::string hex4(unsigned v, bool upper) {
  char buf[8];
  std::snprintf(buf, sizeof buf, upper ? "%04X" : "%04x", v);
  return buf;
}

bool sameJson(const Json& a, const Json& b) {
  if (a.type() != b.type()) return false;
  switch (a.type()) {
    case Json::Type::Null:
      return true;
    case Json::Type::Bool:
      return a.asBool() == b.asBool();
    case Json::Type::Number:
      return std::bit_cast<uint64_t>(a.asNumber()) == std::bit_cast<uint64_t>(b.asNumber());
    case Json::Type::String:
      return a.asString() == b.asString();
    case Json::Type::Array:
      if (a.size() != b.size()) return false;
      for (size_t i = 0; i < a.size(); ++i)
        if (!sameJson(a.asArray()[i], b.asArray()[i])) return false;
      return true;
    case Json::Type::Object:
      if (a.size() != b.size()) return false;
      for (size_t i = 0; i < a.size(); ++i) {
        const auto& [ka, va] = a.asObject()[i];
        const auto& [kb, vb] = b.asObject()[i];
        if (ka != kb || !sameJson(va, vb)) return false;
      }
      return true;
  }
  return false;
}

TEST(Json, ParsesByHand) {
  const Json j = Json::parse(R"({"a": 1, "b": [true, false, null], "c": {"d": "x"}, "e": -2.5e3, "f": []})");
  ASSERT_TRUE(j.isObject());
  EXPECT_EQ(j.size(), 5u);
  EXPECT_EQ(j.find("a")->asNumber(), 1.0);
  const auto& b = j.find("b")->asArray();
  ASSERT_EQ(b.size(), 3u);
  EXPECT_TRUE(b[0].asBool());
  EXPECT_FALSE(b[1].asBool());
  EXPECT_TRUE(b[2].isNull());
  EXPECT_EQ(j.find("c")->find("d")->asString(), "x");
  EXPECT_EQ(j.find("e")->asNumber(), -2500.0);
  EXPECT_TRUE(j.find("f")->isArray());
  EXPECT_EQ(j.find("f")->size(), 0u);
  EXPECT_EQ(j.find("missing"), nullptr);
  EXPECT_EQ(j.numberOr("missing", 7.0), 7.0);
  EXPECT_EQ(j.stringOr("missing", "fallback"), "fallback");
  // Keys keep insertion order.
  EXPECT_EQ(j.asObject()[0].first, "a");
  EXPECT_EQ(j.asObject()[4].first, "f");
}

TEST(Json, EscapesRoundTrip) {
  std::string all;
  for (int c = 1; c < 128; ++c) all += static_cast<char>(c);
  all += "\xc3\xa9\xe2\x82\xac";  // UTF-8 bytes pass through untouched
  Json j = Json::object();
  j.set("text", all);
  j.set("quote\"key\\", "v");
  for (int indent : {-1, 0, 2}) {
    const std::string text = j.dump(indent);
    // Control characters never appear raw in the output.
    for (char c : text)
      if (static_cast<unsigned char>(c) < 0x20) {
        ASSERT_TRUE(c == '\n') << "raw control character in " << text;
      }
    const Json back = Json::parse(text);
    EXPECT_EQ(back.find("text")->asString(), all);
    EXPECT_EQ(back.find("quote\"key\\")->asString(), "v");
  }
  // Escapes as written by hand, including \u forms (BMP code points become UTF-8).
  const Json e = Json::parse(R"(["\"\\\/\b\f\n\r\t", "\u0041\u00e9\u20ac", "\u0000x"])");
  EXPECT_EQ(e.asArray()[0].asString(), "\"\\/\b\f\n\r\t");
  EXPECT_EQ(e.asArray()[1].asString(), "A\xc3\xa9\xe2\x82\xac");
  EXPECT_EQ(e.asArray()[2].asString(), std::string("\0x", 2));
}

TEST(Json, RandomDocumentsRoundTrip) {
  test::Rng rng(5);
  std::function<Json(int)> make = [&](int depth) -> Json {
    const int kind = depth > 3 ? rng.integer(0, 3) : rng.integer(0, 5);
    switch (kind) {
      case 0:
        return Json();
      case 1:
        return Json(rng.uniform() < 0.5);
      case 2: {
        // Integers, doubles of everyday size with all their digits, and doubles from random bits.
        const double u = rng.uniform();
        if (u < 0.3) return Json(rng.integer(-1000000, 1000000));
        if (u < 0.6) return Json(rng.normal() * std::pow(10.0, rng.integer(-20, 20)));
        return Json(randomDouble(rng));
      }
      case 3: {
        std::string s;
        const int n = rng.integer(0, 12);
        for (int i = 0; i < n; ++i) s += static_cast<char>(rng.integer(1, 126));
        return Json(s);
      }
      case 4: {
        Json a = Json::array();
        const int n = rng.integer(0, 4);
        for (int i = 0; i < n; ++i) a.push(make(depth + 1));
        return a;
      }
      default: {
        Json o = Json::object();
        const int n = rng.integer(0, 4);
        for (int i = 0; i < n; ++i)
          o.set("k" + std::to_string(i) + std::string(1, static_cast<char>(rng.integer(32, 126))), make(depth + 1));
        return o;
      }
    }
  };
  for (int rep = 0; rep < 300; ++rep) {
    const Json j = make(0);
    for (int indent : {-1, 2}) {
      const Json back = Json::parse(j.dump(indent));
      ASSERT_TRUE(sameJson(j, back)) << j.dump(2) << "\nbecame\n" << back.dump(2);
      ASSERT_EQ(back.dump(indent), j.dump(indent));  // the writer is deterministic
    }
  }
}

TEST(Json, DoublesRoundTripBitIdentical) {
  test::Rng rng(11);
  std::vector<double> values = awkwardDoubles();
  for (int i = 0; i < 20000; ++i) values.push_back(randomDouble(rng));
  for (int i = 0; i < 2000; ++i) values.push_back(std::ldexp(rng.uniform(), -1074 + rng.integer(0, 52)));  // subnormal
  for (int i = 0; i < 2000; ++i) values.push_back(rng.integer(1, 1000) / double(rng.integer(1, 1000)));    // p/q
  Json all = Json::array();
  for (const double v : values) {
    const std::string text = Json(v).dump(-1);
    const double back = Json::parse(text).asNumber();
    ASSERT_EQ(std::bit_cast<uint64_t>(back), std::bit_cast<uint64_t>(v)) << text;
    all.push(v);
  }
  // Inside a document and through a second round trip: nothing drifts.
  for (int indent : {-1, 2}) {
    const Json once = Json::parse(all.dump(indent));
    const Json twice = Json::parse(once.dump(indent));
    ASSERT_EQ(twice.size(), values.size());
    for (size_t i = 0; i < values.size(); ++i)
      ASSERT_EQ(std::bit_cast<uint64_t>(twice.asArray()[i].asNumber()), std::bit_cast<uint64_t>(values[i]));
    EXPECT_EQ(once.dump(indent), all.dump(indent));
  }
}

TEST(Json, NumbersAreWrittenPlainly) {
  EXPECT_EQ(Json(42).dump(-1), "42");
  EXPECT_EQ(Json(0.1).dump(-1), "0.1");  // shortest text that reads back exactly, not 0.100000001
  EXPECT_EQ(Json(size_t(7)).dump(-1), "7");
  // JSON has no NaN or infinity: they are written as null.
  EXPECT_EQ(Json(std::nan("")).dump(-1), "null");
  EXPECT_EQ(Json(INFINITY).dump(-1), "null");
  EXPECT_EQ(Json(-INFINITY).dump(-1), "null");
}

TEST(Json, SurrogatePairsDecodeToUtf8) {
  // U+1F600 (an emoji), the first and the last supplementary code points.
  EXPECT_EQ(Json::parse(R"("\ud83d\ude00")").asString(), "\xF0\x9F\x98\x80");
  EXPECT_EQ(Json::parse(R"("\uD800\uDC00")").asString(), "\xF0\x90\x80\x80");
  EXPECT_EQ(Json::parse(R"("\udbff\udfff")").asString(), "\xF4\x8F\xBF\xBF");
  test::Rng rng(3);
  for (int i = 0; i < 2000; ++i) {
    const uint32_t cp = 0x10000 + static_cast<uint32_t>(rng.integer(0, 0xFFFFF));
    const unsigned hi = 0xD800 + ((cp - 0x10000) >> 10), lo = 0xDC00 + ((cp - 0x10000) & 0x3FF);
    const bool upper = rng.uniform() < 0.5;
    const std::string text = "[\"a\\u" + hex4(hi, upper) + "\\u" + hex4(lo, upper) + "b\"]";
    const Json j = Json::parse(text);
    ASSERT_EQ(j.asArray()[0].asString(), "a" + utf8(cp) + "b") << text;
    // What the writer makes of it reads back the same (UTF-8 is written as it is).
    ASSERT_EQ(Json::parse(j.dump(-1)).asArray()[0].asString(), "a" + utf8(cp) + "b");
  }
  // Every BMP code point outside the surrogate block as a \u escape.
  for (uint32_t cp = 1; cp < 0x10000; cp += 7) {
    if (cp >= 0xD800 && cp <= 0xDFFF) continue;
    ASSERT_EQ(Json::parse("\"\\u" + hex4(cp, cp % 2) + "\"").asString(), utf8(cp)) << cp;
  }
  // Half a pair, a pair the wrong way round, or a low surrogate alone is not text: an error naming the line.
  for (const char* bad : {"\n[\"\\ud83d\"]", "\n[\"\\ude00\\ud83d\"]", "\n[\"\\ude00\"]", "\n[\"\\ud83dx\"]"}) {
    const std::string msg = parseError(bad, "names.json");
    EXPECT_NE(msg.find("names.json:2:"), std::string::npos) << bad << ": " << msg;
    EXPECT_NE(msg.find("surrogate"), std::string::npos) << msg;
  }
}

TEST(Json, BytesThatAreNotUtf8AreWrittenAsReplacementCharacters) {
  // A marker name from a Latin-1 C3D: the report still gets written, as valid JSON.
  const Json j = Json(std::string("caf\xe9"));
  const std::string text = j.dump(-1);
  EXPECT_EQ(Json::parse(text).asString(), "caf\xEF\xBF\xBD");
}

TEST(Json, SyntaxErrorsNameTheFileLineAndColumn) {
  EXPECT_EQ(parseError("[1, 2,\n\n 3 4]", "take.json").rfind("take.json:3:4: invalid JSON: ", 0), 0u)
      << parseError("[1, 2,\n\n 3 4]", "take.json");
  EXPECT_EQ(parseError("{\"a\": 1,\n  \"b\" 2}", "rig.json").rfind("rig.json:2:7: invalid JSON: ", 0), 0u)
      << parseError("{\"a\": 1,\n  \"b\" 2}", "rig.json");
  EXPECT_NE(parseError("{\"a\": [1,\n").find("truncated"), std::string::npos);
  // A stray character put anywhere between the tokens of a pretty-printed document is reported where it was put;
  // the expected line and column come from splitting the text into lines.
  test::Rng rng(17);
  Json doc = Json::object();
  for (int k = 0; k < 12; ++k) {
    Json row = Json::array();
    for (int i = 0; i < 3; ++i) row.push(i % 2 ? Json(randomDouble(rng)) : Json("s" + std::to_string(i)));
    doc.set("key" + std::to_string(k), row);
  }
  const std::string text = doc.dump(2);
  std::vector<size_t> between;  // indices outside strings where a new token may start
  bool inString = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (inString) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        inString = false;
      continue;
    }
    if (c == '"') inString = true;
    if (c == ' ' || c == '\n' || c == ',' || c == ']' || c == '}' || c == '"') between.push_back(i);
  }
  ASSERT_GT(between.size(), 50u);
  for (int rep = 0; rep < 200; ++rep) {
    const size_t at = between[static_cast<size_t>(rng.integer(0, static_cast<int>(between.size()) - 1))];
    std::string bad = text;
    bad.insert(at, "#");
    std::istringstream lines(bad);
    std::string line;
    size_t lineNo = 0, start = 0;
    while (std::getline(lines, line)) {
      ++lineNo;
      if (at < start + line.size() + 1) break;
      start += line.size() + 1;
    }
    const std::string want = "doc.json:" + std::to_string(lineNo) + ":" + std::to_string(at - start + 1) + ": ";
    const std::string msg = parseError(bad, "doc.json");
    ASSERT_EQ(msg.rfind(want, 0), 0u) << "'#' inserted at " << at << ": " << msg;
  }
}

TEST(Json, ParseErrorsNameTheLine) {
  const std::string msg = parseError("{\n  \"a\": 1,\n  \"b\": tru\n}", "session.json");
  EXPECT_NE(msg.find("session.json:3:"), std::string::npos) << msg;
  EXPECT_NE(parseError("[1, 2,\n\n 3 4]").find(":3:"), std::string::npos) << parseError("[1, 2,\n\n 3 4]");
  EXPECT_NE(parseError("{\"a\" 1}").find(":1:"), std::string::npos);
  EXPECT_NE(parseError("{\"a\": 1}\n\nextra").find(":3:"), std::string::npos);
  EXPECT_NE(parseError("\n\n{\"a\": \"\\q\"}").find(":3:"), std::string::npos);  // unknown escape
  EXPECT_NE(parseError("{a: 1}").find(":1:"), std::string::npos);                // unquoted key
  EXPECT_NE(parseError("[-]").find("number"), std::string::npos);
  EXPECT_NE(parseError("").find("session.json"), std::string::npos);
}

TEST(Json, NonJsonTokensAreRejected) {
  // The parser is documented as strict: what strtod or strtoul would accept beyond JSON's grammar must be an error.
  for (const char* text :
       {"[-inf]", "[-nan]", "[0x10]", "[1e]", "[.5]", "[+1]", "[\"\\u12G4\"]", "[\"\\u00\"]", "[01]", "[1e999]"}) {
    EXPECT_FALSE(parseError(text).empty()) << text << " was accepted";
  }
  for (const char* text : {"[0]", "[-0.5]", "[1e5]", "[1E-5]", "[2.5e+3]", "[\"\\u00e9\"]"}) {
    EXPECT_TRUE(parseError(text).empty()) << text << ": " << parseError(text);
  }
}

TEST(Json, TruncatedInputIsAnError) {
  const std::string full =
      R"({"name": "take \"01\"", "frames": [1, 2, 3], "nested": {"k": [true, null]}, "u": "\u00e9"})";
  ASSERT_NO_THROW(Json::parse(full));
  // Every proper prefix (except those that happen to be complete values, which none of these are) must fail cleanly.
  for (size_t n = 0; n < full.size(); ++n) {
    const std::string msg = parseError(full.substr(0, n), "cut.json");
    EXPECT_FALSE(msg.empty()) << "prefix of length " << n << " parsed: " << full.substr(0, n);
    EXPECT_NE(msg.find("cut.json:1:"), std::string::npos) << msg;
  }
}

TEST(Json, WrongTypesAreNamed) {
  const Json j = Json::parse(R"({"ks": "high", "n": 3})");
  try {
    j.numberOr("ks", 0.1);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("\"ks\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(j.find("n")->asString(), Error);
  EXPECT_THROW(j.asArray(), Error);
}

TEST(Json, DeepNestingIsRejectedNotACrash) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_FALSE(parseError(deep).empty());
}

}  // namespace
}  // namespace blendmap::core
