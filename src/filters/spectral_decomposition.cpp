#include "robicp/filters/spectral_decomposition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include "keep_if.hpp"
#include "tensor_voting.hpp"

namespace robicp {

namespace {

struct Vote {
  tv::Neighbours nb;
  tv::Saliencies s;
};

// Unit balls voting in closed form over the current cloud.
Vote ball_vote(const Matrix3Xf& pts, int k, float sigma) {
  Vote v{tv::neighbours_of(pts, k), {}};
  v.s = tv::decompose(tv::closed_form_vote(pts, v.nb, sigma, tv::identities(pts.cols())));
  return v;
}

// One thinning rule of libpointmatcher's SpectralDecomposition: a point is kept if one of its eigenvalues
// (divided by k) is below its factor times xi, or else with probability `chance`.
struct Thinning {
  double f1, f2, f3, chance;
};

// Applies the rule to the cloud, with the eigenvalues l (3 x N, divided by k) thinned alongside.
void thin(PointCloud& cloud, Eigen::Matrix3Xf& l, const Thinning& t, double xi, Rng& rng) {
  std::vector<Index> keep;
  for (Index i = 0; i < cloud.size(); ++i) {
    const double u = rng.uniform();  // one draw per point, kept or not
    if (l(0, i) < t.f1 * xi || l(1, i) < t.f2 * xi || l(2, i) < t.f3 * xi || u < t.chance) keep.push_back(i);
  }
  if (static_cast<Index>(keep.size()) == cloud.size()) return;
  cloud.select(keep);
  l = l(Eigen::all, keep).eval();
}

// |l1|, |l2|, |l3| of each tensor, from its saliencies.
Eigen::Matrix3Xf eigenvalues(const tv::Saliencies& s) {
  Eigen::Matrix3Xf l(3, s.size());
  l.row(2) = s.ball;
  l.row(1) = s.plate + s.ball;
  l.row(0) = s.stick + l.row(1);
  return l;
}

// Drops the points whose saliency of their own kind (the largest) is in the lowest 10 % of its range.
void remove_outliers(PointCloud& cloud, const tv::Saliencies& s) {
  const auto threshold = [](const Eigen::RowVectorXf& v) {
    return v.minCoeff() + 0.1f * (v.maxCoeff() - v.minCoeff());
  };
  const float th_ball = threshold(s.ball), th_plate = threshold(s.plate), th_stick = threshold(s.stick);
  keep_if(cloud, [&](Index i) {
    const float label = tv::label_of(s.ball[i], s.plate[i], s.stick[i]);
    return label == 1 ? s.ball[i] >= th_ball : label == 2 ? s.plate[i] >= th_plate : s.stick[i] >= th_stick;
  });
}

}  // namespace

double SpectralDecompositionFilter::expected_decay(int dim, double sigma, double r) {
  const double e = std::exp(-r * r / sigma), erf_term = std::sqrt(M_PI * sigma) * std::erf(r / std::sqrt(sigma));
  if (dim == 1) return erf_term / (2 * r);                                    // (1/r) int_0^r exp(-x^2/s) dx
  if (dim == 2) return sigma * (1 - e) / (r * r);                             // (2/r^2) int_0^r x exp(-x^2/s) dx
  if (dim == 3) return 3 * sigma * (erf_term - 2 * r * e) / (4 * r * r * r);  // (3/r^3) int_0^r x^2 exp(.) dx
  return 1;
}

void SpectralDecompositionFilter::apply(PointCloud& cloud, Rng& rng) const {
  if (cloud.empty() || o_.k > cloud.size()) return;  // too few points to vote: left as it is
  Vote v = ball_vote(cloud.points, o_.k, o_.sigma);
  const double xi_ball = expected_decay(3, o_.sigma, o_.radius), xi_surface = expected_decay(2, o_.sigma, o_.radius),
               xi_curve = expected_decay(1, o_.sigma, o_.radius);
  Index before = cloud.size();
  for (int round = 1;; ++round) {
    Eigen::Matrix3Xf l = eigenvalues(v.s) / static_cast<float>(std::max(1, v.nb.k));
    thin(cloud, l, {5.0 / 6, 5.0 / 6, 5.0 / 6, 0.2}, xi_ball, rng);
    thin(cloud, l, {1, 1, 0.5, 0.5}, xi_curve, rng);
    thin(cloud, l, {1, 0.75, 0.75, 0.5}, xi_surface, rng);
    v = ball_vote(cloud.points, o_.k, o_.sigma);
    const bool converged = before - cloud.size() < 5 || round >= o_.it_max || o_.k >= cloud.size();
    before = cloud.size();
    if (converged) break;
  }
  const tv::Tensors tokens = tv::sticks_and_plates(v.s, v.nb.k);
  const tv::Saliencies s = tv::decompose(tv::closed_form_vote(cloud.points, v.nb, o_.sigma, tokens));
  tv::write_saliencies(cloud, s, v.nb.k, o_.keep_normals, o_.keep_tensors);
  if (o_.keep_lambdas) {
    const Eigen::Matrix3Xf l = eigenvalues(s);
    cloud.set_descriptor("lambda1", l.row(0)), cloud.set_descriptor("lambda2", l.row(1));
    cloud.set_descriptor("lambda3", l.row(2));
  }
  if (o_.keep_labels) {
    Eigen::MatrixXf labels(1, cloud.size());
    for (Index i = 0; i < cloud.size(); ++i) labels(0, i) = tv::label_of(s.ball[i], s.plate[i], s.stick[i]);
    cloud.set_descriptor("labels", std::move(labels));
  }
  remove_outliers(cloud, s);
}

ModuleSpec SpectralDecompositionFilter::spec() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return {"SpectralDecompositionDataPointsFilter",
          "Tensor-voting saliencies, with over-dense points, curves and surfaces thinned to a uniform density",
          {int_param("k", 50, "neighbours, the point itself included", 6, 4294967295.0),
           double_param("sigma", 0.2, "scale of the votes", 0, inf),
           double_param("radius", 0.4, "scale of the uniform distribution the densities are compared with", 0, inf),
           int_param("itMax", 10, "most thinning rounds", 1, 4294967295.0),
           bool_param("keepNormals", true, "set the normals and add 'tangents'"),
           bool_param("keepLabels", true, "add 'labels': 1 point, 2 curve, 3 surface"),
           bool_param("keepLambdas", true, "add 'lambda1', 'lambda2', 'lambda3'"),
           bool_param("keepTensors", true, "add 'sticks' (4), 'plates' (7) and 'balls' (1)")}};
}

std::unique_ptr<DataFilter> SpectralDecompositionFilter::create(const Params& p) {
  SpectralDecompositionOptions o;
  o.k = static_cast<int>(std::min<long>(p.get_int("k"), 2147483647L));
  o.sigma = static_cast<float>(p.get_double("sigma"));
  o.radius = static_cast<float>(p.get_double("radius"));
  o.it_max = static_cast<int>(std::min<long>(p.get_int("itMax"), 2147483647L));
  o.keep_normals = p.get_bool("keepNormals");
  o.keep_labels = p.get_bool("keepLabels");
  o.keep_lambdas = p.get_bool("keepLambdas");
  o.keep_tensors = p.get_bool("keepTensors");
  return std::make_unique<SpectralDecompositionFilter>(o);
}

}  // namespace robicp
