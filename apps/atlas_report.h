#pragma once
//! JSON report pieces and output-name checks shared by `msp atlas` and `msp hyperbolic`: the
//! same cut graph, charts, transitions and verification, whichever geometry built them.
#include <nlohmann/json.hpp>

#include <string>

#include "msp/atlas/charts/chart_atlas.h"
#include "msp/atlas/charts/atlas_verification.h"
#include "msp/atlas/flat/flat_atlas.h"
#include "msp/atlas/topology/cut_graph.h"

namespace msp::cli {

nlohmann::json matrix_json(const Eigen::Matrix2d& m);
nlohmann::json matrix_json(const Eigen::Matrix3d& m);

//! [{kind: handle|boundary, length, vertices}]: vertex sequences from the base vertex back to it.
nlohmann::json cut_loops_json(const IntrinsicTriangulation& tri, const CutGraph& cut);

//! Adds charts, transitions, transition_group, max_transition_residual,
//! max_orthogonality_residual, max_affine_fit_residual, underdetermined_fits,
//! max_cocycle_residual, triple_overlap_faces, max_chart_seam, precision_floor,
//! uncovered_vertices, uncovered_edges to j.
void add_atlas_json(nlohmann::json& j, const ChartAtlas& atlas, const AtlasVerification& v);

//! The whole report of `msp atlas` (also the `report` of the Python module's atlas()); mesh is
//! the name reported under "mesh".
nlohmann::json flat_atlas_report_json(const std::string& mesh, const FlatAtlasResult& r, double read_seconds);

//! For the Python module (the CLI checks its outputs while parsing, apps/cli_common.h): refuse output names msp cannot write before any work is done: the glTF must be .glb or
//! .gltf (or .obj where obj_allowed), the picture .svg (empty names are not checked). \throw IOError naming the file.
void check_output_names(const std::string& gltf, const std::string& svg, bool obj_allowed = false);

//! The output name ends in .obj (any case).
bool output_is_obj(const std::string& path);

}  // namespace msp::cli
