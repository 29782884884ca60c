// Tests of atlas/topology/canonical_generators: the handle normalisation reproduces the boundary word by
// free reduction (u · Π[a_i, b_i] · u⁻¹ = W), finds g handles, rejects words that are not
// one-vertex schemata, and on real cut graphs (genus 3 and 4, non-canonical words) the deck
// matrices of the canonical generators satisfy [A1,B1]⋯[Ag,Bg] = I.
#include "msp/atlas/topology/canonical_generators.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include "msp/atlas/flat/flat_atlas.h"
#include "msp/io/read_mesh.h"
#include "tests/test_support.h"

namespace msp {
namespace {

//! The letters of w once freely and cyclically reduced (a conjugate's core).
GroupWord cyclically_reduced_letters(GroupWord w) {
  w = reduce_word(w);
  while (w.size() >= 2 && w.front() == -w.back()) w = GroupWord(w.begin() + 1, w.end() - 1);
  return w;
}

void expect_normalises(const GroupWord& w) {
  const CanonicalGenerators g = canonical_generators(w);
  ASSERT_TRUE(g.ok) << g.message;
  EXPECT_EQ(g.a.size() * 4, w.size());
  EXPECT_EQ(g.b.size(), g.a.size());
}

TEST(CanonicalGenerators, WordsFromRealCutGraphs) {
  expect_normalises({1, -2, -1, 2});                                         // torus.obj
  expect_normalises({4, -1, -4, 1, 3, -2, -3, 2});                           // eight.off
  expect_normalises({5, -6, 4, -5, -2, -4, 3, 2, -3, -1, 6, 1});             // 3holes.off
  expect_normalises({1, -3, 2, -8, -2, -7, -6, 3, 6, 4, -5, -4, -1, 5, 7, 8});  // fertility.off
}

//! Random one-vertex schemata: the canonical word of genus g under random relabelling,
//! inversion of letters and "handle slides" (Nielsen moves x ↦ x·y realised on the word), then
//! rotated. Every such word is a one-vertex schema of genus g.
TEST(CanonicalGenerators, RandomRelabelledCanonicalWords) {
  std::mt19937 rng(3);
  for (int g = 1; g <= 6; ++g)
    for (int trial = 0; trial < 20; ++trial) {
      GroupWord w;
      std::vector<int> label(static_cast<std::size_t>(2 * g));
      for (int k = 0; k < 2 * g; ++k) label[static_cast<std::size_t>(k)] = k + 1;
      std::shuffle(label.begin(), label.end(), rng);
      for (int k = 0; k < 2 * g; ++k)
        if (rng() % 2) label[static_cast<std::size_t>(k)] = -label[static_cast<std::size_t>(k)];
      for (int i = 0; i < g; ++i) {
        const int a = label[static_cast<std::size_t>(2 * i)], b = label[static_cast<std::size_t>(2 * i + 1)];
        w.insert(w.end(), {a, b, -a, -b});
      }
      std::rotate(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(rng() % w.size()), w.end());
      expect_normalises(w);
    }
}

// Surfaces with boundary: the boundary loops' letters occur once. Handles are split off as in
// the closed case and what is left are the boundary letters, conjugated by the pairs nested
// around them; u · Π [a_i, b_i] · Π c_j · u⁻¹ = W by free reduction (checked inside: ok).
TEST(CanonicalGenerators, BoundaryLettersBecomeConjugatedBoundaryWords) {
  const CanonicalGenerators hole = canonical_generators({-1, -3, 4, -2, -4, 2, 5, 1, 3}, {5});  // eight.hole.off
  ASSERT_TRUE(hole.ok) << hole.message;
  EXPECT_EQ(hole.a.size(), 2u);
  ASSERT_EQ(hole.c.size(), 1u);
  EXPECT_EQ(cyclically_reduced_letters(hole.c[0]), GroupWord{5});
  const CanonicalGenerators nested = canonical_generators({4, 3, -4, 1, 2, -1, -2, 5}, {3, 5});
  ASSERT_TRUE(nested.ok) << nested.message;
  EXPECT_EQ(nested.a.size(), 1u);
  ASSERT_EQ(nested.c.size(), 2u);
  // conjugates of loops 3 and 5, in the order the normalisation leaves them
  std::vector<GroupWord> cores{cyclically_reduced_letters(nested.c[0]), cyclically_reduced_letters(nested.c[1])};
  std::sort(cores.begin(), cores.end());
  EXPECT_EQ(cores, (std::vector<GroupWord>{{3}, {5}}));
  const CanonicalGenerators planar = canonical_generators({1, 3, 5, 2, 4}, {1, 2, 3, 4, 5});  // plane_holes-like
  ASSERT_TRUE(planar.ok) << planar.message;
  EXPECT_TRUE(planar.a.empty());
  EXPECT_EQ(planar.c.size(), 5u);
  EXPECT_FALSE(canonical_generators({1, 2, -1, -2, 3, 3}, {3}).ok);  // a boundary letter twice
  EXPECT_FALSE(canonical_generators({1, 2, -1, -2, 3}).ok);           // 3 not declared a boundary letter
}

TEST(CanonicalGenerators, RejectsWordsThatAreNotOneVertexSchemata) {
  EXPECT_FALSE(canonical_generators({1, 2, -1}).ok);          // 2 unpaired
  EXPECT_FALSE(canonical_generators({1, 1, -1, -1}).ok);      // twice the same sign
  EXPECT_FALSE(canonical_generators({1, -1, 2, -2}).ok);      // a sphere schema: no linked pair
  EXPECT_TRUE(canonical_generators({}).ok);                   // the sphere with no letters: genus 0
}

TEST(CanonicalGenerators, FreeReductionAndInverse) {
  EXPECT_EQ(reduce_word({1, 2, -2, -1, 3}), GroupWord({3}));
  EXPECT_EQ(inverse_word({1, -2, 3}), GroupWord({-3, 2, -1}));
  EXPECT_EQ(concatenate({1, 2}, {-2, 4}), GroupWord({1, 4}));
}

void expect_canonical_relation(const std::string& file) {
  const FlatAtlasResult r = compute_flat_atlas(read_mesh(file).mesh);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_TRUE(r.canonical.ok) << r.canonical.message;
  EXPECT_EQ(static_cast<int>(r.canonical_a.size()), r.metric.genus);
  EXPECT_LT(r.canonical_relation_residual, 1e-9);
  // The generators are not the identity (each a_i, b_i is a non-trivial deck transformation).
  for (const Eigen::Matrix3d& a : r.canonical_a) EXPECT_GT((a - Eigen::Matrix3d::Identity()).norm(), 1e-3);
}

TEST(CanonicalGenerators, DeckMatricesSatisfyTheCanonicalRelation) {
  expect_canonical_relation(test::data_path("eight.off"));
}

TEST(CanonicalGeneratorsCorpus, DeckMatricesSatisfyTheCanonicalRelationOnGenusThree) {
  expect_canonical_relation(test::corpus_mesh("3holes.off").string());
}

}  // namespace
}  // namespace msp
