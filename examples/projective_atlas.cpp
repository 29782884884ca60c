// The real projective atlas of a closed surface of genus ≥ 2: the hyperbolic metric by discrete
// Ricci flow, charts in the Klein model whose transitions are Lorentz matrices acting as
// projective maps, the Fuchsian group and the Teichmüller length coordinates.
// Usage: example_projective_atlas MESH
#include <cstdio>
#include <exception>

#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s MESH\n", argv[0]);
    return 2;
  }
  try {
    const msp::MeshFile file = msp::read_mesh(argv[1]);
    const msp::HyperbolicAtlasResult r = msp::compute_hyperbolic_atlas(file.mesh);
    if (!r.ok) {
      std::fprintf(stderr, "%s: no verified projective atlas: %s\n", argv[1], r.message.c_str());
      return 1;
    }
    std::printf("%s: genus %d, %zu Klein charts, transitions %s\n", argv[1], r.genus, r.atlas.charts.size(),
                r.verification.transition_group.c_str());
    std::printf("max transition residual %.3g, cocycle %.3g\n", r.verification.max_transition_residual,
                r.verification.max_cocycle_residual);
    std::printf("%zu length coordinates:", r.coordinates.coordinates.size());
    for (const msp::LengthCoordinate& c : r.coordinates.coordinates) std::printf(" %.6f", c.length);
    std::printf("\n");
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
