#pragma once
// One table of names per enum, so that the command line, presets, sessions, reports and the studio all spell an enum
// value the same way and every "unknown name" error lists exactly the names that are accepted.
//
// An enum's header declares its table next to the enum:
//
//   inline constexpr EnumNames<GraphKind, 4> kGraphKindNames{"graph kind", {{
//       {GraphKind::GeodesicVoronoi, "geodesic"}, {GraphKind::KNearest, "knn"}, {GraphKind::MeshEdges, "mesh"},
//       {GraphKind::GeodesicVoronoi, "voronoi", EnumAlias::Yes},  // still read, never written
//   }}};
//
// and its users call kGraphKindNames.str(kind), kGraphKindNames.parse(text) (throws Error "unknown graph kind 'x'
// (use geodesic, knn or mesh)") or kGraphKindNames.find(text) (no throw); a command line builds its help text and
// its check from names() or list("|"). The first entry of a value is its name; aliases are parsed but neither
// written nor listed.

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/util/error.h"

namespace blendmap::core {

/// Names for a message: "a, b or c"; with a `separator`, that between all of them instead (e.g. "|" for help text).
inline std::string joinNames(const std::vector<std::string>& names, std::string_view separator = {}) {
  std::string out;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i > 0) out += !separator.empty() ? std::string(separator) : (i + 1 == names.size() ? " or " : ", ");
    out += names[i];
  }
  return out;
}

enum class EnumAlias { No, Yes };

template <class E>
struct EnumName {
  E value;
  std::string_view name;
  EnumAlias alias = EnumAlias::No;  ///< an old or alternative spelling: parsed, never written or listed
};

template <class E, std::size_t N>
struct EnumNames {
  std::string_view what;  ///< what the names name, for messages ("graph kind")
  std::array<EnumName<E>, N> entries;

  /// The name of `value` ("?" for a value the table lacks, which a test of each table rules out).
  constexpr std::string_view name(E value) const {
    for (const auto& e : entries)
      if (e.value == value && e.alias == EnumAlias::No) return e.name;
    return "?";
  }
  std::string str(E value) const { return std::string(name(value)); }

  /// The value named `text` (exact match, aliases included), or nothing.
  constexpr std::optional<E> find(std::string_view text) const {
    for (const auto& e : entries)
      if (e.name == text) return e.value;
    return std::nullopt;
  }

  /// The value named `text`; otherwise throws Error "unknown <what> '<text>' (use a, b or c)".
  E parse(std::string_view text) const {
    if (const auto v = find(text)) return *v;
    throw Error(unknown(text));
  }
  /// The message for a name the table lacks.
  std::string unknown(std::string_view text) const {
    return "unknown " + std::string(what) + " '" + std::string(text) + "' (use " + list() + ")";
  }

  /// The names that are written (no aliases), in table order.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : entries)
      if (e.alias == EnumAlias::No) out.emplace_back(e.name);
    return out;
  }

  /// The accepted names for a message: "a, b or c" (`separator` between all of them instead, e.g. "|").
  std::string list(std::string_view separator = {}) const { return joinNames(names(), separator); }
};

}  // namespace blendmap::core
