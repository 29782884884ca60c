#pragma once
//! Shared helpers for msp's tests: mesh generators with known topology, writers for every
//! input format (written here byte by byte, independently of OpenMesh, so reading is tested
//! against an independent encoder), a scratch directory, and a runner for the msp binary.
#include "msp/core/triangle_mesh.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace msp::test {

// ---- generators (consistently oriented, outward normals) ----
//! Torus of revolution, n around the axis, m around the tube; genus 1.
TriangleMesh make_torus(int n, int m, double R = 2.0, double r = 0.7);
//! UV sphere with a vertex at each pole; genus 0.
TriangleMesh make_sphere(int n_lon, int n_lat, double radius = 1.0);
//! Flat disk of the given radius: rings x segments around a centre vertex; one boundary loop.
TriangleMesh make_disk(int rings, int segments, double radius = 1.0);
//! Open cylinder (annulus topology): two boundary loops.
TriangleMesh make_cylinder(int n, int m, double radius = 1.0, double height = 2.0);
//! Closed surface of genus g: the boundary of a one-voxel-thick plate with g square holes.
TriangleMesh make_genus_surface(int genus);
//! Irregular torus of revolution (radii R > r): an n x m grid of parameter samples (angle around
//! the axis, angle around the tube), each moved by a uniform random offset of at most `jitter`
//! cells in both parameters, every quad split along a random diagonal. Points lie on the torus.
TriangleMesh make_irregular_torus(double R, double r, int n, int m, double jitter, unsigned seed);
//! Planar annulus inner < |z| < outer in z = 0: n samples around each of m + 1 rings at
//! geometrically spaced radii (near-square cells), interior samples jittered by at most `jitter`
//! cells in angle and radius, boundary samples in angle only (they stay on the circles); random
//! diagonals, counter-clockwise seen from +z.
TriangleMesh make_planar_annulus(double inner, double outer, int n, int m, double jitter, unsigned seed);
//! A hole of a planar circle domain: centre (x, y) and radius.
struct Disk2 {
  double x = 0, y = 0, radius = 0;
};
//! Unit disk minus disjoint holes inside it, in z = 0, by a Bowyer–Watson Delaunay triangulation
//! (Bowyer 1981, Watson 1981) of the circles sampled every `spacing` (moved radially by at most
//! 1e-7 spacing, which removes exact cocircularity) and a jittered hexagonal grid of interior
//! points kept 0.6 spacing away from the circles; triangles whose centroid is outside the domain
//! are dropped. \throw std::runtime_error if the result is not a triangulation (a bug).
TriangleMesh make_circle_domain(const std::vector<Disk2>& holes, double spacing, unsigned seed);

// ---- writers (return the path written) ----
void write_obj(const TriangleMesh& mesh, const std::filesystem::path& path);
void write_off(const TriangleMesh& mesh, const std::filesystem::path& path);
void write_ply(const TriangleMesh& mesh, const std::filesystem::path& path, bool binary);
void write_stl(const TriangleMesh& mesh, const std::filesystem::path& path, bool binary);
void write_text(const std::filesystem::path& path, const std::string& text);

//! A fresh, empty directory under the system temp dir, removed at destruction.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

struct CommandResult {
  int exit_code = -1;
  std::string output;  //!< stdout and stderr together
};
//! Run the msp binary with the given arguments (a shell-quoted string).
CommandResult run_msp(const std::string& args);

//! Parse a JSON file (a report or metric file written by msp).
nlohmann::json load_json(const std::filesystem::path& path);

//! Runs scripts/validate-gltf.js --strict (the Khronos glTF-Validator) on the files and expects
//! 0 errors and 0 warnings in each; fails (never skips) when node or the validator is missing,
//! since CI installs both (scripts/install-gltf-validator.sh).
void expect_valid_gltf(const std::vector<std::filesystem::path>& files);

std::string data_path(const std::string& name);         //!< file in data/
//! The shared mesh corpus (MSP_CORPUS_DIR, docs/testing.md), read by the suites named *Corpus.
//! \throw std::runtime_error when the build has no corpus or the folder holds no MANIFEST.md.
std::filesystem::path corpus_dir();
//! A file of the corpus. \throw std::runtime_error naming the file when it is missing: a corpus
//! test fails, never skips, when its mesh is not there.
std::filesystem::path corpus_mesh(const std::string& name);

}  // namespace msp::test
