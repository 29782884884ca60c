#pragma once
//! Evaluating a Powell–Sabin spline in bulk and at chart coordinates: batch
//! evaluation at (face, barycentric) parameters, split over threads, and point location in an
//! atlas chart — (chart, u, v) → (face, barycentric) — by a uniform bucket grid over the chart's
//! faces, so that s(chart, u, v) costs O(1) on average.
#include <optional>
#include <vector>

#include "msp/spline/powell_sabin.h"

namespace msp {

struct SplineParameter {
  int face = -1;
  Eigen::Vector3d barycentric = Eigen::Vector3d::Constant(1.0 / 3);
};

//! space.evaluate at every parameter (derivatives in each face's assembly chart), `threads`
//! threads. \throw InvalidInput naming the index of a parameter outside the spline domain.
std::vector<SplinePoint> evaluate_batch(const PowellSabinSpace& space, const std::vector<Vec3>& control,
                                        const std::vector<SplineParameter>& parameters, int threads = 2);

//! Point location in one atlas chart.
class ChartLocator {
 public:
  //! \throw InvalidInput if chart is not a chart of the space's atlas.
  ChartLocator(const PowellSabinSpace& space, int chart);
  int chart() const { return chart_; }
  //! The domain face of the chart containing uv (to a relative 1e-12 on its edges; the face whose
  //! smallest barycentric coordinate is largest), or none outside the chart.
  std::optional<SplineParameter> locate(const Eigen::Vector2d& uv) const;

 private:
  const PowellSabinSpace* space_;
  int chart_;
  Eigen::Vector2d lo_, cell_;
  int nx_ = 1, ny_ = 1;
  std::vector<std::vector<int>> bucket_;  // chart-local face indices per cell
};

//! s at chart coordinates, derivatives with respect to them; none outside the chart.
std::optional<SplinePoint> evaluate_at(const PowellSabinSpace& space, const std::vector<Vec3>& control,
                                       const ChartLocator& locator, const Eigen::Vector2d& uv);

}  // namespace msp
