#include "core/formats/take_maya.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>
#include <unordered_map>

#include "core/util/error.h"
#include "core/util/text_file.h"

namespace blendmap::core {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr long kMaxKeys = 10'000'000;

struct Token {
  std::string_view text;
  int line = 0;
  bool quoted = false;
};

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

/// Splits the scene into MEL statements: tokens up to an unquoted `;`. `//` comments are recognised between
/// statements (where Maya writes them).
class Lexer {
 public:
  Lexer(const std::string& text, const std::string& path)
      : p_(text.data()), end_(text.data() + text.size()), path_(path) {}

  /// Fills `out` with the next statement's tokens; false at the end of the file.
  bool next(std::vector<Token>& out) {
    out.clear();
    for (;;) {
      skipSpace();
      if (p_ == end_) return false;
      if (*p_ == '/' && p_ + 1 < end_ && p_[1] == '/') {
        while (p_ < end_ && *p_ != '\n') ++p_;
        continue;
      }
      break;
    }
    const int start = line_;
    for (;;) {
      skipSpace();
      if (p_ == end_) {
        std::string what = out.empty() ? std::string("statement") : "'" + std::string(out[0].text) + "' statement";
        throw Error(path_ + ":" + std::to_string(start) + ": the file ends inside the " + what +
                    " that starts on this line (no closing ';'); is the file truncated?");
      }
      const char c = *p_;
      if (c == ';') {
        ++p_;
        return true;
      }
      if (c == '"') {
        const int l = line_;
        const char* s = ++p_;
        while (p_ < end_ && *p_ != '"') {
          if (*p_ == '\\' && p_ + 1 < end_) ++p_;
          if (*p_ == '\n') ++line_;
          ++p_;
        }
        if (p_ >= end_)
          throw Error(path_ + ":" + std::to_string(l) +
                      ": a string starting on this line is not closed before the end of the file; is the file "
                      "truncated?");
        out.push_back({std::string_view(s, static_cast<size_t>(p_ - s)), l, true});
        ++p_;
        continue;
      }
      const char* s = p_;
      while (p_ < end_ && !isSpace(*p_) && *p_ != ';' && *p_ != '"') ++p_;
      out.push_back({std::string_view(s, static_cast<size_t>(p_ - s)), line_, false});
    }
  }

 private:
  void skipSpace() {
    while (p_ < end_ && isSpace(*p_)) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
  }
  const char* p_;
  const char* end_;
  int line_ = 1;
  const std::string& path_;
};

struct Transform {
  std::string name;
  std::string path;  ///< full DAG path, "|MoCapData|ForeHead_M"
  int line = 0;
  bool excluded = false;  ///< holds a camera or light
  double translate[3] = {0.0, 0.0, 0.0};
  int curve[3] = {-1, -1, -1};
};

struct Curve {
  std::string name;
  int line = 0;
  long declared = -1;
  int declaredLine = 0;
  std::vector<double> t, v;
  std::vector<char> given;
  bool used = false;
};

struct Connection {
  std::string src, srcAttr, dst, dstAttr;
  int line = 0;
};

std::string str(std::string_view s) {
  return std::string(s);
}

/// Splits "node.attr.sub" at the first '.': node names cannot contain dots.
void splitPlug(std::string_view plug, std::string& node, std::string& attr) {
  size_t dot = plug.find('.');
  if (dot == std::string_view::npos) {
    node = str(plug);
    attr.clear();
  } else {
    node = str(plug.substr(0, dot));
    attr = str(plug.substr(dot + 1));
  }
  if (!node.empty() && node[0] == ':' && (node.size() < 2 || node[1] != ':')) node.erase(0, 1);  // root namespace
}

/// 0, 1, 2 for a translate plug ("tx", "translateY", "t.tz", "translate.translateZ"), else -1.
int translateAxis(const std::string& attr) {
  std::string_view a(attr);
  size_t dot = a.rfind('.');
  if (dot != std::string_view::npos) a = a.substr(dot + 1);
  if (a == "tx" || a == "translateX") return 0;
  if (a == "ty" || a == "translateY") return 1;
  if (a == "tz" || a == "translateZ") return 2;
  return -1;
}

class SceneParser {
 public:
  SceneParser(const std::string& path, MayaTakeInfo& info) : path_(path), info_(info) {}

