#pragma once
//! Shared helpers for msp's tests: mesh generators with known topology, writers for every
//! input format (written here byte by byte, independently of OpenMesh, so reading is tested
//! against an independent encoder), a scratch directory, and a runner for the msp binary.
#include "io/triangle_mesh.h"

#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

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

std::string data_path(const std::string& name);         //!< file in data/
std::filesystem::path shared_mesh_dir();                //!< ../shared/data/meshes (may not exist)

}  // namespace msp::test
