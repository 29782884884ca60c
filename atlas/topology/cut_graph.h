#pragma once
//! Cut graph (system of loops through one base vertex) of an intrinsic triangulation, by
//! tree–cotree decomposition (Eppstein 2003, "Dynamic generators of topologically embedded
//! graphs", §2) with the greedy choice of Erickson & Whittlesey 2005 ("Greedy optimal
//! homotopy and homology generators", §3): T = shortest-path tree from the base vertex,
//! C = maximum spanning tree of the dual graph over the edges not in T, weighted by the length
//! of the loop each edge closes, σ(uv) = d(u) + ℓ_uv + d(v). Every edge in neither T nor C
//! closes one loop: tree path to u, the edge, tree path back from v.
//!
//! Closed genus g: 2g loops. Surfaces with b boundary loops: the tree contains every boundary
//! loop but one of its sides (walking along a boundary is free when the tree is grown), so
//! there are 2g "handle" loops and b "boundary" loops (tree path to the boundary, once around
//! it, back). Cutting along the interior edges of all loops gives a topological disk.
//!
//! Works on Δ-complexes (loops, multi-edges, a face glued to itself): only edges and
//! halfedges are used. Not guaranteed: that the loops are the shortest system for surfaces with
//! boundary (the free boundary walk changes T), that loops are simple (tree paths near the
//! base are shared and run twice), or that the boundary word is canonical
//! (a1 b1 a1⁻¹ b1⁻¹ …): it is a valid one-vertex polygonal schema, checked by
//! check_cut_graph, but turning it into the canonical one (Lazarus et al. 2001) is not done.
#include <string>
#include <vector>

#include "msp/atlas/mesh/intrinsic_triangulation.h"