  void statement(const std::vector<Token>& toks) {
    const std::string_view cmd = toks[0].text;
    if (cmd == "createNode") {
      createNode(toks);
    } else if (cmd == "setAttr") {
      setAttr(toks);
    } else if (cmd == "connectAttr") {
      connectAttr(toks);
    } else if (cmd == "select") {
      select(toks);
    } else if (cmd == "currentUnit") {
      currentUnit(toks);
    }
    // Everything else (requires, fileInfo, rename -uid, relationship, addAttr, file references, ...) is not part of
    // the marker animation and leaves the current node alone.
  }

  std::vector<Transform> transforms;
  std::vector<Curve> curves;
  std::vector<Connection> connections;

  /// A transform named by a short name, partial or full DAG path; -1 when unknown or ambiguous.
  int findTransform(const std::string& ref) const {
    if (ref.find('|') != std::string::npos) {
      if (ref[0] == '|') {
        auto it = byPath_.find(ref);
        return it == byPath_.end() ? -1 : it->second;
      }
      int found = -1;
      const std::string suffix = "|" + ref;
      for (size_t i = 0; i < transforms.size(); ++i) {
        const std::string& p = transforms[i].path;
        if (p.size() >= suffix.size() && p.compare(p.size() - suffix.size(), suffix.size(), suffix) == 0) {
          if (found >= 0) return -1;
          found = static_cast<int>(i);
        }
      }
      return found;
    }
    auto it = byName_.find(ref);
    if (it == byName_.end() || it->second.size() != 1) return -1;
    return it->second[0];
  }
  int findCurve(const std::string& name) const {
    auto it = curveByName_.find(name);
    return it == curveByName_.end() ? -1 : it->second;
  }

 private:
  enum class Kind { None, Transform, Curve };

  std::string at(int line) const { return path_ + ":" + std::to_string(line); }

  double number(const Token& t, const std::string& context) const {
    double v = 0.0;
    const char* b = t.text.data();
    const char* e = b + t.text.size();
    auto r = std::from_chars(b, e, v);
    if (t.quoted || t.text.empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(v))
      throw Error(at(t.line) + ": '" + str(t.text) + "' is not a number (" + context + ")");
    return v;
  }

  void createNode(const std::vector<Token>& toks) {
    current_ = Kind::None;
    if (toks.size() < 2) return;
    const std::string_view type = toks[1].text;
    std::string name, parent;
    for (size_t i = 2; i < toks.size(); ++i) {
      const std::string_view f = toks[i].text;
      if (toks[i].quoted) continue;
      if ((f == "-n" || f == "-name") && i + 1 < toks.size()) {
        name = str(toks[++i].text);
      } else if ((f == "-p" || f == "-parent") && i + 1 < toks.size()) {
        parent = str(toks[++i].text);
      }
    }
    const int line = toks[0].line;
    if (type == "transform" || type == "joint") {
      Transform t;
      t.name = name;
      t.line = line;
      int p = parent.empty() ? -1 : findTransform(parent);
      if (parent.empty())
        t.path = "|" + name;
      else if (p >= 0)
        t.path = transforms[p].path + "|" + name;
      else
        t.path = (parent[0] == '|' ? parent : "|" + parent) + "|" + name;
      currentIndex_ = static_cast<int>(transforms.size());
      current_ = Kind::Transform;
      byName_[t.name].push_back(currentIndex_);
      byPath_.emplace(t.path, currentIndex_);
      transforms.push_back(std::move(t));
    } else if (type == "animCurveTL") {
      Curve c;
      c.name = name;
      c.line = line;
      currentIndex_ = static_cast<int>(curves.size());
      current_ = Kind::Curve;
      curveByName_[c.name] = currentIndex_;
      curves.push_back(std::move(c));
    } else if (type == "camera" || (type.size() > 5 && type.substr(type.size() - 5) == "Light")) {
      int p = parent.empty() ? -1 : findTransform(parent);
      if (p >= 0) transforms[p].excluded = true;
    }
  }

