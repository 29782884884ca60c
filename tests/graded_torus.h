#pragma once
//! A generated mesh with tiny well-shaped triangles (validate_test, inspect_command_test).
#include "tests/test_support.h"

#include <algorithm>
#include <map>
#include <vector>

namespace msp::test {

//! make_torus(n, m) with the fan of vertex 0 refined `levels` times toward vertex 0: each level
//! adds the midpoints of the fan's spokes (c + (w - c) / 2), keeps the fan's triangles halved
//! (c, p', q') and splits each ring between (p', p, q, q') along p'q. Every triangle is a scaled
//! copy of one of a few shapes, so the innermost ones, 2^-levels of the original size, are tiny
//! but as well shaped as the rest — like the tiny triangles marching cubes makes where the
//! surface passes near a grid vertex. Every point lies on the original faces; genus 1.
inline TriangleMesh make_graded_torus(int n, int m, int levels) {
  TriangleMesh mesh = make_torus(n, m);
  const int c = 0;
  std::vector<std::size_t> fan;
  for (std::size_t f = 0; f < mesh.n_faces(); ++f)
    if (std::find(mesh.triangles[f].begin(), mesh.triangles[f].end(), c) != mesh.triangles[f].end()) fan.push_back(f);
  for (int level = 0; level < levels; ++level) {
    std::map<int, int> mid;  // ring vertex -> midpoint of its spoke
    auto midpoint = [&](int w) {
      auto [it, inserted] = mid.try_emplace(w, static_cast<int>(mesh.points.size()));
      if (inserted) mesh.points.push_back(mesh.points[c] + 0.5 * (mesh.points[static_cast<std::size_t>(w)] - mesh.points[c]));
      return it->second;
    };
    for (std::size_t f : fan) {
      Triangle t = mesh.triangles[f];
      std::rotate(t.begin(), std::find(t.begin(), t.end(), c), t.end());  // (c, p, q), same orientation
      const int p = t[1], q = t[2], p2 = midpoint(p), q2 = midpoint(q);
      mesh.triangles[f] = {c, p2, q2};
      mesh.triangles.push_back({p2, p, q});
      mesh.triangles.push_back({p2, q, q2});
    }
  }
  return mesh;
}

}  // namespace msp::test
