// msp.fit and the Fit object: control points, evaluation at (chart, u, v), tessellation, export
// as glTF or STEP (docs/python.md).
#include <pybind11/stl.h>

#include <limits>
#include <memory>

#include "apps/fit_options.h"
#include "msp/core/errors.h"
#include "msp/io/gltf_writer.h"
#include "msp/io/length_unit.h"
#include "msp/spline/scan_fit.h"
#include "msp/spline/spline_evaluation.h"
#include "msp/spline/spline_gltf_scene.h"
#include "msp/spline/spline_tessellation.h"
#include "py_bindings.h"
#include "py_convert.h"

namespace msp::py {

namespace {

//! A fitted spline: the whole ScanFitResult, and the options and name its report needs.
struct Fit {
  std::shared_ptr<const ScanFitResult> result;
  cli::FitCliOptions options;
  std::string name;

  const ScanFitResult& r() const { return *result; }
  const SplineSpace& spline() const {
    if (!r().spline) throw InvalidInput(name + ": no spline was fitted (" + r().message + ")");
    return *r().spline;
  }
};

Fit fit_py(const pyb::object& mesh, const pyb::object& F, const cli::FitCliOptions& o) {
  check_member("scheme", o.scheme, {"powell-sabin", "dms", "loop"});
  check_member("hole_fill", o.hole_fill, {"hermite", "subdivision"});
  check_member("distance", o.distance, {"point", "tangent"});
  check_member("solver", o.solver, {"automatic", "ceres", "split"});
  if (o.degree < 2 || o.degree > 5) throw InvalidInput("degree=" + std::to_string(o.degree) + ": must be in [2, 5]");
  if (o.domain_vertices < 4) throw InvalidInput("domain_vertices must be at least 4");
  if (o.control_points != 0 && o.control_points < 4) throw InvalidInput("control_points must be 0 (unused) or at least 4");
  if (o.tessellation < 1 || o.tessellation > 64) throw InvalidInput("tessellation must be in [1, 64]");
  if (o.rounds < 1 || o.rounds > 100) throw InvalidInput("rounds must be in [1, 100]");
  if (!(o.fairing >= 0)) throw InvalidInput("fairing must be non-negative");
  Fit fit;
  fit.options = o;
  const TriangleMesh scan = surface_argument(mesh, F, o.repair, &fit.name);
  const ScanFitOptions so = cli::to_scan_fit_options(o, nullptr);
  // Built in place, never moved: the spline space points into the result's atlas.
  {
    pyb::gil_scoped_release release;
    fit.result = std::shared_ptr<const ScanFitResult>(new ScanFitResult(fit_scan(scan, so)));
  }
  return fit;
}

pyb::dict evaluate_py(const Fit& fit, int chart, const pyb::object& uv_obj) {
  const SplineSpace& space = fit.spline();
  const auto* ps = fit.r().powell_sabin;
  if (!ps) throw InvalidInput("evaluate at chart coordinates is implemented for the powell-sabin scheme, not " + space.scheme());
  const auto uv = pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>::ensure(uv_obj);
  if (!uv || !((uv.ndim() == 2 && uv.shape(1) == 2) || (uv.ndim() == 1 && uv.shape(0) == 2)))
    throw InvalidInput("uv must have shape (n, 2) or (2,)");
  const pyb::ssize_t n = uv.ndim() == 2 ? uv.shape(0) : 1;
  const ChartLocator locator(*ps, chart);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  pyb::array_t<double> position({n, pyb::ssize_t{3}}), du({n, pyb::ssize_t{3}}), dv({n, pyb::ssize_t{3}}),
      normal({n, pyb::ssize_t{3}});
  pyb::array_t<bool> inside(n);
  auto P = position.mutable_unchecked<2>(), U = du.mutable_unchecked<2>(), V = dv.mutable_unchecked<2>(),
       N = normal.mutable_unchecked<2>();
  const double* in = uv.data();
  for (pyb::ssize_t i = 0; i < n; ++i) {
    const std::optional<SplinePoint> s = evaluate_at(*ps, fit.r().fit.control, locator, {in[2 * i], in[2 * i + 1]});
    inside.mutable_data()[i] = s.has_value();
    for (int c = 0; c < 3; ++c) {
      P(i, c) = s ? s->position[c] : nan;
      U(i, c) = s ? s->du[c] : nan;
      V(i, c) = s ? s->dv[c] : nan;
      N(i, c) = s ? s->normal[c] : nan;
    }
  }
  pyb::dict d;
  const bool single = uv.ndim() == 1;
  d["position"] = single ? position.attr("reshape")(3) : position;
  d["du"] = single ? du.attr("reshape")(3) : du;
  d["dv"] = single ? dv.attr("reshape")(3) : dv;
  d["normal"] = single ? normal.attr("reshape")(3) : normal;
  d["inside"] = single ? pyb::object(pyb::bool_(inside.data()[0])) : pyb::object(inside);
  return d;
}

pyb::tuple tessellate_py(const Fit& fit, const pyb::object& subdivisions) {
  const ScanFitResult& r = fit.r();
  const SplineSpace& space = fit.spline();
  if (subdivisions.is_none()) return pyb::make_tuple(points_array(r.surface.mesh.points), triangles_array(r.surface.mesh.triangles));
  SplineTessellationOptions topt;
  topt.subdivisions = subdivisions.cast<int>();
  if (topt.subdivisions < 1 || topt.subdivisions > 64) throw InvalidInput("subdivisions must be in [1, 64]");
  const SplineTessellation t = [&] {
    pyb::gil_scoped_release release;
    return tessellate_spline(space, r.fit.control, r.hole_filled ? &r.hole_fill : nullptr,
                             r.scheme == "loop" ? nullptr : &r.atlas.atlas, topt);
  }();
  return pyb::make_tuple(points_array(t.mesh.points), triangles_array(t.mesh.triangles));
}

pyb::dict export_py(const Fit& fit, const pyb::object& path_obj, bool checker, double colour_max, bool no_control_net,
                    const std::string& units) {
  std::string path;
  if (!is_path(path_obj, &path)) throw InvalidInput("export: path must be a str or os.PathLike");
  const bool step = cli::check_fit_output(path);
  const double metres = metres_per_unit(parse_length_unit(units));
  fit.spline();
  if (!(colour_max > 0)) throw InvalidInput("colour_max must be positive");
  if (step) {
    const nlohmann::json j = [&] {
      pyb::gil_scoped_release release;
      return cli::export_cad_json(path, fit.r(), units);
    }();
    return json_to_python(j);
  }
  SplineGltfOptions eo;
  eo.checkerboard = checker;
  eo.colour_max = colour_max;
  eo.control_net = !no_control_net;
  {
    pyb::gil_scoped_release release;
    GltfOptions go;
    go.metres_per_unit = metres;
    write_gltf(path, spline_gltf_scene(fit.r(), eo), go);
  }
  pyb::dict d;
  d["file"] = path;
  return d;
}

}  // namespace

void bind_fit(pyb::module_& m) {
  using namespace pybind11::literals;
  const cli::FitCliOptions d;
  pyb::class_<Fit>(m, "Fit", "A manifold spline fitted to a surface by msp.fit().")
      .def_property_readonly("ok", [](const Fit& f) { return f.r().ok; })
      .def_property_readonly("message", [](const Fit& f) { return f.r().message; })
      .def_property_readonly("scheme", [](const Fit& f) { return f.r().scheme; })
      .def_property_readonly("degree", [](const Fit& f) { return f.r().degree; })
      .def_property_readonly("report", [](const Fit& f) { return report_to_python(cli::fit_report_json(f.name, f.options, f.r(), 0.0)); },
                             "The keys of `msp fit --json`.")
      .def_property_readonly("control_points", [](const Fit& f) { f.spline(); return points_array(f.r().fit.control); },
                             "(k×3) control points of the spline.")
      .def_property_readonly("charts", [](const Fit& f) { return charts_list(f.r().atlas.atlas); },
                             "The charts of the domain's atlas (as msp.atlas()['charts']): where (chart, u, v) live.")
      .def_property_readonly("domain", [](const Fit& f) {
            return pyb::make_tuple(points_array(f.r().domain.mesh.points), triangles_array(f.r().domain.mesh.triangles)); },
            "(V, F) of the spline's domain (the decimated surface).")
      .def("evaluate", &evaluate_py, "chart"_a, "uv"_a,
           "The spline at chart coordinates uv ((n, 2) or (2,)) of a chart of the domain's atlas (powell-sabin): "
           "position, du, dv, normal ((n, 3); NaN outside the chart) and inside.")
      .def("tessellate", &tessellate_py, "subdivisions"_a = pyb::none(),
           "(V, F) of the tessellated surface (spline and hole patches): the fit's own (subdivisions=None: its "
           "tessellation option) or K² triangles per domain face.")
      .def("export", &export_py, "path"_a, pyb::kw_only(), "checker"_a = d.checkerboard, "colour_max"_a = d.colour_max,
           "no_control_net"_a = d.no_control_net, "units"_a = d.units,
           "Write glTF (.glb, .gltf: surface, deviation colours, control net), STEP (.step, .stp) or IGES (.igs, "
           ".iges): B-spline faces of one shell, a solid when closed; units (mm, cm, m, in) is recorded in the file. "
           "Returns {'file': path}, or the CAD report (the 'step' / 'iges' keys of `msp fit --json`).");
  m.def(
      "fit",
      [](const pyb::object& mesh, const pyb::object& F, const std::string& scheme, int degree, bool grid_fairing,
         const std::string& hole_fill, int domain_vertices, int control_points, double fairing, int tessellation,
         int rounds, const std::string& distance, const std::string& solver, bool no_baseline, bool repair) {
        cli::FitCliOptions o;
        o.scheme = scheme;
        o.degree = degree;
        o.grid_fairing = grid_fairing;
        o.hole_fill = hole_fill;
        o.domain_vertices = domain_vertices;
        o.control_points = control_points;
        o.fairing = fairing;
        o.tessellation = tessellation;
        o.rounds = rounds;
        o.distance = distance;
        o.solver = solver;
        o.no_baseline = no_baseline;
        o.repair = repair;
        return fit_py(mesh, F, o);
      },
      "mesh"_a, "F"_a = pyb::none(), pyb::kw_only(), "scheme"_a = d.scheme, "degree"_a = d.degree,
      "grid_fairing"_a = d.grid_fairing, "hole_fill"_a = d.hole_fill, "domain_vertices"_a = d.domain_vertices,
      "control_points"_a = d.control_points, "fairing"_a = d.fairing, "tessellation"_a = d.tessellation,
      "rounds"_a = d.rounds, "distance"_a = d.distance, "solver"_a = d.solver, "no_baseline"_a = d.no_baseline,
      "repair"_a = false,
      "Fit a manifold spline to a surface (`msp fit`): a Fit with report, control_points, charts, evaluate(), "
      "tessellate(), export().");
}

}  // namespace msp::py