  void select(const std::vector<Token>& toks) {
    current_ = Kind::None;
    for (size_t i = toks.size(); i-- > 1;) {
      if (!toks[i].quoted && !toks[i].text.empty() && toks[i].text[0] == '-') continue;
      std::string node, attr;
      splitPlug(toks[i].text, node, attr);
      if (int c = findCurve(node); c >= 0) {
        current_ = Kind::Curve;
        currentIndex_ = c;
      } else if (int t = findTransform(node); t >= 0) {
        current_ = Kind::Transform;
        currentIndex_ = t;
      }
      return;
    }
  }

  void currentUnit(const std::vector<Token>& toks) {
    for (size_t i = 1; i + 1 < toks.size(); ++i) {
      const std::string_view f = toks[i].text;
      const Token& arg = toks[i + 1];
      if (f == "-l" || f == "-linear") {
        double m;
        if (!mayaLinearUnitMetres(str(arg.text), m))
          throw Error(at(arg.line) + ": unknown linear unit '" + str(arg.text) +
                      "' (expected mm, cm, m, km, in, ft, yd or mi)");
        if (sawKeys_ && str(arg.text) != info_.linearUnit)
          throw Error(at(arg.line) + ": the linear unit changes after keys were written; this is not supported");
        info_.linearUnit = str(arg.text);
        info_.metresPerUnit = m;
        ++i;
      } else if (f == "-t" || f == "-time") {
        double fps;
        if (!mayaTimeUnitFps(str(arg.text), fps))
          throw Error(at(arg.line) + ": unknown time unit '" + str(arg.text) +
                      "' (expected game, film, pal, ntsc, show, palf, ntscf, <n>fps, sec, millisec, min or hour)");
        if (sawKeys_ && str(arg.text) != info_.timeUnit)
          throw Error(at(arg.line) + ": the time unit changes after keys were written; this is not supported");
        info_.timeUnit = str(arg.text);
        info_.timeUnitFps = fps;
        ++i;
      }
    }
  }

  void connectAttr(const std::vector<Token>& toks) {
    const Token* plug[2] = {nullptr, nullptr};
    int n = 0;
    for (size_t i = 1; i < toks.size() && n < 2; ++i)
      if (toks[i].quoted) plug[n++] = &toks[i];
    if (n < 2) return;
    Connection c;
    splitPlug(plug[0]->text, c.src, c.srcAttr);
    splitPlug(plug[1]->text, c.dst, c.dstAttr);
    c.line = toks[0].line;
    connections.push_back(std::move(c));
  }

  void setAttr(const std::vector<Token>& toks) {
    size_t i = 1;
    long size = -1;
    const Token* sizeTok = nullptr;
    while (i < toks.size() && !toks[i].quoted) {
      const std::string_view f = toks[i].text;
      if ((f == "-s" || f == "-size") && i + 1 < toks.size()) {
        sizeTok = &toks[i + 1];
        i += 2;
      } else if (f == "-type" && i + 1 < toks.size()) {
        i += 2;
      } else if (i + 1 < toks.size() && !toks[i + 1].quoted && !toks[i + 1].text.empty() &&
                 toks[i + 1].text[0] != '-') {
        i += 2;  // a flag with an argument: -k on, -l off, -cb on
      } else {
        ++i;
      }
    }
    if (i >= toks.size()) return;
    const Token& attrTok = toks[i];
    std::string_view attr = attrTok.text;
    Kind kind = current_;
    int index = currentIndex_;
    if (attr.empty()) return;
    if (attr[0] != '.') {
      std::string node, rest;
      splitPlug(attr, node, rest);
      if (int c = findCurve(node); c >= 0) {
        kind = Kind::Curve;
        index = c;
      } else if (int t = findTransform(node); t >= 0) {
        kind = Kind::Transform;
        index = t;
      } else {
        return;
      }
      attr = attr.substr(attr.find('.'));
    }
    attr.remove_prefix(1);
    if (kind == Kind::Curve) {
      if (sizeTok) {
        double v = number(*sizeTok, "the key count of curve '" + curves[index].name + "'");
        if (v < 0 || v > kMaxKeys || v != std::floor(v))
          throw Error(at(sizeTok->line) + ": curve '" + curves[index].name + "' declares " + str(sizeTok->text) +
                      " keys; expected a count between 0 and " + std::to_string(kMaxKeys));
        size = static_cast<long>(v);
      }
      curveKeys(curves[index], attr, toks, i + 1, size, toks[0].line);
    } else if (kind == Kind::Transform) {
      staticTranslate(transforms[index], attr, toks, i + 1);
    }
  }

