#include "robicp/pipeline/trace.hpp"

namespace robicp {

IterationObserver RegistrationTrace::observer() {
  return [this](const IterationView& view) { record(view); };
}

void RegistrationTrace::record(const IterationView& view) {
  if (iterations_.empty() && view.reading) reading_ = *view.reading;  // the loop shows one reading throughout
  IterationRecord r;
  r.iteration = view.iteration;
  r.transform = view.transform;
  r.scale = view.scale;
  if (view.reading_ids) r.reading_ids = *view.reading_ids;
  if (view.reference_ids) r.reference_ids = *view.reference_ids;
  if (view.weights) r.weights = *view.weights;
  iterations_.push_back(std::move(r));
}

Eigen::ArrayXf RegistrationTrace::point_weights(size_t iteration) const {
  const IterationRecord& r = iterations_.at(iteration);
  const Index n = reading_.size();
  Eigen::ArrayXf sum = Eigen::ArrayXf::Zero(n), count = Eigen::ArrayXf::Zero(n);
  for (size_t j = 0; j < r.reading_ids.size() && j < static_cast<size_t>(r.weights.size()); ++j) {
    sum[r.reading_ids[j]] += r.weights[static_cast<Index>(j)];
    count[r.reading_ids[j]] += 1;
  }
  return (count > 0).select(sum / count.max(1), -1.0f);
}

}  // namespace robicp
