#pragma once
//! The options of `msp fit` (also the keyword arguments of the Python module's fit(), with the
//! same defaults), their mapping onto ScanFitOptions, and the fit's JSON report.
#include <nlohmann/json.hpp>

#include <string>

#include "msp/spline/scan_fit.h"
#include "msp/spline/spline_gltf_scene.h"

namespace msp {
class Progress;
namespace cli {

struct FitCliOptions {
  std::string scan, json, output, distance = "tangent", scheme = "powell-sabin", hole_fill = "hermite", solver = "automatic";
  std::string units = "mm";  //!< length unit of the scan's coordinates, recorded in the outputs
  int domain_vertices = 2000, control_points = 0, degree = 3, tessellation = 8, rounds = SplineFitOptions{}.rounds;
  double fairing = SplineFitOptions{}.fairing, colour_max = SplineGltfOptions{}.colour_max;
  bool checkerboard = false, no_control_net = false, no_baseline = false, repair = false, quiet = false;
  bool grid_fairing = false;
};

//! Whether output names a STEP or IGES file (.step, .stp, .igs, .iges); else it must be empty, .glb or .gltf.
//! \throw InvalidInput for another extension; IOError for STEP without OpenCASCADE.
bool check_fit_output(const std::string& output);

//! \throw InvalidInput for --grid-fairing with a scheme other than dms.
ScanFitOptions to_scan_fit_options(const FitCliOptions& o, Progress* progress);

//! The report of `msp fit --json` (scan: the name reported under "scan").
nlohmann::json fit_report_json(const std::string& scan, const FitCliOptions& o, const ScanFitResult& r, double read_seconds);

//! Whether output names an IGES file (.igs, .iges); STEP otherwise (any case).
bool is_iges_output(const std::string& output);

//! The spline and hole patches as B-spline surfaces on one shell (a solid when closed) in a STEP
//! or IGES file (by the extension), in the length unit `units`; the report's "step" / "iges".
//! \throw InvalidInput for the loop baseline or an unknown unit; IOError as write_step / write_iges.
nlohmann::json export_cad_json(const std::string& path, const ScanFitResult& r, const std::string& units);

}  // namespace cli
}  // namespace msp
