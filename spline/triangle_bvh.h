#pragma once
//! Axis-aligned bounding-box tree over the triangles of a TriangleMesh, with exact closest-point
//! queries (projecting scan points onto the spline domain, measuring fitting distances).
//!
//! Build: top-down, each node split at the median face centroid along the longest axis of its
//! centroids' box (std::nth_element, O(n log n)), leaves of at most TriangleBvhOptions::leaf_size
//! faces. Query: depth-first with an explicit stack, nearer child first, a subtree pruned when
//! its box is not nearer than the best face found so far; the closest point on each triangle is
//! Ericson's region test (Real-Time Collision Detection, 2005, §5.1.5 "Closest point on triangle
//! to point"). Zero-area triangles (repeated vertex, collinear corners) are answered by the
//! closest point on their three sides, never NaN.
//!
//! Not guaranteed: when several faces are equally near (a query point on an edge or vertex), which
//! of them is returned depends on the traversal order; the distance does not.
#include <Eigen/Core>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "msp/core/triangle_mesh.h"

namespace msp {

//! A non-owning reference to a callable `bool(int face)`: true keeps the face, false skips it.
//! Cheaper than std::function (no allocation, one indirect call). It refers to the callable, so
//! pass a lambda straight to the query (a temporary lives until the query returns); do not keep a
//! FaceFilter made from a temporary. A default-constructed filter keeps every face.
class FaceFilter {
 public:
  FaceFilter() = default;
  template <class F, class = std::enable_if_t<!std::is_same_v<std::decay_t<F>, FaceFilter>>>
  FaceFilter(F&& f)  // NOLINT(google-explicit-constructor): meant to convert from lambdas
      : object_(const_cast<void*>(static_cast<const void*>(&f))), call_([](void* o, int face) {
          return static_cast<bool>((*static_cast<std::remove_reference_t<F>*>(o))(face));
        }) {}
  bool operator()(int face) const { return call_ == nullptr || call_(object_, face); }
  bool keeps_all() const { return call_ == nullptr; }

 private:
  void* object_ = nullptr;
  bool (*call_)(void*, int) = nullptr;
};

//! Result of a closest-point query.
struct ClosestPoint {
  int face = -1;                                              //!< −1: none (empty tree, all filtered, too far)
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();      //!< of the triangle's corners; ≥ 0, sum 1
  Vec3 point = Vec3::Zero();                                  //!< Σ barycentric[k] · corner k
  double distance = std::numeric_limits<double>::infinity();  //!< |query − point|; +inf if none
  bool found() const { return face >= 0; }
};

//! Closest point to q on triangle (a, b, c): Ericson §5.1.5; for a zero-area triangle the closest
//! point on its sides, for a thin one (see triangle_bvh.cpp) the nearer of the two. face is 0.
ClosestPoint closest_point_on_triangle(const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c);

struct TriangleBvhOptions {
  int leaf_size = 4;  //!< most faces per leaf (≥ 1)
  bool is_valid(std::string* why = nullptr) const;
};

struct TriangleBvhStats {
  int nodes = 0, leaves = 0, depth = 0;
  int degenerate_faces = 0;  //!< zero-area faces: answered by the closest point on their sides
  int thin_faces = 0;        //!< near-zero area: the nearer of the region test and the sides
  double build_seconds = 0;
};

class TriangleBvh {
 public:
  //! Copies the triangles' corners (the mesh need not outlive the tree).
  //! \throw InvalidInput if a face has an index out of range or a corner with a non-finite
  //!        coordinate (naming the face), or the options are invalid.
  explicit TriangleBvh(const TriangleMesh& mesh, const TriangleBvhOptions& options = {});

  //! The nearest point on any face that `filter` keeps; none only if the filter keeps no face
  //! (or the mesh has no face).
  ClosestPoint closest_point(const Vec3& q, FaceFilter filter = {}) const {
    return closest_point_within(q, std::numeric_limits<double>::infinity(), filter);
  }
  //! The same, restricted to faces at distance ≤ max_distance: none when there is no such face
  //! (and for a non-finite q or a negative or NaN max_distance).
  ClosestPoint closest_point_within(const Vec3& q, double max_distance, FaceFilter filter = {}) const;

  std::size_t n_faces() const { return face_.size(); }
  const TriangleBvhStats& stats() const { return stats_; }

 private:
  struct Node {
    double lo[3], hi[3];
    int first;  //!< leaf: first slot in face_; inner: index of the left child (right = first + 1)
    int count;  //!< leaf: number of faces (≥ 1); inner: 0
  };
  static constexpr int max_depth = 62;
  void build(int node, int begin, int end, int depth, const std::vector<Vec3>& centroid);

  std::vector<Node> nodes_;
  std::vector<int> face_;     //!< per slot (leaf order): the mesh face
  std::vector<Vec3> corner_;  //!< per slot: 3 corners
  std::vector<char> kind_;    //!< per slot: 0 ordinary, 1 thin, 2 zero area
  TriangleBvhOptions options_;
  TriangleBvhStats stats_;
};

}  // namespace msp
