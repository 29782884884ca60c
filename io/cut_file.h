#pragma once
//! Cut-graph files for `msp atlas --cut FILE`: either text, one loop per line as vertex indices
//! (from 0) separated by spaces or commas, optionally preceded by the word `handle` or
//! `boundary`, '#' starting a comment; or JSON, an `msp atlas` report (its
//! `cut_loops[].vertices` and `.kind`) or an object {"cut_loops": [[v0, v1, …], …]}.
#include <string>
#include <vector>

namespace msp {

//! \throw IOError naming the file (and the line, for text): unreadable, a token that is not a
//!        non-negative integer, JSON without cut_loops, no loop at all.
struct CutFile {
  std::vector<std::vector<int>> loops;
  std::vector<std::string> kinds;  //!< per loop: "handle", "boundary" or "" (not given)
};
CutFile read_cut_file(const std::string& path);

}  // namespace msp
