#pragma once
// Maya ASCII (.ma) scenes: the lexer and the parser that keep what a baked marker take needs.
//
// A Maya ASCII file is a MEL script: statements such as `createNode`, `setAttr` and `connectAttr` ended by `;`
// (a statement may wrap over many lines; strings are double-quoted with backslash escapes; `//` comments between
// statements). This parser follows the layout Maya writes (Autodesk, "Maya ASCII file format" in the Maya
// documentation) and records:
//  - `currentUnit -l <unit> -t <unit>` (MayaUnits; Maya's defaults centimeter and film without it);
//  - `createNode transform|joint -n "<name>" [-p "<parent>"]` (MayaTransform, with its DAG path; a camera or light
//    shape under it marks it excluded), their static `setAttr ".t"` / `".tx"` values;
//  - `createNode animCurveTL -n "<curve>"` with `setAttr -s <n> ".ktv"` and `setAttr ".ktv[a:b]" t0 v0 ...`
//    (MayaCurve: key times in the time unit, values in the linear unit);
//  - `connectAttr "<src>.<attr>" "<dst>.<attr>"` (MayaConnection);
//  - `select` (which node an attribute-only `setAttr` applies to).
// Everything else is skipped. How curves become marker samples is take_maya.h's business.
//
// Errors name the file and line: a statement or string cut off by the end of the file, malformed numbers, a
// `.ktv` list with the wrong number of values, a key index never given, unknown units or units changing after keys
// were written, and key values or static translates outside the coordinate range (util/limits.h).

#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace blendmap::core {

/// The most keys one curve may declare or index.
inline constexpr long kMayaMaxKeys = 10'000'000;

struct MayaUnits {
  std::string linearUnit = "centimeter";  ///< `currentUnit -l`, as written (positions are in this unit)
  double metresPerUnit = 0.01;            ///< 0.01 for centimetres, 0.001 for millimetres, ...
  std::string timeUnit = "film";          ///< `currentUnit -t`, as written
  double timeUnitFps = 24.0;              ///< time units per second (film: 24)
};

struct MayaTransform {
  std::string name;
  std::string path;  ///< full DAG path, "|MoCapData|ForeHead_M"
  int line = 0;
  bool excluded = false;  ///< holds a camera or light
  double translate[3] = {0.0, 0.0, 0.0};
  int curve[3] = {-1, -1, -1};  ///< the animCurveTL driving each axis (filled by the take binding)
};

/// One `.ktv` time/value pair as written.
struct MayaKey {
  long index = 0;
  double time = 0.0;
  double value = 0.0;
};

struct MayaCurve {
  std::string name;
  int line = 0;
  long declared = -1;  ///< `setAttr -s` key count, -1 when not declared
  int declaredLine = 0;
  std::vector<double> t, v;    ///< key times and values, by key index 0..n-1 (every index given)
  std::vector<MayaKey> given;  ///< the keys as written, while parsing (empty once parseMayaAscii returns)
  bool used = false;           ///< drives an axis (filled by the take binding)
};

struct MayaConnection {
  std::string src, srcAttr, dst, dstAttr;
  int line = 0;
};

/// What a scene holds, in file order, with name lookups.
struct MayaScene {
  MayaUnits units;
  std::vector<MayaTransform> transforms;
  std::vector<MayaCurve> curves;
  std::vector<MayaConnection> connections;
  std::unordered_map<std::string, std::vector<int>> transformsByName;  ///< short name -> transforms
  std::unordered_map<std::string, int> transformsByPath;               ///< full DAG path -> transform
  std::unordered_map<std::string, int> curvesByName;

  /// A transform named by a short name, partial or full DAG path; -1 when unknown or ambiguous.
  int findTransform(const std::string& ref) const;
  int findCurve(const std::string& name) const;
};

/// Parses the text of a Maya ASCII file (`path` names it in errors). Throws Error when the first line does not
/// start with "//Maya ASCII" (binary .mb scenes are refused with that advice).
MayaScene parseMayaAscii(const std::string& text, const std::string& path);

/// 0, 1, 2 for a translate plug ("tx", "translateY", "t.tz", "translate.translateZ"), else -1.
int mayaTranslateAxis(const std::string& attr);
/// Frames per second of a Maya time unit name (`film`, `ntsc`, `120fps`, `sec`, ...); false when unknown.
bool mayaTimeUnitFps(const std::string& unit, double& fps);
/// Metres per Maya linear unit (`mm`, `centimeter`, `in`, ...); false when unknown.
bool mayaLinearUnitMetres(const std::string& unit, double& metres);

}  // namespace blendmap::core
