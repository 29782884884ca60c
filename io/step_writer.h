#pragma once
//! STEP (ISO 10303-21, AP214) export of tensor-product Bézier patches through OpenCASCADE
//! (a CAD exchange format for the fitted surface), and a reader for tests. OpenCASCADE stays inside io/step_writer.cpp: the
//! interface has msp's plain types only. Without OpenCASCADE (CMake option MSP_WITH_OCCT=OFF or
//! the library absent) the functions exist and throw IOError saying STEP support was not built.
//!
//! Each patch becomes a Geom_BSplineSurface with Bézier knots ({0,1}, multiplicities degree+1),
//! a face with its natural bounds (edges whose poles coincide become degenerated edges: the
//! collapsed corner of a converted triangle, the apex of a hole patch); the faces are sewn into
//! one shell (BRepBuilderAPI_Sewing) and written to a temporary file renamed into place.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "msp/core/triangle_mesh.h"

namespace msp {

//! A tensor-product Bézier patch: point (i, j) = points[i * (degree_v + 1) + j], i = 0..degree_u.
struct StepPatch {
  int degree_u = 0, degree_v = 0;
  std::vector<Vec3> points;
};

struct StepWriteOptions {
  //! Sewing tolerance relative to the bounding-box diagonal of all control points: the largest
  //! gap between two boundary curves that sewing closes. Exact conversions leave gaps of
  //! rounding size; 1e-6 is far below any patch's size for the domains msp builds.
  double relative_sewing_tolerance = 1e-6;
  bool sew = true;  //!< false: write the faces as an unsewn compound
  bool is_valid(std::string* why = nullptr) const;
};

struct StepWriteReport {
  int faces = 0;
  int free_edges = 0;           //!< after sewing: 0 for a closed, watertight surface
  int multiple_edges = 0;       //!< edges shared by more than two faces (should be 0)
  int degenerated_shapes = 0;   //!< as BRepBuilderAPI_Sewing counts them
  int shells = 0;               //!< shells in the sewn shape
  double diagonal = 0;          //!< of the control points' bounding box
  double sewing_tolerance = 0;  //!< absolute, in model units
  std::uintmax_t bytes = 0;     //!< file size
  double build_seconds = 0, sew_seconds = 0, write_seconds = 0;
};

//! True when msp was built with OpenCASCADE.
bool step_support_available();

//! Write the patches as one STEP file. \throw InvalidInput if there is no patch, a patch has a
//! degree < 1 or > 25 (OCCT's limit), the wrong number of points or non-finite points, or the
//! options are invalid; IOError if STEP support was not built or writing fails (names the file).
StepWriteReport write_step(const std::filesystem::path& path, const std::vector<StepPatch>& patches,
                           const StepWriteOptions& options = {});

//! A STEP file read back with STEPControl_Reader: its faces' surfaces, evaluable in their own
//! parameters. For tests and checks; holds OpenCASCADE objects behind a pointer.
class StepModel {
 public:
  StepModel();
  ~StepModel();
  StepModel(StepModel&&) noexcept;
  StepModel& operator=(StepModel&&) noexcept;

  int n_faces() const;
  //! Surface point of face f at (u, v) (the surface's parameters, not the face's orientation).
  Vec3 evaluate(int face, double u, double v) const;
  //! The surface's parameter bounds (u0, u1, v0, v1).
  std::array<double, 4> bounds(int face) const;
  //! Poles of a B-spline surface (row-major in u as StepPatch), empty for other surfaces;
  //! degrees through the pointers.
  std::vector<Vec3> poles(int face, int* degree_u = nullptr, int* degree_v = nullptr) const;

  int roots = 0;     //!< transferred roots
  int fails = 0;     //!< fail messages of the reader's model check
  int warnings = 0;  //!< warning messages of the model check

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  friend StepModel read_step_surfaces(const std::filesystem::path& path);
};

//! \throw IOError if the file cannot be read or holds no face, or STEP support was not built.
StepModel read_step_surfaces(const std::filesystem::path& path);

}  // namespace msp
