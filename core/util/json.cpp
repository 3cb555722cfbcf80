#include "core/util/json.h"

#include <algorithm>
#include <type_traits>

#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::core {

// Json::view hands out a child ordered_json as a Json in place: that needs the two to be one object layout.
static_assert(std::is_standard_layout_v<Json>, "Json must stay a standard-layout wrapper of ordered_json");
static_assert(sizeof(Json) == sizeof(nlohmann::ordered_json) && alignof(Json) == alignof(nlohmann::ordered_json),
              "Json must hold exactly one ordered_json and nothing else");

namespace {
using Value = nlohmann::ordered_json;

// Deeper documents are refused: nlohmann parses iteratively, but copying or writing a value recurses.
constexpr int kMaxDepth = 200;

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

// nlohmann's parse_error counts bytes (1-based, the last one read); editors count lines and columns.
std::string lineColumn(const std::string& text, size_t byte) {
  const size_t at = std::min(byte > 0 ? byte - 1 : 0, text.size());  // index of the offending byte
  const auto begin = text.begin(), end = begin + static_cast<std::ptrdiff_t>(at);
  const size_t line = 1 + static_cast<size_t>(std::count(begin, end, '\n'));
  const size_t lineStart = at == 0 ? std::string::npos : text.rfind('\n', at - 1);
  const size_t column = lineStart == std::string::npos ? at + 1 : at - lineStart;
  return std::to_string(line) + ":" + std::to_string(column);
}

// "[json.exception.parse_error.101] parse error at line 3, column 4: syntax error ..." -> "syntax error ...", and
// "[json.exception.out_of_range.406] number overflow parsing '1e400'" -> "number overflow parsing '1e400'".
std::string reason(const std::exception& e) {
  std::string what = e.what();
  if (const size_t id = what.find("] "); what.rfind("[json.exception.", 0) == 0 && id != std::string::npos)
    what.erase(0, id + 2);
  if (what.rfind("parse error", 0) == 0)
    if (const size_t colon = what.find(": "); colon != std::string::npos) what.erase(0, colon + 2);
  return what;
}
}  // namespace

Json::Type Json::type() const {
  switch (value_.type()) {
    case Value::value_t::boolean:
      return Type::Bool;
    case Value::value_t::number_integer:
    case Value::value_t::number_unsigned:
    case Value::value_t::number_float:
      return Type::Number;
    case Value::value_t::string:
      return Type::String;
    case Value::value_t::array:
      return Type::Array;
    case Value::value_t::object:
      return Type::Object;
    default:  // null; binary and discarded never come out of parse() or the constructors
      return Type::Null;
  }
}

double Json::asNumber(const std::string& what) const {
  if (!isNumber()) wrongType(what, "a number", type());
  return value_.get<double>();
}
bool Json::asBool(const std::string& what) const {
  if (!isBool()) wrongType(what, "true or false", type());
  return value_.get<bool>();
}
const std::string& Json::asString(const std::string& what) const {
  if (!isString()) wrongType(what, "a string", type());
  return value_.get_ref<const std::string&>();
}
Json::ArrayView Json::asArray(const std::string& what) const {
  if (!isArray()) wrongType(what, "an array", type());
  return ArrayView(value_.get_ref<const Value::array_t&>());
}
Json::ObjectView Json::asObject(const std::string& what) const {
  if (!isObject()) wrongType(what, "an object", type());
  return ObjectView(value_.get_ref<const Value::object_t&>());
}

const Json& Json::ArrayView::at(size_t i) const {
  if (i >= a_->size())
    throw Error("array index " + std::to_string(i) + " is out of range (the array has " + std::to_string(a_->size()) +
                " elements)");
  return (*this)[i];
}

Json& Json::set(const std::string& key, Json value) {
  if (!isNull() && !isObject()) wrongType("JSON value", "an object", type());
  Value& slot = value_[key];  // ordered_json: a new key goes last, an existing one keeps its place
  slot = std::move(value.value_);
  return view(slot);
}

const Json* Json::find(const std::string& key) const {
  if (!isObject()) return nullptr;
  const auto it = value_.find(key);
  return it == value_.end() ? nullptr : &view(*it);
}
Json* Json::find(const std::string& key) {
  if (!isObject()) return nullptr;
  const auto it = value_.find(key);
  return it == value_.end() ? nullptr : &view(*it);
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
  if (!isNull() && !isArray()) wrongType("JSON value", "an array", type());
  value_.push_back(std::move(value.value_));
  return view(value_.back());
}

size_t Json::size() const {
  return isArray() || isObject() ? value_.size() : 0;
}

std::string Json::dump(int indent) const {
  std::string out = value_.dump(indent, ' ', false, Value::error_handler_t::replace);
  if (indent >= 0) out += '\n';
  return out;
}

Json Json::parse(const std::string& text, const std::string& source) {
  const Value::parser_callback_t limitDepth = [&](int depth, Value::parse_event_t event, Value&) {
    if (depth >= kMaxDepth &&
        (event == Value::parse_event_t::object_start || event == Value::parse_event_t::array_start))
      throw Error(source + ": invalid JSON: nested deeper than " + std::to_string(kMaxDepth) + " levels");
    return true;
  };
  try {
    return Json(Value::parse(text, limitDepth));
  } catch (const Value::parse_error& e) {
    std::string msg = reason(e);
    if (msg.find("unexpected end of input") != std::string::npos) msg += " (truncated file?)";
    throw Error(source + ":" + lineColumn(text, e.byte) + ": invalid JSON: " + msg);
  } catch (const Value::out_of_range& e) {
    // A number beyond the double range ("1e400"): nlohmann does not say where, its message quotes the number.
    throw Error(source + ": invalid JSON: " + reason(e) + " (beyond the range of a double)");
  }
}

Json Json::parseFile(const std::string& path) {
  return parse(readTextFile(path, "JSON file"), path);
}

}  // namespace blendmap::core
