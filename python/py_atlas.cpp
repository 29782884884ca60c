// msp.atlas, msp.hyperbolic_atlas, msp.teichmuller (docs/python.md).
#include <pybind11/stl.h>

#include "apps/atlas_export.h"
#include "apps/atlas_report.h"
#include "apps/flow_options.h"
#include "apps/hyperbolic_export.h"
#include "apps/hyperbolic_report.h"
#include "apps/teichmuller_report.h"
#include "msp/atlas/flat/flat_atlas.h"
#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"
#include "msp/core/errors.h"
#include "msp/io/cut_file.h"
#include "py_bindings.h"
#include "py_convert.h"

namespace msp::py {

namespace {

//! The atlas part both geometries share: triangles, charts, transitions, verification.
void add_atlas(pyb::dict& d, const IntrinsicTriangulation& tri, const ChartAtlas& atlas, const AtlasVerification& v) {
  d["triangles"] = triangles_array(corner_triangles(tri));
  d["charts"] = charts_list(atlas);
  d["transitions"] = transitions_list(atlas);
  nlohmann::json j;
  cli::add_atlas_json(j, atlas, v);
  d["verification"] = json_to_python(j);
}

void read_cut(const std::string& cut, std::vector<std::vector<int>>& loops, std::vector<std::string>& kinds) {
  if (cut.empty()) return;
  CutFile c = read_cut_file(cut);
  loops = std::move(c.loops);
  kinds = std::move(c.kinds);
}

//! The files written, as `msp atlas -o` / `msp hyperbolic -o` report them to the caller.
pyb::list written(const std::string& gltf, const std::string& svg) {
  pyb::list files;
  for (const std::string& f : {gltf, svg})
    if (!f.empty()) files.append(f);
  return files;
}

void check_tiles(int tiles) {
  if (tiles < 0 || tiles > 4) throw InvalidInput("tiles=" + std::to_string(tiles) + ": must be in [0, 4]");
}

struct Files {
  std::string output, picture;
};

pyb::dict atlas_py(const pyb::object& mesh, const pyb::object& F, cli::FlowCliOptions o, const std::string& cut,
                   bool repair, const Files& files, const cli::AtlasPictureOptions& pictures) {
  check_flow_options(o);
  check_positive("checker", pictures.checker_squares);
  check_tiles(pictures.tile_depth);
  cli::check_output_names(files.output, files.picture, true);
  std::string name;
  const TriangleMesh m = surface_argument(mesh, F, repair, &name);
  FlatAtlasOptions ao;
  ao.metric = cli::to_flat_metric_options(o, nullptr);
  read_cut(cut, ao.cut_loops, ao.cut_kinds);
  // Initialised in place (no move of the result).
  const FlatAtlasResult r = [&] {
    pyb::gil_scoped_release release;
    return compute_flat_atlas(m, ao);
  }();
  pyb::dict d;
  d["ok"] = r.ok;
  d["message"] = r.message;
  d["vertices"] = points_array(r.metric.mesh.points);
  d["singular_vertex"] = r.atlas.singular_vertex;
  if (r.metric.ok) {
    const IntrinsicTriangulation& tri = r.metric.flow.triangulation;
    add_atlas(d, tri, r.atlas, r.verification);
    d["layout_uv"] = layout_array(tri, r.layout);
    pyb::list deck;
    for (const DeckTransformation& t : r.deck.loops) deck.append(matrix_array(t.matrix));
    d["deck_transformations"] = deck;
    {
      pyb::gil_scoped_release release;
      cli::write_atlas_files(r, files.output, files.picture, pictures);
    }
    d["files"] = written(files.output, files.picture);
  } else {
    d["files"] = pyb::list();
  }
  d["report"] = report_to_python(cli::flat_atlas_report_json(name, r, 0.0));
  return d;
}

pyb::dict element_dict(const FuchsianElement& e) {
  pyb::dict d;
  d["sl2r"] = matrix_array(e.sl2r);
  d["lorentz"] = matrix_array(e.lorentz);
  d["trace"] = e.trace;
  d["hyperbolic"] = e.hyperbolic;
  d["translation_length"] = e.translation_length;
  return d;
}

pyb::dict hyperbolic_py(const pyb::object& mesh, const pyb::object& F, const std::string& scheme,
                        const std::string& start, double tol, int max_iterations, const std::string& cut, bool repair,
                        const std::string& output, const std::string& picture, int tiles) {
  check_tiles(tiles);
  cli::check_output_names(output, picture);
  check_member("scheme", cli::canonical_scheme(scheme, false), {"vertex-scaling", "circle-packing"});
  check_member("start", start, {"mesh", "delaunay", "automatic"});
  check_positive("tol", tol);
  check_positive("max_iterations", max_iterations);
  std::string name;
  const TriangleMesh m = surface_argument(mesh, F, repair, &name);
  HyperbolicAtlasOptions ho = cli::hyperbolic_atlas_options(cli::canonical_scheme(scheme, false), start, tol, max_iterations, nullptr);
  read_cut(cut, ho.cut_loops, ho.cut_kinds);
  // Initialised in place (no move of the result).
  const HyperbolicAtlasResult r = [&] {
    pyb::gil_scoped_release release;
    return compute_hyperbolic_atlas(m, ho);
  }();
  pyb::dict d;
  d["ok"] = r.ok;
  d["message"] = r.message;
  d["hyperbolic_area"] = r.flow.hyperbolic_area;
  d["target_area"] = r.flow.target_area;
  d["euler_characteristic"] = r.euler_characteristic;
  if (r.flow.ok) {
    d["edge_lengths"] = vector_array(r.flow.edge_lengths);
    d["face_edges"] = face_edges_array(r.triangulation);
    add_atlas(d, r.triangulation, r.atlas, r.verification);
    d["klein_uv"] = layout_array(r.triangulation, r.klein);
    pyb::list generators;
    for (const FuchsianGenerator& g : r.group.generators) {
      pyb::dict e = element_dict(g.element);
      e["loop"] = g.loop;
      e["side_residual"] = g.side_residual;
      generators.append(e);
    }
    d["generators"] = generators;
    pyb::list canonical;
    for (std::size_t i = 0; i < r.group.alpha.size(); ++i)
      canonical.append(pyb::make_tuple(element_dict(r.group.alpha[i]), element_dict(r.group.beta[i])));
    d["canonical_generators"] = canonical;
    d["teichmuller"] = json_to_python(cli::teichmuller_json(r));
    cli::HyperbolicPictureOptions pictures;
    pictures.tile_depth = tiles;
    {
      pyb::gil_scoped_release release;
      cli::write_hyperbolic_files(r, m, output, picture, pictures);
    }
    d["files"] = written(output, picture);
  } else {
    d["files"] = pyb::list();
  }
  d["report"] = report_to_python(cli::hyperbolic_report_json(name, r, 0.0));
  return d;
}

pyb::dict teichmuller_py(const pyb::object& mesh, const pyb::object& F, const std::string& scheme, int count,
                         bool repair) {
  check_member("scheme", cli::canonical_scheme(scheme, false), {"vertex-scaling", "circle-packing"});
  if (count < 1 || count > 1000) throw InvalidInput("count=" + std::to_string(count) + ": must be in [1, 1000]");
  std::string name;
  const TriangleMesh m = surface_argument(mesh, F, repair, &name);
  HyperbolicAtlasOptions ho = cli::hyperbolic_atlas_options(cli::canonical_scheme(scheme, false), "automatic", HyperbolicAtlasOptions{}.flow.tolerance,
                                                            HyperbolicAtlasOptions{}.flow.max_iterations, nullptr);
  ho.spectrum.count = count;
  HyperbolicAtlasResult r;
  cli::SurfaceTopology topology;
  nlohmann::json bordered;
  {
    pyb::gil_scoped_release release;
    r = cli::describe_surface(m, ho, topology, bordered);
  }
  pyb::dict d = json_to_python(cli::mesh_report(name, r, topology, bordered));
  std::vector<double> coordinates;
  if (r.teichmuller_ok)
    for (const LengthCoordinate& c : r.coordinates.coordinates) coordinates.push_back(c.length);
  d["coordinates"] = vector_array(coordinates);
  d["lengths"] = vector_array(r.spectrum_ok ? r.spectrum.lengths : std::vector<double>{});
  return d;
}

}  // namespace

void bind_atlas(pyb::module_& m) {
  using namespace pybind11::literals;
  const cli::FlowCliOptions d;
  m.def(
      "atlas",
      [](const pyb::object& mesh, const pyb::object& F, const std::string& scheme, const std::string& boundary,
         const std::string& cones, int singular_vertex, double tol, const std::string& method, int max_iterations,
         const std::string& cut, bool repair, const std::string& output, const std::string& picture, double checker,
         int tiles) {
        cli::AtlasPictureOptions pictures;
        pictures.checker_squares = checker;
        pictures.tile_depth = tiles;
        return atlas_py(mesh, F, {scheme, boundary, cones, singular_vertex, tol, method, max_iterations}, cut, repair,
                        {output, picture}, pictures);
      },
      "mesh"_a, "F"_a = pyb::none(), pyb::kw_only(), "scheme"_a = d.scheme, "boundary"_a = d.boundary,
      "cones"_a = d.cones, "singular_vertex"_a = d.singular_vertex, "tol"_a = d.tolerance, "method"_a = d.method,
      "max_iterations"_a = d.max_iterations, "cut"_a = "", "repair"_a = false, "output"_a = "", "picture"_a = "",
      "checker"_a = cli::AtlasPictureOptions{}.checker_squares, "tiles"_a = cli::AtlasPictureOptions{}.tile_depth,
      "The affine atlas of the flat metric (`msp atlas`): ok, message, vertices, triangles (corner order), charts "
      "[{kind, faces, uv (k×3×2), ...}], transitions [{charts, kind, matrix (3×3), faces}], verification (the keys of "
      "`msp atlas --json`), layout_uv, deck_transformations, files (written: output glTF, picture SVG), and report "
      "(all of `msp atlas --json`).");
  m.def("hyperbolic_atlas", &hyperbolic_py, "mesh"_a, "F"_a = pyb::none(), pyb::kw_only(),
        "scheme"_a = "vertex-scaling", "start"_a = "automatic", "tol"_a = HyperbolicAtlasOptions{}.flow.tolerance,
        "max_iterations"_a = HyperbolicAtlasOptions{}.flow.max_iterations, "cut"_a = "", "repair"_a = false,
        "output"_a = "", "picture"_a = "", "tiles"_a = cli::HyperbolicPictureOptions{}.tile_depth,
        "The hyperbolic metric (chi < 0), Fuchsian group and real projective (Klein) atlas (`msp hyperbolic`): ok, "
        "message, hyperbolic_area, target_area, charts and transitions (homographies), verification, klein_uv, "
        "generators [{sl2r, lorentz, trace, translation_length, loop, side_residual}], canonical_generators "
        "[(a, b)], teichmuller, files (written: output glTF, picture SVG), and report (all of `msp hyperbolic --json`).");
  m.def("teichmuller", &teichmuller_py, "mesh"_a, "F"_a = pyb::none(), pyb::kw_only(), "scheme"_a = "vertex-scaling",
        "count"_a = 20, "repair"_a = false,
        "Teichmüller length coordinates and length spectrum (`msp teichmuller`, one mesh): the keys of a mesh's "
        "entry of `msp teichmuller --json`, plus coordinates and lengths as arrays.");
}

}  // namespace msp::py
