#include "core/formats/c3d_params.h"

#include <cstdint>
#include <cstdlib>

#include "core/util/checked.h"
#include "core/util/error.h"

namespace blendmap::core {

namespace {
std::string upper(std::string s) {
  for (char& c : s)
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  return s;
}

std::string trimRight(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0' || s.back() == '\t' || s.back() == '\r')) s.pop_back();
  return s;
}
}  // namespace

C3dParams::C3dParams(const std::string& path, const std::string& bytes, const C3dCodec& codec, size_t start)
    : path_(path), bytes_(bytes), codec_(codec) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const size_t size = bytes.size();
  auto truncated = [&](const std::string& what) {
    return Error(path + ": the parameter section is cut short (" + what + " at byte " + std::to_string(start) +
                 " runs past the end of the file); is the file truncated?");
  };
  size_t p = start + 4;
  for (int guard = 0; guard < 100000; ++guard) {
    if (p + 2 > size) throw truncated("a parameter record");
    const int nameLen = std::abs(static_cast<int>(static_cast<int8_t>(b[p])));
    const int id = static_cast<int8_t>(b[p + 1]);
    if (nameLen == 0 || id == 0) return;
    const size_t offPos = p + 2 + static_cast<size_t>(nameLen);
    if (offPos + 2 > size) throw truncated("a parameter name");
    std::string name = upper(std::string(bytes, p + 2, static_cast<size_t>(nameLen)));
    const int offset = codec.i16(b + offPos);
    if (id < 0) {
      groups_[-id] = name;
    } else {
      size_t q = offPos + 2;
      if (q + 2 > size) throw truncated("parameter " + name);
      C3dParam prm;
      prm.group = id;
      prm.name = name;
      prm.type = static_cast<int8_t>(b[q]);
      const int nd = b[q + 1];
      q += 2;
      if (prm.type != -1 && prm.type != 1 && prm.type != 2 && prm.type != 4)
        throw Error(path + ": parameter " + name + " has element size " + std::to_string(prm.type) +
                    " (expected -1, 1, 2 or 4): the parameter section is corrupt");
      if (q + static_cast<size_t>(nd) > size) throw truncated("parameter " + name);
      for (int d = 0; d < nd; ++d) prm.dims.push_back(b[q + static_cast<size_t>(d)]);
      q += static_cast<size_t>(nd);
      prm.data = q;
      const std::string sizeWhat = path + ": the dimensions of parameter " + name;
      for (int d : prm.dims) prm.count = checkedMul(prm.count, static_cast<size_t>(d), sizeWhat);
      const size_t bytes = checkedMul(prm.count, static_cast<size_t>(std::abs(prm.type)), sizeWhat);
      if (bytes > size - q) throw truncated("parameter " + name);
      params_.push_back(std::move(prm));
    }
    if (offset == 0) return;
    if (offset < 2)
      throw Error(path + ": the parameter record " + name + " points backwards (offset " + std::to_string(offset) +
                  "): the parameter section is corrupt");
    p = offPos + static_cast<size_t>(offset);
  }
  throw Error(path + ": too many parameter records: the parameter section is corrupt");
}

const C3dParam* C3dParams::find(const std::string& group, const std::string& name) const {
  for (const auto& p : params_) {
    if (p.name != name) continue;
    auto g = groups_.find(p.group);
    if (g != groups_.end() && g->second == group) return &p;
  }
  return nullptr;
}

double C3dParams::number(const C3dParam& p, size_t i, bool asUnsigned) const {
  if (i >= p.count || p.type == -1)
    throw Error(path_ + ": parameter " + fullName(p) + " is not a number (or has too few values)");
  const auto* b = reinterpret_cast<const unsigned char*>(bytes_.data()) + p.data;
  switch (p.type) {
    case 1:
      return b[i];
    case 2:
      return asUnsigned ? codec_.u16(b + 2 * i) : codec_.i16(b + 2 * i);
    default:
      return codec_.f32(b + 4 * i);
  }
}

double C3dParams::numberOr(const std::string& group, const std::string& name, double fallback, bool asUnsigned) const {
  const C3dParam* p = find(group, name);
  return p && p->count > 0 && p->type != -1 ? number(*p, 0, asUnsigned) : fallback;
}

std::vector<std::string> C3dParams::strings(const C3dParam& p) const {
  std::vector<std::string> out;
  if (p.type != -1) return out;
  const size_t len = p.dims.empty() ? 1 : static_cast<size_t>(p.dims[0]);
  const size_t n = len == 0 ? 0 : p.count / len;
  for (size_t k = 0; k < n; ++k) out.push_back(trimRight(bytes_.substr(p.data + k * len, len)));
  return out;
}

std::string C3dParams::fullName(const C3dParam& p) const {
  auto g = groups_.find(p.group);
  return (g == groups_.end() ? std::string("?") : g->second) + ":" + p.name;
}

}  // namespace blendmap::core
