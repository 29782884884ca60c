#pragma once
//! Checking a UV layout that msp did not build (BFF, xatlas, Blender, a seamless
//! parametrisation, or msp's own atlas read back from a file): a surface mesh with texture
//! coordinates per face corner is an atlas whose charts are the pieces of the surface cut along
//! its seams, and whose transition maps are the maps between the two copies of each seam.
//!   * Seams: an interior edge whose two faces give one of its end points different UVs (UVs
//!     compare bit-for-bit). Charts: the connected components of the faces across non-seam
//!     edges. A seam is a maximal chain of seam edges between the same two charts whose
//!     consecutive edges share both UV copies of their common vertex (so the two copies of a
//!     torus's cut loop form one seam each, and a cut-graph branch point ends its chains).
//!   * Transition classes, fitted by least squares to a seam's corresponding points p_i → q_i
//!     (the UVs of its vertices on its two sides): translation, rotation by kπ/2 (k = 1, 2, 3)
//!     plus translation (the transitions of seamless quad-layout parametrisations), rigid
//!     motion (atlas/charts/rigid_motion.h), similarity (the complex-linear fit q = a p + b),
//!     affine map (atlas_verification.h's fit_affine_map; determined only by ≥ 3 non-collinear
//!     points — along a straight seam every affine map is a similarity), homography
//!     (homography_fit.h; determined by ≥ 4 points in general position). Each class's residual
//!     is max |F(p_i) − q_i| relative to the layout's bounding-box diagonal; a seam's class is the
//!     first accepted (residual ≤ tolerance), "none" if none is.
//!   * Cocycle around every interior vertex: the transitions met walking once around it,
//!     composed; every face of the fan mapped into the first face's chart by them. The
//!     developed angle is the sum of the mapped corner angles at the vertex: 2π at a regular
//!     point, the cone angle at a cone of a conformal layout (6π at the one cone of a genus-2
//!     flat atlas, Gu et al. 2008, §4). Vertices whose developed angle differs from 2π are the
//!     singular vertices, reported with their angle and cocycle residual; at every other
//!     interior vertex the composition must be the identity: residual max |M p − p| over the
//!     first face's corners, relative to the layout diagonal.
//!   * Flipped triangles (signed UV area ≤ 0); overlapping triangles of one chart (interiors
//!     intersecting by more than tolerance · diagonal, found through a uniform grid per chart,
//!     then the separating-axis test); angle and area distortion of the map surface → UV per face
//!     (singular values σ₁ ≥ σ₂ of its Jacobian: conformal distortion σ₁/σ₂, area ratio σ₁σ₂
//!     normalised by total UV area / total surface area).
//!
//! Not guaranteed: a seam whose points do not determine its true transition (a straight seam:
//! affine maps look like similarities; a one-edge seam: two points, which a translation may fit
//! exactly) gets the most special class that fits its points, and the cocycle around its end
//! vertices then composes that class's map, which shows as a cocycle failure or a false
//! singular vertex when the true map is more general. The counts `points` and the `determined`
//! flags say where this can happen. Overlaps between different charts are not looked for
//! (packed charts may legitimately share UV space in some pipelines).
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "msp/core/triangle_mesh.h"