  void curveKeys(Curve& c, std::string_view attr, const std::vector<Token>& toks, size_t first, long size, int line) {
    size_t bracket = attr.find('[');
    const std::string_view base = attr.substr(0, bracket);
    if (base != "ktv" && base != "keyTimeValue") return;
    if (size >= 0) {
      c.declared = size;
      c.declaredLine = line;
    }
    if (bracket == std::string_view::npos) return;
    size_t close = attr.find(']', bracket);
    if (close == std::string_view::npos)
      throw Error(at(line) + ": curve '" + c.name + "': malformed key index '" + str(attr) + "'");
    std::string_view range = attr.substr(bracket + 1, close - bracket - 1);
    size_t colon = range.find(':');
    long a = 0, b = 0;
    const bool okA = parseInt(colon == std::string_view::npos ? range : range.substr(0, colon), a);
    const bool okB = colon == std::string_view::npos ? (b = a, okA) : parseInt(range.substr(colon + 1), b);
    if (!okA || !okB || a < 0 || b < a || b >= kMaxKeys)
      throw Error(at(line) + ": curve '" + c.name + "': malformed key index range '[" + str(range) + "]'");
    const size_t pairs = static_cast<size_t>(b - a + 1);
    const size_t found = toks.size() - first;
    if (found != 2 * pairs)
      throw Error(at(line) + ": curve '" + c.name + "': .ktv[" + str(range) + "] needs " + std::to_string(2 * pairs) +
                  " numbers (" + std::to_string(pairs) + " time/value pairs), found " + std::to_string(found) +
                  (found < 2 * pairs ? " (is the file truncated?)" : ""));
    if (c.t.size() < static_cast<size_t>(b + 1)) {
      c.t.resize(b + 1, 0.0);
      c.v.resize(b + 1, 0.0);
      c.given.resize(b + 1, 0);
    }
    const std::string context = "a key of curve '" + c.name + "'";
    for (size_t k = 0; k < pairs; ++k) {
      c.t[a + k] = number(toks[first + 2 * k], context);
      c.v[a + k] = number(toks[first + 2 * k + 1], context);
      c.given[a + k] = 1;
    }
    sawKeys_ = true;
  }

  void staticTranslate(Transform& t, std::string_view attr, const std::vector<Token>& toks, size_t first) {
    std::vector<const Token*> values;
    for (size_t i = first; i < toks.size(); ++i) {
      if (!toks[i].quoted && toks[i].text == "-type") {
        ++i;
        continue;
      }
      values.push_back(&toks[i]);
    }
    const std::string context = "the translate of '" + t.name + "'";
    if (attr == "t" || attr == "translate") {
      if (values.size() != 3) return;
      for (int k = 0; k < 3; ++k) t.translate[k] = number(*values[k], context);
    } else if (int axis = translateAxis(str(attr)); axis >= 0 && attr.find('.') == std::string_view::npos) {
      if (values.size() != 1) return;
      t.translate[axis] = number(*values[0], context);
    }
  }

