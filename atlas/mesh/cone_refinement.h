#pragma once
//! Connectivity changes around a chosen singular (cone) vertex that keep the surface geometry
//! exactly: new vertices are edge midpoints and every new triangle lies in the plane of the
//! triangle it came from.
//!
//! Gu, He, Jin, Luo, Qin, Yau 2008 ("Manifold splines with a single extraordinary point"),
//! §4 step 2: a cone of curvature 2πχ (cone angle 2π(2g−1)) needs a vertex of valence at
//! least 4g. A fixed triangulation cannot even represent it otherwise: every corner angle is
//! below π, so the angle sum is below π·valence. msp refines the cone vertex's star by
//! splitting the edges of its link (each round doubles the valence); the intrinsic Delaunay
//! flips of the flow then give the star well-shaped triangles. The paper's second condition
//! (valence ≥ 6 in the first ring) is not enforced: the new midpoints have valence 4 before the
//! flow's flips, which change the intrinsic connectivity anyway.
#include "msp/core/triangle_mesh.h"

#include <cstddef>
#include <vector>

namespace msp {

struct StarRefinement {
  TriangleMesh mesh;             //!< the refined mesh; vertices [0, n_input) are the input's
  int valence_before = 0;
  int valence_after = 0;
  std::size_t vertices_added = 0;
  int rounds = 0;
};

//! Split the link edges of vertex v at their midpoints until v has at least min_valence
//! neighbours. \pre mesh is a manifold, consistently oriented; v is an interior vertex.
//! \throw InvalidInput if v is out of range or on the boundary.
StarRefinement refine_vertex_star(const TriangleMesh& mesh, int v, int min_valence);

struct StarRemoval {
  TriangleMesh mesh;             //!< the mesh without v and its incident faces
  std::vector<int> vertex_map;   //!< input vertex -> output vertex; -1 for v
  std::vector<int> new_to_old;   //!< output vertex -> input vertex
};

//! Remove vertex v and the faces around it: a closed genus-0 surface becomes a disk whose
//! boundary is v's link (the single-point construction for the sphere).
//! \throw InvalidInput if v is out of range or has no faces.
StarRemoval remove_vertex_star(const TriangleMesh& mesh, int v);

//! Number of faces incident to v.
int vertex_face_count(const TriangleMesh& mesh, int v);

}  // namespace msp
