#pragma once
// The correspondence gate of streaming odometry, adapted to how wrong the motion model has been: KISS-ICP's
// adaptive threshold (Vizzo et al., RA-L 2023, Sec. III-C). Each registration's correction of its prior is
// turned into the largest displacement it causes within `max_range` of the scanner; the gate is three times
// the RMS of those displacements (only corrections above `min_motion` count, so standing still does not
// shrink it to zero).
#include <Eigen/Geometry>

namespace robicp::mapping {

struct GateOptions {
  double initial = 2.0;     // m, until a correction larger than min_motion was seen
  double min_motion = 0.1;  // m: smaller corrections are not evidence of the model's error
  double max_range = 100;   // m: the scans' reach, where a rotation error displaces points most
  double sigmas = 3;        // gate = sigmas * RMS displacement
};

class AdaptiveGate {
 public:
  explicit AdaptiveGate(GateOptions options = {});
  // The registration moved the scan from `prior` to `registered` (both scanner -> world).
  void update(const Eigen::Isometry3d& prior, const Eigen::Isometry3d& registered);
  // The model's RMS displacement (m); GateOptions::initial / sigmas before any sample.
  double sigma() const;
  // The matcher's maximum distance for the next scan (m).
  double distance() const { return options_.sigmas * sigma(); }
  const GateOptions& options() const { return options_; }

 private:
  GateOptions options_;
  double sum_squares_ = 0;
  long samples_ = 0;
};

// The largest displacement within `max_range` m of the scanner that `correction` causes: its translation plus
// the chord that its rotation sweeps at that range, 2 r sin(theta / 2) (KISS-ICP, Sec. III-C).
double correction_displacement(const Eigen::Isometry3d& correction, double max_range);

}  // namespace robicp::mapping
