#include "robicp/datasets/derived_pair.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "robicp/datasets/perturbation.hpp"
#include "robicp/error.hpp"
#include "robicp/util/random.hpp"

namespace robicp::study {

namespace {
// Everything random is drawn once per point, so every band width tried sees the same samples and noise.
struct Draws {
  std::vector<double> rank;  // quantile of the point along the split direction, in [0, 1]
  std::vector<bool> keep_ref, keep_read;
  std::vector<double> noise_ref, noise_read;  // range offsets (m)
};

void check_options(const PointCloud& scan, const DerivedPairOptions& o) {
  if (scan.count_non_finite() == scan.size()) throw Error("derive_pair: the scan has no finite point");
  if (!(o.overlap > 0 && o.overlap <= 1)) throw Error("derive_pair: overlap must be in (0, 1]");
  if (!(o.keep_ratio > 0 && o.keep_ratio <= 1)) throw Error("derive_pair: keep_ratio must be in (0, 1]");
  if (!(o.range_noise >= 0)) throw Error("derive_pair: range_noise must be >= 0");
  if (!(o.direction.norm() > 0)) throw Error("derive_pair: direction must be non-zero");
}

Draws draw(const PointCloud& scan, const DerivedPairOptions& o) {
  const Index n = scan.size();
  const Eigen::Vector3f d = o.direction.normalized().cast<float>();
  std::vector<float> key(static_cast<std::size_t>(n));  // non-finite points last: NaN would break the sort
  for (Index i = 0; i < n; ++i)
    key[static_cast<std::size_t>(i)] =
        scan.points.col(i).allFinite() ? scan.points.col(i).dot(d) : std::numeric_limits<float>::infinity();
  std::vector<Index> order(static_cast<std::size_t>(n));
  std::iota(order.begin(), order.end(), Index{0});
  std::stable_sort(order.begin(), order.end(), [&](Index a, Index b) {
    return key[static_cast<std::size_t>(a)] < key[static_cast<std::size_t>(b)];
  });
  Draws w;
  w.rank.resize(order.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    w.rank[static_cast<std::size_t>(order[k])] = n > 1 ? static_cast<double>(k) / static_cast<double>(n - 1) : 0.0;
  Rng keep(derive_seed(o.seed, 1)), noise(derive_seed(o.seed, 2));
  for (Index i = 0; i < n; ++i) {
    const bool finite = scan.points.col(i).allFinite();
    w.keep_ref.push_back(keep.uniform() < o.keep_ratio && finite);
    w.keep_read.push_back(keep.uniform() < o.keep_ratio && finite);
    w.noise_ref.push_back(o.range_noise * noise.normal());
    w.noise_read.push_back(o.range_noise * noise.normal());
  }
  return w;
}

// Reference = ranks [0, 1 - b], reading = ranks [b, 1]: they share the band [b, 1 - b].
std::vector<Index> crop(const Draws& w, double b, bool reference) {
  std::vector<Index> ids;
  for (std::size_t i = 0; i < w.rank.size(); ++i) {
    const bool in = reference ? w.rank[i] <= 1 - b : w.rank[i] >= b;
    if (in && (reference ? w.keep_ref[i] : w.keep_read[i])) ids.push_back(static_cast<Index>(i));
  }
  return ids;
}

// The points of `ids`, each moved along its ray from the sensor by its range offset.
Matrix3Xf noisy(const PointCloud& scan, const std::vector<Index>& ids, const std::vector<double>& offsets,
                const Eigen::Vector3d& origin) {
  Matrix3Xf out(3, static_cast<Index>(ids.size()));
  const Eigen::Vector3f o = origin.cast<float>();
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const Eigen::Vector3f p = scan.points.col(ids[k]);
    const float range = (p - o).norm();
    const float off = static_cast<float>(offsets[static_cast<std::size_t>(ids[k])]);
    out.col(static_cast<Index>(k)) = range > 0 ? Eigen::Vector3f(p + off * (p - o) / range) : p;
  }
  return out;
}

double measure(const PointCloud& scan, const Draws& w, double b, const DerivedPairOptions& o) {
  const OverlapReference ref(noisy(scan, crop(w, b, true), w.noise_ref, o.sensor_origin), o.measure);
  return ref.overlap(noisy(scan, crop(w, b, false), w.noise_read, o.sensor_origin));
}

// Band parameter b in [0, 0.5] whose measured overlap is closest to the target; overlap falls as b grows.
double search_band(const PointCloud& scan, const Draws& w, const DerivedPairOptions& o) {
  double lo = 0, hi = 0.5, best = 0, best_gap = std::abs(measure(scan, w, 0, o) - o.overlap);
  for (int it = 0; it < 30 && best_gap > 1e-3; ++it) {
    const double b = 0.5 * (lo + hi), f = measure(scan, w, b, o);
    if (std::abs(f - o.overlap) < best_gap) {
      best = b;
      best_gap = std::abs(f - o.overlap);
    }
    if (f > o.overlap)
      lo = b;
    else
      hi = b;
  }
  return best;
}
}  // namespace

DerivedPair derive_pair(const PointCloud& scan, const DerivedPairOptions& options) {
  check_options(scan, options);
  const Draws w = draw(scan, options);
  const double b = search_band(scan, w, options);
  DerivedPair pair;
  pair.reference_ids = crop(w, b, true);
  pair.reading_ids = crop(w, b, false);
  pair.reference = scan;
  pair.reference.select(pair.reference_ids);
  pair.reference.points = noisy(scan, pair.reference_ids, w.noise_ref, options.sensor_origin);
  pair.reading = scan;
  pair.reading.select(pair.reading_ids);
  pair.reading.points = noisy(scan, pair.reading_ids, w.noise_read, options.sensor_origin);
  pair.overlap = OverlapReference(pair.reference.points, options.measure).overlap(pair.reading.points);
  pair.truth = random_perturbation(derive_seed(options.seed, 3), options.max_translation, options.max_angle_deg);
  pair.reading.transform(pair.truth.inverse());  // so truth * reading lands back in the scan's frame
  return pair;
}

}  // namespace robicp::study
