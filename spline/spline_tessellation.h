#pragma once
//! Uniform tessellation of a spline (spline/spline_space.h: Powell–Sabin, DMS, Loop), with the hole fill of
//! spline/hole_fill.h when one is given, into one triangle mesh with exact normals (the
//! surface written to glTF and compared with the scan).
//!
//! Every domain face is split on the barycentric grid i + j + k = K into K² triangles (corner
//! order of the face, so the output keeps the domain's orientation). Grid points are shared:
//! one output vertex per domain vertex, K − 1 per domain edge keyed by (edge id, index along the
//! edge's canonical halfedge IntrinsicTriangulation::edge_halfedge), which stays correct for
//! loops and multi-edges of an intrinsic triangulation; interior points belong to one face.
//! Each hole patch is the triangle (a, b, P*) on the same grid, (i, j, k) ↦ t = j/(K − k),
//! r = k/K: its seam row reuses the spline's edge vertices, the rays r ↦ S(0, r) are shared
//! with the neighbouring patch, the apex is one vertex. Shared indices make the result
//! watertight when the spline surface is closed (with its hole filled); it is C⁰ to rounding
//! in position (max_shared_gap measures it).
//!
//! Normals are exact: the spline's normal at spline vertices, ∂S/∂t × ∂S/∂r at hole vertices,
//! N at the apex; on a shared ray (where the patches are only C⁰) the normalised mean of the two
//! patches' normals. UVs are corner data in the central chart (chart 0, which holds every domain
//! face): the spline's chart coordinates, and for hole corners the patch's continuation
//! uv(seam) + r·D(t) (the apex corner of a patch uses t = 1/2). Corners of one vertex have the
//! same uv unless the vertex lies on a cut edge (the central chart is the cut-open fundamental
//! domain). Not guaranteed: that the triangles do not intersect each other.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "msp/core/triangle_mesh.h"
#include "msp/spline/hole_fill.h"
#include "msp/spline/powell_sabin.h"

namespace msp {

struct SplineTessellationOptions {
  int subdivisions = 8;  //!< K ≥ 1: every domain face and hole patch becomes K² triangles
  bool is_valid(std::string* why = nullptr) const;
};

//! Where an output vertex was evaluated (shared vertices: the first face / the ray's own patch).
struct TessellationVertexSource {
  int face = -1;  //!< domain face of a spline vertex (−1 for a hole vertex)
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();
  int patch = -1;  //!< hole patch of a hole vertex (−1 for a spline vertex)
  double t = 0, r = 0;
};

struct SplineTessellation {
  TriangleMesh mesh;                                      //!< positions and triangles
  std::vector<Vec3> normals;                              //!< per vertex, unit (zero where undefined)
  std::vector<TessellationVertexSource> source;           //!< per vertex
  std::vector<std::array<Eigen::Vector2d, 3>> corner_uv;  //!< per triangle corner, chart 0
  std::vector<int> triangle_face;                         //!< per triangle: its domain face, −1 for hole triangles
  std::vector<int> triangle_patch;                        //!< per triangle: its hole patch, −1 for spline triangles
  int subdivisions = 0;                                   //!< K used
  int spline_triangles = 0, hole_triangles = 0;
  int spline_vertices = 0, hole_vertices = 0;

  // ---- checks of the output ----
  int boundary_edges = 0;        //!< output edges with one triangle
  int non_manifold_edges = 0;    //!< output edges with more than two triangles
  int misoriented_edges = 0;     //!< edges whose two triangles traverse them the same way
  int degenerate_triangles = 0;  //!< triangles repeating a vertex index
  int zero_normals = 0;          //!< vertices where the normal vanishes
  //! every output edge has exactly two triangles (closed input, or its hole filled)
  bool watertight = false;
  //! max distance between a shared vertex and the same point evaluated from another face or
  //! patch, relative to the bounding-box diagonal of the control points (C⁰ of the output)
  double max_shared_gap = 0;
  double seconds = 0;
};

//! \param hole the fill of the space's hole (build_hole_fill with the same control points), or
//!        nullptr for the spline alone (then a surface with a hole has boundary edges there).
//! \throw InvalidInput if options are invalid, control has the wrong size, or a domain face is
//!        not in chart 0.
SplineTessellation tessellate_spline(const PowellSabinSpace& space, const std::vector<Vec3>& control,
                                     const HoleFill* hole = nullptr, const SplineTessellationOptions& options = {});

//! Any scheme (spline/spline_space.h). UVs come from chart 0 of uv_atlas when given (the atlas
//! schemes), else from each face's uv_corners (per-face frames: the Loop baseline has no atlas).
//! \throw InvalidInput as above, or if a hole is given without its atlas.
SplineTessellation tessellate_spline(const SplineSpace& space, const std::vector<Vec3>& control, const HoleFill* hole,
                                     const ChartAtlas* uv_atlas, const SplineTessellationOptions& options = {});

}  // namespace msp
