#pragma once
// A small JSON value with a strict parser and a deterministic writer.
//
// The library may only depend on Eigen, OpenMesh, tinyobjloader and the standard library, and it needs JSON for
// rig manifests, reports and studio sessions, so it carries this one. Objects keep their keys in insertion order
// so reports read in a stable, human-friendly order. Parse errors name the source and the line.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace blendmap::core {

class Json {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };
  using Array = std::vector<Json>;
  using Object = std::vector<std::pair<std::string, Json>>;

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : type_(Type::Bool), bool_(b) {}
  Json(int v) : type_(Type::Number), number_(v) {}
  Json(long v) : type_(Type::Number), number_(static_cast<double>(v)) {}
  Json(long long v) : type_(Type::Number), number_(static_cast<double>(v)) {}
  Json(size_t v) : type_(Type::Number), number_(static_cast<double>(v)) {}
  Json(double v) : type_(Type::Number), number_(v) {}
  Json(const char* s) : type_(Type::String), string_(s) {}
  Json(std::string s) : type_(Type::String), string_(std::move(s)) {}
  Json(Array a) : type_(Type::Array), array_(std::move(a)) {}
  static Json object() {
    Json j;
    j.type_ = Type::Object;
    return j;
  }
  static Json array() {
    Json j;
    j.type_ = Type::Array;
    return j;
  }

  Type type() const { return type_; }
  bool isNull() const { return type_ == Type::Null; }
  bool isNumber() const { return type_ == Type::Number; }
  bool isString() const { return type_ == Type::String; }
  bool isArray() const { return type_ == Type::Array; }
  bool isObject() const { return type_ == Type::Object; }
  bool isBool() const { return type_ == Type::Bool; }

  /// Accessors throw Error (naming `what`) when the type is wrong.
  double asNumber(const std::string& what = "value") const;
  bool asBool(const std::string& what = "value") const;
  const std::string& asString(const std::string& what = "value") const;
  const Array& asArray(const std::string& what = "value") const;
  const Object& asObject(const std::string& what = "value") const;

  /// Object access: `set` replaces or appends; `find` returns nullptr when absent.
  Json& set(const std::string& key, Json value);
  const Json* find(const std::string& key) const;
  Json* find(const std::string& key);
  bool contains(const std::string& key) const { return find(key) != nullptr; }
  /// Convenience: number/string/bool at key or the fallback when absent (wrong type throws).
  double numberOr(const std::string& key, double fallback) const;
  std::string stringOr(const std::string& key, const std::string& fallback) const;
  bool boolOr(const std::string& key, bool fallback) const;

  /// Array append.
  Json& push(Json value);
  size_t size() const;

  /// Serialises; indent < 0 gives one line. Non-finite numbers are written as null (JSON has no NaN).
  std::string dump(int indent = 2) const;
  /// Parses text; errors name `source` and the line.
  static Json parse(const std::string& text, const std::string& source = "<json>");
  static Json parseFile(const std::string& path);

 private:
  void dumpTo(std::string& out, int indent, int depth) const;
  Type type_ = Type::Null;
  bool bool_ = false;
  double number_ = 0.0;
  std::string string_;
  Array array_;
  Object object_;
};

}  // namespace blendmap::core
