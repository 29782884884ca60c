#pragma once
//! JSON report pieces and output-name checks shared by `msp atlas` and `msp hyperbolic`: the
//! same cut graph, charts, transitions and verification, whichever geometry built them.
#include <nlohmann/json.hpp>

#include <string>

#include "msp/atlas/charts/chart_atlas.h"
#include "msp/atlas/charts/atlas_verification.h"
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

}  // namespace msp::cli
