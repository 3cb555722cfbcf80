#include "core/util/json.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::core {

namespace {
const char* typeName(Json::Type t) {
  switch (t) {
    case Json::Type::Null:
      return "null";
    case Json::Type::Bool:
      return "a boolean";
    case Json::Type::Number:
      return "a number";
    case Json::Type::String:
      return "a string";
    case Json::Type::Array:
      return "an array";
    case Json::Type::Object:
      return "an object";
  }
  return "?";
}

[[noreturn]] void wrongType(const std::string& what, const char* wanted, Json::Type got) {
  throw Error(what + " should be " + wanted + " but is " + typeName(got));
}

void appendEscaped(std::string& out, const std::string& s) {
  out += '"';
  for (unsigned char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", c);
          out += buf;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  out += '"';
}

class Parser {
 public:
  Parser(const std::string& text, const std::string& source) : s_(text), source_(source) {}
  Json parseDocument() {
    skipSpace();
    Json v = parseValue(0);
    skipSpace();
    if (pos_ != s_.size()) fail("unexpected text after the JSON value");
    return v;
  }

 private:
  [[noreturn]] void fail(const std::string& msg) const {
    int line = 1;
    for (size_t i = 0; i < pos_ && i < s_.size(); ++i)
      if (s_[i] == '\n') ++line;
    throw Error(source_ + ":" + std::to_string(line) + ": invalid JSON: " + msg);
  }
  void skipSpace() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r')) ++pos_;
  }
  bool consume(const char* word) {
    size_t n = std::char_traits<char>::length(word);
    if (s_.compare(pos_, n, word) == 0) {
      pos_ += n;
      return true;
    }
    return false;
  }
  Json parseValue(int depth) {
    if (depth > 200) fail("nesting is too deep");
    if (pos_ >= s_.size()) fail("the text ends where a value was expected (truncated file?)");
    char c = s_[pos_];
    if (c == '{') return parseObject(depth);
    if (c == '[') return parseArray(depth);
    if (c == '"') return Json(parseString());
    if (consume("true")) return Json(true);
    if (consume("false")) return Json(false);
    if (consume("null")) return Json();
    if (c == '-' || (c >= '0' && c <= '9')) return parseNumber();
    fail(std::string("unexpected character '") + c + "'");
  }
  Json parseNumber() {
    // JSON's grammar, checked before strtod (which would also take inf, nan, hex and leading zeros):
    // -? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?
    auto digit = [&](size_t i) { return i < s_.size() && s_[i] >= '0' && s_[i] <= '9'; };
    size_t i = pos_;
    if (i < s_.size() && s_[i] == '-') ++i;
    if (!digit(i)) fail("malformed number");
    if (s_[i] == '0') {
      ++i;
      if (digit(i)) fail("malformed number (leading zero)");
    } else {
      while (digit(i)) ++i;
    }
    if (i < s_.size() && s_[i] == '.') {
      if (!digit(++i)) fail("malformed number");
      while (digit(i)) ++i;
    }
    if (i < s_.size() && (s_[i] == 'e' || s_[i] == 'E')) {
      ++i;
      if (i < s_.size() && (s_[i] == '+' || s_[i] == '-')) ++i;
      if (!digit(i)) fail("malformed number");
      while (digit(i)) ++i;
    }
    const double v = std::strtod(s_.substr(pos_, i - pos_).c_str(), nullptr);
    if (!std::isfinite(v)) fail("number out of range");
    pos_ = i;
    return Json(v);
  }
  std::string parseString() {
    ++pos_;  // opening quote
    std::string out;
    while (true) {
      if (pos_ >= s_.size()) fail("a string is not closed (truncated file?)");
      char c = s_[pos_++];
      if (c == '"') break;
      if (c != '\\') {
        out += c;
        continue;
      }
      if (pos_ >= s_.size()) fail("a string is not closed (truncated file?)");
      char e = s_[pos_++];
      switch (e) {
        case '"':
          out += '"';
          break;
        case '\\':
          out += '\\';
          break;
        case '/':
          out += '/';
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
          if (pos_ + 4 > s_.size()) fail("a \\u escape is cut short");
          for (size_t k = pos_; k < pos_ + 4; ++k)
            if (!std::isxdigit(static_cast<unsigned char>(s_[k]))) fail("a \\u escape needs four hex digits");
          unsigned code = static_cast<unsigned>(std::strtoul(s_.substr(pos_, 4).c_str(), nullptr, 16));
          pos_ += 4;
          if (code < 0x80) {
            out += static_cast<char>(code);
          } else if (code < 0x800) {
            out += static_cast<char>(0xC0 | (code >> 6));
            out += static_cast<char>(0x80 | (code & 0x3F));
          } else {
            out += static_cast<char>(0xE0 | (code >> 12));
            out += static_cast<char>(0x80 | ((code >> 6) & 0x3F));
            out += static_cast<char>(0x80 | (code & 0x3F));
          }
          break;
        }
        default:
          fail(std::string("unknown escape \\") + e);
      }
    }
    return out;
  }
  Json parseArray(int depth) {
    ++pos_;
    Json a = Json::array();
    skipSpace();
    if (pos_ < s_.size() && s_[pos_] == ']') {
      ++pos_;
      return a;
    }
    while (true) {
      skipSpace();
      a.push(parseValue(depth + 1));
      skipSpace();
      if (pos_ >= s_.size()) fail("an array is not closed (truncated file?)");
      if (s_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (s_[pos_] == ']') {
        ++pos_;
        return a;
      }
      fail("expected ',' or ']' in an array");
    }
  }
  Json parseObject(int depth) {
    ++pos_;
    Json o = Json::object();
    skipSpace();
    if (pos_ < s_.size() && s_[pos_] == '}') {
      ++pos_;
      return o;
    }
    while (true) {
      skipSpace();
      if (pos_ >= s_.size() || s_[pos_] != '"') fail("expected a quoted key in an object");
      std::string key = parseString();
      skipSpace();
      if (pos_ >= s_.size() || s_[pos_] != ':') fail("expected ':' after key \"" + key + "\"");
      ++pos_;
      skipSpace();
      o.set(key, parseValue(depth + 1));
      skipSpace();
      if (pos_ >= s_.size()) fail("an object is not closed (truncated file?)");
      if (s_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (s_[pos_] == '}') {
        ++pos_;
        return o;
      }
      fail("expected ',' or '}' in an object");
    }
  }
  const std::string& s_;
  const std::string& source_;
  size_t pos_ = 0;
};
}  // namespace

double Json::asNumber(const std::string& what) const {
  if (type_ != Type::Number) wrongType(what, "a number", type_);
  return number_;
}
bool Json::asBool(const std::string& what) const {
  if (type_ != Type::Bool) wrongType(what, "true or false", type_);
  return bool_;
}
const std::string& Json::asString(const std::string& what) const {
  if (type_ != Type::String) wrongType(what, "a string", type_);
  return string_;
}
const Json::Array& Json::asArray(const std::string& what) const {
  if (type_ != Type::Array) wrongType(what, "an array", type_);
  return array_;
}
const Json::Object& Json::asObject(const std::string& what) const {
  if (type_ != Type::Object) wrongType(what, "an object", type_);
  return object_;
}

Json& Json::set(const std::string& key, Json value) {
  if (type_ == Type::Null) type_ = Type::Object;
  if (type_ != Type::Object) wrongType("JSON value", "an object", type_);
  for (auto& kv : object_)
    if (kv.first == key) {
      kv.second = std::move(value);
      return kv.second;
    }
  object_.emplace_back(key, std::move(value));
  return object_.back().second;
}

const Json* Json::find(const std::string& key) const {
  if (type_ != Type::Object) return nullptr;
  for (const auto& kv : object_)
    if (kv.first == key) return &kv.second;
  return nullptr;
}
Json* Json::find(const std::string& key) {
  if (type_ != Type::Object) return nullptr;
  for (auto& kv : object_)
    if (kv.first == key) return &kv.second;
  return nullptr;
}

double Json::numberOr(const std::string& key, double fallback) const {
  const Json* j = find(key);
  return (j && !j->isNull()) ? j->asNumber("\"" + key + "\"") : fallback;
}
std::string Json::stringOr(const std::string& key, const std::string& fallback) const {
  const Json* j = find(key);
  return (j && !j->isNull()) ? j->asString("\"" + key + "\"") : fallback;
}
bool Json::boolOr(const std::string& key, bool fallback) const {
  const Json* j = find(key);
  return (j && !j->isNull()) ? j->asBool("\"" + key + "\"") : fallback;
}

Json& Json::push(Json value) {
  if (type_ == Type::Null) type_ = Type::Array;
  if (type_ != Type::Array) wrongType("JSON value", "an array", type_);
  array_.push_back(std::move(value));
  return array_.back();
}

size_t Json::size() const {
  if (type_ == Type::Array) return array_.size();
  if (type_ == Type::Object) return object_.size();
  return 0;
}

std::string Json::dump(int indent) const {
  std::string out;
  dumpTo(out, indent, 0);
  if (indent >= 0) out += '\n';
  return out;
}

void Json::dumpTo(std::string& out, int indent, int depth) const {
  auto newline = [&](int d) {
    if (indent < 0) return;
    out += '\n';
    out.append(static_cast<size_t>(indent * d), ' ');
  };
  switch (type_) {
    case Type::Null:
      out += "null";
      break;
    case Type::Bool:
      out += bool_ ? "true" : "false";
      break;
    case Type::Number: {
      if (!std::isfinite(number_)) {
        out += "null";
      } else if (number_ == std::floor(number_) && std::fabs(number_) < 1e15) {
        out += std::to_string(static_cast<long long>(number_));
      } else {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.9g", number_);
        out += buf;
      }
      break;
    }
    case Type::String:
      appendEscaped(out, string_);
      break;
    case Type::Array: {
      out += '[';
      // Short arrays of scalars stay on one line: per-frame records and curves read better that way.
      bool flat = true;
      for (const auto& v : array_) flat = flat && !v.isArray() && !v.isObject();
      for (size_t i = 0; i < array_.size(); ++i) {
        if (i) out += flat || indent < 0 ? ", " : ",";
        if (!flat) newline(depth + 1);
        array_[i].dumpTo(out, indent, depth + 1);
      }
      if (!flat && !array_.empty()) newline(depth);
      out += ']';
      break;
    }
    case Type::Object: {
      out += '{';
      for (size_t i = 0; i < object_.size(); ++i) {
        if (i) out += ',';
        newline(depth + 1);
        appendEscaped(out, object_[i].first);
        out += indent < 0 ? ":" : ": ";
        object_[i].second.dumpTo(out, indent, depth + 1);
      }
      if (!object_.empty()) newline(depth);
      out += '}';
      break;
    }
  }
}

Json Json::parse(const std::string& text, const std::string& source) {
  return Parser(text, source).parseDocument();
}

Json Json::parseFile(const std::string& path) {
  return parse(readTextFile(path, "JSON file"), path);
}

}  // namespace blendmap::core
