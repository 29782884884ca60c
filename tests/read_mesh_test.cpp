// Reading every supported format, and every way a file can be broken.
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "msp/io/write_mesh.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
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

void expect_io_error(const std::filesystem::path& path, const std::string& fragment);

bool same_bits(const Vec3& a, const Vec3& b) {
  for (int k = 0; k < 3; ++k)
    if (std::bit_cast<std::uint64_t>(a[k]) != std::bit_cast<std::uint64_t>(b[k])) return false;
  return true;
}

//! A torus moved to large offsets with random fractional parts (a georeferenced scan).
TriangleMesh large_offset_torus() {
  TriangleMesh m = test::make_torus(12, 8);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> frac(0, 1);
  for (Vec3& p : m.points) p = Vec3(4e6, 2.5e6, 1e3) + 10 * p + Vec3(frac(rng), frac(rng), frac(rng)) * 1e-3;
  m.points[0] = Vec3(4000000.654321, 2500000.123456789, 1000.000001);
  return m;
}

TEST(ReadMesh, LargeOffsetCoordinatesRoundTripExactly) {
  ScratchDir dir;
  const TriangleMesh m = large_offset_torus();
  for (const char* name : {"r.obj", "r.off", "r.ply", "r.stl", "R.PLY"}) {
    SCOPED_TRACE(name);
    write_mesh(m, (dir / name).string());
    const MeshFile f = read_mesh((dir / name).string());
    ASSERT_EQ(f.mesh.n_faces(), m.n_faces());
    ASSERT_EQ(f.mesh.n_vertices(), m.n_vertices());
    if (f.format == MeshFormat::stl) {  // welded in order of first appearance: compare per corner
      for (std::size_t t = 0; t < m.n_faces(); ++t)
        for (int k = 0; k < 3; ++k)
          ASSERT_TRUE(same_bits(f.mesh.points[static_cast<std::size_t>(f.mesh.triangles[t][k])],
                                m.points[static_cast<std::size_t>(m.triangles[t][k])])) << "face " << t;
      continue;
    }
    for (std::size_t v = 0; v < m.n_vertices(); ++v) ASSERT_TRUE(same_bits(f.mesh.points[v], m.points[v])) << "vertex " << v;
    EXPECT_EQ(f.mesh.triangles, m.triangles);
  }
  std::ifstream ply(dir / "r.ply");
  const std::string text((std::istreambuf_iterator<char>(ply)), {});
  EXPECT_NE(text.find("property double x"), std::string::npos);
  EXPECT_EQ(text.find("property float"), std::string::npos);
}

// Decimals in the file are read as the nearest double: the compiler's literal is that double.
TEST(ReadMesh, DecimalsAreCorrectlyRoundedInEveryTextFormat) {
  ScratchDir dir;
  const Vec3 p0(4000000.654321, -0.1, 1e-300), p1(2.5e6, 0.30000000000000004, 7), p2(123456789.123456789, 1e22, -5e-324);
  const std::string v0 = "4000000.654321 -0.1 1e-300", v1 = "+2.5e6 0.30000000000000004 7",
                    v2 = "123456789.123456789 1E22 -5e-324";
  test::write_text(dir / "d.obj", "v " + v0 + "\nv " + v1 + "\nv " + v2 + "\nf 1 2 3\n");
  test::write_text(dir / "d.off", "OFF\n3 1 0\n" + v0 + "\n" + v1 + "\n" + v2 + "\n3 0 1 2\n");
  test::write_text(dir / "d.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                                  "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" +
                                      v0 + "\n" + v1 + "\n" + v2 + "\n3 0 1 2\n");
  test::write_text(dir / "d.stl", "solid s\nfacet normal 0 0 1\nouter loop\nvertex " + v0 + "\nvertex " + v1 + "\nvertex " +
                                      v2 + "\nendloop\nendfacet\nendsolid s\n");
  for (const char* name : {"d.obj", "d.off", "d.ply", "d.stl"}) {
    SCOPED_TRACE(name);
    const MeshFile f = read_mesh((dir / name).string());
    ASSERT_EQ(f.mesh.n_vertices(), 3u);
    EXPECT_TRUE(same_bits(f.mesh.points[0], p0));
    EXPECT_TRUE(same_bits(f.mesh.points[1], p1));
    EXPECT_TRUE(same_bits(f.mesh.points[2], p2));
  }
}

//! A binary PLY written here byte by byte: double or float coordinates, either byte order,
//! with an extra property and an extra element, and a uint/ushort face list.
std::string binary_ply(const TriangleMesh& m, bool big, bool doubles) {
  std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\ncomment test\nelement vertex " + std::to_string(m.n_vertices()) + "\nproperty " +
                  (doubles ? "double" : "float") + " x\nproperty uchar red\nproperty " + (doubles ? "float64" : "float32") +
                  " y\nproperty " + (doubles ? "double" : "float") + " z\nelement face " + std::to_string(m.n_faces()) +
                  "\nproperty list ushort uint vertex_indices\nproperty int flags\nelement edge 1\nproperty int a\nend_header\n";
  auto put = [&](auto x) {
    char b[sizeof x];
    std::memcpy(b, &x, sizeof x);
    if (big) std::reverse(b, b + sizeof x);
    s.append(b, sizeof x);
  };
  for (const Vec3& p : m.points) {
    if (doubles) put(p.x()), put(std::uint8_t{200}), put(p.y()), put(p.z());
    else put(static_cast<float>(p.x())), put(std::uint8_t{200}), put(static_cast<float>(p.y())), put(static_cast<float>(p.z()));
  }
  for (const Triangle& t : m.triangles) {
    put(std::uint16_t{3});
    for (int v : t) put(static_cast<std::uint32_t>(v));
    put(std::int32_t{-1});
  }
  put(std::int32_t{7});
  return s;
}

