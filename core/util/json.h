#pragma once
// JSON for rig manifests, presets, reports and studio sessions: a thin accessor over nlohmann::ordered_json.
//
// nlohmann-json parses and writes (strict RFC 8259, `\u` surrogate pairs decoded to UTF-8, doubles written in the
// shortest form that reads back bit-identical). This class only adds what every caller here wants: errors that
// name the file and the line (and the key or the expected type), `find` returning a pointer, `numberOr`-style
// defaults, one number type, and objects that keep their keys in insertion order (ordered_json), so reports and
// sessions read in a stable, human-friendly order.
//
// A child value lives inside its parent as an nlohmann::ordered_json; `find`, `asArray` and `asObject` hand it out
// as a `const Json&` in place, without a copy. That works because Json is a standard-layout class whose one member
// is that ordered_json (same address, same size: checked by static_asserts in json.cpp).

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

namespace blendmap::core {

class Json {
 public:
  enum class Type { Null, Bool, Number, String, Array, Object };
  class ArrayView;
  class ObjectView;

  Json() = default;
  Json(std::nullptr_t) {}
  Json(bool b) : value_(b) {}
  Json(int v) : value_(v) {}
  Json(long v) : value_(v) {}
  Json(long long v) : value_(v) {}
  Json(size_t v) : value_(v) {}
  Json(double v) : value_(v) {}
  Json(const char* s) : value_(s) {}
  Json(std::string s) : value_(std::move(s)) {}
  static Json object() { return Json(nlohmann::ordered_json::object()); }
  static Json array() { return Json(nlohmann::ordered_json::array()); }

  Type type() const;
  bool isNull() const { return value_.is_null(); }
  bool isNumber() const { return value_.is_number(); }
  bool isString() const { return value_.is_string(); }
  bool isArray() const { return value_.is_array(); }
  bool isObject() const { return value_.is_object(); }
  bool isBool() const { return value_.is_boolean(); }

  /// Accessors throw Error (naming `what`) when the type is wrong. Integers and doubles are both numbers.
  double asNumber(const std::string& what = "value") const;
  bool asBool(const std::string& what = "value") const;
  const std::string& asString(const std::string& what = "value") const;
  ArrayView asArray(const std::string& what = "value") const;
  ObjectView asObject(const std::string& what = "value") const;

  /// Object access: `set` replaces or appends (a null becomes an object); `find` returns nullptr when absent or
  /// when this is not an object.
  Json& set(const std::string& key, Json value);
  const Json* find(const std::string& key) const;
  Json* find(const std::string& key);
  bool contains(const std::string& key) const { return find(key) != nullptr; }
  /// The number/string/bool at key, or the fallback when absent or null; a wrong type throws, naming the key.
  double numberOr(const std::string& key, double fallback) const;
  std::string stringOr(const std::string& key, const std::string& fallback) const;
  bool boolOr(const std::string& key, bool fallback) const;

  /// Array append (a null becomes an array).
  Json& push(Json value);
  /// Elements of an array or members of an object; 0 for anything else.
  size_t size() const;

  /// Serialises; indent < 0 gives one line, indent >= 0 ends with a newline. Doubles are written so that they parse
  /// back bit-identical; non-finite numbers are written as null (JSON has no NaN); bytes that are not UTF-8 are
  /// written as U+FFFD (JSON text is UTF-8).
  std::string dump(int indent = 2) const;
  /// Parses text; errors name `source`, the line and the column ("rig.json:3:9: invalid JSON: ...").
  static Json parse(const std::string& text, const std::string& source = "<json>");
  static Json parseFile(const std::string& path);

 private:
  explicit Json(nlohmann::ordered_json v) : value_(std::move(v)) {}
  /// A child of an ordered_json seen as a Json, in place (see the file comment).
  static const Json& view(const nlohmann::ordered_json& v) { return *reinterpret_cast<const Json*>(&v); }
  static Json& view(nlohmann::ordered_json& v) { return *reinterpret_cast<Json*>(&v); }
  nlohmann::ordered_json value_;
};

/// The elements of a JSON array, as `const Json&`; valid while the array is.
class Json::ArrayView {
 public:
  using Base = nlohmann::ordered_json::array_t;
  class iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = Json;
    using difference_type = std::ptrdiff_t;
    using pointer = const Json*;
    using reference = const Json&;
    iterator() = default;
    explicit iterator(Base::const_iterator it) : it_(it) {}
    const Json& operator*() const { return Json::view(*it_); }
    const Json* operator->() const { return &Json::view(*it_); }
    iterator& operator++() {
      ++it_;
      return *this;
    }
    iterator operator++(int) { return iterator(it_++); }
    difference_type operator-(const iterator& o) const { return it_ - o.it_; }
    bool operator==(const iterator& o) const { return it_ == o.it_; }

   private:
    Base::const_iterator it_;
  };
  explicit ArrayView(const Base& a) : a_(&a) {}
  size_t size() const { return a_->size(); }
  bool empty() const { return a_->empty(); }
  const Json& operator[](size_t i) const { return Json::view((*a_)[i]); }
  /// Throws Error when i is out of range.
  const Json& at(size_t i) const;
  iterator begin() const { return iterator(a_->begin()); }
  iterator end() const { return iterator(a_->end()); }

 private:
  const Base* a_;
};

/// The members of a JSON object in their order, as pairs (key, `const Json&`); valid while the object is.
class Json::ObjectView {
 public:
  using Base = nlohmann::ordered_json::object_t;
  using Member = std::pair<const std::string&, const Json&>;
  class iterator {
   public:
    using iterator_category = std::input_iterator_tag;
    using value_type = Member;
    using difference_type = std::ptrdiff_t;
    using reference = Member;
    iterator() = default;
    explicit iterator(Base::const_iterator it) : it_(it) {}
    Member operator*() const { return {it_->first, Json::view(it_->second)}; }
    iterator& operator++() {
      ++it_;
      return *this;
    }
    bool operator==(const iterator& o) const { return it_ == o.it_; }

   private:
    Base::const_iterator it_;
  };
  explicit ObjectView(const Base& o) : o_(&o) {}
  size_t size() const { return o_->size(); }
  bool empty() const { return o_->empty(); }
  /// The i-th member in insertion order (not a key lookup: use Json::find for that).
  Member operator[](size_t i) const { return *iterator(o_->begin() + static_cast<std::ptrdiff_t>(i)); }
  iterator begin() const { return iterator(o_->begin()); }
  iterator end() const { return iterator(o_->end()); }

 private:
  const Base* o_;
};

}  // namespace blendmap::core
