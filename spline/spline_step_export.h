#pragma once
//! A fitted spline (and its hole patches) as tensor-product Bézier patches for STEP export
//! (io/step_writer.h): exact for Powell–Sabin, an interpolation with its
//! measured error for DMS.
//!
//! Spline (merge_patches, the default): each domain face gives three B-spline patches of degree
//! (2, 2), one per triangle (Z, V_i, V_{i+1}) of its incenter Z and edge i: the map
//! (u, v) ↦ (1 − u) Z + u ((1 − v) V_i + v V_{i+1}) is bilinear, so each of the two quadratic
//! mini-triangles (Z, V_i, R_i), (Z, R_i, V_{i+1}) of the Powell–Sabin 6-split (Powell & Sabin
//! 1977; R_i = (1 − s) V_i + s V_{i+1}, s = split_parameter) becomes a (2, 2) Bézier patch in
//! (u, v) (the exact conversion of spline/bezier_conversion.h with Z as P0), and the segment
//! R_i Z is the line v = s: the pair is one B-spline with the inner v-knot s (multiplicity 2,
//! then reduced where the spline is C¹ across it: io/step_writer.h reduce_knots). u = 0 is the
//! collapsed corner Z. Not possible exactly: one patch per face or per pair of faces — the six
//! split lines meet at Z inside the face, and a tensor patch over a triangle has its isolines
//! through one corner only, so no polynomial map makes all six pieces rectangles of one
//! parameter domain (3 faces per domain face is the least for an exact tensor export).
//! Without merge_patches: six (2, 2) Bézier patches, one per mini-triangle, patch (u, v) the
//! point with barycentrics (1−u, u(1−v), uv) in its vertex order (P0 = V_i or R_i, see
//! locate_in_split), so u = 0 is the collapsed corner P0.
//!
//! Hole: each hole patch S(t, r) (spline/hole_fill.h) gives one B-spline patch (u, v) = S(u, v)
//! with the inner u-knot t_R (merge_patches; without: one Bézier patch per t-piece [0, t_R],
//! [t_R, 1], patch (u, v) = S(t0 + u (t1 − t0), v)). With HoleDirection::chart_linear the piece
//! is a polynomial of degree (2 in t, 3 in r): c and m are quadratic, d = J D with J and D
//! affine, and the Hermite basis is cubic; the degree (2, 3) patch interpolating S at the
//! 3 × 4 uniform nodes is then S itself (hole_max_error measures it at rounding level). The
//! other modes normalise the spline normal (not polynomial): their pieces are interpolated at
//! degree (approximate_degree_t, 3) and marked approximate, with the measured error.
//! Not guaranteed: that the approximate patches join the spline exactly (their seam is
//! interpolated, so gaps of hole_max_error size can remain).
#include <string>
#include <vector>

#include "msp/io/step_writer.h"
#include "msp/spline/hole_fill.h"
#include "msp/spline/powell_sabin.h"

namespace msp {

struct SplineStepOptions {
  //! t-degree of hole patches whose direction mode is not polynomial (not chart_linear).
  int approximate_degree_t = 6;
  //! Per patch, error_samples² points (an offset grid) compare the hole patch with HoleFill.
  int error_samples = 7;
  //! Degree of the triangular Bézier patch that interpolates each domain face of a scheme whose
  //! pieces are not polynomial on the faces (DMS: polynomial on the cells of its knot lines).
  int approximate_degree_face = 6;
  //! Each such face is first split uniformly into k² sub-triangles (k = approximate_subdivision),
  //! one patch each. A larger k hardly helps and multiplies the faces: the fitted DMS
  //! surface bends within the knot clouds' radius around each vertex, a scale neither resolves.
  int approximate_subdivision = 1;
  //! Powell–Sabin: three B-spline patches per domain face and one per hole patch (see above),
  //! half the faces of one patch per mini-triangle and t-piece.
  bool merge_patches = true;
  bool is_valid(std::string* why = nullptr) const;
};

//! Where a patch came from: a mini-triangle of a domain face, or a t-piece of a hole patch.
struct SplineStepSource {
  bool hole = false;
  int face = -1, mini = -1;         //!< spline patches (mini = −1: merged, see corner)
  int corner = -1;                  //!< merged spline patch of triangle (Z, V_corner, V_corner+1)
  int hole_patch = -1, piece = -1;  //!< hole patches: piece 0 = [0, t_R], 1 = [t_R, 1], −1 both
  double t0 = 0, t1 = 1;            //!< the piece's t-range
};

struct SplineStepPatches {
  std::vector<StepPatch> patches;
  std::vector<SplineStepSource> source;  //!< one per patch
  int spline_patches = 0, hole_patches = 0;
  //! Powell–Sabin: every piece converted exactly. Otherwise (DMS) each of the k² sub-triangles of a
  //! face is interpolated at the (d+1)(d+2)/2 uniform nodes of degree d = approximate_degree_face —
  //! adjacent patches share their edge nodes, so they still meet exactly — and spline_max_error
  //! measures it.
  bool spline_exact = true;
  double spline_max_error = 0;  //!< max |patch − spline| / diagonal over an offset grid per face
  bool hole_exact = true;  //!< chart_linear (or no hole): the hole patches are exact
  //! max |patch − HoleFill::evaluate| / diagonal over the sample points (0 without a hole).
  double hole_max_error = 0;
  double diagonal = 0;  //!< of the control points' bounding box
  double seconds = 0;
};

//! \throw InvalidInput if control has the wrong size or the options are invalid.
SplineStepPatches spline_step_patches(const PowellSabinSpace& space, const std::vector<Vec3>& control,
                                      const HoleFill& hole_fill, const SplineStepOptions& options = {});

//! Any other scheme (DMS): the approximate face patches described at spline_exact; a hole fill
//! built on such a spline evaluates its seam (HoleFill::seam_space), so each hole patch becomes
//! k pieces in t of degree (approximate_degree_face, 3), interpolated at the face patches' edge nodes
//! (so it shares their edge curve exactly) and marked approximate.
SplineStepPatches spline_step_patches(const SplineSpace& space, const std::vector<Vec3>& control,
                                      const HoleFill& hole_fill, const SplineStepOptions& options = {});

//! The face barycentrics of the three vertices of mini-triangle `mini` of a face (vertex order
//! of locate_in_split: (V_i, R_i, Z) for mini 2i, (R_i, V_{i+1}, Z) for 2i+1).
std::array<Eigen::Vector3d, 3> mini_triangle_barycentrics(const PowellSabinSpace& space, int face, int mini);

//! The face barycentrics of point (u, v) of the merged patch of `corner` (see above).
Eigen::Vector3d merged_patch_barycentric(const PowellSabinSpace& space, int face, int corner, double u, double v);

}  // namespace msp
