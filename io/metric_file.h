#pragma once
//! The metric file written by `msp flow -o metric.json`: the intrinsic triangulation the flow
//! ended on (after Delaunay flips, a Δ-complex: faces refer to edges, and an edge may be a
//! loop or one of several between two vertices), its edge lengths and the conformal factor,
//! plus the modified mesh when the flow changed the connectivity (cone-star refinement or
//! removal).
#include "msp/core/triangle_mesh.h"

#include <array>
#include <string>
#include <vector>

namespace msp {

struct MetricFileContents {
  std::string source;                          //!< input mesh path
  std::string scheme;                          //!< "yamabe", ...
  int n_vertices = 0;
  std::vector<std::array<int, 3>> faces;       //!< vertex per corner
  std::vector<std::array<int, 3>> face_edges;  //!< edge per side (side k from corner k to k+1)
  std::vector<double> edge_lengths;            //!< final lengths
  std::vector<double> u;                       //!< conformal factor per vertex
  std::vector<double> target_curvature;        //!< K̄ per vertex
  const TriangleMesh* modified_mesh = nullptr; //!< written when not null
  std::vector<int> input_vertex;               //!< per vertex, its input index (−1: new)
};

//! Writes JSON (17 significant digits) atomically. \throw IOError naming the file.
void write_metric_file(const std::string& path, const MetricFileContents& contents);

}  // namespace msp
