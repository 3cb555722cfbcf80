// readObj on small hand-written OBJs (triangles, quads, n-gons, v/vt/vn indices) and on damaged files, whose errors
// must name the file and, where there is one, the line.

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "core/formats/obj_mesh.h"
#include "core/util/error.h"
#include "support/test_support.h"

namespace blendmap::core {
namespace {

std::string errorOf(const std::string& path) {
  return test::errorOf([&] { readObj(path); });
}

TEST(Obj, ReadsTrianglesQuadsAndNgons) {
  test::TempDir dir("obj");
  const std::string path = dir.write("mixed.obj",
                                     "# a comment\n"
                                     "o thing\n"
                                     "v 0 0 0\n"
                                     "v 1 0 0\n"
                                     "v 1 1 0\n"
                                     "v 0 1 0\n"
                                     "v 0.5 2 -1.25\n"
                                     "v 2 2 2\n"
                                     "vt 0 0\nvt 1 0\nvt 1 1\n"
                                     "vn 0 0 1\n"
                                     "f 1 2 3\n"                // triangle
                                     "f 1 2 3 4\n"              // quad
                                     "f 1/1 2/2 3/3 5/1 4/2\n"  // pentagon with texture indices
                                     "f 4//1 3//1 6//1\n"       // vertex//normal
                                     "f -1 -2 -3\n");           // relative indices: 6 5 4
  const ObjMesh m = readObj(path);
  ASSERT_EQ(m.vertices.rows(), 6);
  EXPECT_EQ(m.vertices(4, 0), 0.5);
  EXPECT_EQ(m.vertices(4, 1), 2.0);
  EXPECT_EQ(m.vertices(4, 2), -1.25);
  const std::vector<int> offsets = {0, 3, 7, 12, 15, 18};
  const std::vector<int> indices = {0, 1, 2, 0, 1, 2, 3, 0, 1, 2, 4, 3, 3, 2, 5, 5, 4, 3};
  EXPECT_EQ(m.faceOffsets, offsets);
  EXPECT_EQ(m.faceIndices, indices);
}

TEST(Obj, WriteThenReadRoundTrip) {
  test::TempDir dir("objrt");
  Eigen::MatrixXd v(5, 3);
  v << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.25, 0.5, 0.75;
  const std::vector<int> offsets = {0, 4, 7}, indices = {0, 1, 2, 3, 0, 3, 4};
  const std::string path = dir.str("rt.obj");
  writeObj(path, v, offsets, indices, "test");
  const ObjMesh m = readObj(path);
  EXPECT_TRUE(m.vertices.isApprox(v, 1e-6));
  EXPECT_EQ(m.faceOffsets, offsets);
  EXPECT_EQ(m.faceIndices, indices);
}

TEST(Obj, VertexLineWithTooFewNumbersNamesFileAndLine) {
  test::TempDir dir("objbad");
  const std::string path = dir.write("short.obj", "v 0 0 0\nv 1 0 0\n# fine so far\nv 1 1\nv 0 1 0\nf 1 2 3\n");
  const std::string msg = errorOf(path);
  EXPECT_NE(msg.find(path + ":4:"), std::string::npos) << msg;
  const std::string junk = dir.write("junk.obj", "v 0 0 0\nv 1 x 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_NE(errorOf(junk).find(junk + ":2:"), std::string::npos) << errorOf(junk);
}

TEST(Obj, TruncatedFileIsAnError) {
  test::TempDir dir("objcut");
  const std::string full = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n";
  // Cut inside the last vertex line: the line has fewer than three numbers.
  const std::string path = dir.write("cut.obj", full.substr(0, full.find("v 0 1 0") + 4));
  const std::string msg = errorOf(path);
  EXPECT_NE(msg.find(path + ":4:"), std::string::npos) << msg;
  // Cut after the vertices: no faces. That is a point cloud, readable, but cut inside a face it must not pass silently
  // with a face that refers to a vertex that is not there.
  const std::string cutFace = dir.write("cutface.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3 1");
  EXPECT_NO_THROW(readObj(cutFace));
  const std::string empty = dir.write("empty.obj", "");
  EXPECT_NE(errorOf(empty).find(empty), std::string::npos);
  const std::string noVerts = dir.write("noverts.obj", "# nothing\n");
  EXPECT_NE(errorOf(noVerts).find(noVerts), std::string::npos);
  EXPECT_NE(errorOf(dir.str("absent.obj")).find("absent.obj"), std::string::npos);
}

TEST(Obj, OutOfRangeFaceIndexNamesFileAndLine) {
  test::TempDir dir("objrange");
  const std::string path = dir.write("range.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nf 1 2 9\n");
  const std::string msg = errorOf(path);
  EXPECT_FALSE(msg.empty()) << "a face with vertex 9 of 3 was accepted";
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_TRUE(msg.find(path + ":5:") != std::string::npos || msg.find("line 5") != std::string::npos)
      << "no line number: " << msg;
  const std::string zero = dir.write("zero.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 0 1 2\n");
  EXPECT_FALSE(errorOf(zero).empty()) << "OBJ indices start at 1; index 0 was accepted";
  const std::string negative = dir.write("neg.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nf -1 -2 -7\n");
  EXPECT_FALSE(errorOf(negative).empty()) << "relative index -7 of 3 was accepted";
}

}  // namespace
}  // namespace blendmap::core
