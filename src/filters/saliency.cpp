#include "robicp/filters/saliency.hpp"

#include <algorithm>
#include <limits>
#include <memory>

#include "tensor_voting.hpp"

namespace robicp {

void SaliencyFilter::apply(PointCloud& cloud, Rng& /*rng*/) const {
  if (cloud.empty()) return;
  const tv::Neighbours nb = tv::neighbours_of(cloud.points, o_.k);
  const tv::Saliencies first = tv::decompose(tv::ball_vote(cloud.points, nb, o_.sigma));
  const tv::Tensors tokens = tv::sticks_and_plates(first, nb.k);
  const tv::Saliencies s = tv::decompose(tv::closed_form_vote(cloud.points, nb, o_.sigma, tokens));
  tv::write_saliencies(cloud, s, nb.k, o_.keep_normals, o_.keep_tensors);
  if (!o_.keep_labels) return;
  // libpointmatcher's label: the largest of pointness, curveness - pointness, surfaceness - curveness.
  Eigen::MatrixXf labels(1, cloud.size());
  for (Index i = 0; i < cloud.size(); ++i)
    labels(0, i) = tv::label_of(s.ball[i], s.plate[i] - s.ball[i], s.stick[i] - s.plate[i]);
  cloud.set_descriptor("labels", std::move(labels));
}

ModuleSpec SaliencyFilter::spec() {
  constexpr double inf = std::numeric_limits<double>::infinity();
  return {"SaliencyDataPointsFilter",
          "Tensor voting: surfaceness, curveness and pointness of each point, with normals and labels",
          {int_param("k", 50, "neighbours, the point itself included", 6, 4294967295.0),
           double_param("sigma", 0.2, "scale of the votes (m)", 0, inf),
           bool_param("keepNormals", true, "set the normals and add 'tangents'"),
           bool_param("keepLabels", true, "add 'labels': 1 point, 2 curve, 3 surface"),
           bool_param("keepTensors", true, "add 'sticks' (4), 'plates' (7) and 'balls' (1)")}};
}

std::unique_ptr<DataFilter> SaliencyFilter::create(const Params& p) {
  SaliencyOptions o;
  o.k = static_cast<int>(std::min<long>(p.get_int("k"), 2147483647L));
  o.sigma = static_cast<float>(p.get_double("sigma"));
  o.keep_normals = p.get_bool("keepNormals");
  o.keep_labels = p.get_bool("keepLabels");
  o.keep_tensors = p.get_bool("keepTensors");
  return std::make_unique<SaliencyFilter>(o);
}

}  // namespace robicp