TEST(ReadMesh, BinaryPlyInEitherByteOrderWithFloatOrDouble) {
  ScratchDir dir;
  const TriangleMesh m = large_offset_torus();
  for (bool big : {false, true})
    for (bool doubles : {false, true}) {
      SCOPED_TRACE(std::string(big ? "big" : "little") + (doubles ? " double" : " float"));
      test::write_text(dir / "b.ply", binary_ply(m, big, doubles));
      const MeshFile f = read_mesh((dir / "b.ply").string());
      EXPECT_TRUE(f.binary);
      ASSERT_EQ(f.mesh.n_vertices(), m.n_vertices());
      EXPECT_EQ(f.mesh.triangles, m.triangles);
      for (std::size_t v = 0; v < m.n_vertices(); ++v) {
        const Vec3 expected = doubles ? m.points[v] : m.points[v].cast<float>().cast<double>();
        ASSERT_TRUE(same_bits(f.mesh.points[v], expected)) << "vertex " << v;
      }
    }
}

TEST(ReadMesh, ObjCornerFormsNegativeIndicesTextureCoordinatesAndContinuation) {
  ScratchDir dir;
  test::write_text(dir / "c.obj",
                   "# a comment\nmtllib x.mtl\no square\nv 0 0 0\nv 1 0 0 # trailing comment\nv 1 1 0 1.0\n"
                   "v 0 1 0 0.5 0.5 0.5\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\ns off\nusemtl m\n"
                   "f 1/1/1 2/2/1 3/3/1\nf -4//1 -2//1 \\\n -1//1\nf 1/4 3/3 4\nl 1 2\n");
  const MeshFile f = read_mesh((dir / "c.obj").string());
  ASSERT_EQ(f.mesh.n_faces(), 3u);
  EXPECT_EQ(f.mesh.triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(f.mesh.triangles[1], (Triangle{0, 2, 3})) << "negative indices, continued line";
  EXPECT_EQ(f.mesh.triangles[2], (Triangle{0, 2, 3}));
  ASSERT_EQ(f.corner_uv.size(), 9u);
  EXPECT_EQ(f.corner_uv[1], (std::array<double, 2>{1, 0}));
  EXPECT_EQ(f.corner_uv[2], (std::array<double, 2>{1, 1}));
  EXPECT_TRUE(std::isnan(f.corner_uv[3][0])) << "a corner without vt";
  EXPECT_EQ(f.corner_uv[6], (std::array<double, 2>{0, 1}));
  EXPECT_TRUE(std::isnan(f.corner_uv[8][1]));
  test::write_text(dir / "n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_TRUE(read_mesh((dir / "n.obj").string()).corner_uv.empty());
  test::write_text(dir / "z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  expect_io_error(dir / "z.obj", "face 0 (line 4) has corner '0'");
  test::write_text(dir / "t.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n");
  expect_io_error(dir / "t.obj", "refers to texture coordinate 1");
  test::write_text(dir / "x.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n");
  expect_io_error(dir / "x.obj", "has corner 'x'");
}

TEST(ReadMesh, OffVariantsAndPlyAsciiWithOtherProperties) {
  ScratchDir dir;
  test::write_text(dir / "c.off", "COFF\n# comment\n3 1 3\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n"
                                  "3 0 1 2 1 0 0\n");
  test::write_text(dir / "n.off", "NOFF 3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n\n0 1 0 0 0 1\n3 0 1 2\n");
  test::write_text(dir / "q.ply", "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                  "property float z\nproperty uchar red\nelement face 1\nproperty list uint int vertex_index\n"
                                  "property float quality\nend_header\n0 0 0 9\n1 0 0 9\n1 1 0 9\n0 1 0 9\n4 0 1 2 3 0.5\n");
  for (const char* name : {"c.off", "n.off", "q.ply"}) {
    SCOPED_TRACE(name);
    const MeshFile f = read_mesh((dir / name).string());
    EXPECT_EQ(f.file_faces, 1u);
    EXPECT_EQ(f.mesh.points[1], Vec3(1, 0, 0));
  }
  test::write_text(dir / "4.off", "4OFF\n3 1 0\n0 0 0 0\n1 0 0 0\n0 1 0 0\n3 0 1 2\n");
  expect_io_error(dir / "4.off", "not an OFF file");
  test::write_text(dir / "s.off", "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n");
  expect_io_error(dir / "s.off", "vertex 1 (line 4) has fewer than 3 coordinates");
  test::write_text(dir / "s.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                  "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                  "0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n");
  expect_io_error(dir / "s.ply", "vertex 1 (line 11) has coordinate 'nan'");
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
