// Json: round trips, escapes, and parse errors that name the source and the line.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/util/error.h"
#include "core/util/json.h"
#include "support/oracles.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {

std::string parseError(const std::string& text, const std::string& source = "session.json") {
  return test::errorOf([&] { Json::parse(text, source); });
}

bool sameJson(const Json& a, const Json& b) {
  if (a.type() != b.type()) return false;
  switch (a.type()) {
    case Json::Type::Null:
      return true;
    case Json::Type::Bool:
      return a.asBool() == b.asBool();
    case Json::Type::Number:
      return a.asNumber() == b.asNumber();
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
        // Integers, and doubles that survive %.9g (the writer's precision): 9 significant digits.
        if (rng.uniform() < 0.5) return Json(static_cast<double>(rng.integer(-1000000, 1000000)));
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.9g", rng.normal() * std::pow(10.0, rng.integer(-20, 20)));
        return Json(std::strtod(buf, nullptr));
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

TEST(Json, NumbersAreWrittenExactlyEnough) {
  for (double v : {0.0, 1.0, -3.0, 1e14, 0.1, 1.0 / 3.0, -2.5e-7, 123456789.0, 6.02214076e23}) {
    const Json back = Json::parse(Json(v).dump(-1));
    EXPECT_NEAR(back.asNumber(), v, std::fabs(v) * 1e-8) << v;
  }
  EXPECT_EQ(Json(42).dump(-1), "42");
  // JSON has no NaN or infinity: they are written as null.
  EXPECT_EQ(Json(std::nan("")).dump(-1), "null");
  EXPECT_EQ(Json(INFINITY).dump(-1), "null");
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
