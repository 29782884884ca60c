#include "msp/spline/spline_evaluation.h"

#include <algorithm>
#include <cmath>

#include "msp/core/errors.h"
#include "msp/core/parallel_slices.h"

namespace msp {

std::vector<SplinePoint> evaluate_batch(const PowellSabinSpace& space, const std::vector<Vec3>& control,
                                        const std::vector<SplineParameter>& parameters, int threads) {
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    const int f = parameters[i].face;
    if (f < 0 || f >= space.n_faces() || !space.in_domain(f))
      throw InvalidInput("evaluate_batch: parameter " + std::to_string(i) + " names face " + std::to_string(f) +
                         ", which is not in the spline domain");
  }
  std::vector<SplinePoint> out(parameters.size());
  parallel_slices(parameters.size(), threads, 1024, [&](int, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) out[i] = space.evaluate(control, parameters[i].face, parameters[i].barycentric);
  });
  return out;
}

ChartLocator::ChartLocator(const PowellSabinSpace& space, int chart) : space_(&space), chart_(chart) {
  const ChartAtlas& atlas = space.atlas();
  if (chart < 0 || chart >= static_cast<int>(atlas.charts.size()))
    throw InvalidInput("ChartLocator: chart " + std::to_string(chart) + " does not exist (" +
                       std::to_string(atlas.charts.size()) + " charts)");
  const AtlasChart& c = atlas.charts[static_cast<std::size_t>(chart)];
  Eigen::AlignedBox2d box;
  for (const auto& f : c.corner_uv)
    for (const Eigen::Vector2d& p : f) box.extend(p);
  // About two faces per cell.
  const double side = std::sqrt(box.volume() / std::max<std::size_t>(1, c.faces.size()) * 2) + 1e-300;
  lo_ = box.min();
  nx_ = std::clamp(static_cast<int>(std::ceil(box.sizes().x() / side)), 1, 4096);
  ny_ = std::clamp(static_cast<int>(std::ceil(box.sizes().y() / side)), 1, 4096);
  cell_ = Eigen::Vector2d(box.sizes().x() / nx_ + 1e-300, box.sizes().y() / ny_ + 1e-300);
  bucket_.assign(static_cast<std::size_t>(nx_) * ny_, {});
  for (std::size_t i = 0; i < c.faces.size(); ++i) {
    if (!space.in_domain(c.faces[i])) continue;
    Eigen::AlignedBox2d fb;
    for (const Eigen::Vector2d& p : c.corner_uv[i]) fb.extend(p);
    const int x0 = std::clamp(static_cast<int>((fb.min().x() - lo_.x()) / cell_.x()), 0, nx_ - 1);
    const int x1 = std::clamp(static_cast<int>((fb.max().x() - lo_.x()) / cell_.x()), 0, nx_ - 1);
    const int y0 = std::clamp(static_cast<int>((fb.min().y() - lo_.y()) / cell_.y()), 0, ny_ - 1);
    const int y1 = std::clamp(static_cast<int>((fb.max().y() - lo_.y()) / cell_.y()), 0, ny_ - 1);
    for (int x = x0; x <= x1; ++x)
      for (int y = y0; y <= y1; ++y) bucket_[static_cast<std::size_t>(y) * nx_ + x].push_back(static_cast<int>(i));
  }
}

std::optional<SplineParameter> ChartLocator::locate(const Eigen::Vector2d& uv) const {
  const int x = static_cast<int>(std::floor((uv.x() - lo_.x()) / cell_.x()));
  const int y = static_cast<int>(std::floor((uv.y() - lo_.y()) / cell_.y()));
  if (x < 0 || y < 0 || x >= nx_ || y >= ny_) return std::nullopt;
  const AtlasChart& c = space_->atlas().charts[static_cast<std::size_t>(chart_)];
  double best = -1e-12;
  std::optional<SplineParameter> found;
  for (int i : bucket_[static_cast<std::size_t>(y) * nx_ + x]) {
    const Eigen::Vector3d b = barycentric_in(c.corner_uv[static_cast<std::size_t>(i)], uv);
    if (b.minCoeff() > best) {
      best = b.minCoeff();
      found = SplineParameter{c.faces[static_cast<std::size_t>(i)], b.cwiseMax(0.0) / b.cwiseMax(0.0).sum()};
    }
  }
  return found;
}

std::optional<SplinePoint> evaluate_at(const PowellSabinSpace& space, const std::vector<Vec3>& control,
                                       const ChartLocator& locator, const Eigen::Vector2d& uv) {
  const std::optional<SplineParameter> p = locator.locate(uv);
  if (!p) return std::nullopt;
  return space.evaluate_in_chart(control, p->face, p->barycentric, locator.chart());
}

}  // namespace msp
