// The README's library example: the flat atlas of a torus of revolution, from msp's atlas
// component alone (no file formats, no splines). Built on its own against an installed msp by
// scripts/test.sh, with the packages the other components need hidden from CMake.
#include <cmath>
#include <cstdio>

#include <msp/atlas/flat/flat_atlas.h>

int main() {
  // A torus of revolution (R = 3, r = 1) sampled on a 64 × 32 grid.
  const int n = 64, m = 32;
  const double pi = std::acos(-1.0);
  msp::TriangleMesh torus;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      const double a = 2 * pi * i / n, b = 2 * pi * j / m;
      torus.points.emplace_back((3 + std::cos(b)) * std::cos(a), (3 + std::cos(b)) * std::sin(a), std::sin(b));
    }
  auto v = [&](int i, int j) { return (i % n) * m + (j % m); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      torus.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
      torus.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
    }

  // Flat metric by Ricci flow, cut graph, layout, deck transformations, charts, verification.
  const msp::FlatAtlasResult r = msp::compute_flat_atlas(torus);
  if (!r.ok) {
    std::printf("atlas not verified: %s\n", r.message.c_str());
    return 1;
  }
  std::printf("%zu charts, %zu transitions, largest transition residual %.1e\n", r.atlas.charts.size(),
              r.atlas.transitions.size(), r.verification.max_transition_residual);
}
