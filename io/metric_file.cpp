#include "msp/io/metric_file.h"

#include "msp/io/atomic_file.h"

#include <nlohmann/json.hpp>

namespace msp {

void write_metric_file(const std::string& path, const MetricFileContents& c) {
  nlohmann::json j;
  j["format"] = "msp-metric";
  j["version"] = 1;
  j["source"] = c.source;
  j["scheme"] = c.scheme;
  j["vertices"] = c.n_vertices;
  j["faces"] = c.faces;
  j["face_edges"] = c.face_edges;
  j["edge_lengths"] = c.edge_lengths;
  j["u"] = c.u;
  j["target_curvature"] = c.target_curvature;
  if (c.modified_mesh) {
    nlohmann::json points = nlohmann::json::array();
    for (const Vec3& p : c.modified_mesh->points) points.push_back({p.x(), p.y(), p.z()});
    j["mesh"] = {{"points", points}, {"triangles", c.modified_mesh->triangles}, {"input_vertex", c.input_vertex}};
  }
  // nlohmann writes doubles with the shortest representation that round-trips exactly.
  write_file_atomically(path, j.dump() + "\n");
}

}  // namespace msp
