// Tests of read_uv_mesh: OBJ with v/vt/vn corners, negative indices, quads, exact doubles (a
// 17-digit value reads back bit for bit), and every refusal naming the file and the line.
#include "msp/io/uv_mesh_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "msp/core/errors.h"
#include "tests/test_support.h"

namespace msp {
namespace {

std::string error_of(const std::string& path) {
  try {
    read_uv_mesh(path);
  } catch (const IOError& e) {
    return e.what();
  }
  return "";
}

TEST(UvMeshFile, ObjCornersQuadsNegativeIndicesAndExactDoubles) {
  test::ScratchDir dir;
  const auto path = dir / "quad.obj";
  test::write_text(path,
                   "# a quad and a triangle\n"
                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                   "vt 0.10000000000000001 0\nvt 1 0\nvt 1 1\nvt +2.5e-300 1\n"
                   "vn 0 0 1\n"
                   "f 1/1/1 2/2/1 3/3/1 4/4/1\n"
                   "f -4/-4 -2/-2 -1/-1\n");
  const UvMeshFile f = read_uv_mesh(path.string());
  ASSERT_EQ(f.mesh.n_vertices(), 4u);
  ASSERT_EQ(f.mesh.n_faces(), 3u);
  EXPECT_EQ(f.polygons_triangulated, 1u);
  EXPECT_EQ(f.mesh.triangles[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(f.mesh.triangles[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(f.mesh.triangles[2], (Triangle{0, 2, 3}));
  ASSERT_EQ(f.corner_uv.size(), 9u);
  EXPECT_EQ(f.corner_uv[6], 0);
  EXPECT_EQ(f.corner_uv[8], 3);
  EXPECT_EQ(f.uvs[0].x(), 0.1);       // correctly rounded, not through float
  EXPECT_EQ(f.uvs[3].x(), 2.5e-300);  // far below float's range
}

TEST(UvMeshFile, WeldMergesBitIdenticalPositions) {
  test::ScratchDir dir;
  const auto path = dir / "split.obj";
  // Two triangles along the edge x = 1, written with their own copies of its end points.
  test::write_text(path,
                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 1 0 0\nv 2 0 0\nv 1 1 0\nv 1 1 1e-17\n"
                   "vt 0 0\nvt 1 0\nvt 1 1\nvt 5 0\nvt 6 0\nvt 5 1\n"
                   "f 1/1 2/2 3/3\nf 4/4 5/5 6/6\nf 3/3 6/6 7/6\n");
  const UvMeshFile plain = read_uv_mesh(path.string());
  EXPECT_EQ(plain.mesh.n_vertices(), 7u);
  EXPECT_EQ(plain.welded_vertices, 0u);
  UvMeshReadOptions o;
  o.weld = true;
  const UvMeshFile welded = read_uv_mesh(path.string(), o);
  EXPECT_EQ(welded.mesh.n_vertices(), 5u);  // (1,0,0) and (1,1,0) merged; (1,1,1e-17) is not (1,1,0)
  EXPECT_EQ(welded.welded_vertices, 2u);
  EXPECT_EQ(welded.mesh.triangles[1], (Triangle{1, 3, 2}));
  EXPECT_EQ(welded.mesh.triangles[2], (Triangle{2, 2, 4}));
  EXPECT_EQ(welded.corner_uv, plain.corner_uv);
}

TEST(UvMeshFile, RefusalsNameFileAndLine) {
  test::ScratchDir dir;
  auto refused = [&](const std::string& name, const std::string& text, const std::string& expected) {
    const auto path = dir / name;
    test::write_text(path, text);
    const std::string e = error_of(path.string());
    EXPECT_NE(e.find(path.string()), std::string::npos) << e;
    EXPECT_NE(e.find(expected), std::string::npos) << e;
  };
  refused("no_vt.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1 2 3\n", ":5: face corner '1' has no texture coordinate");
  refused("vn_only.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n", ":5: face corner");
  refused("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n",
          ":5: texture coordinate index 2 out of range");
  refused("nan.obj", "v 0 0 0\nv nan 0 0\n", ":2: not a finite number: 'nan'");
  refused("garbage.obj", "v 0 0 0\nvt 0 0x1\n", ":2: not a finite number: '0x1'");
  refused("two.obj", "v 0 0 0\nv 1 0 0\nvt 0 0\nf 1/1 2/1\n", ":4: a face needs at least 3 corners");
  refused("empty.obj", "# nothing\n", "no faces");
  refused("mesh.off", "OFF\n", "unsupported extension '.off'");
  EXPECT_NE(error_of((dir / "missing.obj").string()).find("no such file"), std::string::npos);
  EXPECT_NE(error_of(dir.path().string()).find("is a directory"), std::string::npos);
  refused("bad.glb", "not a glb", "cannot read glTF");
}

}  // namespace
}  // namespace msp
