// Tests of atlas/hyperbolic/loop_holonomy: the cut loops' holonomies developed along the loops. Checked
// against group theory (the cut-disk word is the identity; developing is a homomorphism: a
// loop run after another gives the product of their holonomies), against an independent
// development (the loop pushed to its right side, through other faces), and against the
// Fuchsian group's side pairings (each loop's holonomy is conjugate to a product of pairings
// with the same trace up to their precision).
#include <gtest/gtest.h>

#include <cmath>

#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"
#include "msp/atlas/hyperbolic/loop_holonomy.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

const HyperbolicAtlasResult& eight() {
  static const HyperbolicAtlasResult r = compute_hyperbolic_atlas(read_mesh(test::data_path("eight.off")).mesh);
  return r;
}

long double relative_distance_up_to_sign(const Matrix2ld& a, const Matrix2ld& b) {
  return distance_from_plus_minus_identity(a * (Matrix2ld() << b(1, 1), -b(0, 1), -b(1, 0), b(0, 0)).finished()) /
         std::max(a.cwiseAbs().maxCoeff(), b.cwiseAbs().maxCoeff());
}

TEST(LoopHolonomy, BoundaryWordIsTheIdentityAndBothSidesAgree) {
  const HyperbolicAtlasResult& r = eight();
  ASSERT_TRUE(r.ok) << r.message;
  const GroupWord& w = r.cut.check.boundary_word;
  const LoopHolonomyDevelopment L = develop_loop_holonomies(r.triangulation, r.flow.edge_lengths, r.cut, w);
  const LoopHolonomyDevelopment R =
      develop_loop_holonomies(r.triangulation, r.flow.edge_lengths, r.cut, w, LoopSide::right);
  ASSERT_EQ(L.loop.size(), 4u);
  EXPECT_LT(L.boundary_word_residual, 1e-10L);
  EXPECT_LT(R.boundary_word_residual, 1e-10L);
  for (std::size_t k = 0; k < L.loop.size(); ++k) {
    SCOPED_TRACE(k);
    EXPECT_NEAR(static_cast<double>(L.loop[k].determinant()), 1.0, 1e-13);
    EXPECT_LT(static_cast<double>(relative_distance_up_to_sign(L.loop[k], R.loop[k])), 1e-13);
    EXPECT_GT(L.strip_faces[k], 0);
    // The free homotopy class is the cut loop's: the same trace as the side pairings' holonomy
    // of the loop (Lorentz trace = tr² − 1). That holonomy is a word product of 3×3 Lorentz
    // matrices in double (FuchsianGroup::holonomies), not in the double-double of L: it carries
    // a relative error of a few 1e-6 on eight.off (measured 4.9e-6), so this checks the class,
    // not the digits (docs/method/hyperbolic.md: the holonomies in double-double are the cure).
    const double lorentz_trace = r.group.holonomies.loop[k].trace();
    const double sl2_trace = std::sqrt(lorentz_trace + 1);
    EXPECT_NEAR(std::abs(static_cast<double>(L.loop[k].trace())) / sl2_trace, 1.0, 1e-5);
    // A closed geodesic is no longer than any loop in its class.
    double length = 0;
    for (int s : r.cut.loops[k]) length += r.flow.edge_lengths[static_cast<std::size_t>(r.triangulation.edge(s))];
    EXPECT_LE(2 * std::acosh(std::abs(static_cast<double>(L.loop[k].trace())) / 2), length);
  }
}

TEST(LoopHolonomy, DevelopingIsAHomomorphism) {
  const HyperbolicAtlasResult& r = eight();
  CutGraph two;
  two.loops = {r.cut.loops[0], r.cut.loops[1]};
  CutGraph joined;  // loop 0 run first, then loop 1: one closed path through the base vertex
  joined.loops = {r.cut.loops[0]};
  joined.loops[0].insert(joined.loops[0].end(), r.cut.loops[1].begin(), r.cut.loops[1].end());
  const LoopHolonomyDevelopment a = develop_loop_holonomies(r.triangulation, r.flow.edge_lengths, two, {});
  const LoopHolonomyDevelopment b = develop_loop_holonomies(r.triangulation, r.flow.edge_lengths, joined, {});
  EXPECT_TRUE(std::isinf(a.boundary_word_residual));
  const Matrix2ld product = a.loop[0] * a.loop[1], reversed = a.loop[1] * a.loop[0];
  EXPECT_LT(static_cast<double>(relative_distance_up_to_sign(b.loop[0], product)), 1e-13);
  EXPECT_GT(static_cast<double>(relative_distance_up_to_sign(b.loop[0], reversed)), 1e-3);  // not an anti-homomorphism
  EXPECT_NEAR(static_cast<double>(evaluate_holonomy_word(a.loop, {1, 2, -1}).trace()),
              static_cast<double>(a.loop[1].trace()), 1e-12 * std::abs(static_cast<double>(a.loop[1].trace())));
}

TEST(LoopHolonomy, RejectsBadInput) {
  const HyperbolicAtlasResult& r = eight();
  CutGraph open;
  open.loops = {r.cut.loops[0]};
  open.loops[0].pop_back();
  EXPECT_THROW(develop_loop_holonomies(r.triangulation, r.flow.edge_lengths, open, {}), InvalidInput);
  std::vector<double> lengths = r.flow.edge_lengths;
  lengths.pop_back();
  EXPECT_THROW(develop_loop_holonomies(r.triangulation, lengths, r.cut, {}), InvalidInput);
  const IntrinsicTriangulation hole = IntrinsicTriangulation::from_mesh(read_mesh(test::data_path("eight.hole.off")).mesh);
  EXPECT_THROW(develop_loop_holonomies(hole, hole.edge_lengths(), r.cut, {}), InvalidInput);
}

}  // namespace
}  // namespace msp
