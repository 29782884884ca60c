#pragma once
//! Cone files: one cone per line, "VERTEX CURVATURE", where CURVATURE is in radians or a
//! multiple of π written "-4pi" / "-4*pi"; '#' starts a comment. Vertex indices from 0.
#include <string>
#include <utility>
#include <vector>

namespace msp {

struct ConeLine {
  int vertex = 0;
  double curvature = 0.0;  //!< radians
  int line = 0;            //!< 1-based line number in the file
};

//! \throw IOError naming the file and line: unreadable file, malformed line, negative or
//!        duplicate vertex, non-finite curvature, no cone at all.
std::vector<ConeLine> read_cone_file(const std::string& path);

}  // namespace msp