  const std::string& path_;
  MayaTakeInfo& info_;
  Kind current_ = Kind::None;
  int currentIndex_ = -1;
  bool sawKeys_ = false;
  std::unordered_map<std::string, std::vector<int>> byName_;
  std::unordered_map<std::string, int> byPath_;
  std::unordered_map<std::string, int> curveByName_;
};

/// "ForeHead_M_translateX" -> ("ForeHead_M", 0); a numeric suffix is allowed ("..._translateY1").
bool curveNameAxis(const std::string& name, std::string& base, int& axis) {
  size_t end = name.size();
  while (end > 0 && std::isdigit(static_cast<unsigned char>(name[end - 1]))) --end;
  static const std::string kSuffix = "_translate";
  if (end < kSuffix.size() + 2) return false;
  const char a = name[end - 1];
  if (a != 'X' && a != 'Y' && a != 'Z') return false;
  if (name.compare(end - 1 - kSuffix.size(), kSuffix.size(), kSuffix) != 0) return false;
  base = name.substr(0, end - 1 - kSuffix.size());
  axis = a - 'X';
  return true;
}

double snapRate(double fps) {
  const double r = std::round(fps);
  if (std::abs(fps - r) <= 1e-6 * fps) return r;
  const double ntsc = std::round(fps * 1.001);
  if (std::abs(fps - ntsc / 1.001) <= 1e-6 * fps) return ntsc * 1000.0 / 1001.0;
  return fps;
}

std::string fmt(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

bool mayaTimeUnitFps(const std::string& unit, double& fps) {
  static const std::unordered_map<std::string, double> kUnits = {
      {"game", 15.0},
      {"film", 24.0},
      {"pal", 25.0},
      {"ntsc", 30.0},
      {"show", 48.0},
      {"palf", 50.0},
      {"ntscf", 60.0},
      {"sec", 1.0},
      {"second", 1.0},
      {"millisec", 1000.0},
      {"millisecond", 1000.0},
      {"min", 1.0 / 60.0},
      {"minute", 1.0 / 60.0},
      {"hour", 1.0 / 3600.0},
      {"2fps", 2.0},
      {"23.976fps", 24000.0 / 1001.0},
      {"29.97fps", 30000.0 / 1001.0},
      {"29.97df", 30000.0 / 1001.0},
      {"47.952fps", 48000.0 / 1001.0},
      {"59.94fps", 60000.0 / 1001.0},
      {"119.88fps", 120000.0 / 1001.0},
  };
  auto it = kUnits.find(unit);
  if (it != kUnits.end()) {
    fps = it->second;
    return true;
  }
  if (unit.size() > 3 && unit.compare(unit.size() - 3, 3, "fps") == 0) {
    double v;
    if (parseDouble(unit.substr(0, unit.size() - 3), v) && v > 0.0) {
      fps = v;
      return true;
    }
  }
  return false;
}

bool mayaLinearUnitMetres(const std::string& unit, double& metres) {
  static const std::unordered_map<std::string, double> kUnits = {
      {"mm", 0.001},  {"millimeter", 0.001}, {"cm", 0.01},     {"centimeter", 0.01}, {"m", 1.0},     {"meter", 1.0},
      {"km", 1000.0}, {"kilometer", 1000.0}, {"in", 0.0254},   {"inch", 0.0254},     {"ft", 0.3048}, {"foot", 0.3048},
      {"yd", 0.9144}, {"yard", 0.9144},      {"mi", 1609.344}, {"mile", 1609.344},
  };
  auto it = kUnits.find(unit);
  if (it == kUnits.end()) return false;
  metres = it->second;
  return true;
}

Take readTakeMaya(const std::string& path, const TakeLoadOptions& options) {
  MayaTakeInfo info;
  return readTakeMaya(path, options, info);
}

Take readTakeMaya(const std::string& path, const TakeLoadOptions&, MayaTakeInfo& info) {
  info = MayaTakeInfo{};
  const std::string text = readTextFile(path, "take");
  if (text.rfind("//Maya ASCII", 0) != 0)
    throw Error(path + ":1: not a Maya ASCII scene (the first line should start with '//Maya ASCII'); binary .mb " +
                "scenes are not supported: save the scene as Maya ASCII");

  SceneParser scene(path, info);
  {
    Lexer lexer(text, path);
    std::vector<Token> toks;
    toks.reserve(1024);
    while (lexer.next(toks))
      if (!toks.empty()) scene.statement(toks);
  }

  // Keys: complete, as many as declared, increasing in time.
  for (Curve& c : scene.curves) {
    const long n = static_cast<long>(c.t.size());
    if (c.declared >= 0 && n != c.declared)
      throw Error(path + ":" + std::to_string(c.declaredLine) + ": curve '" + c.name + "' declares " +
                  std::to_string(c.declared) + " keys but " + std::to_string(n) + " were given" +
                  (n < c.declared ? " (is the file truncated?)" : ""));
    for (long k = 0; k < n; ++k) {
      if (!c.given[k])
        throw Error(path + ":" + std::to_string(c.line) + ": curve '" + c.name + "': key " + std::to_string(k) +
                    " is never given (is the file truncated?)");
      if (k > 0 && !(c.t[k] > c.t[k - 1]))
        throw Error(path + ":" + std::to_string(c.line) + ": curve '" + c.name +
                    "': key times must increase, but key " + std::to_string(k) + " at " + fmt(c.t[k]) + " follows " +
                    fmt(c.t[k - 1]));
    }
  }

  // Which curve drives which axis: connections first, then the <transform>_translateX naming convention.
  auto& xf = scene.transforms;
  for (const Connection& con : scene.connections) {
    const int c = scene.findCurve(con.src);
    if (c < 0 || scene.curves[c].t.empty() || (con.srcAttr != "o" && con.srcAttr != "output")) continue;
    const int axis = translateAxis(con.dstAttr);
    const int t = axis < 0 ? -1 : scene.findTransform(con.dst);
    if (t < 0) continue;
    int& slot = xf[t].curve[axis];
    if (slot >= 0 && slot != c)
      throw Error(path + ":" + std::to_string(con.line) + ": two curves drive '" + con.dst + "." + con.dstAttr +
                  "' ('" + scene.curves[slot].name + "' and '" + scene.curves[c].name + "')");
    slot = c;
    scene.curves[c].used = true;
  }
  for (size_t c = 0; c < scene.curves.size(); ++c) {
    Curve& curve = scene.curves[c];
    if (curve.used || curve.t.empty()) continue;
    std::string base;
    int axis;
    if (!curveNameAxis(curve.name, base, axis)) continue;
    const int t = scene.findTransform(base);
    if (t < 0 || xf[t].curve[axis] >= 0) continue;
    xf[t].curve[axis] = static_cast<int>(c);
    curve.used = true;
  }

  std::vector<int> markers;
  for (size_t t = 0; t < xf.size(); ++t)
    if (!xf[t].excluded && (xf[t].curve[0] >= 0 || xf[t].curve[1] >= 0 || xf[t].curve[2] >= 0))
      markers.push_back(static_cast<int>(t));
  if (markers.empty())
    throw Error(path + ": no animated marker found: expected transforms animated by animCurveTL nodes " +
                "(<Marker>_translateX/Y/Z with setAttr \".ktv[...]\" keys)");

  // The key grid: the most common spacing between consecutive keys.
  std::vector<double> diffs;
  double tmin = std::numeric_limits<double>::infinity(), tmax = -tmin;
  for (int t : markers)
    for (int c : xf[t].curve) {
      if (c < 0) continue;
      const auto& times = scene.curves[c].t;
      tmin = std::min(tmin, times.front());
      tmax = std::max(tmax, times.back());
      for (size_t k = 1; k < times.size(); ++k) diffs.push_back(times[k] - times[k - 1]);
    }
  double step = 1.0;
  if (!diffs.empty()) {
    std::sort(diffs.begin(), diffs.end());
    size_t bestStart = 0, bestCount = 0;
    for (size_t s = 0; s < diffs.size();) {
      size_t e = s;
      while (e < diffs.size() && diffs[e] - diffs[s] <= 1e-6 * diffs[s]) ++e;
      if (e - s > bestCount) bestStart = s, bestCount = e - s;
      s = e;
    }
    double sum = 0.0;
    for (size_t k = bestStart; k < bestStart + bestCount; ++k) sum += diffs[k];
    step = sum / static_cast<double>(bestCount);
  }
  const double spanSteps = (tmax - tmin) / step;
  if (spanSteps > kMaxKeys)
    throw Error(path + ": the keys span " + fmt(tmax - tmin) + " " + info.timeUnit + " at a spacing of " + fmt(step) +
                ", more than ten million frames");
  const long lastIndex = std::lround(spanSteps);
  if (lastIndex > 0 && std::abs(spanSteps - static_cast<double>(lastIndex)) < 1e-3)
    step = (tmax - tmin) / static_cast<double>(lastIndex);
  const int numFrames = static_cast<int>(lastIndex) + 1;
  const double firstFrame = std::round(tmin / step);
  if (std::abs(firstFrame) + numFrames > 2e9) throw Error(path + ": the key times are out of range");
  info.keyStep = step;
  info.firstKeyTime = tmin;

  Take take;
  take.source = path;
  take.fps = snapRate(info.timeUnitFps / step);
  take.frameNumbers.resize(numFrames);
  for (int k = 0; k < numFrames; ++k) take.frameNumbers[k] = static_cast<int>(firstFrame) + k;

  // Marker names: short names, DAG paths where two markers share one.
  std::unordered_map<std::string, int> nameCount;
  for (int t : markers) ++nameCount[xf[t].name];
  for (int t : markers) take.markerNames.push_back(nameCount[xf[t].name] > 1 ? xf[t].path.substr(1) : xf[t].name);

  const int nm = static_cast<int>(markers.size());
  take.positions.assign(numFrames, Eigen::MatrixXd::Constant(nm, 3, kNaN));
  const double eps = 1e-6 * step;
  std::vector<char> has(numFrames);
  for (int m = 0; m < nm; ++m) {
    const Transform& tr = xf[markers[m]];
    double lo = -std::numeric_limits<double>::infinity(), hi = -lo;
    std::fill(has.begin(), has.end(), 0);
    bool resampled = false;
    const std::vector<double>* firstTimes = nullptr;
    for (int c : tr.curve) {
      if (c < 0) continue;
      const auto& times = scene.curves[c].t;
      lo = std::max(lo, times.front());
      hi = std::min(hi, times.back());
      for (double t : times) {
        const double g = (t - tmin) / step;
        const long k = std::lround(g);
        has[std::clamp<long>(k, 0, numFrames - 1)] = 1;
        if (std::abs(g - static_cast<double>(k)) > 1e-4) resampled = true;
      }
      if (!firstTimes) {
        firstTimes = &times;
      } else if (times.size() != firstTimes->size()) {
        resampled = true;
      } else {
        for (size_t k = 0; k < times.size() && !resampled; ++k)
          if (std::abs(times[k] - (*firstTimes)[k]) > eps) resampled = true;
      }
    }
    const long kLo = std::max<long>(0, static_cast<long>(std::ceil((lo - tmin) / step - 1e-6)));
    const long kHi = std::min<long>(numFrames - 1, static_cast<long>(std::floor((hi - tmin) / step + 1e-6)));
    bool any = false;
    for (long k = kLo; k <= kHi; ++k) any = any || has[k];
    if (!any)
      throw Error(path + ":" + std::to_string(tr.line) + ": marker '" + take.markerNames[m] +
                  "': its translate curves do not overlap in time, so it has no sample");
    if (resampled) info.resampledMarkers.push_back(take.markerNames[m]);
    for (int axis = 0; axis < 3; ++axis) {
      const int c = tr.curve[axis];
      if (c < 0) {
        for (long k = kLo; k <= kHi; ++k)
          if (has[k]) take.positions[k](m, axis) = tr.translate[axis];
        continue;
      }
      const auto& times = scene.curves[c].t;
      const auto& values = scene.curves[c].v;
      const size_t n = times.size();
      size_t j = 0;
      for (long k = kLo; k <= kHi; ++k) {
        if (!has[k]) continue;
        const double tk = tmin + static_cast<double>(k) * step;
        while (j + 1 < n && times[j + 1] <= tk + eps) ++j;
        double v;
        if (std::abs(times[j] - tk) <= eps || j + 1 >= n || tk < times[j]) {
          v = values[j];
        } else {
          const double a = (tk - times[j]) / (times[j + 1] - times[j]);
          v = values[j] + a * (values[j + 1] - values[j]);
        }
        take.positions[k](m, axis) = v;
      }
    }
  }
  take.validate();
  return take;
}

}  // namespace blendmap::core
