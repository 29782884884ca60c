#include "py_convert.h"

#include <cstdint>
#include <string>

#include <tbb/task_arena.h>

#include "apps/cli_common.h"
#include "apps/load_mesh.h"
#include "msp/core/errors.h"
#include "msp/io/read_mesh.h"

namespace msp::py {

namespace {

std::string shape_string(const pyb::array& a) {
  std::string s = "(";
  for (pyb::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

pyb::array as_array(const pyb::handle& obj, const char* name) {
  pyb::array a = pyb::array::ensure(obj);
  if (!a) throw InvalidInput(std::string(name) + " must be a NumPy array (or convertible to one)");
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw InvalidInput(std::string(name) + " must have shape (" + (name[0] == 'V' ? "n" : "m") + ", 3), got " +
                       shape_string(a));
  return a;
}

}  // namespace

TriangleMesh mesh_from_arrays(const pyb::handle& V, const pyb::handle& F) {
  const pyb::array va = as_array(V, "V"), fa = as_array(F, "F");
  const char vk = va.dtype().kind(), fk = fa.dtype().kind();
  if (vk != 'f' && vk != 'i' && vk != 'u') throw InvalidInput("V must hold real numbers, got dtype " + std::string(pyb::str(va.dtype())));
  if (fk != 'i' && fk != 'u') throw InvalidInput("F must hold integers, got dtype " + std::string(pyb::str(fa.dtype())));
  const auto v = pyb::array_t<double, pyb::array::c_style | pyb::array::forcecast>::ensure(va);
  const auto f = pyb::array_t<std::int64_t, pyb::array::c_style | pyb::array::forcecast>::ensure(fa);
  TriangleMesh mesh;
  const auto vr = v.unchecked<2>();
  for (pyb::ssize_t i = 0; i < vr.shape(0); ++i) mesh.points.emplace_back(vr(i, 0), vr(i, 1), vr(i, 2));
  const auto fr = f.unchecked<2>();
  const auto n = static_cast<std::int64_t>(mesh.points.size());
  for (pyb::ssize_t t = 0; t < fr.shape(0); ++t) {
    Triangle tri;
    for (int c = 0; c < 3; ++c) {
      const std::int64_t k = fr(t, c);
      if (k < 0 || k >= n)
        throw InvalidInput("F[" + std::to_string(t) + ", " + std::to_string(c) + "] = " + std::to_string(k) +
                           " is not a vertex index (V has " + std::to_string(n) + " rows)");
      tri[c] = static_cast<int>(k);
    }
    mesh.triangles.push_back(tri);
  }
  if (mesh.triangles.empty()) throw InvalidInput("F has no triangles");
  return mesh;
}

bool is_path(const pyb::handle& obj, std::string* path) {
  const pyb::module_ os = pyb::module_::import("os");
  if (!pyb::isinstance<pyb::str>(obj) && !pyb::isinstance(obj, os.attr("PathLike"))) return false;
  const pyb::object p = os.attr("fspath")(obj);
  if (!pyb::isinstance<pyb::str>(p)) throw InvalidInput("the mesh's path must be a str, not bytes");
  *path = p.cast<std::string>();
  return true;
}

TriangleMesh surface_argument(const pyb::object& mesh, const pyb::object& F, bool repair, std::string* name) {
  cli::RepairChoice choice;  // repair=True: the CLI's --repair with its defaults (the largest component)
  choice.repair = repair;
  choice.components = "largest";
  std::string path;
  if (is_path(mesh, &path)) {
    if (!F.is_none()) throw InvalidInput("give a file name or V and F, not both");
    *name = path;
    pyb::gil_scoped_release release;
    return cli::load_surface(path, choice, nullptr, "python").mesh;
  }
  if (F.is_none()) throw InvalidInput("give a file name, or V (n×3) and F (m×3)");
  *name = "(V, F)";
  TriangleMesh m = mesh_from_arrays(mesh, F);
  return cli::check_surface(std::move(m), *name, choice, {}, nullptr, "python").mesh;
}

pyb::array_t<double> points_array(const std::vector<Vec3>& points) {
  pyb::array_t<double> a({static_cast<pyb::ssize_t>(points.size()), pyb::ssize_t{3}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int c = 0; c < 3; ++c) w(static_cast<pyb::ssize_t>(i), c) = points[i][c];
  return a;
}

pyb::array_t<std::int64_t> triangles_array(const std::vector<Triangle>& triangles) {
  pyb::array_t<std::int64_t> a({static_cast<pyb::ssize_t>(triangles.size()), pyb::ssize_t{3}});
  auto w = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (int c = 0; c < 3; ++c) w(static_cast<pyb::ssize_t>(i), c) = triangles[i][static_cast<std::size_t>(c)];
  return a;
}

pyb::array_t<double> vector_array(const std::vector<double>& v) {
  pyb::array_t<double> a(static_cast<pyb::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

pyb::array_t<std::int64_t> index_array(const std::vector<int>& v) {
  pyb::array_t<std::int64_t> a(static_cast<pyb::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

pyb::array_t<double> matrix_array(const Eigen::Matrix3d& m) {
  pyb::array_t<double> a({pyb::ssize_t{3}, pyb::ssize_t{3}});
  auto w = a.mutable_unchecked<2>();
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) w(i, k) = m(i, k);
  return a;
}

pyb::array_t<double> matrix_array(const Eigen::Matrix2d& m) {
  pyb::array_t<double> a({pyb::ssize_t{2}, pyb::ssize_t{2}});
  auto w = a.mutable_unchecked<2>();
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 2; ++k) w(i, k) = m(i, k);
  return a;
}

pyb::object json_to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null: return pyb::none();
    case nlohmann::json::value_t::boolean: return pyb::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer: return pyb::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned: return pyb::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float: return pyb::float_(j.get<double>());
    case nlohmann::json::value_t::string: return pyb::str(j.get<std::string>());
    case nlohmann::json::value_t::array: {
      pyb::list l;
      for (const nlohmann::json& e : j) l.append(json_to_python(e));
      return l;
    }
    case nlohmann::json::value_t::object: {
      pyb::dict d;
      for (auto it = j.begin(); it != j.end(); ++it) d[pyb::str(it.key())] = json_to_python(it.value());
      return d;
    }
    default: return pyb::none();  // binary and discarded values: never in msp's reports
  }
}

pyb::object report_to_python(nlohmann::json j) {
  cli::stamp_report(j, tbb::this_task_arena::max_concurrency());
  // The CLI's "repairs" summary: the module's repair=True returns no summary (msp.repair() does).
  if (j.is_object() && !j.contains("repairs")) j["repairs"] = nullptr;
  return json_to_python(j);
}

std::vector<Triangle> corner_triangles(const IntrinsicTriangulation& tri) {
  std::vector<Triangle> t(static_cast<std::size_t>(tri.n_faces()));
  for (int f = 0; f < tri.n_faces(); ++f) {
    const std::array<int, 3> h = tri.face_halfedges(f);
    t[static_cast<std::size_t>(f)] = {tri.tail(h[0]), tri.tail(h[1]), tri.tail(h[2])};
  }
  return t;
}

pyb::array_t<std::int64_t> face_edges_array(const IntrinsicTriangulation& tri) {
  std::vector<Triangle> e(static_cast<std::size_t>(tri.n_faces()));
  for (int f = 0; f < tri.n_faces(); ++f) {
    const std::array<int, 3> h = tri.face_halfedges(f);
    e[static_cast<std::size_t>(f)] = {tri.edge(h[0]), tri.edge(h[1]), tri.edge(h[2])};
  }
  return triangles_array(e);
}

pyb::array_t<double> layout_array(const IntrinsicTriangulation& tri, const PlanarLayout& layout) {
  pyb::array_t<double> a({static_cast<pyb::ssize_t>(tri.n_faces()), pyb::ssize_t{3}, pyb::ssize_t{2}});
  auto w = a.mutable_unchecked<3>();
  for (int f = 0; f < tri.n_faces(); ++f) {
    const std::array<int, 3> h = tri.face_halfedges(f);
    for (int c = 0; c < 3; ++c)
      for (int d = 0; d < 2; ++d) w(f, c, d) = layout.corner_uv[static_cast<std::size_t>(h[static_cast<std::size_t>(c)])][d];
  }
  return a;
}

pyb::list charts_list(const ChartAtlas& atlas) {
  pyb::list charts;
  for (const AtlasChart& c : atlas.charts) {
    pyb::array_t<double> uv({static_cast<pyb::ssize_t>(c.corner_uv.size()), pyb::ssize_t{3}, pyb::ssize_t{2}});
    auto w = uv.mutable_unchecked<3>();
    for (std::size_t f = 0; f < c.corner_uv.size(); ++f)
      for (int k = 0; k < 3; ++k)
        for (int d = 0; d < 2; ++d) w(static_cast<pyb::ssize_t>(f), k, d) = c.corner_uv[f][static_cast<std::size_t>(k)][d];
    pyb::dict d;
    d["kind"] = to_string(c.kind);
    d["faces"] = index_array(c.faces);
    d["uv"] = uv;
    d["centre_vertices"] = index_array(c.centre_vertices);
    d["loop"] = c.loop;
    d["diameter"] = c.diameter;
    charts.append(d);
  }
  return charts;
}

pyb::list transitions_list(const ChartAtlas& atlas) {
  pyb::list transitions;
  for (const AtlasTransition& t : atlas.transitions) {
    pyb::dict d;
    d["charts"] = pyb::make_tuple(t.chart_a, t.chart_b);
    d["kind"] = to_string(t.kind);
    d["matrix"] = matrix_array(t.matrix);
    d["faces"] = index_array(t.faces);
    transitions.append(d);
  }
  return transitions;
}

}  // namespace msp::py
