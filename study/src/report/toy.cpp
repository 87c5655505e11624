#include "robicp/study/report/toy.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <map>

#include "robicp/error.hpp"
#include "robicp/outliers/robust_filter.hpp"
#include "robicp/outliers/scale.hpp"
#include "robicp/outliers/trimming.hpp"
#include "robicp/outliers/weights.hpp"
#include "robicp/util/random.hpp"

namespace robicp::study::report {

namespace {
// The shared shape: a gentle wave with a bump, so the registration is constrained in x.
Eigen::Vector2d curve(double x) { return {x, 0.5 * std::sin(1.2 * x) + 0.8 * std::exp(-(x - 3.5) * (x - 3.5))}; }

Eigen::Matrix2Xd sample_curve(double from, double to, double step, double noise, Rng& rng) {
  const int n = static_cast<int>(std::floor((to - from) / step)) + 1;
  Eigen::Matrix2Xd m(2, n);
  for (int i = 0; i < n; ++i)
    m.col(i) = curve(from + i * step) + noise * Eigen::Vector2d(rng.normal(), rng.normal());
  return m;
}

std::vector<double> nearest_errors(const Toy& t, const Eigen::Matrix2Xd& reading, std::vector<int>* match) {
  std::vector<double> d(reading.cols());
  if (match) match->assign(reading.cols(), 0);
  for (Eigen::Index i = 0; i < reading.cols(); ++i) d[i] = nearest(t.reference, reading.col(i), match ? &(*match)[i] : nullptr);
  return d;
}

Eigen::ArrayXf as_floats(const std::vector<double>& v) {
  Eigen::ArrayXf a(static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) a[static_cast<Eigen::Index>(i)] = static_cast<float>(v[i]);
  return a;
}

// Weighted 2D Kabsch: the rigid motion taking `from` onto `to`.
Eigen::Isometry2d weighted_fit(const Eigen::Matrix2Xd& from, const Eigen::Matrix2Xd& to, const Eigen::VectorXd& w) {
  const double sw = w.sum();
  if (!(sw > 0)) return Eigen::Isometry2d::Identity();
  const Eigen::Vector2d cf = from * w / sw, ct = to * w / sw;
  const Eigen::Matrix2d H = (from.colwise() - cf) * w.asDiagonal() * (to.colwise() - ct).transpose();
  const double angle = std::atan2(H(0, 1) - H(1, 0), H(0, 0) + H(1, 1));
  Eigen::Isometry2d T = Eigen::Isometry2d::Identity();
  T.linear() = Eigen::Rotation2Dd(angle).toRotationMatrix();
  T.translation() = ct - T.linear() * cf;
  return T;
}
}  // namespace

double nearest(const Eigen::Matrix2Xd& points, const Eigen::Vector2d& p, int* index) {
  Eigen::Index i = 0;
  const double d2 = (points.colwise() - p).colwise().squaredNorm().minCoeff(&i);
  if (index) *index = static_cast<int>(i);
  return std::sqrt(d2);
}

Toy make_toy(std::uint64_t seed) {
  Rng rng(seed);
  Toy t;
  t.reference = sample_curve(0.0, 6.0, 0.12, 0.015, rng);
  const Eigen::Matrix2Xd reading = sample_curve(2.45, 8.45, 0.12, 0.015, rng);  // 3.55 m of 6 overlap
  const double angle = rng.uniform(-10.0, 10.0) * 3.14159265358979323846 / 180.0;
  const double r = 0.35 * std::sqrt(rng.uniform()), heading = rng.uniform(0.0, 6.283185307179586);
  const Eigen::Vector2d centre = reading.rowwise().mean();
  Eigen::Isometry2d P = Eigen::Isometry2d::Identity();
  P.translate(centre + r * Eigen::Vector2d(std::cos(heading), std::sin(heading))).rotate(angle).translate(-centre);
  t.reading = P * reading;
  t.final_reading = t.reading;
  t.initial_errors = nearest_errors(t, t.reading, &t.initial_match);
  return t;
}

std::function<double(double)> toy_weight(const std::string& f, double p, const std::vector<double>& errors) {
  std::vector<float> scratch;
  const Eigen::ArrayXf d = as_floats(errors);
  const double mad = usable_scale(mad_scale(d, scratch));
  using namespace robust;
  if (f == "L2") return [](double) { return 1.0; };
  if (f == "L1") return [](double e) { return l1(e); };
  if (f == "Huber MAD") return [=](double e) { return huber(e / mad, p); };
  if (f == "Cauchy") return [=](double e) { return cauchy(e, p); };
  if (f == "Cauchy MAD") return [=](double e) { return cauchy(e / mad, p); };
  if (f == "Cauchy Berg") {
    const double s = usable_scale(berg_initial_scale(d, scratch));
    return [=](double e) { return cauchy(e / s, kBergCauchyTuning); };
  }
  if (f == "SC MAD") return [=](double e) { return sc(e / mad, p); };
  if (f == "GM MAD") return [=](double e) { return gm(e / mad, p); };
  if (f == "Welsch MAD") return [=](double e) { return welsch(e / mad, p); };
  if (f == "Tukey MAD") return [=](double e) { return tukey(e / mad, p); };
  if (f == "Student") return [=](double e) { return student(e, p); };
  if (f == "Max. Dist.") return [=](double e) { return maxdist(e, p); };
  if (f == "Trim" || f == "Median" || f == "Var. Trim.") {
    const double t = f == "Trim" ? trim_threshold(d, p, scratch) : f == "Median" ? trim_threshold(d, 0.5, scratch) : optimize_overlap(d, 0.4, 1.0, p, scratch).threshold;
    return [=](double e) { return e <= t ? 1.0 : 0.0; };
  }
  throw Error("no weight function for the filter '" + f + "'");
}

void register_toy(Toy& t, const std::string& filter, double parameter, int iterations) {
  Eigen::Matrix2Xd reading = t.reading;
  for (int it = 0; it < iterations; ++it) {
    std::vector<int> match;
    const std::vector<double> d = nearest_errors(t, reading, &match);
    const auto w = toy_weight(filter, parameter, d);
    Eigen::VectorXd weights(reading.cols());
    Eigen::Matrix2Xd target(2, reading.cols());
    for (Eigen::Index i = 0; i < reading.cols(); ++i) {
      weights[i] = w(d[i]);
      target.col(i) = t.reference.col(match[i]);
    }
    const Eigen::Isometry2d step = weighted_fit(reading, target, weights);
    reading = step * reading;
    // The paper's differential checker, in toy units: stop below 0.1 mm and 0.1 mrad.
    if (step.translation().norm() < 1e-4 && std::abs(Eigen::Rotation2Dd(step.linear()).angle()) < 1e-4) break;
  }
  t.final_reading = reading;
}

}  // namespace robicp::study::report
