// The mesh module on ICT-FaceKit's neutral (26,719 vertices, quads and triangles): building the halfedge mesh and
// the CSR adjacency the graph and geodesics use (once per rig load and per Retargeter), and the per-frame geometry
// the studio recomputes whenever the face moves (area-weighted normals in float, as the renderer takes them).

#include <benchmark/benchmark.h>

#include "bench_data.h"
#include "core/mesh/mesh_geometry.h"
#include "core/mesh/mesh_topology.h"
#include "core/mesh/polygon_mesh.h"
#include "core/mesh/triangulation.h"

namespace blendmap::bench {
namespace {

void BM_PolygonMeshIct(benchmark::State& state) {
  const core::Rig& rig = *benchData().rig;
  for (auto _ : state) {
    core::PolygonMesh mesh(rig.neutral, rig.faceOffsets, rig.faceIndices);
    benchmark::DoNotOptimize(mesh.refusedFaces().size());
  }
}

void BM_MeshTopologyIct(benchmark::State& state) {
  const core::Rig& rig = *benchData().rig;
  for (auto _ : state) benchmark::DoNotOptimize(core::buildMeshTopology(rig).neighbours.size());
}

void BM_TriangulateIct(benchmark::State& state) {
  const core::Rig& rig = *benchData().rig;
  for (auto _ : state)
    benchmark::DoNotOptimize(core::triangulatePolygons(rig.neutral, rig.faceOffsets, rig.faceIndices).face.size());
}

void BM_VertexNormalsIctFloat(benchmark::State& state) {
  const core::Rig& rig = *benchData().rig;
  using Points3f = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const Points3f p = rig.neutral.cast<float>();
  const std::vector<uint32_t> tris = core::triangulatePolygons(rig.neutral, rig.faceOffsets, rig.faceIndices).indices;
  for (auto _ : state) benchmark::DoNotOptimize(core::vertexNormals(p, tris).data());
}

BENCHMARK(BM_PolygonMeshIct)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MeshTopologyIct)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TriangulateIct)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VertexNormalsIctFloat)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace blendmap::bench
