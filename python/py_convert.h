#pragma once
//! Conversions between NumPy / Python objects and msp's types for the module msp (docs/python.md):
//! V (n×3 float64) and F (m×3 integer) in, NumPy arrays and dicts out, and the one way every
//! function takes its surface (a file name, or V and F) and refuses an unclean one.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>

#include <array>
#include <string>
#include <vector>

#include "msp/atlas/charts/chart_atlas.h"
#include "msp/atlas/charts/planar_layout.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"
#include "msp/core/triangle_mesh.h"

namespace msp::py {

namespace pyb = pybind11;

//! A mesh from V (n×3, any real dtype) and F (m×3, an integer dtype).
//! \throw InvalidInput naming the array and the problem (shape, dtype, an index out of range).
TriangleMesh mesh_from_arrays(const pyb::handle& V, const pyb::handle& F);

//! The surface an algorithm runs on: `mesh` a file name (str or os.PathLike; F must be None) or V
//! with F. Read, optionally repaired, refused unless clean exactly as the CLI does (apps/load_mesh.h).
//! name receives the path, or "(V, F)".
TriangleMesh surface_argument(const pyb::object& mesh, const pyb::object& F, bool repair, std::string* name);

//! Whether obj is a str or an os.PathLike; path receives os.fspath(obj).
bool is_path(const pyb::handle& obj, std::string* path);

pyb::array_t<double> points_array(const std::vector<Vec3>& points);
pyb::array_t<std::int64_t> triangles_array(const std::vector<Triangle>& triangles);
pyb::array_t<double> vector_array(const std::vector<double>& v);
pyb::array_t<std::int64_t> index_array(const std::vector<int>& v);
pyb::array_t<double> matrix_array(const Eigen::Matrix3d& m);
pyb::array_t<double> matrix_array(const Eigen::Matrix2d& m);

//! A JSON report as Python objects (dict, list, str, int, float, bool, None).
pyb::object json_to_python(const nlohmann::json& j);
//! A report as the CLI writes it (schema_version and threads added), as a dict.
pyb::object report_to_python(nlohmann::json j);

//! The triangulation's faces, vertices in corner order (corner c at the tail of the c-th halfedge
//! from face_halfedge(f): the order of AtlasChart::corner_uv and PlanarLayout corners).
std::vector<Triangle> corner_triangles(const IntrinsicTriangulation& tri);

//! Per face, the edge ids of its three halfedges (m×3, corner order: edge c joins corners c and c+1).
pyb::array_t<std::int64_t> face_edges_array(const IntrinsicTriangulation& tri);

//! Per face, the layout's three corner positions (m×3×2, same corner order).
pyb::array_t<double> layout_array(const IntrinsicTriangulation& tri, const PlanarLayout& layout);

//! [{kind, faces, uv (k×3×2), centre_vertices, loop, diameter}] per chart.
pyb::list charts_list(const ChartAtlas& atlas);
//! [{charts: (a, b), kind, matrix (3×3, chart a → chart b), faces}] per transition.
pyb::list transitions_list(const ChartAtlas& atlas);

}  // namespace msp::py
