#include "core/formats/fbx_rig.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <functional>

#include "core/formats/rig_weld.h"
#include "core/util/error.h"

namespace blendmap::core {

bool isFbxPath(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".fbx";
}

namespace {

std::vector<std::string> shapeNames(const aiMesh* m) {
  std::vector<std::string> names;
  for (unsigned a = 0; a < m->mNumAnimMeshes; ++a) names.push_back(m->mAnimMeshes[a]->mName.C_Str());
  return names;
}

}  // namespace

Rig loadFbxRig(const std::string& path) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, aiProcess_Triangulate);
  if (!scene || !scene->mRootNode)
    throw Error(path + ": not a readable FBX file (" + std::string(importer.GetErrorString()) + ")");
  // Each mesh's world transform: the first node that instances it.
  std::vector<aiMatrix4x4> world(scene->mNumMeshes);
  std::vector<bool> placed(scene->mNumMeshes, false);
  std::function<void(const aiNode*, const aiMatrix4x4&)> walk = [&](const aiNode* n, const aiMatrix4x4& parent) {
    const aiMatrix4x4 W = parent * n->mTransformation;
    for (unsigned k = 0; k < n->mNumMeshes; ++k)
      if (n->mMeshes[k] < scene->mNumMeshes && !placed[n->mMeshes[k]])
        world[n->mMeshes[k]] = W, placed[n->mMeshes[k]] = true;
    for (unsigned c = 0; c < n->mNumChildren; ++c) walk(n->mChildren[c], W);
  };
  walk(scene->mRootNode, aiMatrix4x4());
  int first = -1;
  for (unsigned m = 0; m < scene->mNumMeshes && first < 0; ++m)
    if (scene->mMeshes[m]->mNumAnimMeshes > 0) first = static_cast<int>(m);
  if (first < 0) throw Error(path + ": no mesh has blend shapes (export the face with its shape keys / blendshapes)");
  const std::vector<std::string> names = shapeNames(scene->mMeshes[first]);
  Rig rig;
  rig.source = path;
  std::vector<Eigen::RowVector3d> neutral;
  std::vector<std::vector<Eigen::RowVector3d>> deltas(names.size());
  for (unsigned mi = 0; mi < scene->mNumMeshes; ++mi) {
    const aiMesh* m = scene->mMeshes[mi];
    if (shapeNames(m) != names) continue;  // another object of the scene (eyes, teeth with other shapes)
    const aiMatrix4x4& W = world[mi];
    aiMatrix3x3 L(W);
    const int base = static_cast<int>(neutral.size());
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const aiVector3D p = W * m->mVertices[v];
      neutral.emplace_back(p.x, p.y, p.z);
    }
    for (size_t a = 0; a < names.size(); ++a) {
      const aiAnimMesh* am = m->mAnimMeshes[a];
      const bool has = am->mVertices && am->mNumVertices == m->mNumVertices;
      for (unsigned v = 0; v < m->mNumVertices; ++v) {
        const aiVector3D d = has ? L * (am->mVertices[v] - m->mVertices[v]) : aiVector3D(0, 0, 0);
        deltas[a].emplace_back(d.x, d.y, d.z);
      }
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices < 3) continue;  // points and lines
      for (unsigned k = 0; k < face.mNumIndices; ++k)
        rig.faceIndices.push_back(base + static_cast<int>(face.mIndices[k]));
      rig.faceOffsets.push_back(static_cast<int>(rig.faceIndices.size()));
    }
  }
  if (names.size() < 2)
    throw Error(path + ": a rig needs at least two blend shapes (found " + std::to_string(names.size()) + ")");
  for (size_t t = 0; t < names.size(); ++t) {
    rig.poseNames.push_back(names[t].empty() ? "shape" + std::to_string(t) : names[t]);
    for (size_t u = 0; u < t; ++u)
      if (rig.poseNames[t] == rig.poseNames[u])
        throw Error(path + ": two blend shapes are both named '" + rig.poseNames[t] + "'");
  }
  rig.neutral.resize(static_cast<Eigen::Index>(neutral.size()), 3);
  for (size_t v = 0; v < neutral.size(); ++v) rig.neutral.row(static_cast<Eigen::Index>(v)) = neutral[v];
  for (const auto& d : deltas) {
    Eigen::MatrixXd D(static_cast<Eigen::Index>(d.size()), 3);
    for (size_t v = 0; v < d.size(); ++v) D.row(static_cast<Eigen::Index>(v)) = d[v];
    rig.deltas.push_back(std::move(D));
  }
  rig.weldedVertices = weldRig(rig).welded;
  rig.validate(path);
  return rig;
}

}  // namespace blendmap::core
