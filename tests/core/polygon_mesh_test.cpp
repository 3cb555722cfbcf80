// The mesh module (core/mesh): the halfedge mesh's one-rings, edges and boundaries against what the face lists say
// directly (the adjacency every layer used before OpenMesh, rebuilt here as the oracle), on hand-made non-manifold
// meshes and on ICT-FaceKit's neutral; triangulation, areas and normals against hand computations.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <vector>

#include "core/demo/demo_rig.h"
#include "core/formats/obj_mesh.h"
#include "core/formats/rig_io.h"
#include "core/mesh/mesh_geometry.h"
#include "core/mesh/mesh_topology.h"
#include "core/mesh/polygon_mesh.h"
#include "core/mesh/triangulation.h"
#include "support/test_support.h"
#include "support/tiny_rig.h"

namespace blendmap::core {
namespace {

struct Faces {
  std::vector<int> offsets{0};
  std::vector<int> indices;
  void add(std::initializer_list<int> corners) {
    indices.insert(indices.end(), corners);
    offsets.push_back(static_cast<int>(indices.size()));
  }
};

// Every pair of consecutive corners of every face (the face lists, no halfedges): sorted, unique neighbours.
std::vector<std::vector<int>> faceListAdjacency(int nv, const std::vector<int>& offsets,
                                                const std::vector<int>& indices) {
  std::vector<std::vector<int>> adj(nv);
  for (size_t f = 0; f + 1 < offsets.size(); ++f) {
    const int b = offsets[f], e = offsets[f + 1];
    for (int k = b; k < e; ++k) {
      const int u = indices[k], v = indices[k + 1 < e ? k + 1 : b];
      if (u == v) continue;
      adj[u].push_back(v);
      adj[v].push_back(u);
    }
  }
  for (auto& a : adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  return adj;
}

// Polygon sides per undirected edge, counted from the face lists (a boundary edge has one).
std::map<std::pair<int, int>, int> sidesPerEdge(const std::vector<int>& offsets, const std::vector<int>& indices) {
  std::map<std::pair<int, int>, int> count;
  for (size_t f = 0; f + 1 < offsets.size(); ++f) {
    const int b = offsets[f], e = offsets[f + 1];
    for (int k = b; k < e; ++k) {
      const int u = indices[k], v = indices[k + 1 < e ? k + 1 : b];
      if (u != v) ++count[{std::min(u, v), std::max(u, v)}];
    }
  }
  return count;
}

// Checks the mesh's one-rings, edges, boundaries and CSR topology against the face lists.
void expectMatchesFaceLists(const Eigen::MatrixXd& vertices, const std::vector<int>& offsets,
                            const std::vector<int>& indices) {
  const int nv = static_cast<int>(vertices.rows());
  const PolygonMesh mesh(vertices, offsets, indices);
  const auto adj = faceListAdjacency(nv, offsets, indices);
  int mismatched = 0;
  for (int v = 0; v < nv; ++v)
    if (mesh.oneRing(v) != adj[v] && ++mismatched <= 5) ADD_FAILURE() << "one-ring of vertex " << v << " differs";
  EXPECT_EQ(mismatched, 0);

  std::vector<std::pair<int, int>> edges, boundary;
  for (const auto& [edge, faces] : sidesPerEdge(offsets, indices)) {
    edges.push_back(edge);
    if (faces == 1) boundary.push_back(edge);
  }
  EXPECT_EQ(mesh.edges(), edges);
  EXPECT_EQ(mesh.boundaryEdges(), boundary);

  // The CSR rows the graph and geodesics walk: neighbours sorted as before, lengths the same doubles.
  const MeshTopology topo = buildMeshTopology(vertices, offsets, indices);
  ASSERT_EQ(topo.numVertices(), nv);
  for (int v = 0; v < nv; ++v) {
    const std::vector<int> row(topo.neighbours.begin() + topo.offsets[v],
                               topo.neighbours.begin() + topo.offsets[v + 1]);
    ASSERT_EQ(row, adj[v]) << "vertex " << v;
    for (int k = topo.offsets[v]; k < topo.offsets[v + 1]; ++k)
      ASSERT_EQ(topo.lengths[k], (vertices.row(topo.neighbours[k]) - vertices.row(v)).norm());
  }
}

Eigen::MatrixXd randomPoints(int n) {
  Eigen::MatrixXd p = Eigen::MatrixXd::Random(n, 3);
  return p;
}

TEST(PolygonMesh, ThreeTrianglesOnOneEdgeRefuseOneAndKeepEveryNeighbour) {
  // Vertices 0 and 1 carry the edge; 2, 3, 4 are the fan's wings. The first two faces are a manifold pair (the
  // edge once each way); the third runs 0 -> 1 again, which a halfedge mesh cannot hold.
  Faces f;
  f.add({0, 1, 2});
  f.add({1, 0, 3});
  f.add({0, 1, 4});
  const Eigen::MatrixXd p = randomPoints(5);
  const PolygonMesh mesh(p, f.offsets, f.indices);
  EXPECT_EQ(mesh.refusedFaces(), std::vector<int>{2});
  EXPECT_TRUE(mesh.degenerateFaces().empty());
  EXPECT_EQ(mesh.defects().describe(), "1 non-manifold face");
  EXPECT_EQ(mesh.oneRing(0), (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(mesh.oneRing(1), (std::vector<int>{0, 2, 3, 4}));
  EXPECT_EQ(mesh.oneRing(4), (std::vector<int>{0, 1})) << "the refused face's own corner keeps its neighbours";
  EXPECT_EQ(mesh.edges().size(), 7u);
  EXPECT_EQ(mesh.boundaryEdges().size(), 6u) << "the shared edge has three faces: not a boundary";
  const std::vector<char> onBoundary = mesh.boundaryVertices();
  EXPECT_EQ(std::count(onBoundary.begin(), onBoundary.end(), 1), 5);
  expectMatchesFaceLists(p, f.offsets, f.indices);
}

TEST(PolygonMesh, ManyRefusedFacesGrowTheMeshSafely) {
  // Every refused face gets fresh copies of its corners, so 200 copies of one triangle add 597 vertices to a mesh
  // reserved for 3. Found by fuzz_obj: the copies were made from a reference into OpenMesh's point array, which the
  // growth freed (a heap use after free that the sanitizer suite reports; here the result is checked too).
  Faces f;
  for (int k = 0; k < 200; ++k) f.add({0, 1, 2});
  const Eigen::MatrixXd p = randomPoints(3);
  const PolygonMesh mesh(p, f.offsets, f.indices);
  EXPECT_EQ(mesh.refusedFaces().size(), 199u);
  for (int v = 0; v < 3; ++v) EXPECT_EQ(mesh.oneRing(v).size(), 2u) << "vertex " << v;
  EXPECT_EQ(mesh.edges().size(), 3u);
  expectMatchesFaceLists(p, f.offsets, f.indices);
}

TEST(PolygonMesh, FlippedNeighboursCornersTouchingAClosedFanAndRepeatedCornersAreCountedNotLost) {
  // A closed hexagonal fan around vertex 0 (0 becomes interior), then: a triangle touching 0 (complex vertex), a
  // face wound against its neighbour (reuses the directed edge 1 -> 2), a face repeating a corner, a two-corner
  // "face" (degenerate) and a manifold quad elsewhere.
  Faces f;
  for (int k = 0; k < 6; ++k) f.add({0, 1 + k, 1 + (k + 1) % 6});
  f.add({0, 7, 8});         // 6: complex vertex
  f.add({1, 2, 9});         // 7: 1 -> 2 is already face 0's
  f.add({10, 11, 10, 12});  // 8: repeats corner 10
  f.add({13, 14});          // 9: degenerate
  f.add({15, 16, 17, 18});  // 10: fine
  f.add({15, 15, 18, 19});  // 11: a doubled corner only: collapses to a triangle and is accepted
  const Eigen::MatrixXd p = randomPoints(20);
  const PolygonMesh mesh(p, f.offsets, f.indices);
  EXPECT_EQ(mesh.refusedFaces(), (std::vector<int>{6, 7, 8}));
  EXPECT_EQ(mesh.degenerateFaces(), std::vector<int>{9});
  EXPECT_EQ(mesh.defects().describe(), "3 non-manifold faces, 1 degenerate face");
  EXPECT_EQ(mesh.oneRing(0), (std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8}));
  EXPECT_EQ(mesh.oneRing(13), std::vector<int>{14});
  const std::vector<char> onBoundary = mesh.boundaryVertices();
  const auto boundary = mesh.boundaryEdges();
  EXPECT_EQ(std::count(boundary.begin(), boundary.end(), std::make_pair(0, 1)), 0) << "inside the closed fan";
  EXPECT_EQ(std::count(boundary.begin(), boundary.end(), std::make_pair(0, 7)), 1) << "the refused face's edge";
  EXPECT_TRUE(onBoundary[7]);
  expectMatchesFaceLists(p, f.offsets, f.indices);
}

TEST(PolygonMesh, TwoFansMeetingAtAVertexAreAcceptedAndCirculatedWhole) {
  // A bowtie: two triangles share vertex 0 only. OpenMesh takes it (0 stays on the boundary); its one-ring must
  // still see both fans.
  Faces f;
  f.add({0, 1, 2});
  f.add({0, 3, 4});
  f.add({0, 2, 5});
  const Eigen::MatrixXd p = randomPoints(6);
  const PolygonMesh mesh(p, f.offsets, f.indices);
  EXPECT_TRUE(mesh.refusedFaces().empty());
  EXPECT_EQ(mesh.oneRing(0), (std::vector<int>{1, 2, 3, 4, 5}));
  expectMatchesFaceLists(p, f.offsets, f.indices);
}

TEST(PolygonMesh, UnusedVerticesHaveNoNeighboursAndBadIndicesAreErrors) {
  Faces f;
  f.add({0, 1, 2});
  const Eigen::MatrixXd p = randomPoints(4);
  const PolygonMesh mesh(p, f.offsets, f.indices);
  EXPECT_TRUE(mesh.oneRing(3).empty());
  EXPECT_EQ(mesh.boundaryEdges().size(), 3u);
  f.add({0, 2, 7});
  EXPECT_NE(test::errorOf([&] { PolygonMesh(p, f.offsets, f.indices); }).find("face 1 refers to vertex 7"),
            std::string::npos);
}

TEST(PolygonMesh, AClosedCubeHasNoBoundary) {
  Eigen::MatrixXd p(8, 3);
  for (int k = 0; k < 8; ++k) p.row(k) << (k & 1), (k & 2) >> 1, (k & 4) >> 2;
  Faces f;  // outward quads
  f.add({0, 2, 3, 1});
  f.add({4, 5, 7, 6});
  f.add({0, 1, 5, 4});
  f.add({2, 6, 7, 3});
  f.add({0, 4, 6, 2});
  f.add({1, 3, 7, 5});
  const PolygonMesh mesh(p, f.offsets, f.indices);
  EXPECT_TRUE(mesh.defects().empty());
  EXPECT_EQ(mesh.edges().size(), 12u);
  EXPECT_TRUE(mesh.boundaryEdges().empty());
  for (int v = 0; v < 8; ++v) EXPECT_EQ(mesh.oneRing(v).size(), 3u);
  // Area weighting follows the triangles: a quad fanned from corner 0 gives corners 0 and 2 its whole area, corners
  // 1 and 3 half of it. Corner 0 starts all three of its quads (normals -x, -y, -z, whole areas): the diagonal.
  // Corner 1 ends the bottom quad and is second in the front one (half each), and starts the right one (whole):
  // (1, -1/2, -1/2) normalised.
  const Triangulation t = triangulatePolygons(p, f.offsets, f.indices);
  const Eigen::MatrixXd n = vertexNormals(p, t.indices);
  EXPECT_NEAR((n.row(0).transpose() - Eigen::Vector3d(-1, -1, -1).normalized()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((n.row(1).transpose() - Eigen::Vector3d(1, -0.5, -0.5).normalized()).norm(), 0.0, 1e-15);
  for (int v = 0; v < 8; ++v)
    EXPECT_GT(n.row(v).dot((p.row(v) - Eigen::RowVector3d::Constant(0.5))), 0.0) << "corner " << v << " points out";
  EXPECT_NEAR(faceAreas(p, t.indices, t.face, 6).sum(), 6.0, 1e-12);
}

TEST(MeshGeometry, AreasAndNormalsMatchAHandComputation) {
  // Triangle A in z = 0 with legs 2 and 2 (area 2, normal +z); triangle B in x = 0 with legs 2 and 1 (area 1,
  // normal +x); they share the edge from (0,0,0) to (0,2,0).
  Eigen::MatrixXd p(4, 3);
  p << 0, 0, 0,  //
      0, 2, 0,   //
      2, 0, 0,   //
      0, 0, 1;
  Faces f;
  f.add({0, 2, 1});  // (2,0,0)-(0,0,0) x (0,2,0)-(0,0,0) = +z * 4
  f.add({0, 1, 3});  // (0,2,0) x (0,0,1) = +x * 2
  const Triangulation t = triangulatePolygons(p, f.offsets, f.indices);
  const Eigen::VectorXd area = faceAreas(p, t.indices, t.face, 2);
  EXPECT_DOUBLE_EQ(area[0], 2.0);
  EXPECT_DOUBLE_EQ(area[1], 1.0);
  const Eigen::MatrixXd n = vertexNormals(p, t.indices);
  const Eigen::Vector3d shared = Eigen::Vector3d(1, 0, 2).normalized();  // 1 * x + 2 * z
  for (int v : {0, 1}) EXPECT_NEAR((n.row(v).transpose() - shared).norm(), 0.0, 1e-15) << v;
  EXPECT_NEAR((n.row(2).transpose() - Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((n.row(3).transpose() - Eigen::Vector3d::UnitX()).norm(), 0.0, 1e-15);
  const Eigen::VectorXd va = vertexAreas(p, t.indices);
  EXPECT_DOUBLE_EQ(va[0], 1.0);  // a third of 2 and a third of 1
  EXPECT_DOUBLE_EQ(va[2], 2.0 / 3.0);
  // The float path the renderer takes gives the same normals.
  using Points3f = Eigen::Matrix<float, Eigen::Dynamic, 3, Eigen::RowMajor>;
  const Points3f nf = vertexNormals(Points3f(p.cast<float>()), t.indices);
  EXPECT_NEAR((nf.cast<double>() - n).norm(), 0.0, 1e-6);
}

// Shoelace area of a polygon in the z = 0 plane.
double shoelace(const std::vector<Eigen::Vector2d>& q) {
  double a = 0;
  for (size_t k = 0; k < q.size(); ++k) {
    const auto& u = q[k];
    const auto& v = q[(k + 1) % q.size()];
    a += u.x() * v.y() - v.x() * u.y();
  }
  return 0.5 * a;
}

bool insidePolygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& q) {
  bool in = false;
  for (size_t i = 0, j = q.size() - 1; i < q.size(); j = i++)
    if ((q[i].y() > p.y()) != (q[j].y() > p.y()) &&
        p.x() < (q[j].x() - q[i].x()) * (p.y() - q[i].y()) / (q[j].y() - q[i].y()) + q[i].x())
      in = !in;
  return in;
}

TEST(Triangulation, ConvexPolygonsAreFannedFromTheirFirstCorner) {
  Eigen::MatrixXd p(5, 3);
  for (int k = 0; k < 5; ++k) p.row(k) << std::cos(2 * M_PI * k / 5), std::sin(2 * M_PI * k / 5), 0.0;
  Faces f;
  f.add({2, 3, 4, 0, 1});
  const Triangulation t = triangulatePolygons(p, f.offsets, f.indices);
  EXPECT_EQ(t.indices, (std::vector<uint32_t>{2, 3, 4, 2, 4, 0, 2, 0, 1}));
  EXPECT_EQ(t.face, (std::vector<int>{0, 0, 0}));
}

TEST(Triangulation, AConcavePolygonIsCoveredExactlyOnceInAnyPlane) {
  // An L-shaped hexagon listed from its reflex corner (1, 1): a fan from there would fold over itself.
  const std::vector<Eigen::Vector2d> q{{1, 1}, {1, 2}, {0, 2}, {0, 0}, {2, 0}, {2, 1}};
  ASSERT_DOUBLE_EQ(shoelace(q), 3.0);
  // The same polygon in a tilted, shifted plane: the triangulation must not depend on the plane.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d shift(5, -3, 2);
  for (int tilted = 0; tilted < 2; ++tilted) {
    Eigen::MatrixXd p(6, 3);
    for (int k = 0; k < 6; ++k) {
      const Eigen::Vector3d x(q[k].x(), q[k].y(), 0.0);
      p.row(k) = (tilted ? Eigen::Vector3d(R * x + shift) : x).transpose();
    }
    Faces f;
    f.add({0, 1, 2, 3, 4, 5});
    const Triangulation t = triangulatePolygons(p, f.offsets, f.indices);
    ASSERT_EQ(t.numTriangles(), 4);
    EXPECT_NEAR(faceAreas(p, t.indices, t.face, 1)[0], 3.0, 1e-12) << "the triangles cover the polygon's area";
    const Eigen::Vector3d up = tilted ? Eigen::Vector3d(R * Eigen::Vector3d::UnitZ()) : Eigen::Vector3d::UnitZ();
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d a = p.row(t.indices[3 * k]), b = p.row(t.indices[3 * k + 1]),
                            c = p.row(t.indices[3 * k + 2]);
      EXPECT_GT((b - a).cross(c - a).dot(up), 1e-9) << "triangle " << k << " is wound like the polygon";
      const Eigen::Vector3d centroid = (a + b + c) / 3.0;
      const Eigen::Vector3d flat = tilted ? Eigen::Vector3d(R.transpose() * (centroid - shift)) : centroid;
      EXPECT_TRUE(insidePolygon(flat.head<2>(), q)) << "triangle " << k << " lies inside the polygon";
    }
  }
}

TEST(PolygonMesh, LoadingARigCountsItsNonManifoldFaces) {
  test::TempDir dir("mesh-rig");
  Eigen::MatrixXd p = randomPoints(5);
  Faces f;
  f.add({0, 1, 2});
  f.add({1, 0, 3});
  f.add({0, 1, 4});
  for (const char* name : {"neutral.obj", "a.obj", "b.obj"}) writeObj(dir.str(name), p, f.offsets, f.indices);
  const Rig rig = loadRig(dir.str());
  EXPECT_EQ(rig.meshDefects.refusedFaces, 1);
  EXPECT_EQ(rig.meshDefects.degenerateFaces, 0);
  // The graph's adjacency still has the refused face's edges.
  const MeshTopology topo = buildMeshTopology(rig);
  EXPECT_EQ(topo.offsets[5] - topo.offsets[4], 2);
}

TEST(PolygonMesh, TheRetargetSummaryReportsNonManifoldFaces) {
  // The tiny rig's first quad is 1 2 18 17; a triangle 1 2 17 runs 1 -> 2 again, in every pose.
  test::TempDir dir("mesh-cli");
  const std::string rig = test::writeTinyRig(dir.str("rig"));
  for (const auto& e : std::filesystem::directory_iterator(rig))
    if (e.path().extension() == ".obj") std::ofstream(e.path(), std::ios::app) << "f 1 2 17\n";
  const std::string take = test::writeTinyTake(dir.str("take.csv"));
  const auto r = test::runCli("retarget --rig '" + rig + "' --take '" + take + "' --out '" + dir.str("out") + "'");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find(" pose sets, 1 non-manifold face)"), std::string::npos) << r.output;
}

TEST(PolygonMesh, TheDemoRigIsManifoldAndMatchesItsFaceLists) {
  const Rig rig = makeDemoRig();
  EXPECT_TRUE(PolygonMesh(rig.neutral, rig.faceOffsets, rig.faceIndices).defects().empty());
  expectMatchesFaceLists(rig.neutral, rig.faceOffsets, rig.faceIndices);
}

TEST(PolygonMesh, IctFaceKitMatchesItsFaceLists) {
  const std::string data = test::sharedDataDir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: skipping the ICT-FaceKit mesh test";
  const ObjMesh obj = readObj(data + "/ict-facekit/generic_neutral_mesh.obj");
  const PolygonMesh mesh(obj.vertices, obj.faceOffsets, obj.faceIndices);
  // Independent count from the face lists: ICT-FaceKit is an oriented manifold (no directed edge used twice, no
  // edge with a third face), so the halfedge mesh must refuse none of its faces.
  std::map<std::pair<int, int>, int> directed;
  for (size_t fi = 0; fi + 1 < obj.faceOffsets.size(); ++fi)
    for (int k = obj.faceOffsets[fi]; k < obj.faceOffsets[fi + 1]; ++k) {
      const int e = obj.faceOffsets[fi + 1], b = obj.faceOffsets[fi];
      ++directed[{obj.faceIndices[k], obj.faceIndices[k + 1 < e ? k + 1 : b]}];
    }
  int repeatedDirected = 0;
  for (const auto& [edge, n] : directed) repeatedDirected += n - 1;
  int overfull = 0;
  for (const auto& [edge, n] : sidesPerEdge(obj.faceOffsets, obj.faceIndices)) overfull += std::max(0, n - 2);
  std::cout << "ICT-FaceKit: " << obj.vertices.rows() << " vertices, " << obj.faceOffsets.size() - 1 << " faces, "
            << mesh.refusedFaces().size() << " refused, " << mesh.degenerateFaces().size() << " degenerate; "
            << repeatedDirected << " repeated directed edges, " << overfull << " faces past two on an edge\n";
  EXPECT_EQ(repeatedDirected, 0);
  EXPECT_EQ(overfull, 0);
  EXPECT_TRUE(mesh.refusedFaces().empty());
  EXPECT_TRUE(mesh.degenerateFaces().empty());
  expectMatchesFaceLists(obj.vertices, obj.faceOffsets, obj.faceIndices);

  // Triangles cover every face: their areas add up to the faces' areas, and barycentric vertex areas to the total.
  const Triangulation t = triangulatePolygons(obj.vertices, obj.faceOffsets, obj.faceIndices);
  const int nf = static_cast<int>(obj.faceOffsets.size()) - 1;
  const Eigen::VectorXd faces = faceAreas(obj.vertices, t.indices, t.face, nf);
  EXPECT_NEAR(vertexAreas(obj.vertices, t.indices).sum(), faces.sum(), 1e-9 * faces.sum());
  int triangles = 0;
  for (int fi = 0; fi < nf; ++fi) triangles += obj.faceOffsets[fi + 1] - obj.faceOffsets[fi] - 2;
  EXPECT_EQ(t.numTriangles(), triangles);
}

}  // namespace
}  // namespace blendmap::core
