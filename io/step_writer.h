#pragma once
//! STEP (ISO 10303-21, AP214) and IGES (5.3) export of tensor-product B-spline patches through
//! OpenCASCADE (CAD exchange formats for the fitted surface), and a reader for tests. OpenCASCADE
//! stays inside io/step_writer.cpp: the interface has msp's plain types only. Without OpenCASCADE
//! (CMake option MSP_WITH_OCCT=OFF or the library absent) the functions exist and throw IOError
//! saying STEP support was not built.
//!
//! The shell is built from the patches' own topology, not sewn: patch corners within the
//! tolerance are one vertex (a spatial hash, O(1) per corner), the boundary curves between the
//! same two vertices are one edge (made once, with a parameter curve on each face: the sides of
//! the unit square), a side whose poles coincide is a degenerated edge (the collapsed row of a
//! converted triangle, the apex of a hole patch), and faces are flipped so that every shared edge
//! is used once in each direction (a breadth-first pass). Linear in the number of faces. When
//! every edge has two faces the shell is closed and, by default, the boundary of a solid (STEP:
//! MANIFOLD_SOLID_BREP with a CLOSED_SHELL, IGES: a manifold solid B-rep object, type 186),
//! oriented outwards; otherwise it is an open shell (STEP: SHELL_BASED_SURFACE_MODEL). Files are
//! written to a temporary file renamed into place.
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "msp/core/triangle_mesh.h"
#include "msp/io/length_unit.h"

namespace msp {

//! A tensor-product B-spline patch on [0, 1]²: pole (i, j) = points[i * poles_v() + j],
//! i < poles_u(). Empty knots: a Bézier patch ((degree_u + 1) × (degree_v + 1) poles). Otherwise
//! knots_u are the distinct knots (first 0, last 1, increasing) with multiplicities mults_u (the
//! ends degree_u + 1, inner ones 1..degree_u), likewise in v.
struct StepPatch {
  int degree_u = 0, degree_v = 0;
  std::vector<Vec3> points;
  std::vector<double> knots_u = {}, knots_v = {};
  std::vector<int> mults_u = {}, mults_v = {};
  int poles_u() const;
  int poles_v() const;
};

struct StepWriteOptions {
  //! Relative to the bounding-box diagonal of all poles: corners closer than this are one vertex,
  //! and the largest gap allowed between the two faces' curves of a shared edge (edges with a
  //! larger gap get their measured gap as tolerance and are counted in StepWriteReport).
  //! Exact conversions leave gaps of rounding size.
  double relative_tolerance = 1e-6;
  bool solid = true;                 //!< a closed shell is written as a solid
  LengthUnit unit = LengthUnit::mm;  //!< recorded in the file; coordinates are written unchanged
  //! Inner knots of multiplicity = degree (C⁰ joins of Bézier pieces) are removed where the
  //! surface is smoother, within 1e-9 of the diagonal (Geom_BSplineSurface::RemoveUKnot): fewer
  //! poles, the same surface.
  bool reduce_knots = true;
  bool is_valid(std::string* why = nullptr) const;
};

struct StepWriteReport {
  int faces = 0, edges = 0, vertices = 0;
  int degenerated_edges = 0;    //!< collapsed sides (one per face at most for converted triangles)
  int free_edges = 0;           //!< edges of one face: 0 for a closed, watertight surface
  int multiple_edges = 0;       //!< edges shared by more than two faces (should be 0)
  int orientation_conflicts = 0;  //!< shared edges both faces use in the same direction after the pass
  int shells = 0;               //!< 1
  bool closed = false;          //!< free, multiple edges and conflicts all 0
  bool solid = false;           //!< written as a solid (closed and options.solid)
  int knots_removed = 0;        //!< by reduce_knots
  double diagonal = 0;          //!< of the poles' bounding box
  double tolerance = 0;         //!< absolute, in model units
  double max_edge_gap = 0;      //!< largest distance between two faces' curves of an edge (absolute)
  int edges_over_tolerance = 0; //!< shared edges whose gap exceeds the tolerance
  std::uintmax_t bytes = 0;     //!< file size
  //! build = topology (surfaces, knot reduction, vertices, edges) + OpenCASCADE shape (incl. orient).
  //! write = transfer (OCCT's translation into STEP/IGES entities) + writing the text.
  double build_seconds = 0, topology_seconds = 0, orient_seconds = 0, write_seconds = 0, transfer_seconds = 0;
};

//! True when msp was built with OpenCASCADE.
bool step_support_available();

//! Write the patches as one STEP file. \throw InvalidInput if there is no patch, a patch has a
//! degree < 1 or > 25 (OCCT's limit), knots that are not as StepPatch says, the wrong number of
//! points or non-finite points, or the options are invalid; IOError if STEP support was not
//! built or writing fails (names the file).
StepWriteReport write_step(const std::filesystem::path& path, const std::vector<StepPatch>& patches,
                           const StepWriteOptions& options = {});

//! The same shape as an IGES 5.3 file (OpenCASCADE's IGES module, B-rep mode: write.iges.brep.mode
//! = 1). Same errors as write_step.
StepWriteReport write_iges(const std::filesystem::path& path, const std::vector<StepPatch>& patches,
                           const StepWriteOptions& options = {});

//! What OpenCASCADE makes of a shape read back (StepModel::analyse).
struct CadShapeAnalysis {
  bool valid = false;         //!< BRepCheck_Analyzer
  int solids = 0, shells = 0, closed_shells = 0, faces = 0;
  int free_edges = 0;         //!< edges of the free boundary wires (ShapeAnalysis_FreeBounds)
  double volume = 0;          //!< BRepGProp::VolumeProperties (of the solids; 0 without one)
  double area = 0;            //!< BRepGProp::SurfaceProperties
  double seconds = 0;
};

//! A STEP or IGES file read back with STEPControl_Reader / IGESControl_Reader: its faces'
//! surfaces, evaluable in their own parameters, and the shape. For tests, checks and the
//! benchmark; holds OpenCASCADE objects behind a pointer.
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

  //! Validity, free edges, volume and area of the shape read.
  CadShapeAnalysis analyse() const;

  int roots = 0;     //!< transferred roots
  int fails = 0;     //!< fail messages of the reader's model check
  int warnings = 0;  //!< warning messages of the model check
  double read_seconds = 0;  //!< reading and transferring the file

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  friend struct StepModelAccess;  //!< the readers, in io/step_writer.cpp
};

//! Coordinates are converted from the file's unit into `unit` (OpenCASCADE's reader does so).
//! \throw IOError if the file cannot be read or holds no face, or STEP support was not built.
StepModel read_step_surfaces(const std::filesystem::path& path, LengthUnit unit = LengthUnit::mm);
StepModel read_iges_surfaces(const std::filesystem::path& path, LengthUnit unit = LengthUnit::mm);

}  // namespace msp
