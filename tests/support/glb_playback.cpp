#include "support/glb_playback.h"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace blendmap::test {

namespace {

using nlohmann::json;

uint32_t u32(const std::string& b, size_t at) {
  if (at + 4 > b.size()) throw std::runtime_error("glb: truncated");
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);  // GLB is little-endian, as is every machine we run on
  return v;
}

struct Glb {
  json doc;
  std::string bin;

  // The bytes of a buffer view from `offset`, checked against the view's length.
  const char* view(int index, size_t offset, size_t bytes) const {
    const json& v = doc.at("bufferViews").at(index);
    if (v.value("buffer", 0) != 0) throw std::runtime_error("glb: a view of a buffer other than the GLB chunk");
    const size_t start = v.value("byteOffset", size_t{0}) + offset, length = v.at("byteLength").get<size_t>();
    if (offset + bytes > length || start + bytes > bin.size()) throw std::runtime_error("glb: read past a view");
    return bin.data() + start;
  }

  // An accessor as doubles, `count * components` values, sparse substitution applied.
  std::vector<double> accessor(int index, int* sparse = nullptr) const {
    const json& a = doc.at("accessors").at(index);
    static const std::map<std::string, int> kComponents = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}};
    const int c = kComponents.at(a.at("type").get<std::string>());
    const size_t count = a.at("count").get<size_t>();
    if (a.at("componentType").get<int>() != 5126) throw std::runtime_error("glb: expected FLOAT data");
    std::vector<double> out(count * c, 0.0);
    auto floats = [&](int viewIndex, size_t offset, size_t n, double* to) {
      const char* p = view(viewIndex, offset, n * 4);
      for (size_t k = 0; k < n; ++k) {
        float f;
        std::memcpy(&f, p + 4 * k, 4);
        to[k] = f;
      }
    };
    if (a.contains("bufferView"))
      floats(a["bufferView"].get<int>(), a.value("byteOffset", size_t{0}), out.size(), out.data());
    if (a.contains("sparse")) {
      if (sparse) ++*sparse;
      const json& s = a["sparse"];
      const size_t n = s.at("count").get<size_t>();
      const json& idx = s.at("indices");
      const int type = idx.at("componentType").get<int>();
      const size_t size = type == 5125 ? 4 : type == 5123 ? 2 : 1;
      const char* p = view(idx.at("bufferView").get<int>(), idx.value("byteOffset", size_t{0}), n * size);
      std::vector<double> values(n * c);
      floats(s.at("values").at("bufferView").get<int>(), s.at("values").value("byteOffset", size_t{0}), n * c,
             values.data());
      size_t previous = 0;
      for (size_t k = 0; k < n; ++k) {
        uint32_t i = 0;
        std::memcpy(&i, p + size * k, size);
        if (i >= count || (k > 0 && i <= previous)) throw std::runtime_error("glb: sparse indices not increasing");
        previous = i;
        for (int j = 0; j < c; ++j) out[i * c + j] = values[k * c + j];
      }
    }
    return out;
  }
};

Eigen::MatrixXd vec3s(const std::vector<double>& v) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(v.size() / 3), 3);
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (int k = 0; k < 3; ++k) m(i, k) = v[3 * i + k];
  return m;
}

}  // namespace

Eigen::MatrixXd GlbPlayback::mesh(int key) const {
  Eigen::MatrixXd m = base;
  for (size_t t = 0; t < targets.size(); ++t) m += weights(key, static_cast<Eigen::Index>(t)) * targets[t];
  return m;
}

GlbPlayback readGlbPlayback(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string b = ss.str();
  if (b.size() < 20 || b.compare(0, 4, "glTF") != 0 || u32(b, 4) != 2 || u32(b, 8) != b.size())
    throw std::runtime_error(path + ": not a glTF 2.0 binary of its own length");
  Glb g;
  size_t at = 12;
  while (at + 8 <= b.size()) {
    const uint32_t length = u32(b, at), type = u32(b, at + 4);
    if (at + 8 + length > b.size()) throw std::runtime_error(path + ": a chunk runs past the file");
    if (type == 0x4E4F534A) g.doc = json::parse(b.substr(at + 8, length));
    if (type == 0x004E4942) g.bin = b.substr(at + 8, length);
    at += 8 + length;
  }
  GlbPlayback out;
  const json& mesh = g.doc.at("meshes").at(0);
  const json& prim = mesh.at("primitives").at(0);
  out.base = vec3s(g.accessor(prim.at("attributes").at("POSITION").get<int>()));
  if (prim.contains("targets"))
    for (const json& t : prim["targets"])
      out.targets.push_back(vec3s(g.accessor(t.at("POSITION").get<int>(), &out.sparseTargets)));
  if (mesh.contains("extras") && mesh["extras"].contains("targetNames"))
    out.names = mesh["extras"]["targetNames"].get<std::vector<std::string>>();
  if (g.doc.contains("asset") && g.doc["asset"].contains("extras")) out.assetExtras = g.doc["asset"]["extras"].dump();
  for (const json& anim : g.doc.value("animations", json::array()))
    for (const json& ch : anim.at("channels")) {
      if (ch.at("target").at("path") != "weights") continue;
      const json& sampler = anim.at("samplers").at(ch.at("sampler").get<int>());
      out.times = g.accessor(sampler.at("input").get<int>());
      const std::vector<double> w = g.accessor(sampler.at("output").get<int>());
      const size_t nt = out.targets.size();
      if (nt == 0 || w.size() != out.times.size() * nt) throw std::runtime_error(path + ": weights do not fit");
      out.weights.resize(static_cast<Eigen::Index>(out.times.size()), static_cast<Eigen::Index>(nt));
      for (size_t k = 0; k < out.times.size(); ++k)
        for (size_t t = 0; t < nt; ++t) out.weights(k, t) = w[k * nt + t];
    }
  return out;
}

}  // namespace blendmap::test
