// Reading every supported format, and every way a file can be broken.
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <fstream>
#include <random>

namespace msp {
namespace {

using test::ScratchDir;

void expect_same_mesh(const TriangleMesh& expected, const TriangleMesh& got) {
  ASSERT_EQ(expected.n_vertices(), got.n_vertices());
  ASSERT_EQ(expected.n_faces(), got.n_faces());
  for (std::size_t v = 0; v < expected.n_vertices(); ++v)
    EXPECT_LT((expected.points[v] - got.points[v]).norm(), 1e-6) << "vertex " << v;
  for (std::size_t f = 0; f < expected.n_faces(); ++f) EXPECT_EQ(expected.triangles[f], got.triangles[f]) << "face " << f;
}

TEST(ReadMesh, EveryIndexedFormatRoundTrips) {
  ScratchDir dir;
  const TriangleMesh torus = test::make_torus(12, 8);
  test::write_obj(torus, dir / "t.obj");
  test::write_off(torus, dir / "t.off");
  test::write_ply(torus, dir / "a.ply", false);
  test::write_ply(torus, dir / "b.ply", true);
  for (const char* name : {"t.obj", "t.off", "a.ply", "b.ply"}) {
    SCOPED_TRACE(name);
    const MeshFile file = read_mesh((dir / name).string());
    expect_same_mesh(torus, file.mesh);
    EXPECT_EQ(file.file_faces, torus.n_faces());
    EXPECT_EQ(file.polygons_triangulated, 0u);
  }
  EXPECT_TRUE(read_mesh((dir / "b.ply").string()).binary);
  EXPECT_FALSE(read_mesh((dir / "a.ply").string()).binary);
}

TEST(ReadMesh, StlCornersAreWeldedIntoAMesh) {
  ScratchDir dir;
  const TriangleMesh torus = test::make_torus(12, 8);
  for (bool binary : {false, true}) {
    const auto path = dir / (binary ? "b.stl" : "a.stl");
    test::write_stl(torus, path, binary);
    const MeshFile file = read_mesh(path.string());
    EXPECT_EQ(file.binary, binary);
    EXPECT_EQ(file.mesh.n_vertices(), torus.n_vertices()) << "every corner shared by 6 triangles is one vertex";
    EXPECT_EQ(file.mesh.n_faces(), torus.n_faces());
  }
}

TEST(ReadMesh, UpperCaseExtensionIsAccepted) {
  ScratchDir dir;
  test::write_off(test::make_torus(6, 4), dir / "T.OFF");
  EXPECT_EQ(read_mesh((dir / "T.OFF").string()).mesh.n_faces(), 48u);
}

TEST(ReadMesh, PolygonsAreTriangulatedAndTraceBackToTheirFace) {
  ScratchDir dir;
  // A unit square as one quad and a pentagon next to it.
  test::write_text(dir / "p.obj",
                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2.5 0.5 0\nv 2 1 0\n"
                   "f 1 2 3 4\nf 2 5 6 7 3\n");
  const MeshFile file = read_mesh((dir / "p.obj").string());
  EXPECT_EQ(file.file_faces, 2u);
  EXPECT_EQ(file.polygons_triangulated, 2u);
  ASSERT_EQ(file.mesh.n_faces(), 5u);
  EXPECT_EQ(file.source_face, (std::vector<int>{0, 0, 1, 1, 1}));
  double area = 0;
  for (const Triangle& t : file.mesh.triangles)
    area += 0.5 * (file.mesh.points[t[1]] - file.mesh.points[t[0]]).cross(file.mesh.points[t[2]] - file.mesh.points[t[0]]).z();
  EXPECT_NEAR(area, 1.0 + 1.0 + 0.25, 1e-12) << "triangulation keeps the polygons' area and orientation";
}

// Every malformed file must end in an IOError whose message names the file and the problem.
void expect_io_error(const std::filesystem::path& path, const std::string& fragment) {
  try {
    read_mesh(path.string());
    ADD_FAILURE() << path << ": expected an IOError mentioning '" << fragment << "'";
  } catch (const IOError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
  }
}

TEST(ReadMesh, MissingEmptyAndUnsupportedFilesAreClearErrors) {
  ScratchDir dir;
  expect_io_error(dir / "nothing.obj", "no such file");
  test::write_text(dir / "empty.off", "");
  expect_io_error(dir / "empty.off", "empty");
  test::write_text(dir / "mesh.xyz", "1 2 3\n");
  expect_io_error(dir / "mesh.xyz", "unsupported file extension");
  std::filesystem::create_directory(dir / "folder.obj");
  expect_io_error(dir / "folder.obj", "not a regular file");
  test::write_text(dir / "points.obj", "v 0 0 0\nv 1 0 0\n");
  expect_io_error(dir / "points.obj", "no faces");
}

TEST(ReadMesh, TruncatedFilesAreDetected) {
  ScratchDir dir;
  const TriangleMesh torus = test::make_torus(12, 8);
  auto truncate = [&](const std::filesystem::path& from, const std::filesystem::path& to, double keep) {
    std::ifstream in(from, std::ios::binary);
    std::string all((std::istreambuf_iterator<char>(in)), {});
    test::write_text(to, all.substr(0, static_cast<std::size_t>(keep * static_cast<double>(all.size()))));
  };
  test::write_off(torus, dir / "full.off");
  truncate(dir / "full.off", dir / "half.off", 0.5);
  expect_io_error(dir / "half.off", "truncated");
  truncate(dir / "full.off", dir / "most.off", 0.97);  // loses only some face lines
  expect_io_error(dir / "most.off", "truncated");
  test::write_ply(torus, dir / "full.ply", true);
  truncate(dir / "full.ply", dir / "cut.ply", 0.8);
  expect_io_error(dir / "cut.ply", "truncated");
  test::write_stl(torus, dir / "full.stl", true);
  truncate(dir / "full.stl", dir / "cut.stl", 0.8);
  expect_io_error(dir / "cut.stl", "truncated");
  test::write_stl(torus, dir / "ascii.stl", false);
  truncate(dir / "ascii.stl", dir / "cuta.stl", 0.8);
  expect_io_error(dir / "cuta.stl", "endsolid");
  test::write_text(dir / "header.ply", "ply\nformat ascii 1.0\nelement vertex 3\n");
  expect_io_error(dir / "header.ply", "end_header");
  test::write_text(dir / "short.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2\n");
  expect_io_error(dir / "short.obj", "has 2 vertices");
}

TEST(ReadMesh, HugeCountsAndIndicesAreRejectedWithoutAllocating) {
  ScratchDir dir;
  test::write_text(dir / "huge.ply",
                   "ply\nformat binary_little_endian 1.0\nelement vertex 3000000000\nproperty float x\n"
                   "property float y\nproperty float z\nend_header\n0123456789");
  expect_io_error(dir / "huge.ply", "3000000000 vertex");
  test::write_text(dir / "huge.off", "OFF\n2000000000 1000000000 0\n0 0 0\n");
  expect_io_error(dir / "huge.off", "2000000000 vertices");
  test::write_text(dir / "index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999\n");
  expect_io_error(dir / "index.obj", "refers to vertex");
  test::write_text(dir / "index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2147483647\n");
  expect_io_error(dir / "index.off", "refers to vertex");
  test::write_text(dir / "negative.off", "OFF\n-3 1 0\n0 0 0\n");
  expect_io_error(dir / "negative.off", "header");
}

TEST(ReadMesh, BinaryGarbageNeverCrashes) {
  ScratchDir dir;
  std::mt19937 rng(7);
  for (const char* ext : {".obj", ".off", ".ply", ".stl"})
    for (int trial = 0; trial < 20; ++trial) {
      std::string bytes(static_cast<std::size_t>(1 + rng() % 6000), '\0');
      for (char& c : bytes) c = static_cast<char>(rng());
      if (trial % 4 == 1) bytes = "OFF\n" + bytes;  // a valid-looking start
      if (trial % 4 == 2) bytes = "ply\nformat ascii 1.0\n" + bytes;
      if (trial % 4 == 3) bytes = "solid x\n" + bytes;
      const auto path = dir / ("g" + std::to_string(trial) + ext);
      test::write_text(path, bytes);
      try {
        const MeshFile f = read_mesh(path.string());
        // Garbage that happens to parse must still be a consistent mesh.
        for (const Triangle& t : f.mesh.triangles)
          for (int v : t) ASSERT_LT(static_cast<std::size_t>(v), f.mesh.n_vertices());
      } catch (const IOError&) {
      }
    }
}

TEST(ReadMesh, RandomTruncationsEitherReadOrFailCleanly) {
  ScratchDir dir;
  const TriangleMesh sphere = test::make_sphere(10, 6);
  test::write_obj(sphere, dir / "s.obj");
  test::write_off(sphere, dir / "s.off");
  test::write_ply(sphere, dir / "s.ply", true);
  test::write_stl(sphere, dir / "s.stl", true);
  std::mt19937 rng(11);
  for (const char* name : {"s.obj", "s.off", "s.ply", "s.stl"}) {
    std::ifstream in(dir / name, std::ios::binary);
    const std::string all((std::istreambuf_iterator<char>(in)), {});
    for (int trial = 0; trial < 25; ++trial) {
      const auto cut = dir / (std::string("cut-") + name);
      test::write_text(cut, all.substr(0, rng() % all.size()));
      try {
        const MeshFile f = read_mesh(cut.string());
        EXPECT_LE(f.mesh.n_faces(), sphere.n_faces());
        EXPECT_EQ(std::string(name), "s.obj") << "only OBJ has no counts to detect a cut by";
      } catch (const IOError&) {
      }
    }
  }
}

}  // namespace
}  // namespace msp
