#pragma once
//! SL(2,R) acting on the hyperboloid, for the length spectrum (atlas/hyperbolic/length_spectrum.h):
//! group elements identified by their orbit point γ·i, hashed for the breadth-first searches of
//! the Dirichlet domain (atlas/hyperbolic/dirichlet_domain.h) and of the tiles γD.
//!
//! A point of H² is the symmetric matrix S = [[Z+X, Y], [Y, Z−X]] with det S = Z² − X² − Y² = 1,
//! Z > 0; SL(2,R) acts by S ↦ M S Mᵀ, and i ∈ H² is I, i.e. (0, 0, 1). The Minkowski form is
//! minkowski_dot (atlas/hyperbolic/hyperbolic_geometry.h), cosh d(P, Q) = −⟨P, Q⟩, and the Klein
//! model is (X/Z, Y/Z): geodesics are straight chords there.
#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "msp/atlas/topology/canonical_generators.h"

namespace msp::spectrum {

using Mat2 = Eigen::Matrix2d;
using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

//! x with 10 significant digits, for messages.
std::string num(double x);

//! The orbit point M·i: (X, Y, Z) from M Mᵀ; Z = cosh d(i, M i) = |M|_F² / 2.
Vec3 orbit_point(const Mat2& m);
//! Z − 1 = cosh d − 1 without cancellation: ((a − d)² + (b + c)²) / 2 when det = 1.
double z_minus_one(const Mat2& m);
//! The SO(2,1) matrix of M in the coordinates (X, Y, Z) (S ↦ M S Mᵀ).
Eigen::Matrix3d sl2r_lorentz(const Mat2& m);
//! Unit spacelike normal of the axis of a hyperbolic M: the symmetric part of M J,
//! J = [[0, 1], [−1, 0]], is fixed by S ↦ M S Mᵀ (M J Mᵀ = J); the axis is n^⊥ ∩ H².
//! n(M⁻¹) = −n(M): the sign is the orientation.
Vec3 axis_normal(const Mat2& m);

//! A hash key of the grid cell (x, y).
std::uint64_t cell_key(std::int64_t x, std::int64_t y);

//! Group elements identified by their orbit point γ·i (the action is free: distinct elements
//! have orbit points at least the systole apart). Points are hashed on hyperbolic polar cells
//! of size `cell` (rings of width cell, each cut into arcs of length about cell), and a
//! candidate matches when d(γ1 i, γ2 i) < `match`, computed from γ1⁻¹ γ2 without cancellation.
//! The match distance absorbs rounding and an inexact relation (words equal in the group give
//! slightly different matrices); it must stay below the systole.
class OrbitIndex {
 public:
  OrbitIndex(double cell, double match);
  //! Index of a stored element with the same orbit point as m (q = orbit_point(m)), or −1.
  int find(const Mat2& m, const Vec3& q, const std::vector<Mat2>& mats) const;
  void insert(const Vec3& q, int id);

 private:
  std::int64_t arcs(std::int64_t ring) const;
  static std::int64_t arc(double theta, std::int64_t n);
  double cell_, match_;
  std::unordered_map<std::uint64_t, int> head_;
  std::vector<int> next_;
};

//! Axes (unit normals, up to sign) hashed on a grid; equal when all coordinates agree to tol.
class AxisIndex {
 public:
  explicit AxisIndex(double tol) : tol_(tol) {}
  bool contains(const Vec3& n) const;
  void insert(const Vec3& n);

 private:
  std::int64_t key(double x) const;
  double tol_;
  std::unordered_map<std::uint64_t, std::vector<Vec3>> cells_;
};

//! A step of a breadth-first search: a group element with its word in the canonical letters.
struct Generator {
  Mat2 m;
  GroupWord word;
};

//! The word of search element e from the parent links (each step a generator with its word),
//! freely reduced.
GroupWord path_word(int e, const std::vector<int>& parent, const std::vector<int>& step,
                    const std::vector<Generator>& gens);

}  // namespace msp::spectrum
