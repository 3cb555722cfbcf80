#include "core/formats/rig_io.h"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <mutex>

#include "core/formats/fbx_rig.h"
#include "core/formats/gltf_rig.h"
#include "core/formats/obj_mesh.h"
#include "core/mesh/polygon_mesh.h"
#include "core/util/atomic_file.h"
#include "core/util/error.h"
#include "core/util/json.h"
#include "core/util/limits.h"
#include "core/util/parallel_for.h"
#include "core/util/text_file.h"

namespace fs = std::filesystem;

namespace blendmap::core {

namespace {
struct RigFiles {
  std::string neutral;
  std::vector<std::string> poseNames;
  std::vector<std::string> posePaths;
};

RigFiles filesFromFolder(const std::string& folder) {
  RigFiles files;
  std::vector<std::string> objs;
  std::error_code ec;
  fs::directory_iterator it(folder, ec);
  if (ec) throw Error(folder + ": cannot list the rig folder: " + ec.message());
  for (; it != fs::directory_iterator(); it.increment(ec)) {
    if (ec) throw Error(folder + ": cannot list the rig folder: " + ec.message());
    const std::string p = it->path().string();
    if (fileExtension(p) != "obj") continue;
    // Following a symlink can fail (a link to itself: ELOOP); say which entry instead of "filesystem error".
    const bool regular = it->is_regular_file(ec);
    if (ec == std::errc::too_many_symbolic_link_levels)
      throw Error(p +
                  ": is a symbolic link that cannot be followed (too many levels of symbolic links: it points "
                  "at itself or at a loop); remove it or point it at an OBJ");
    if (ec) throw Error(p + ": cannot read this entry of the rig folder: " + ec.message());
    if (regular) objs.push_back(p);
  }
  std::sort(objs.begin(), objs.end());
  if (objs.empty()) throw Error(folder + ": no .obj files in this rig folder");
  std::vector<std::string> neutrals;
  for (const auto& p : objs)
    if (toLower(fileStem(p)).find("neutral") != std::string::npos) neutrals.push_back(p);
  if (neutrals.empty())
    throw Error(folder +
                ": no OBJ whose name contains 'neutral'; rename the neutral mesh (e.g. Neutral.obj) or "
                "write a rig.json naming it");
  if (neutrals.size() > 1)
    throw Error(folder + ": several OBJs have 'neutral' in their name (" + fileStem(neutrals[0]) + ", " +
                fileStem(neutrals[1]) + "); write a rig.json naming the neutral");
  files.neutral = neutrals[0];
  for (const auto& p : objs)
    if (p != files.neutral) {
      files.poseNames.push_back(fileStem(p));
      files.posePaths.push_back(p);
    }
  return files;
}

RigFiles filesFromManifest(const std::string& manifest) {
  Json j = Json::parseFile(manifest);
  if (!j.isObject()) throw Error(manifest + ": a rig manifest must be a JSON object with \"neutral\" and \"poses\"");
  fs::path base = fs::path(manifest).parent_path();
  auto resolve = [&](const std::string& p) { return fs::path(p).is_absolute() ? p : (base / p).string(); };
  RigFiles files;
  const Json* n = j.find("neutral");
  if (!n) throw Error(manifest + ": missing \"neutral\" (the neutral mesh's OBJ path)");
  files.neutral = resolve(n->asString(manifest + ": \"neutral\""));
  const Json* poses = j.find("poses");
  if (!poses) throw Error(manifest + ": missing \"poses\" (a list of OBJ paths or an object name -> path)");
  if (poses->isArray()) {
    for (const auto& p : poses->asArray()) {
      std::string path = resolve(p.asString(manifest + ": an entry of \"poses\""));
      files.poseNames.push_back(fileStem(path));
      files.posePaths.push_back(path);
    }
  } else {
    for (const auto& [name, p] : poses->asObject(manifest + ": \"poses\"")) {
      files.poseNames.push_back(name);
      files.posePaths.push_back(resolve(p.asString(manifest + ": pose \"" + name + "\"")));
    }
  }
  return files;
}
}  // namespace

std::vector<std::string> rigSourceFiles(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": rig not found (give a folder of OBJs, a rig.json or a .glb)");
  if ((isGltfPath(path) || isFbxPath(path)) && !fs::is_directory(path, ec)) return {path};
  const bool folder = fs::is_directory(path, ec);
  RigFiles files = folder ? filesFromFolder(path) : filesFromManifest(path);
  std::vector<std::string> out;
  if (!folder) out.push_back(path);
  out.push_back(files.neutral);
  out.insert(out.end(), files.posePaths.begin(), files.posePaths.end());
  return out;
}