namespace msp {

//! The transition classes, from the most to the least special.
enum class SeamClass { translation, rotation, rigid, similarity, affine, projective, none };
inline constexpr int seam_class_count = 7;
const char* to_string(SeamClass c);
//! \throw InvalidInput for a name that is not one of to_string's.
SeamClass seam_class_from_string(const std::string& name);

struct UvAtlasCheckOptions {
  double tolerance = 1e-9;  //!< residuals relative to the layout's bounding-box diagonal
  //! Radians: developed angles within this of 2π are regular (and their cocycle is tested
  //! against tolerance, so a smaller cone shows as a cocycle failure). Wide enough for float32
  //! UVs (glTF), where angles carry errors of ~1e-5.
  double angle_tolerance = 1e-3;
  //! ok requires every seam's class at most this one (in the order of SeamClass).
  SeamClass required = SeamClass::affine;
  int max_listed = 100;  //!< most flipped triangles and overlapping pairs listed (all are counted)
  bool is_valid(std::string* why = nullptr) const;
};

struct SeamFit {
  Eigen::Matrix3d matrix = Eigen::Matrix3d::Identity();  //!< side a → side b, homogeneous
  double residual = 0;
  bool determined = true;  //!< the points determine the fit (affine: 3 non-collinear; projective: 4)
};

struct UvSeam {
  int chart_a = -1, chart_b = -1;         //!< charts of its two sides
  std::vector<std::array<int, 2>> edges;  //!< mesh vertex pairs of its edges
  std::vector<std::array<int, 2>> faces;  //!< per edge: (face on side a, face on side b)
  int points = 0;                         //!< distinct corresponding points fitted
  std::array<SeamFit, 6> fits;            //!< per class translation .. projective
  int quarter_turns = 0;                  //!< k of the best rotation by kπ/2 (0..3)
  double orthogonality_residual = 0;      //!< max |AᵀA − I| of the affine fit's linear part
  SeamClass kind = SeamClass::none;       //!< first class with residual ≤ tolerance
};

struct VertexCocycle {
  int vertex = -1;
  double angle = 0;     //!< developed angle (radians)
  double residual = 0;  //!< of the composition around it (relative)
};

struct UvAtlasCheck {
  int charts = 0;
  std::vector<int> face_chart;  //!< per face
  int seam_edges = 0;
  int boundary_edges = 0;  //!< edges in one face (a file that splits its vertices at seams has only these)
  std::vector<UvSeam> seams;
  std::array<int, seam_class_count> class_counts{};     //!< seams per SeamClass
  SeamClass transition_class = SeamClass::translation;  //!< the least special seam class
  //! msp atlas's vocabulary: "translation", "rigid" (rotations, rigid), "affine" (similarity,
  //! affine), "projective"; "none" when a seam fits no class.
  std::string transition_group;
  double max_transition_residual = 0;  //!< over seams: the residual of its class's fit (of the projective fit for none)
  double max_affine_fit_residual = 0;
  double max_orthogonality_residual = 0;  //!< over seams whose affine fit is determined
  int underdetermined_fits = 0;           //!< seams whose affine fit is not determined
  int interior_vertices = 0;
  double max_cocycle_residual = 0;               //!< over interior vertices with developed angle 2π
  std::vector<VertexCocycle> cocycle_failures;   //!< regular by angle, residual > tolerance
  std::vector<VertexCocycle> singular_vertices;  //!< developed angle ≠ 2π
  int flipped_triangles = 0;
  std::vector<int> flipped;  //!< the first max_listed
  int overlapping_pairs = 0;
  std::vector<std::array<int, 2>> overlaps;  //!< the first max_listed face pairs
  double layout_diagonal = 0;
  double max_conformal_distortion = 0, mean_conformal_distortion = 0;  //!< σ₁/σ₂; mean by surface area
  double min_area_ratio = 0, max_area_ratio = 0;
  bool ok = false;
  std::string message;  //!< every failed check when !ok
  double seconds = 0;
};

//! Check the layout as described in the file comment. corner_uv holds 3 entries per triangle
//! (corner k of triangle f at 3 f + k).
//! \throw InvalidInput if corner_uv has the wrong size or a non-finite value, the options are
//!        invalid, or the mesh is not an oriented manifold (an edge in more than two faces or
//!        used twice in the same direction, naming it; a vertex whose faces form several fans).
UvAtlasCheck check_uv_atlas(const TriangleMesh& mesh, const std::vector<Eigen::Vector2d>& corner_uv,
                            const UvAtlasCheckOptions& options = {});

}  // namespace msp
