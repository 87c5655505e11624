#include "robicp/filters/normal_space.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "keep_if.hpp"
#include "util/descriptors.hpp"

namespace robicp {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Bucket of a normal: row floor(theta / eps) of ceil(pi / eps), column floor(phi / eps) of ceil(2 pi / eps)
// (libpointmatcher's NormalSpace.cpp). A polar angle of pi stays in the last row (libpointmatcher moves it to
// the first, the opposite pole); an azimuth of 2 pi wraps to column 0.
size_t bucket_of(const Eigen::Vector3f& n, double eps, size_t rows, size_t cols) {
  const double x = n.x(), y = n.y(), z = n.z();
  const double theta = std::atan2(std::hypot(x, y), z);  // acos(z) for a unit normal, and never NaN
  double phi = std::atan2(y, x);
  if (phi < 0) phi += 2 * kPi;
  const size_t row = std::min(rows - 1, static_cast<size_t>(theta / eps));
  size_t col = static_cast<size_t>(phi / eps);
  if (col >= cols) col = 0;
  return row * cols + col;
}

// Point ids grouped by bucket: bucket b holds ids[begin[b] .. begin[b + 1]).
struct Buckets {
  std::vector<Index> ids;
  std::vector<size_t> begin;
};

Buckets bucket_points(const Matrix3Xf& normals, double eps) {
  const size_t rows = static_cast<size_t>(std::ceil(kPi / eps)), cols = static_cast<size_t>(std::ceil(2 * kPi / eps));
  std::vector<size_t> of(static_cast<size_t>(normals.cols()));
  Buckets b;
  b.begin.assign(rows * cols + 1, 0);
  for (Index i = 0; i < normals.cols(); ++i) ++b.begin[(of[i] = bucket_of(normals.col(i), eps, rows, cols)) + 1];
  for (size_t k = 0; k + 1 < b.begin.size(); ++k) b.begin[k + 1] += b.begin[k];
  std::vector<size_t> next(b.begin.begin(), b.begin.end() - 1);
  b.ids.resize(of.size());
  for (Index i = 0; i < normals.cols(); ++i) b.ids[next[of[i]]++] = i;
  return b;
}

}  // namespace

NormalSpaceFilter::NormalSpaceFilter(Index nb_sample, std::uint64_t seed, double epsilon)
    : nb_sample_(nb_sample), seed_(seed), epsilon_(epsilon) {}

void NormalSpaceFilter::apply(PointCloud& cloud, Rng& rng) const {
  const Matrix3Xf& normals = require_normals(cloud, name());
  if (nb_sample_ >= cloud.size()) return;
  // libpointmatcher seeds its own std::mt19937 from `seed` on every call; here `seed` salts a stream drawn from
  // the chain's Rng, so the sample depends on both and a chain run from one seed is reproducible.
  Rng draw(derive_seed(rng.next(), seed_));
  Buckets b = bucket_points(normals, epsilon_);
  std::vector<size_t> open, end;  // the non-empty buckets, and the end of each one's remaining ids
  for (size_t k = 0; k + 1 < b.begin.size(); ++k)
    if (b.begin[k + 1] > b.begin[k]) open.push_back(k);
  end.assign(b.begin.begin() + 1, b.begin.end());
  std::vector<Index> keep;
  keep.reserve(static_cast<size_t>(nb_sample_));
  for (Index s = 0; s < nb_sample_; ++s) {
    const size_t slot =
        std::min(open.size() - 1, static_cast<size_t>(draw.uniform() * static_cast<double>(open.size())));
    const size_t k = open[slot], left = end[k] - b.begin[k];
    const size_t pick =
        b.begin[k] + std::min(left - 1, static_cast<size_t>(draw.uniform() * static_cast<double>(left)));
    keep.push_back(b.ids[pick]);
    std::swap(b.ids[pick], b.ids[--end[k]]);
    if (end[k] == b.begin[k]) open[slot] = open.back(), open.pop_back();
  }
  keep_ids(cloud, std::move(keep));  // in the cloud's order (libpointmatcher's column swaps scramble it)
}

ModuleSpec NormalSpaceFilter::spec() {
  return {"NormalSpaceDataPointsFilter",
          "Subsampling: nbSample points spread evenly over the directions of their normals; needs normals",
          {int_param("nbSample", 5000, "number of points to keep", 1, 4294967295.0),
           int_param("seed", 1, "salt of the random draws (mixed with the chain's seed)", 0, 4294967295.0),
           double_param("epsilon", 0.09817477042, "angular step of the buckets (rad; pi/32)", 0.04908738521,
                        3.14159265359)}};
}

std::unique_ptr<DataFilter> NormalSpaceFilter::create(const Params& p) {
  return std::make_unique<NormalSpaceFilter>(static_cast<Index>(p.get_int("nbSample")),
                                             static_cast<std::uint64_t>(p.get_int("seed")), p.get_double("epsilon"));
}

}  // namespace robicp
