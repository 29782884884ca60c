// Fit a Powell–Sabin spline surface to a scan over its flat atlas (the main job of `msp fit`):
// decimate the scan to a spline domain, compute the domain's atlas, project the scan points into
// the charts, fit by least squares with fairing, fill the singular hole, and measure the errors.
// Usage: example_fit_scan SCAN [DOMAIN_VERTICES]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>

#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"
#include "msp/spline/scan_fit.h"

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s SCAN [DOMAIN_VERTICES]\n", argv[0]);
    return 2;
  }
  try {
    const msp::MeshFile file = msp::read_mesh(argv[1]);
    msp::ScanFitOptions options;  // Powell–Sabin, 2000 domain vertices, the scan's own atlas
    if (argc == 3) options.domain_vertices = std::atoi(argv[2]);
    options.baseline = false;     // skip the piecewise-linear comparison
    std::string why;
    if (!options.is_valid(&why)) {
      std::fprintf(stderr, "invalid options: %s\n", why.c_str());
      return 2;
    }
    const msp::ScanFitResult r = msp::fit_scan(file.mesh, options);
    if (!r.ok) {
      std::fprintf(stderr, "%s: fit failed: %s\n", argv[1], r.message.c_str());
      return 1;
    }
    std::printf("%s: %s spline over %d domain faces, %d scan points\n", argv[1], r.scheme.c_str(), r.domain_faces,
                r.scan_points);
    std::printf("rms error %.3g, max error %.3g (relative to the bounding-box diagonal)\n", r.rms_error,
                r.max_error);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
