// Real meshes: msp's reading, topology and validation against an independent checker's
// figures. The shared corpus comes with MANIFEST.md (computed by a separate Python checker);
// every row of its table is checked. data/ holds a few of the same files for the project's
// own, always-run tests.
#include "msp/io/read_mesh.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"
#include "tests/test_support.h"

#include <gtest/gtest.h>

#include <fstream>
#include <optional>
#include <regex>
#include <sstream>

namespace msp {
namespace {

struct Expected {
  std::string file;
  std::size_t vertices, faces, components, boundary_loops;
  long euler;
  std::optional<int> genus;
  bool edge_manifold, vertex_manifold, orientable;
  std::size_t degenerate, duplicates;
  std::size_t unreferenced = 0, non_manifold_edges = 0;
  bool inconsistent = false;
};

void check(const std::filesystem::path& path, const Expected& e) {
  SCOPED_TRACE(e.file);
  const MeshFile f = read_mesh(path.string());
  const Topology t = compute_topology(f.mesh);
  const ValidationReport r = validate_mesh(f.mesh, t);
  EXPECT_EQ(t.stored_vertices, e.vertices);
  EXPECT_EQ(f.file_faces, e.faces);
  EXPECT_EQ(t.components.size(), e.components);
  EXPECT_EQ(t.boundary_loops.size(), e.boundary_loops);
  EXPECT_EQ(t.euler_characteristic, e.euler);
  EXPECT_EQ(t.genus, e.genus);
  EXPECT_EQ(r.non_manifold_edges.empty(), e.edge_manifold);
  EXPECT_EQ(r.non_manifold_vertices.empty(), e.vertex_manifold);
  EXPECT_EQ(t.orientable, e.orientable);
  EXPECT_EQ(r.degenerate_faces.count, e.degenerate);
  EXPECT_EQ(r.duplicate_vertices.count, e.duplicates);
  EXPECT_EQ(r.isolated_vertices.count, e.unreferenced);
  EXPECT_EQ(r.non_manifold_edges.count, e.non_manifold_edges);
  EXPECT_EQ(!r.inconsistent_edges.empty(), e.inconsistent);
}

std::vector<Expected> parse_manifest(const std::filesystem::path& manifest) {
  std::ifstream in(manifest);
  std::vector<Expected> rows;
  std::string line;
  auto yes = [](const std::string& s) { return s.find("yes") != std::string::npos; };
  while (std::getline(in, line)) {
    if (line.rfind("| ", 0) != 0) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    std::string cell;
    while (std::getline(ss, cell, '|')) cells.push_back(std::regex_replace(cell, std::regex("^\\s+|\\s+$"), ""));
    // | file | what | V | F | components | boundary loops | chi | genus | edge-m | vertex-m | orientable |
    //   degenerate | duplicate | other defects | ...
    if (cells.size() < 14 || !std::regex_match(cells[2], std::regex("[0-9]+"))) continue;
    Expected e;
    e.file = cells[0];
    e.vertices = std::stoul(cells[2]);
    e.faces = std::stoul(cells[3]);
    e.components = std::stoul(cells[4]);
    e.boundary_loops = std::stoul(cells[5]);
    e.euler = std::stol(cells[6]);
    if (std::regex_match(cells[7], std::regex("[0-9]+"))) e.genus = std::stoi(cells[7]);
    e.edge_manifold = yes(cells[8]);
    e.vertex_manifold = yes(cells[9]);
    e.orientable = yes(cells[10]);
    e.degenerate = std::stoul(cells[11]);
    e.duplicates = std::stoul(cells[12]);
    std::smatch m;
    if (std::regex_search(cells[13], m, std::regex("([0-9]+) unreferenced"))) e.unreferenced = std::stoul(m[1]);
    if (std::regex_search(cells[13], m, std::regex("([0-9]+) non-manifold edges"))) e.non_manifold_edges = std::stoul(m[1]);
    e.inconsistent = cells[13].find("inconsistently oriented") != std::string::npos;
    rows.push_back(e);
  }
  return rows;
}

TEST(SharedMeshesCorpus, EveryManifestRowMatches) {
  const auto dir = test::corpus_dir();
  const auto rows = parse_manifest(dir / "MANIFEST.md");
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir))
    if (entry.path().extension() != ".md") ++files;
  ASSERT_EQ(rows.size(), files) << "every mesh in the corpus has a manifest row";
  for (const Expected& e : rows) check(dir / e.file, e);
}

// The copies in data/ (see data/README.md), with the manifest's figures.
TEST(DataMeshes, BundledMeshesHaveTheirKnownTopology) {
  const std::vector<Expected> bundled{
      {"eight.off", 766, 1536, 1, 0, -2, 2, true, true, true, 0, 0},
      {"eight.hole.off", 765, 1530, 1, 1, -3, 2, true, true, true, 0, 0},
      {"torus.obj", 2304, 4608, 1, 0, 0, 1, true, true, true, 0, 0},
      {"knot.obj", 1440, 2880, 1, 0, 0, 1, true, true, true, 0, 0},
      {"spot.obj", 2930, 5856, 1, 0, 2, 0, true, true, true, 0, 0},
      {"kitten.nf20k.off", 10000, 20000, 1, 0, 0, 1, true, true, true, 0, 0},
      {"skull_low_resolution.obj", 5154, 10312, 1, 0, -2, 2, true, true, true, 0, 0},
      {"demosthenes-low-res.obj", 8394, 16719, 1, 1, 1, 0, true, true, true, 0, 0},
      {"plane_holes.obj", 8519, 16747, 1, 27, -25, 0, true, true, true, 0, 0},
  };
  for (const Expected& e : bundled) check(test::data_path(e.file), e);
}

}  // namespace
}  // namespace msp