Rig loadRig(const std::string& path, const RigLoadOptions& options) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw Error(path + ": rig not found (give a folder of OBJs, a rig.json or a .glb)");
  if ((isGltfPath(path) || isFbxPath(path)) && !fs::is_directory(path, ec)) {
    const bool gltf = isGltfPath(path);
    requireRegularFile(path, gltf ? "glTF rig" : "FBX rig");
    checkMemoryLimit(8.0 * static_cast<double>(fs::file_size(path, ec)), options.limits, path,
                     gltf ? "the glTF rig" : "the FBX rig");
    Rig rig = gltf ? loadGltfRig(path) : loadFbxRig(path);
    rig.meshDefects = PolygonMesh(rig.neutral, rig.faceOffsets, rig.faceIndices).defects();
    return rig;
  }
  RigFiles files = fs::is_directory(path, ec) ? filesFromFolder(path) : filesFromManifest(path);
  if (files.posePaths.size() < 2)
    throw Error(path + ": a rig needs at least two poses besides the neutral (found " +
                std::to_string(files.posePaths.size()) + ")");

  const int total = static_cast<int>(files.posePaths.size()) + 1;
  std::vector<ObjMesh> meshes(total);
  std::vector<std::string> paths = {files.neutral};
  paths.insert(paths.end(), files.posePaths.begin(), files.posePaths.end());
  // Memory before parsing: an OBJ line of at least 8 bytes becomes 24 bytes of doubles while it is read and again
  // as a pose delta; about three times the files' total size covers a typical rig.
  double fileBytes = 0.0;
  for (const auto& p : paths) {
    requireRegularFile(p, "OBJ mesh");
    fileBytes += static_cast<double>(fs::file_size(p, ec));
  }
  checkMemoryLimit(3.0 * fileBytes, options.limits, path,
                   "the rig (" + std::to_string(total) + " OBJ files, " +
                       std::to_string(static_cast<long long>(fileBytes / 1e3)) + " kB)");

  std::atomic<int> done{0};
  std::atomic<bool> cancelled{false};
  std::mutex mutex;
  std::string firstError;
  int firstErrorIndex = total;
  // Every file is read even after one fails, so the error reported is the first file's in order, whatever the
  // threads did.
  parallelFor(total, resolveThreads(options.threads, 8), [&](int i) {
    try {
      meshes[i] = readObj(paths[i]);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex);
      if (i < firstErrorIndex) {
        firstErrorIndex = i;
        firstError = e.what();
      }
    }
    const int d = ++done;
    if (options.progress) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!options.progress(d, total)) cancelled = true;
    }
    return !cancelled;
  });
  if (cancelled) throw Cancelled();
  if (!firstError.empty()) throw Error(firstError);

  Rig rig;
  rig.source = path;
  rig.neutralName = fileStem(files.neutral);
  rig.neutral = std::move(meshes[0].vertices);
  rig.faceOffsets = std::move(meshes[0].faceOffsets);
  rig.faceIndices = std::move(meshes[0].faceIndices);
  for (int i = 1; i < total; ++i) {
    const ObjMesh& m = meshes[i];
    const std::string& p = paths[i];
    if (m.vertices.rows() != rig.neutral.rows())
      throw Error(p + ": has " + std::to_string(m.vertices.rows()) + " vertices but the neutral " + files.neutral +
                  " has " + std::to_string(rig.neutral.rows()) +
                  "; every pose must be the neutral's mesh with moved vertices (is the file truncated?)");
    if (m.faceOffsets != rig.faceOffsets || m.faceIndices != rig.faceIndices)
      throw Error(p + ": its faces differ from the neutral's (" + files.neutral +
                  "); every pose must share the neutral's topology");
    rig.poseNames.push_back(files.poseNames[i - 1]);
    rig.deltas.push_back(m.vertices - rig.neutral);
  }
  rig.validate(path);
  rig.meshDefects = PolygonMesh(rig.neutral, rig.faceOffsets, rig.faceIndices).defects();
  return rig;
}

void saveRig(const Rig& rig, const std::string& folder) {
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) throw Error(folder + ": cannot create the rig folder: " + ec.message());
  std::string neutralName = toLower(rig.neutralName).find("neutral") == std::string::npos ? "neutral" : rig.neutralName;
  writeObj((fs::path(folder) / (neutralName + ".obj")).string(), rig.neutral, rig.faceOffsets, rig.faceIndices,
           "blendmap rig neutral");
  Json manifest = Json::object();
  manifest.set("neutral", neutralName + ".obj");
  Json poses = Json::object();
  for (int p = 0; p < rig.numPoses(); ++p) {
    std::string file = rig.poseNames[p] + ".obj";
    writeObj((fs::path(folder) / file).string(), rig.neutral + rig.deltas[p], rig.faceOffsets, rig.faceIndices,
             "blendmap rig pose " + rig.poseNames[p]);
    poses.set(rig.poseNames[p], file);
  }
  manifest.set("poses", poses);
  // Named so that loading the folder itself and loading the manifest give the same rig.
  writeFileAtomic((fs::path(folder) / "rig.json").string(), manifest.dump());
}

}  // namespace blendmap::core
