#include "robicp/outliers/generic_descriptor.hpp"

#include <algorithm>
#include <limits>

#include "outliers/filter_checks.hpp"

namespace robicp {

namespace {
constexpr const char* kName = "GenericDescriptorOutlierFilter";
}  // namespace

GenericDescriptorOutlierFilter::GenericDescriptorOutlierFilter(Config config)
    : config_(std::move(config)), threshold_(static_cast<float>(config_.threshold)) {
  filter_checks::require(config_.threshold > 0, kName, "parameter 'threshold' must be > 0");
  filter_checks::require(!config_.descriptor.empty(), kName, "parameter 'descName' must name a descriptor");
}

MatchNeeds GenericDescriptorOutlierFilter::match_needs() const {
  MatchNeeds n;
  (config_.of_reading ? n.reading_descriptors : n.reference_descriptors).push_back({config_.descriptor, 1});
  return n;
}

void GenericDescriptorOutlierFilter::apply(const Eigen::ArrayXf& errors, OutlierState& state,
                                           Eigen::ArrayXf& weights) const {
  if (filter_checks::nothing_to_do(kName, errors, weights)) return;
  const MatchView& v = filter_checks::matches_of(kName, state, errors.size());
  const Eigen::MatrixXf& desc = v.descriptor(config_.of_reading, config_.descriptor, kName);
  const std::vector<int>& ids = config_.of_reading ? *v.reading_ids : *v.reference_ids;
  const Eigen::Index n = errors.size();
  if (!config_.soft) {
    for (Eigen::Index m = 0; m < n; ++m) {
      const float d = desc(0, ids[m]);
      weights[m] *= (config_.larger_than ? d > threshold_ : d < threshold_) ? 1.f : 0.f;
    }
    return;
  }
  float top = -std::numeric_limits<float>::infinity();
  for (Eigen::Index m = 0; m < n; ++m) top = std::max(top, desc(0, ids[m]));
  if (!(top > 0)) {
    weights.setZero();
    return;
  }
  for (Eigen::Index m = 0; m < n; ++m) weights[m] *= desc(0, ids[m]) / top;
}

ModuleSpec GenericDescriptorOutlierFilter::spec() {
  const double inf = std::numeric_limits<double>::infinity();
  return {"GenericDescriptorOutlierFilter",
          "Weighs matches by a 1-row descriptor of the reference or the reading: its value (soft) or a threshold",
          {choice_param("source", "reference", {"reference", "reading"}, "cloud whose descriptor weighs the match"),
           string_param("descName", "none", "the 1-row descriptor"),
           bool_param("useSoftThreshold", false, "1: the weight is the value divided by the largest one; 0: 0 or 1"),
           bool_param("useLargerThan", true, "hard weights: 1 keeps values > threshold, 0 keeps values < threshold"),
           double_param("threshold", 0.1, "threshold of the hard weights", 0, inf, true, false)}};
}

std::unique_ptr<OutlierFilter> GenericDescriptorOutlierFilter::create(const Params& p) {
  Config c;
  c.of_reading = p.get_string("source") == "reading";
  c.descriptor = p.get_string("descName");
  c.soft = p.get_bool("useSoftThreshold");
  c.larger_than = p.get_bool("useLargerThan");
  c.threshold = p.get_double("threshold");
  return std::make_unique<GenericDescriptorOutlierFilter>(std::move(c));
}

}  // namespace robicp
