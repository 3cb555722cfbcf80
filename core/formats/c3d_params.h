#pragma once
// The parameter section of a C3D file (C3D User Guide, c3d.org): 4 bytes (two ignored, the block count, 83 + the
// processor type), then group and parameter records. Each record: name length (negative: locked), group id (< 0
// for a group, > 0 for a parameter of that group), the name, an int16 offset to the next record (0 ends the
// section), then for a parameter: element type (-1 char, 1 byte, 2 int16, 4 float), the number of dimensions, the
// dimensions (bytes), the data and a description. Groups and parameters may come in any order.
//
// C3dParams reads the records once (checking every record lies inside the file) and answers lookups by
// GROUP:NAME (names are upper-cased); values are decoded on demand with the file's codec.

#include <string>
#include <unordered_map>
#include <vector>

#include "core/formats/c3d_codec.h"

namespace blendmap::core {

struct C3dParam {
  int group = 0;
  std::string name;
  int type = 0;  ///< -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;
  size_t data = 0;   ///< byte offset of the values in the file
  size_t count = 1;  ///< number of elements (the product of the dimensions)
};

class C3dParams {
 public:
  /// Reads the section starting at byte `start` of `bytes` (the whole file). Errors name `path`.
  C3dParams(const std::string& path, const std::string& bytes, const C3dCodec& codec, size_t start);

  /// The parameter GROUP:NAME, or nullptr.
  const C3dParam* find(const std::string& group, const std::string& name) const;
  /// Element i as a number; int16 read as unsigned when `asUnsigned`. Throws Error for char data or i >= count.
  double number(const C3dParam& p, size_t i, bool asUnsigned = false) const;
  /// The first element of GROUP:NAME as a number, or `fallback` when the parameter is absent or not numeric.
  double numberOr(const std::string& group, const std::string& name, double fallback, bool asUnsigned = false) const;
  /// A character parameter as strings: dims [len] is one string, [len, n] is n strings; trailing spaces trimmed.
  std::vector<std::string> strings(const C3dParam& p) const;
  /// "GROUP:NAME" of a parameter, for messages.
  std::string fullName(const C3dParam& p) const;

 private:
  const std::string& path_;
  const std::string& bytes_;
  const C3dCodec& codec_;
  std::unordered_map<int, std::string> groups_;
  std::vector<C3dParam> params_;
};

}  // namespace blendmap::core
