#include "msp/atlas/topology/word_holonomy.h"

#include <algorithm>
#include <cstdlib>
#include <string>

namespace msp {

LoopHolonomies loop_holonomies(const std::vector<int>& w, const std::vector<Eigen::Matrix3d>& pairings,
                               const HolonomyGroup& group) {
  LoopHolonomies out;
  const int n = static_cast<int>(w.size());
  if (n == 0) {
    out.message = "loop_holonomies: the boundary word is empty";
    return out;
  }
  auto position = [&](int letter) {
    return static_cast<int>(std::find(w.begin(), w.end(), letter) - w.begin());
  };
  // n(x)⁻¹ with n(+k) = g_k⁻¹, n(−k) = g_k: g_k for a positive letter, g_k⁻¹ for a negative one.
  auto pairing_inverse = [&](int letter) -> Eigen::Matrix3d {
    const Eigen::Matrix3d& g = pairings.at(static_cast<std::size_t>(std::abs(letter) - 1));
    return letter > 0 ? g : group.inverse(g);
  };
  std::vector<Eigen::Matrix3d> delta(static_cast<std::size_t>(n), Eigen::Matrix3d::Identity());
  std::vector<char> seen(static_cast<std::size_t>(n), 0);
  int i = 0;
  for (int step = 0; step < n; ++step) {
    seen[static_cast<std::size_t>(i)] = 1;
    const int partner = position(-w[static_cast<std::size_t>(i)]);
    if (partner >= n) {
      out.message = "loop_holonomies: letter " + std::to_string(w[static_cast<std::size_t>(i)]) + " has no inverse in the word";
      return out;
    }
    const int next = (partner + 1) % n;
    if (next == 0) break;
    delta[static_cast<std::size_t>(next)] = pairing_inverse(w[static_cast<std::size_t>(i)]) * delta[static_cast<std::size_t>(i)];
    i = next;
  }
  if (std::count(seen.begin(), seen.end(), 1) != n) {
    out.message = "loop_holonomies: the word's corners form more than one vertex class";
    return out;
  }
  auto side = [&](int p) -> Eigen::Matrix3d {
    return group.inverse(delta[static_cast<std::size_t>(p)]) * delta[static_cast<std::size_t>((p + 1) % n)];
  };
  for (std::size_t k = 0; k < pairings.size(); ++k) {
    const int plus = position(static_cast<int>(k) + 1), minus = position(-static_cast<int>(k) - 1);
    if (plus >= n || minus >= n) {
      out.message = "loop_holonomies: loop " + std::to_string(k + 1) + " does not occur with both signs in the word";
      return out;
    }
    const Eigen::Matrix3d m = side(plus);
    out.loop.push_back(m);
    out.loop_inverse.push_back(group.inverse(m));
    out.consistency_residual = std::max(out.consistency_residual, group.identity_residual(m * side(minus)));
  }
  out.ok = true;
  return out;
}

Eigen::Matrix3d evaluate_loop_word(const LoopHolonomies& h, const GroupWord& word) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  for (int x : word) {
    const std::size_t k = static_cast<std::size_t>(std::abs(x) - 1);
    m = m * (x > 0 ? h.loop.at(k) : h.loop_inverse.at(k));
  }
  return m;
}

}  // namespace msp
