// The flat atlas of a closed or bordered mesh: discrete Ricci flow to a flat metric with one
// cone (genus ≥ 2) or none (torus), cut through the cone, charts and their rigid transition maps,
// verified. Usage: example_flat_atlas MESH
#include <cstdio>
#include <exception>

#include "msp/atlas/flat/flat_atlas.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s MESH\n", argv[0]);
    return 2;
  }
  try {
    const msp::MeshFile file = msp::read_mesh(argv[1]);
    const msp::FlatAtlasResult r = msp::compute_flat_atlas(file.mesh);
    if (!r.ok) {
      std::fprintf(stderr, "%s: no verified atlas: %s\n", argv[1], r.message.c_str());
      return 1;
    }
    std::printf("%s: %zu charts, %zu transitions (%s)\n", argv[1], r.atlas.charts.size(), r.atlas.transitions.size(),
                r.verification.transition_group.c_str());
    std::printf("max transition residual %.3g, cocycle %.3g, orthogonality %.3g\n",
                r.verification.max_transition_residual, r.verification.max_cocycle_residual,
                r.verification.max_orthogonality_residual);
    // A transition map from chart a to chart b near face f, as a homogeneous 3x3 matrix.
    const msp::AtlasTransition& t = r.atlas.transitions.front();
    const Eigen::Matrix3d m = r.atlas.transition(t.chart_a, t.chart_b, t.faces.front());
    std::printf("chart %d -> %d: [%.6f %.6f %.6f; %.6f %.6f %.6f]\n", t.chart_a, t.chart_b, m(0, 0), m(0, 1), m(0, 2),
                m(1, 0), m(1, 1), m(1, 2));
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
