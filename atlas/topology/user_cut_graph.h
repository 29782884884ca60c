#pragma once
//! A cut graph given by the user: loops as vertex sequences, each from the
//! base vertex back to it, turned into a CutGraph on the flat metric's triangulation and checked
//! exactly like a computed one (check_cut_graph: the cut surface is a disk, letters paired, one
//! vertex class, intersection rank 2g). The loops must follow edges of that triangulation — the
//! intrinsic Delaunay triangulation of the flat metric, whose edges can differ from the input
//! mesh's after flips; `msp atlas --json` writes its own loops (`cut_loops`) in this form, so a
//! cut can be edited and fed back.
#include <string>
#include <vector>

#include "msp/atlas/topology/cut_graph.h"
#include "msp/atlas/mesh/intrinsic_triangulation.h"

namespace msp {

//! \param loops vertex sequences v0 … vm with v0 = vm, every loop through the same base vertex.
//! \param kinds per loop "handle" or "boundary"; empty (or "" for a loop): a loop is a boundary
//! loop if it runs along a boundary edge no other loop uses (as the computed cuts do: their
//! handle loops may walk along boundaries, but only on edges they share). A loop's closing side
//! is one it runs alone — an interior edge for handle loops, an edge of its boundary, run in the
//! boundary's direction, for boundary loops (the loop is reversed if it runs the other way) —
//! in the middle of the longest such run.
//! \throw InvalidInput naming the loop and position: an index out of range, a loop not closed
//!        at the common base, consecutive vertices not joined by an edge, a loop with no edge of
//!        its own. The topological checks are in CutGraph::check (ok = false, message).
CutGraph cut_graph_from_loops(const IntrinsicTriangulation& tri, const std::vector<std::vector<int>>& loops,
                              const std::vector<std::string>& kinds = {});

}  // namespace msp
