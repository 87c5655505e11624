#include "robicp/view/render.hpp"

#include <algorithm>
#include <cmath>

namespace robicp::view {

Rgb viridis(float t) {
  static constexpr Rgb stops[] = {{68, 1, 84},    {71, 44, 122},  {59, 82, 139},   {44, 113, 142}, {33, 145, 140},
                                  {40, 174, 128}, {94, 201, 98}, {170, 220, 50}, {253, 231, 37}};
  const float x = std::clamp(std::isfinite(t) ? t : 0.0f, 0.0f, 1.0f) * 8;
  const int i = std::min(static_cast<int>(x), 7);
  const float f = x - static_cast<float>(i);
  Rgb c;
  for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(std::lround(stops[i][k] + f * (stops[i + 1][k] - stops[i][k])));
  return c;
}

namespace {
Eigen::Vector2f plane(const Eigen::Vector3f& p, ViewAxis axis) {
  return axis == ViewAxis::Top ? Eigen::Vector2f(p.x(), p.y()) : Eigen::Vector2f(p.x(), p.z());
}
}  // namespace

Eigen::Vector2i Projection::pixel(const Eigen::Vector3f& p) const {
  const Eigen::Vector2f d = (plane(p, axis) - centre) * pixels_per_metre;
  return {static_cast<int>(std::floor(width / 2.0f + d.x())), static_cast<int>(std::floor(height / 2.0f - d.y()))};
}

Projection fit(const std::vector<const Eigen::Matrix3Xf*>& clouds, ViewAxis axis, int width, int height,
               int margin) {
  Eigen::Vector2f lo = Eigen::Vector2f::Constant(INFINITY), hi = -lo;
  for (const Eigen::Matrix3Xf* cloud : clouds)
    for (Eigen::Index i = 0; i < cloud->cols(); ++i) {
      const Eigen::Vector2f q = plane(cloud->col(i), axis);
      if (!q.allFinite()) continue;
      lo = lo.cwiseMin(q), hi = hi.cwiseMax(q);
    }
  Projection pr{axis, width, height, Eigen::Vector2f::Zero(), 1};
  if (!(lo.array() <= hi.array()).all()) return pr;
  const Eigen::Vector2f extent = (hi - lo).cwiseMax(1e-6f);
  pr.centre = (lo + hi) / 2;
  pr.pixels_per_metre = std::min((width - 2 * margin) / extent.x(), (height - 2 * margin) / extent.y());
  return pr;
}

void draw_panel(Image& image, const Projection& pr, const Eigen::Matrix3Xf& reference,
                const Eigen::Matrix3Xf& reading, const Eigen::ArrayXf& weights) {
  for (Eigen::Index i = 0; i < reference.cols(); ++i) {
    const Eigen::Vector2i p = pr.pixel(reference.col(i));
    image.set(p.x(), p.y(), kReferenceGrey);
  }
  std::vector<Eigen::Index> order(static_cast<size_t>(reading.cols()));
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<Eigen::Index>(i);
  // Low weights first, so the trusted points stay visible where they overlap.
  std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return weights[a] < weights[b]; });
  std::vector<Eigen::Vector2i> rejected;
  for (const Eigen::Index i : order) {
    const Eigen::Vector2i p = pr.pixel(reading.col(i));
    if (weights[i] <= kRejectedWeight) {
      rejected.push_back(p);
      continue;
    }
    image.fill_rect(p.x(), p.y(), 2, 2, viridis(weights[i]));
  }
  for (const Eigen::Vector2i& p : rejected)
    for (int d = -1; d <= 1; ++d) image.set(p.x() + d, p.y() + d, kRejectedRed), image.set(p.x() + d, p.y() - d, kRejectedRed);
}

namespace {
constexpr int kGap = 6, kMargin = 8, kBarHeight = 14, kTick = 5;

void draw_frame(Image& image, int x0, int y0, int w, int h) {
  const Rgb frame{210, 210, 210};
  image.fill_rect(x0, y0, w, 1, frame), image.fill_rect(x0, y0 + h - 1, w, 1, frame);
  image.fill_rect(x0, y0, 1, h, frame), image.fill_rect(x0 + w - 1, y0, 1, h, frame);
}

// The weights' colour bar from 0 (left) to 1 (right) with five ticks under it, then the rejected swatch.
void draw_legend(Image& image, int x0, int y0, int width) {
  const int bar = width - 3 * kBarHeight;
  for (int u = 0; u < bar; ++u)
    image.fill_rect(x0 + u, y0, 1, kBarHeight, viridis(static_cast<float>(u) / static_cast<float>(bar - 1)));
  for (int k = 0; k <= 4; ++k) image.fill_rect(x0 + k * (bar - 1) / 4, y0 + kBarHeight, 1, kTick, {0, 0, 0});
  image.fill_rect(x0 + width - 2 * kBarHeight, y0, 2 * kBarHeight, kBarHeight, kRejectedRed);
}
}  // namespace

Image render(const std::vector<Scene>& scenes, int size) {
  const int columns = std::max<int>(1, static_cast<int>(scenes.size()));
  const int width = columns * size + (columns + 1) * kGap;
  const int side_height = size / 2;  // a scan's height is a fraction of its extent
  const int height = 2 * size + side_height + 5 * kGap + kBarHeight + kTick;
  Image image(width, height, kBackground);
  std::vector<const Eigen::Matrix3Xf*> all;
  for (const Scene& s : scenes) all.insert(all.end(), {&s.reference, &s.before, &s.after});
  const Projection top = fit(all, ViewAxis::Top, size, size, kMargin);
  const Projection side = fit(all, ViewAxis::Side, size, side_height, kMargin);
  for (size_t c = 0; c < scenes.size(); ++c) {
    const Scene& s = scenes[c];
    const int x = kGap + static_cast<int>(c) * (size + kGap);
    const Projection* rows[] = {&top, &top, &side};
    const Eigen::Matrix3Xf* readings[] = {&s.before, &s.after, &s.after};
    for (int r = 0; r < 3; ++r) {
      Image panel(size, rows[r]->height, kBackground);
      draw_panel(panel, *rows[r], s.reference, *readings[r], s.weights);
      draw_frame(panel, 0, 0, size, rows[r]->height);
      image.paste(panel, x, kGap + r * (size + kGap));
    }
  }
  draw_legend(image, kGap, 2 * size + side_height + 4 * kGap, std::min(width - 2 * kGap, size));
  return image;
}

}  // namespace robicp::view
