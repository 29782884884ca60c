#include "msp/atlas/topology/canonical_generators.h"

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <map>

namespace msp {

namespace {

GroupWord slice(const GroupWord& w, std::size_t from, std::size_t to) {
  return GroupWord(w.begin() + static_cast<std::ptrdiff_t>(from), w.begin() + static_cast<std::ptrdiff_t>(to));
}

GroupWord join(std::initializer_list<GroupWord> parts) {
  GroupWord out;
  for (const GroupWord& p : parts) out.insert(out.end(), p.begin(), p.end());
  return reduce_word(out);
}

GroupWord commutator(const GroupWord& x, const GroupWord& y) {
  return join({x, y, inverse_word(x), inverse_word(y)});
}

GroupWord conjugate(const GroupWord& x, const GroupWord& by) {  // by⁻¹ x by
  return join({inverse_word(by), x, by});
}

}  // namespace

GroupWord reduce_word(const GroupWord& w) {
  GroupWord out;
  for (int x : w) {
    if (!out.empty() && out.back() == -x)
      out.pop_back();
    else
      out.push_back(x);
  }
  return out;
}

GroupWord cyclically_reduce_word(const GroupWord& w) {
  GroupWord r = reduce_word(w);
  std::size_t lo = 0, hi = r.size();
  while (hi - lo >= 2 && r[lo] == -r[hi - 1]) {
    ++lo;
    --hi;
  }
  return GroupWord(r.begin() + static_cast<std::ptrdiff_t>(lo), r.begin() + static_cast<std::ptrdiff_t>(hi));
}

GroupWord inverse_word(const GroupWord& w) {
  GroupWord out(w.rbegin(), w.rend());
  for (int& x : out) x = -x;
  return out;
}

GroupWord concatenate(const GroupWord& a, const GroupWord& b) { return join({a, b}); }

CanonicalGenerators canonical_generators(const GroupWord& boundary_word, const std::vector<int>& boundary_letters) {
  CanonicalGenerators g;
  auto is_boundary = [&](int x) {
    return std::find(boundary_letters.begin(), boundary_letters.end(), std::abs(x)) != boundary_letters.end();
  };
  std::map<int, int> count;
  for (int x : boundary_word) {
    if (x == 0) {
      g.message = "letter 0 in the boundary word";
      return g;
    }
    ++count[x];
  }
  for (const auto& [x, n] : count) {
    if (is_boundary(x)) {
      if (n != 1 || count.count(-x) != 0) {
        g.message = "boundary letter " + std::to_string(std::abs(x)) + " does not occur exactly once";
        return g;
      }
    } else if (n != 1 || count.count(-x) == 0) {
      g.message = "letter " + std::to_string(x) + " does not occur exactly once with each sign";
      return g;
    }
  }
  GroupWord rest = boundary_word, u;
  while (!rest.empty()) {
    const std::size_t n = rest.size();
    // A linked pair: s at position p, s⁻¹ at q > p, t strictly between with t⁻¹ after q.
    bool found = false;
    std::size_t p = 0, q = 0, i = 0, j = 0;
    for (p = 0; p < n && !found; ++p) {
      q = static_cast<std::size_t>(std::find(rest.begin(), rest.end(), -rest[p]) - rest.begin());
      if (q < p) continue;
      if (q == n) continue;  // a boundary letter: no partner
      for (i = p + 1; i < q && !found; ++i) {
        j = static_cast<std::size_t>(std::find(rest.begin(), rest.end(), -rest[i]) - rest.begin());
        if (j > q && j < n) found = true;
      }
      if (found) --i;
    }
    if (!found) {
      // Left: boundary letters and non-crossing pairs. Nested pairs reduce away in the free
      // group, so rest = Π S_j x_j S_j⁻¹ with S_j the reduced product of the paired letters
      // before x_j; anything else (pairs but no boundary letter) is a schema with more vertices.
      if (boundary_letters.empty() || std::none_of(rest.begin(), rest.end(), is_boundary)) {
        g.message = "no linked pair of letters left: not a one-vertex schema";
        return g;
      }
      GroupWord before;
      for (int x : rest) {
        if (is_boundary(x))
          g.c.push_back(join({before, {x}, inverse_word(before)}));
        else
          before = join({before, {x}});
      }
      if (!before.empty()) {
        g.message = "the pairs left between the boundary letters do not nest";
        return g;
      }
      break;
    }
    --p;
    // Rotate so that s comes first: rest = A · rotated · A⁻¹ with A = rest[0, p).
    const GroupWord A = slice(rest, 0, p);
    GroupWord r = slice(rest, p, n);
    r.insert(r.end(), A.begin(), A.end());
    const std::size_t ti = i - p, sq = q - p, tj = j - p;  // positions in r
    const int s = r[0], t = r[ti];
    const GroupWord X = slice(r, 1, ti), Y = slice(r, ti + 1, sq), Z = slice(r, sq + 1, tj), T = slice(r, tj + 1, n);
    const GroupWord c = join({X, {t}, Y}), d = join({inverse_word(Y), inverse_word(Z), {s}}), h = join({Z, Y});
    const GroupWord w = join({A, h});
    for (std::size_t k = 0; k < g.a.size(); ++k) {
      g.a[k] = conjugate(g.a[k], w);
      g.b[k] = conjugate(g.b[k], w);
    }
    g.a.push_back(d);
    g.b.push_back(c);
    u = join({u, w});
    rest = join({X, T, Z, Y});
  }
  g.conjugator = u;
  // Check: u · Π [a_i, b_i] · u⁻¹ reduces to the boundary word.
  GroupWord product = u;
  for (std::size_t k = 0; k < g.a.size(); ++k) product = join({product, commutator(g.a[k], g.b[k])});
  for (const GroupWord& c : g.c) product = join({product, c});
  product = join({product, inverse_word(u)});
  g.ok = product == reduce_word(boundary_word);
  if (!g.ok) g.message = "free reduction does not reproduce the boundary word";
  return g;
}

}  // namespace msp
