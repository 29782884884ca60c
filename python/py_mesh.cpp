// msp.read_mesh, msp.inspect, msp.repair, msp.flow (docs/python.md).
#include <pybind11/stl.h>

#include "apps/flow_options.h"
#include "apps/flow_report.h"
#include "apps/inspect_report.h"
#include "msp/core/errors.h"
#include "msp/core/repair.h"
#include "msp/core/topology.h"
#include "msp/core/validate.h"
#include "msp/io/read_mesh.h"
#include "py_bindings.h"
#include "py_convert.h"

namespace msp::py {

namespace {

pyb::tuple read_mesh_py(const pyb::object& path) {
  std::string p;
  if (!is_path(path, &p)) throw InvalidInput("read_mesh: path must be a str or os.PathLike");
  MeshFile file;
  {
    pyb::gil_scoped_release release;
    file = read_mesh(p);
  }
  return pyb::make_tuple(points_array(file.mesh.points), triangles_array(file.mesh.triangles));
}

pyb::dict inspect_py(const pyb::object& mesh, const pyb::object& F, bool repair, double weld_tolerance) {
  std::string path;
  MeshFile file;
  const bool from_file = is_path(mesh, &path);
  if (from_file) {
    if (!F.is_none()) throw InvalidInput("give a file name or V and F, not both");
    pyb::gil_scoped_release release;
    file = read_mesh(path);
  } else {
    if (F.is_none()) throw InvalidInput("give a file name, or V (n×3) and F (m×3)");
    file.path = path = "(V, F)";
    file.mesh = mesh_from_arrays(mesh, F);
    file.file_faces = file.mesh.n_faces();
  }
  InspectInput input{path, from_file ? to_string(file.format) : "arrays", file.binary, file.file_faces,
                     file.polygons_triangulated, nullptr};
  RepairResult repaired;
  const TriangleMesh* m = &file.mesh;
  if (repair) {
    RepairOptions ro;
    ro.weld_tolerance = weld_tolerance;
    repaired = repair_mesh(file.mesh, ro);
    m = &repaired.mesh;
    input.repair = &repaired;
  }
  const Topology topology = compute_topology(*m);
  const ValidationReport validation = validate_mesh(*m, topology);
  pyb::dict d = report_to_python(inspect_report_json(input, topology, validation));
  d["messages"] = validation.messages(input.path, repair ? std::vector<int>{} : file.source_face);
  d["clean"] = validation.clean();
  if (repair) {
    d["V"] = points_array(m->points);
    d["F"] = triangles_array(m->triangles);
  }
  return d;
}

pyb::tuple repair_py(const pyb::object& V, const pyb::object& F, double weld_tolerance) {
  const TriangleMesh mesh = mesh_from_arrays(V, F);
  RepairOptions ro;
  ro.weld_tolerance = weld_tolerance;
  const RepairResult r = repair_mesh(mesh, ro);
  pyb::dict info;
  info["welded_vertices"] = r.welded_vertices;
  info["collapsed_faces_removed"] = r.collapsed_faces_removed;
  info["removed_isolated_vertices"] = r.removed_isolated_vertices;
  info["flipped_faces"] = r.flipped_faces;
  info["vertex_map"] = index_array(r.vertex_map);
  return pyb::make_tuple(points_array(r.mesh.points), triangles_array(r.mesh.triangles), info);
}

pyb::dict flow_py(const pyb::object& mesh, const pyb::object& F, cli::FlowCliOptions o, bool repair) {
  check_flow_options(o);
  std::string name;
  const TriangleMesh m = surface_argument(mesh, F, repair, &name);
  const FlatMetricOptions fo = cli::to_flat_metric_options(o, nullptr);
  // Initialised in place (no move of the result).
  const FlatMetricResult r = [&] {
    pyb::gil_scoped_release release;
    return compute_flat_metric(m, fo);
  }();
  const IntrinsicTriangulation& tri = r.flow.triangulation;
  pyb::dict d;
  d["ok"] = r.ok;
  d["message"] = r.message;
  d["iterations"] = r.total_iterations;
  d["max_curvature_error"] = r.max_curvature_error;
  d["gauss_bonnet_residual"] = r.gauss_bonnet_residual;
  d["vertices"] = points_array(r.mesh.points);
  d["triangles"] = triangles_array(corner_triangles(tri));
  d["face_edges"] = face_edges_array(tri);
  d["edge_lengths"] = vector_array(tri.edge_lengths());
  d["u"] = vector_array(r.flow.u);
  d["target_curvature"] = vector_array(r.target_curvature);
  d["input_vertex"] = index_array(r.input_vertex);
  d["report"] = report_to_python(cli::flow_report_json(name, o, r, 0.0));
  return d;
}

}  // namespace

void check_member(const char* option, const std::string& value, std::initializer_list<const char*> choices) {
  std::string list;
  for (const char* c : choices) {
    if (value == c) return;
    list += (list.empty() ? "" : ", ") + std::string(c);
  }
  throw InvalidInput(std::string(option) + "='" + value + "': not one of " + list);
}

void check_positive(const char* option, double value) {
  if (!(value > 0)) throw InvalidInput(std::string(option) + "=" + std::to_string(value) + ": must be positive");
}

void check_flow_options(cli::FlowCliOptions& o) {
  const std::string scheme = cli::canonical_scheme(o.scheme, true);
  if (scheme.empty())
    throw InvalidInput("scheme='" + o.scheme + "': not one of vertex-scaling, circle-packing, inversive-distance "
                       "(old names yamabe, thurston, inversive)");
  o.scheme = scheme;
  check_member("boundary", o.boundary, {"free", "fixed", "circle", "straight"});
  check_member("method", o.method, {"newton", "gradient"});
  check_positive("tol", o.tolerance);
  check_positive("max_iterations", o.max_iterations);
  if (o.singular_vertex < -1) throw InvalidInput("singular_vertex must be a vertex index (or -1: automatic)");
}

void bind_mesh(pyb::module_& m) {
  using namespace pybind11::literals;
  m.def("read_mesh", &read_mesh_py, "path"_a,
        "Read a mesh file (.obj, .off, .ply, .stl) as it is stored: (V (n×3 float64), F (m×3 int64)); polygons "
        "fan-triangulated. Raises msp.IOError naming the file and the problem.");
  m.def("inspect", &inspect_py, "mesh"_a, "F"_a = pyb::none(), "repair"_a = false, "weld_tolerance"_a = 0.0,
        "Topology and defects of a mesh (a file name, or V and F): the keys of `msp inspect --json`, plus messages "
        "(one line per defect), clean, and with repair=True the repaired V and F.");
  m.def("repair", &repair_py, "V"_a, "F"_a, "weld_tolerance"_a = 0.0,
        "Weld duplicates, drop isolated vertices, orient consistently: (V, F, info).");
  const cli::FlowCliOptions d;
  m.def(
      "flow",
      [](const pyb::object& mesh, const pyb::object& F, const std::string& scheme, const std::string& boundary,
         const std::string& cones, int singular_vertex, double tol, const std::string& method, int max_iterations,
         bool repair) {
        return flow_py(mesh, F, {scheme, boundary, cones, singular_vertex, tol, method, max_iterations}, repair);
      },
      "mesh"_a, "F"_a = pyb::none(), pyb::kw_only(), "scheme"_a = d.scheme, "boundary"_a = d.boundary,
      "cones"_a = d.cones, "singular_vertex"_a = d.singular_vertex, "tol"_a = d.tolerance, "method"_a = d.method,
      "max_iterations"_a = d.max_iterations, "repair"_a = false,
      "The flat metric by discrete Ricci flow (`msp flow`): ok, message, iterations, max_curvature_error, "
      "gauss_bonnet_residual, the triangulation (vertices, triangles, face_edges), edge_lengths, u, target_curvature, "
      "and report (the keys of `msp flow --json`).");
}

}  // namespace msp::py
