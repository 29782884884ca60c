#include "msp/io/cone_file.h"

#include "msp/core/errors.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

namespace msp {

std::vector<ConeLine> read_cone_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IOError(path + ": cannot open the cone file");
  std::vector<ConeLine> cones;
  std::set<int> seen;
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::string vertex_text, curvature_text, extra;
    if (!(ls >> vertex_text)) continue;
    auto bad = [&](const std::string& why) {
      return IOError(path + ": line " + std::to_string(line_no) + ": " + why + " (expected 'VERTEX CURVATURE')");
    };
    if (!(ls >> curvature_text) || (ls >> extra)) throw bad("not two fields");
    char* end = nullptr;
    const long v = std::strtol(vertex_text.c_str(), &end, 10);
    if (*end != '\0' || v < 0 || v > 2147483647L) throw bad("vertex '" + vertex_text + "' is not a non-negative integer");
    double k = std::strtod(curvature_text.c_str(), &end);
    std::string unit = end;
    if (end == curvature_text.c_str()) {  // a bare "pi" or "-pi"
      if (curvature_text == "pi") k = 1, unit = "pi";
      else if (curvature_text == "-pi") k = -1, unit = "pi";
    }
    if (unit == "pi" || unit == "*pi") k *= std::numbers::pi;
    else if (!unit.empty()) throw bad("curvature '" + curvature_text + "' is not a number or a multiple of pi");
    if (!std::isfinite(k)) throw bad("curvature '" + curvature_text + "' is not finite");
    if (!seen.insert(static_cast<int>(v)).second) throw bad("vertex " + vertex_text + " is given twice");
    cones.push_back({static_cast<int>(v), k, line_no});
  }
  if (cones.empty()) throw IOError(path + ": the cone file lists no cone");
  return cones;
}

}  // namespace msp
