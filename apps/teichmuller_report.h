#pragma once
//! One mesh's part of the `msp teichmuller` report (also the Python module's teichmuller()):
//! its hyperbolic structure, or for a surface with boundary its double's with the surface's own
//! length coordinates.
#include <nlohmann/json.hpp>

#include <string>

#include "msp/atlas/hyperbolic/hyperbolic_atlas.h"

namespace msp::cli {

//! Genus and boundary loops of an input surface (not of its double).
struct SurfaceTopology {
  int genus = 0, boundaries = 0;
  bool operator==(const SurfaceTopology&) const = default;
};

//! The descriptor of one surface; topology receives the input's, bordered the double's block of
//! the report (empty for a closed surface). \throw InvalidInput as compute_hyperbolic_atlas.
HyperbolicAtlasResult describe_surface(const TriangleMesh& mesh, const HyperbolicAtlasOptions& ho,
                                       SurfaceTopology& topology, nlohmann::json& bordered);

//! The mesh's entry of the report's "meshes" (teichmuller_json plus genus, boundary_loops,
//! descriptor_of, double, mesh, faces, ok, message, relation_residual, seconds).
nlohmann::json mesh_report(const std::string& path, const HyperbolicAtlasResult& r, const SurfaceTopology& topology,
                           const nlohmann::json& bordered);

}  // namespace msp::cli