namespace msp {

//! A "side" is a directed edge traversal: s ≥ 0 is halfedge s traversed from tail(s) to head(s);
//! s < 0 is halfedge ~s (= −s−1) traversed backwards, used only for boundary edges (they have
//! one halfedge and no twin). On closed surfaces every side is a plain halfedge.
int side_tail(const IntrinsicTriangulation& tri, int side);
int side_head(const IntrinsicTriangulation& tri, int side);
inline int side_edge(const IntrinsicTriangulation& tri, int side) { return tri.edge(side >= 0 ? side : ~side); }
//! The same edge traversed the other way: the twin halfedge, or the encoded backwards side.
int reverse_side(const IntrinsicTriangulation& tri, int side);

struct CutGraphOptions {
  //! Base vertex of all loops; −1 = automatic: the vertex of largest degree (smallest index on
  //! ties). For closed surfaces of genus ≥ 2 pass the singular vertex of the flat metric.
  int base_vertex = -1;
  //! Run check_cut_graph on the result and store it in CutGraph::check (linear time).
  bool verify = true;
  //! False (and why) if a field is out of range; the base vertex is checked against the
  //! triangulation by compute_cut_graph.
  bool is_valid(std::string* why = nullptr) const;
};

enum class CutLoopKind {
  handle,    //!< closed by an interior edge: one of the 2g homology generators
  boundary,  //!< closed by a boundary side: goes once around boundary loop boundary_index
};

//! What check_cut_graph found. The boundary word is read along the boundary of the cut disk
//! (faces on the left), one letter per side lying on a loop's closing edge: +(k+1) where the
//! side runs the way loop k does, −(k+1) the other way; all other sides lie on tree edges,
//! which contract to the base vertex (G/T is a bouquet of circles), so the word is the
//! polygonal schema of the surface.
struct CutGraphCheck {
  bool paths_closed = false;       //!< every loop: consecutive sides, from base back to base
  bool cut_edges_match = false;    //!< is_cut_edge = interior edges on loops, loop_of_edge consistent
  int euler_characteristic = 0;    //!< χ of the cut surface (1 for a disk)
  int n_boundary_loops = 0;        //!< of the cut surface (1 for a disk)
  int n_components = 0;            //!< of the cut surface (1)
  bool is_disk = false;            //!< connected, χ = 1, one boundary loop
  std::vector<int> boundary_word;  //!< cyclic, see above (empty unless is_disk)
  bool letters_paired = false;     //!< handle letters once each way, boundary letters once (+)
  int schema_vertices =
      0;  //!< vertex classes of the glued polygon (1 expected; only handle letters make this a real test)
  int intersection_rank = 0;  //!< GF(2) rank of the interleaving matrix of handle letters (2g)
  bool canonical = false;     //!< handle word is cyclically a product of x y x⁻¹ y⁻¹ blocks
  bool ok = false;            //!< all of the above except canonical hold
  std::string message;        //!< first failed check, empty if ok
};

struct CutGraph {
  int base_vertex = -1;
  int genus = 0, n_boundary_loops = 0;  //!< of the input surface
  //! Each loop a closed path of sides (see side_tail), from base_vertex back to it. Handle loops
  //! first, by increasing length, then boundary loops in the order of boundary_loops(tri).
  std::vector<std::vector<int>> loops;
  std::vector<CutLoopKind> loop_kind;
  std::vector<int> loop_closing_side;    //!< per loop: the side of the edge in neither T nor C
  std::vector<int> loop_boundary_index;  //!< per loop: boundary loop index, −1 for handle loops
  std::vector<double> loop_length;       //!< per loop: Σ ℓ_e over its sides (current metric)
  std::vector<char> is_cut_edge;         //!< per edge: interior edge on some loop (boundary edges are never cut)
  std::vector<int> loop_of_edge;         //!< per edge: smallest index of a loop through it, −1 if none
  std::vector<int> loop_count_of_edge;   //!< per edge: number of loops through it (tree edges near the base are shared)
  std::vector<double> distance;          //!< per vertex: length of its tree path from the base
  double total_cut_length = 0.0;         //!< Σ ℓ_e over the cut edges
  double seconds = 0.0;                  //!< time of compute_cut_graph without verification
  double verify_seconds = 0.0;
  CutGraphCheck check;  //!< filled when CutGraphOptions::verify
};

//! \pre tri is connected and has at least one face.
//! \throw InvalidInput if the options are invalid, the base vertex is out of range or the
//!        triangulation is not connected.
CutGraph compute_cut_graph(const IntrinsicTriangulation& tri, const CutGraphOptions& options = {});

//! Fills is_cut_edge, loop_of_edge, loop_count_of_edge and total_cut_length from cut.loops.
void index_cut_edges(const IntrinsicTriangulation& tri, CutGraph& cut);

//! The surface cut open along the given interior edges (boundary edges in the set are ignored):
//! vertices duplicated by corner fans. Corner h is the corner of face(h) at tail(h).
struct CutSurface {
  int n_vertices = 0, n_edges = 0, n_faces = 0;
  int euler_characteristic = 0, n_components = 0;
  bool is_disk = false;                    //!< connected, χ = 1, one boundary loop
  std::vector<int> corner_vertex;          //!< per halfedge: the cut-surface vertex at its corner
  std::vector<int> original_vertex;        //!< per cut-surface vertex: its vertex in tri
  std::vector<std::vector<int>> boundary;  //!< boundary loops as halfedges of tri (face on the left)
};

//! \pre is_cut_edge.size() == tri.n_edges()
CutSurface cut_open(const IntrinsicTriangulation& tri, const std::vector<char>& is_cut_edge);

//! The boundary word (CutGraphCheck::boundary_word's convention) read along boundary, a
//! boundary loop of cut_open(tri, cut.is_cut_edge) given as its halfedges: the closing sides'
//! letters in order, +(k+1) where the loop's closing side itself is met, −(k+1) at its twin.
std::vector<int> cut_boundary_word(const IntrinsicTriangulation& tri, const CutGraph& cut, const std::vector<int>& boundary);

//! All checks listed in CutGraphCheck: linear in the mesh size, plus O(g³) for the rank.
CutGraphCheck check_cut_graph(const IntrinsicTriangulation& tri, const CutGraph& cut);

}  // namespace msp
