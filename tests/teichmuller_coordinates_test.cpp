// Tests of atlas/hyperbolic/teichmuller_coordinates: the documented word set (6g − 5 words, 7 for genus 2),
// lengths equal to the Fricke traces a surface was built from (two one-holed tori glued along
// their boundary), invariance under conjugation, dependence on the marking (a1 → a1 b1 moves
// the "a1" coordinate to the old "a1 b1" one), the Euclidean distance, and invalid input.
#include "msp/atlas/hyperbolic/teichmuller_coordinates.h"

#include <gtest/gtest.h>

#include <algorithm>

#include <Eigen/Dense>

#include <cmath>
#include <random>

#include "msp/atlas/hyperbolic/length_spectrum.h"
#include "msp/core/errors.h"
#include "tests/glued_tori.h"

namespace msp {
namespace {

using test::Glued;
using test::glued_tori;
using test::inv;
using test::Mat2;


double len(double t) { return 2 * std::acosh(t / 2); }

TEST(TeichmullerCoordinates, WordCountIsTheSixGMinusFiveOfThePaper) {
  EXPECT_EQ(teichmuller_coordinate_words(2).size(), 7u);   // Table 1: seven coordinates
  EXPECT_EQ(teichmuller_coordinate_words(3).size(), 13u);  // §5: 13 for genus 3
  for (int g = 3; g <= 8; ++g) EXPECT_EQ(teichmuller_coordinate_words(g).size(), static_cast<std::size_t>(6 * g - 5));
  for (const LengthCoordinateWord& w : teichmuller_coordinate_words(5)) {
    EXPECT_EQ(reduce_word(w.word), w.word) << w.name;
    EXPECT_EQ(word_to_string(w.word).empty(), false);
  }
  const auto w4 = teichmuller_coordinate_words(4);
  int cuffs = 0;
  for (const auto& w : w4) cuffs += w.role == "cuff";
  EXPECT_EQ(cuffs, 1);  // d2 = [a1,b1][a2,b2]
  EXPECT_THROW(teichmuller_coordinate_words(1), InvalidInput);
}

TEST(TeichmullerCoordinates, LengthsAreTheFrickeTracesTheSurfaceWasBuiltFrom) {
  const double x1 = 3.2, y1 = 3.3, z1 = 3.4, x2 = 3.1, y2 = 3.6;
  const Glued s = glued_tori(x1, y1, z1, x2, y2, 0.3);
  const TeichmullerCoordinates t = teichmuller_coordinates(s.g);
  ASSERT_EQ(t.coordinates.size(), 7u);
  const double expect[6] = {len(x1), len(y1), len(z1), len(x2), len(y2), len(s.z2)};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(t.coordinates[static_cast<std::size_t>(i)].length, expect[i], 1e-12) << i;
  EXPECT_EQ(t.coordinates[6].word.name, "a1 a2");
  // The cuff c = [a1,b1] has the trace of Fricke's identity, in both tori.
  const double kappa = x1 * x1 + y1 * y1 + z1 * z1 - x1 * y1 * z1 - 2;
  EXPECT_NEAR(std::abs(evaluate_word(s.g, {1, 2, -1, -2}).trace()), std::abs(kappa), 1e-11);
  EXPECT_NEAR(std::abs(evaluate_word(s.g, {3, 4, -3, -4}).trace()), std::abs(kappa), 1e-11);
  // The twist changes only the twist coordinate.
  const TeichmullerCoordinates u = teichmuller_coordinates(glued_tori(x1, y1, z1, x2, y2, 0.9).g);
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR(u.coordinates[static_cast<std::size_t>(i)].length, t.coordinates[static_cast<std::size_t>(i)].length, 1e-12);
  EXPECT_GT(std::abs(u.coordinates[6].length - t.coordinates[6].length), 1e-3);
  EXPECT_NEAR(coordinate_distance(t, u), std::abs(u.coordinates[6].length - t.coordinates[6].length), 1e-12);
}

TEST(TeichmullerCoordinates, ConjugationInvariantButMarkingDependent) {
  const Glued s = glued_tori(3.2, 3.3, 3.4, 3.1, 3.6, 0.3);
  const TeichmullerCoordinates t = teichmuller_coordinates(s.g);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  Mat2 h;
  h << 1.3, -0.4, 0.7, 0.55;
  h /= std::sqrt(h.determinant());
  std::vector<Mat2> gh;
  for (const Mat2& m : s.g) gh.push_back(h * m * inv(h));
  const TeichmullerCoordinates th = teichmuller_coordinates(gh);
  EXPECT_LT(coordinate_distance(t, th), 1e-9);
  // a1 → a1 b1: the new "a1" is the old "a1 b1"; the new "a1 b1" is a1 b1², another curve.
  std::vector<Mat2> g2 = s.g;
  g2[0] = s.g[0] * s.g[1];
  const TeichmullerCoordinates t2 = teichmuller_coordinates(g2);
  EXPECT_NEAR(t2.coordinates[0].length, t.coordinates[2].length, 1e-12);
  EXPECT_GT(coordinate_distance(t, t2), 0.1);
}

// Surfaces with boundary: 6g − 6 + 3r words (dim T with free boundary lengths) from n = g + r ≥ 3
// holes, the one-holed torus 4 (one more, as the closed count); each boundary curve is a word.
TEST(TeichmullerCoordinates, BorderedWordCountIsTheDimension) {
  for (const auto& [g, r] : std::vector<std::pair<int, int>>{{2, 1}, {0, 3}, {0, 4}, {3, 2}, {1, 2}, {0, 27}}) {
    const auto w = teichmuller_coordinate_words(g, r);
    EXPECT_EQ(static_cast<int>(w.size()), 6 * g - 6 + 3 * r) << g << ", " << r;
    EXPECT_EQ(std::count_if(w.begin(), w.end(), [](const LengthCoordinateWord& x) { return x.role == "boundary"; }), r);
  }
  EXPECT_EQ(teichmuller_coordinate_words(1, 1).size(), 4u);
  EXPECT_THROW(teichmuller_coordinate_words(0, 2), InvalidInput);  // an annulus: χ = 0
  EXPECT_THROW(teichmuller_coordinate_words(2, 0), InvalidInput);  // closed: the other overload
}

TEST(TeichmullerCoordinates, RejectsInvalidInput) {
  const Glued s = glued_tori(3.2, 3.3, 3.4, 3.1, 3.6, 0.3);
  std::vector<Mat2> bad = s.g;
  bad[3] *= 2;
  EXPECT_THROW(teichmuller_coordinates(bad), InvalidInput);
  EXPECT_THROW(teichmuller_coordinates({s.g[0], s.g[1], s.g[2]}), InvalidInput);
  bad = s.g;
  bad[1](1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(teichmuller_coordinates(bad), InvalidInput);
  TeichmullerCoordinates a, b;
  a.genus = 2;
  b.genus = 3;
  EXPECT_THROW(coordinate_distance(a, b), InvalidInput);
}

}  // namespace
}  // namespace msp
