#pragma once
//! Local frames shared by the Powell–Sabin and DMS spaces (spline/powell_sabin.h,
//! spline/dms_space.h): each face's own frame from its edge lengths, and each vertex's star of
//! domain faces developed into the plane around it (flat metric lengths only, no atlas chart).
#include <Eigen/Core>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "msp/atlas/mesh/intrinsic_triangulation.h"

namespace msp {

//! Face frame → star frame of a halfedge's tail: x ↦ rotation x + translation.
struct StarMotion {
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  Eigen::Vector2d translation = Eigen::Vector2d::Zero();
  bool valid = false;  //!< the halfedge's face is a domain face
};

//! Third corner of a triangle on the base (0,0)–(l,0), at distances da from the origin and db from
//! (l,0), above the base (sign +1) or below (−1).
Eigen::Vector2d triangle_apex(double l, double da, double db, double sign = 1);

//! Corners of every face in its own frame: corner 0 at the origin, corner 1 on the positive x axis,
//! corner 2 above it, from the edge lengths alone (full relative precision whatever the conformal
//! factor).
std::vector<std::array<Eigen::Vector2d, 3>> face_frames(const IntrinsicTriangulation& tri);

struct StarFrames {
  std::vector<StarMotion> motion;  //!< per halfedge
  //! per vertex: 1 where its domain faces form an open fan (a domain boundary vertex), else 0
  std::vector<char> boundary;
  std::vector<double> fan_angle;   //!< per vertex: the sum of its domain corner angles (radians)
};

//! Develops the star of every vertex with a domain face: its domain faces walked counter-clockwise
//! from the first one of its fan, the corner angles accumulated, so that the vertex is the origin
//! and its first outgoing edge the positive x axis. `out`: the outgoing halfedges of each vertex.
//! `check(v, closed, angle)`, when given, is called for each such vertex as it is developed.
//! \throw InvalidInput, its message starting with `who`, if a vertex's domain faces form more
//!        than one fan.
StarFrames develop_stars(const IntrinsicTriangulation& tri, const std::vector<char>& in_domain,
                         const std::vector<std::array<Eigen::Vector2d, 3>>& face_frame,
                         const std::vector<std::vector<int>>& out, const std::string& who,
                         const std::function<void(int, bool, double)>& check = {});

}  // namespace msp
