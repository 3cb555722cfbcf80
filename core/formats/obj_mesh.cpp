#include "core/formats/obj_mesh.h"

#include <tiny_obj_loader.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/limits.h"
#include "core/util/text_file.h"

namespace blendmap::core {

namespace {
// tinyobjloader reads "v 1.0" or "v 1 x 2" as a vertex with zeros (a truncated file typically ends on such a line)
// and takes "v nan nan nan" as it is. One cheap pass over the vertex lines catches both, with the line number:
// every vertex needs three numbers, each finite and within the coordinate bound (util/limits.h).
void checkVertexLines(const std::string& path, const std::string& text) {
  size_t pos = 0;
  int line = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    ++line;
    if (end - pos > 2 && text[pos] == 'v' && (text[pos + 1] == ' ' || text[pos + 1] == '\t')) {
      const char* p = text.c_str() + pos + 2;
      const char* stop = text.c_str() + end;
      int numbers = 0;
      while (numbers < 3) {
        while (p < stop && (*p == ' ' || *p == '\t')) ++p;
        if (p >= stop || *p == '\r') break;
        char* q = nullptr;
        const double v = std::strtod(p, &q);
        if (q == p || (q < stop && *q != ' ' && *q != '\t' && *q != '\r')) break;
        if (!coordinateInRange(v))
          throw Error(path + ":" + std::to_string(line) + ": a vertex has " + coordinateRangeMessage(v));
        p = q;
        ++numbers;
      }
      if (numbers < 3)
        throw Error(path + ":" + std::to_string(line) +
                    ": a vertex line has fewer than three numbers (is the file truncated or damaged?)");
    }
    pos = end + 1;
  }
}
}  // namespace

ObjMesh readObj(const std::string& path) {
  const std::string text = readTextFile(path, "OBJ mesh");
  if (text.empty()) throw Error(path + ": the OBJ file is empty");
  checkVertexLines(path, text);

  tinyobj::ObjReaderConfig config;
  config.triangulate = false;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  // Materials are irrelevant here; parsing from a string skips the .mtl lookup and its warnings.
  if (!reader.ParseFromString(text, "", config)) {
    std::string err = reader.Error();
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw Error(path + ": cannot read the OBJ: " + err + " (is the file truncated or damaged?)");
  }
  const std::string& warn = reader.Warning();
  if (warn.find("out of bounds") != std::string::npos) {
    std::string w = warn.substr(0, warn.find('\n'));
    throw Error(path + ": a face uses a vertex that does not exist: " + w + " (is the file truncated?)");
  }
  const auto& attrib = reader.GetAttrib();
  ObjMesh mesh;
  const int nv = static_cast<int>(attrib.vertices.size() / 3);
  if (nv == 0) throw Error(path + ": the OBJ has no vertices");
  mesh.vertices.resize(nv, 3);
  for (int v = 0; v < nv; ++v)
    for (int k = 0; k < 3; ++k) mesh.vertices(v, k) = attrib.vertices[3 * v + k];
  for (const auto& shape : reader.GetShapes()) {
    size_t offset = 0;
    for (unsigned char fv : shape.mesh.num_face_vertices) {
      for (size_t k = 0; k < fv; ++k) {
        int idx = shape.mesh.indices[offset + k].vertex_index;
        if (idx < 0 || idx >= nv)
          throw Error(path + ": a face uses vertex " + std::to_string(idx + 1) + " but the file has " +
                      std::to_string(nv) + " vertices (is the file truncated?)");
        mesh.faceIndices.push_back(idx);
      }
      offset += fv;
      mesh.faceOffsets.push_back(static_cast<int>(mesh.faceIndices.size()));
    }
  }
  return mesh;
}

void writeObj(const std::string& path, const Eigen::MatrixXd& vertices, const std::vector<int>& faceOffsets,
              const std::vector<int>& faceIndices, const std::string& comment) {
  writeFileAtomic(path, [&](std::ostream& o) {
    if (!comment.empty()) o << "# " << comment << "\n";
    char buf[96];
    for (int v = 0; v < vertices.rows(); ++v) {
      std::snprintf(buf, sizeof buf, "v %.6f %.6f %.6f\n", vertices(v, 0), vertices(v, 1), vertices(v, 2));
      o << buf;
    }
    for (size_t f = 0; f + 1 < faceOffsets.size(); ++f) {
      o << 'f';
      for (int k = faceOffsets[f]; k < faceOffsets[f + 1]; ++k) o << ' ' << faceIndices[k] + 1;
      o << '\n';
    }
  });
}

}  // namespace blendmap::core
