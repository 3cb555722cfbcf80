#include "core/formats/maya_ascii.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <unordered_map>

#include "core/util/error.h"
#include "core/util/limits.h"
#include "core/util/text_file.h"

namespace blendmap::core {

namespace {
struct MayaToken {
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
  bool next(std::vector<MayaToken>& out) {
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

class SceneParser {
 public:
  SceneParser(const std::string& path, MayaScene& scene) : path_(path), scene_(scene) {}

  void statement(const std::vector<MayaToken>& toks) {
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

 private:
  enum class Kind { None, Transform, Curve };

  std::string at(int line) const { return path_ + ":" + std::to_string(line); }

  double number(const MayaToken& t, const std::string& context) const {
    double v = 0.0;
    const char* b = t.text.data();
    const char* e = b + t.text.size();
    auto r = std::from_chars(b, e, v);
    if (t.quoted || t.text.empty() || r.ec != std::errc() || r.ptr != e || !std::isfinite(v))
      throw Error(at(t.line) + ": '" + str(t.text) + "' is not a number (" + context + ")");
    return v;
  }

  void createNode(const std::vector<MayaToken>& toks) {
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
      MayaTransform t;
      t.name = name;
      t.line = line;
      int p = parent.empty() ? -1 : scene_.findTransform(parent);
      if (parent.empty())
        t.path = "|" + name;
      else if (p >= 0)
        t.path = scene_.transforms[p].path + "|" + name;
      else
        t.path = (parent[0] == '|' ? parent : "|" + parent) + "|" + name;
      currentIndex_ = static_cast<int>(scene_.transforms.size());
      current_ = Kind::Transform;
      scene_.transformsByName[t.name].push_back(currentIndex_);
      scene_.transformsByPath.emplace(t.path, currentIndex_);
      scene_.transforms.push_back(std::move(t));
    } else if (type == "animCurveTL") {
      MayaCurve c;
      c.name = name;
      c.line = line;
      currentIndex_ = static_cast<int>(scene_.curves.size());
      current_ = Kind::Curve;
      scene_.curvesByName[c.name] = currentIndex_;
      scene_.curves.push_back(std::move(c));
    } else if (type == "camera" || (type.size() > 5 && type.substr(type.size() - 5) == "Light")) {
      int p = parent.empty() ? -1 : scene_.findTransform(parent);
      if (p >= 0) scene_.transforms[p].excluded = true;
    }
  }

  void select(const std::vector<MayaToken>& toks) {
    current_ = Kind::None;
    for (size_t i = toks.size(); i-- > 1;) {
      if (!toks[i].quoted && !toks[i].text.empty() && toks[i].text[0] == '-') continue;
      std::string node, attr;
      splitPlug(toks[i].text, node, attr);
      if (int c = scene_.findCurve(node); c >= 0) {
        current_ = Kind::Curve;
        currentIndex_ = c;
      } else if (int t = scene_.findTransform(node); t >= 0) {
        current_ = Kind::Transform;
        currentIndex_ = t;
      }
      return;
    }
  }

  void currentUnit(const std::vector<MayaToken>& toks) {
    for (size_t i = 1; i + 1 < toks.size(); ++i) {
      const std::string_view f = toks[i].text;
      const MayaToken& arg = toks[i + 1];
      if (f == "-l" || f == "-linear") {
        double m;
        if (!mayaLinearUnitMetres(str(arg.text), m))
          throw Error(at(arg.line) + ": unknown linear unit '" + str(arg.text) +
                      "' (expected mm, cm, m, km, in, ft, yd or mi)");
        if (sawKeys_ && str(arg.text) != scene_.units.linearUnit)
          throw Error(at(arg.line) + ": the linear unit changes after keys were written; this is not supported");
        scene_.units.linearUnit = str(arg.text);
        scene_.units.metresPerUnit = m;
        ++i;
      } else if (f == "-t" || f == "-time") {
        double fps;
        if (!mayaTimeUnitFps(str(arg.text), fps))
          throw Error(at(arg.line) + ": unknown time unit '" + str(arg.text) +
                      "' (expected game, film, pal, ntsc, show, palf, ntscf, <n>fps, sec, millisec, min or hour)");
        if (sawKeys_ && str(arg.text) != scene_.units.timeUnit)
          throw Error(at(arg.line) + ": the time unit changes after keys were written; this is not supported");
        scene_.units.timeUnit = str(arg.text);
        scene_.units.timeUnitFps = fps;
        ++i;
      }
    }
  }

  void connectAttr(const std::vector<MayaToken>& toks) {
    const MayaToken* plug[2] = {nullptr, nullptr};
    int n = 0;
    for (size_t i = 1; i < toks.size() && n < 2; ++i)
      if (toks[i].quoted) plug[n++] = &toks[i];
    if (n < 2) return;
    MayaConnection c;
    splitPlug(plug[0]->text, c.src, c.srcAttr);
    splitPlug(plug[1]->text, c.dst, c.dstAttr);
    c.line = toks[0].line;
    scene_.connections.push_back(std::move(c));
  }

  void setAttr(const std::vector<MayaToken>& toks) {
    size_t i = 1;
    long size = -1;
    const MayaToken* sizeTok = nullptr;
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
    const MayaToken& attrTok = toks[i];
    std::string_view attr = attrTok.text;
    Kind kind = current_;
    int index = currentIndex_;
    if (attr.empty()) return;
    if (attr[0] != '.') {
      std::string node, rest;
      splitPlug(attr, node, rest);
      if (int c = scene_.findCurve(node); c >= 0) {
        kind = Kind::Curve;
        index = c;
      } else if (int t = scene_.findTransform(node); t >= 0) {
        kind = Kind::Transform;
        index = t;
      } else {
        return;
      }
      // A plug without an attribute ("setAttr nodeName ...") sets nothing we read (found by fuzz_take_maya: the
      // substr past npos threw std::out_of_range).
      const size_t dot = attr.find('.');
      if (dot == std::string_view::npos) return;
      attr = attr.substr(dot);
    }
    attr.remove_prefix(1);
    if (kind == Kind::Curve) {
      if (sizeTok) {
        double v = number(*sizeTok, "the key count of curve '" + scene_.curves[index].name + "'");
        if (v < 0 || v > kMayaMaxKeys || v != std::floor(v))
          throw Error(at(sizeTok->line) + ": curve '" + scene_.curves[index].name + "' declares " + str(sizeTok->text) +
                      " keys; expected a count between 0 and " + std::to_string(kMayaMaxKeys));
        size = static_cast<long>(v);
      }
      curveKeys(scene_.curves[index], attr, toks, i + 1, size, toks[0].line);
    } else if (kind == Kind::Transform) {
      staticTranslate(scene_.transforms[index], attr, toks, i + 1);
    }
  }

  void curveKeys(MayaCurve& c, std::string_view attr, const std::vector<MayaToken>& toks, size_t first, long size,
                 int line) {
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
    if (!okA || !okB || a < 0 || b < a || b >= kMayaMaxKeys)
      throw Error(at(line) + ": curve '" + c.name + "': malformed key index range '[" + str(range) + "]'");
    const size_t pairs = static_cast<size_t>(b - a + 1);
    const size_t found = toks.size() - first;
    if (found != 2 * pairs)
      throw Error(at(line) + ": curve '" + c.name + "': .ktv[" + str(range) + "] needs " + std::to_string(2 * pairs) +
                  " numbers (" + std::to_string(pairs) + " time/value pairs), found " + std::to_string(found) +
                  (found < 2 * pairs ? " (is the file truncated?)" : ""));
    // Keys are collected as given and ordered once the file is read (parseMayaAscii), so memory follows the
    // number of keys written, not the largest index a line names.
    const std::string context = "a key of curve '" + c.name + "'";
    for (size_t k = 0; k < pairs; ++k) {
      const MayaToken& value = toks[first + 2 * k + 1];
      MayaKey key{a + static_cast<long>(k), number(toks[first + 2 * k], context), number(value, context)};
      if (!coordinateInRange(key.value))
        throw Error(at(value.line) + ": curve '" + c.name + "': " + coordinateRangeMessage(key.value));
      c.given.push_back(key);
    }
    sawKeys_ = true;
  }

  void staticTranslate(MayaTransform& t, std::string_view attr, const std::vector<MayaToken>& toks, size_t first) {
    std::vector<const MayaToken*> values;
    for (size_t i = first; i < toks.size(); ++i) {
      if (!toks[i].quoted && toks[i].text == "-type") {
        ++i;
        continue;
      }
      values.push_back(&toks[i]);
    }
    const std::string context = "the translate of '" + t.name + "'";
    auto coordinate = [&](const MayaToken& tok) {
      const double v = number(tok, context);
      if (!coordinateInRange(v)) throw Error(at(tok.line) + ": " + context + ": " + coordinateRangeMessage(v));
      return v;
    };
    if (attr == "t" || attr == "translate") {
      if (values.size() != 3) return;
      for (int k = 0; k < 3; ++k) t.translate[k] = coordinate(*values[k]);
    } else if (int axis = mayaTranslateAxis(str(attr)); axis >= 0 && attr.find('.') == std::string_view::npos) {
      if (values.size() != 1) return;
      t.translate[axis] = coordinate(*values[0]);
    }
  }

  const std::string& path_;
  MayaScene& scene_;
  Kind current_ = Kind::None;
  int currentIndex_ = -1;
  bool sawKeys_ = false;
};
}  // namespace

int MayaScene::findTransform(const std::string& ref) const {
  if (ref.find('|') != std::string::npos) {
    if (ref[0] == '|') {
      auto it = transformsByPath.find(ref);
      return it == transformsByPath.end() ? -1 : it->second;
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
  auto it = transformsByName.find(ref);
  if (it == transformsByName.end() || it->second.size() != 1) return -1;
  return it->second[0];
}
int MayaScene::findCurve(const std::string& name) const {
  auto it = curvesByName.find(name);
  return it == curvesByName.end() ? -1 : it->second;
}

int mayaTranslateAxis(const std::string& attr) {
  std::string_view a(attr);
  size_t dot = a.rfind('.');
  if (dot != std::string_view::npos) a = a.substr(dot + 1);
  if (a == "tx" || a == "translateX") return 0;
  if (a == "ty" || a == "translateY") return 1;
  if (a == "tz" || a == "translateZ") return 2;
  return -1;
}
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

MayaScene parseMayaAscii(const std::string& text, const std::string& path) {
  if (text.rfind("//Maya ASCII", 0) != 0)
    throw Error(path + ":1: not a Maya ASCII scene (the first line should start with '//Maya ASCII'); binary .mb " +
                "scenes are not supported: save the scene as Maya ASCII");
  MayaScene scene;
  SceneParser parser(path, scene);
  Lexer lexer(text, path);
  std::vector<MayaToken> toks;
  toks.reserve(1024);
  while (lexer.next(toks))
    if (!toks.empty()) parser.statement(toks);
  // Each curve's keys in index order (a later statement giving the same index wins, as in Maya); every index from 0
  // to the largest must have been given.
  for (MayaCurve& c : scene.curves) {
    std::stable_sort(c.given.begin(), c.given.end(),
                     [](const MayaKey& x, const MayaKey& y) { return x.index < y.index; });
    c.t.clear();
    c.v.clear();
    for (size_t k = 0; k < c.given.size(); ++k) {
      if (k + 1 < c.given.size() && c.given[k + 1].index == c.given[k].index) continue;
      const long expected = static_cast<long>(c.t.size());
      if (c.given[k].index != expected)
        throw Error(path + ":" + std::to_string(c.line) + ": curve '" + c.name + "': key " + std::to_string(expected) +
                    " is never given (is the file truncated?)");
      c.t.push_back(c.given[k].time);
      c.v.push_back(c.given[k].value);
    }
    c.given.clear();
    c.given.shrink_to_fit();
  }
  return scene;
}

}  // namespace blendmap::core
