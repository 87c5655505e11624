#pragma once
// The built-in simulator as a Dataset: a seeded environment, a walk of scan poses through it, and
// scans cast on demand, each deterministic from (seed, index).
#include <cstdint>
#include <memory>
#include <mutex>

#include "robicp/datasets/dataset.hpp"
#include "robicp/datasets/overlap.hpp"
#include "robicp/datasets/sim/environments.hpp"
#include "robicp/datasets/sim/lidar.hpp"

namespace robicp::study {

using sim::LidarOptions;

struct SimOptions {
  int scans = 35;      // poses along the walk, like an ETH sequence
  LidarOptions lidar;  // beams, azimuth_steps (horizontal resolution), ranges, range_noise, dropout
  // Fewer, coarser scans (10 poses, 32 x 120 rays, 2-4k points) over the same walk: for fast tests.
  static SimOptions small();
  // The indoor-outdoor route: 360 poses, 0.5 m apart (a robot at 1 m/s scanning at 2 Hz).
  static SimOptions route();
};

// Its overlap matrix is the ground truth of the simulation: the fraction of the reading's points that the
// reference scanner sees (in range, in its field of view, not occluded), on every 8th point.
class SimulatedDataset : public Dataset, public OverlapSource {
 public:
  // Builds the scene and the walk; throws robicp::Error for Environment::Unknown or bad options.
  SimulatedDataset(Environment environment, std::uint64_t seed, SimOptions options = {});
  // Any world: `name` as name(), e.g. the indoor-outdoor route ("sim-route", environment Unknown).
  SimulatedDataset(sim::World world, std::string name, Environment environment, std::uint64_t seed, SimOptions options);

  std::string name() const override;  // "sim-structured", "sim-semi-structured", "sim-unstructured", "sim-route"
  Environment environment() const override { return environment_; }
  int size() const override { return static_cast<int>(world_.path.size()); }
  PointCloud scan(int i) const override;          // cast now; thread-safe
  Eigen::Isometry3d pose(int i) const override;   // scanner -> world
  const Eigen::MatrixXd& overlap_matrix() const override;  // computed on first use; thread-safe

  const sim::Scene& scene() const { return world_.scene; }
  const SimOptions& options() const { return options_; }
  std::uint64_t seed() const { return seed_; }

 private:
  void check_index(int i) const;
  Environment environment_;
  std::string name_;
  std::uint64_t seed_;
  SimOptions options_;
  sim::World world_;
  mutable std::once_flag overlap_once_;
  mutable Eigen::MatrixXd overlap_;
};

std::unique_ptr<SimulatedDataset> make_simulated_dataset(Environment environment, std::uint64_t seed,
                                                         SimOptions options = {});
// The paper's indoor-outdoor mapping route (sim::make_route) as a sequence of scans with poses.
std::unique_ptr<SimulatedDataset> make_route_dataset(std::uint64_t seed, SimOptions options = SimOptions::route());
// A driven sequence through an environment (sim::make_drive, poses 0.5 m apart), named "sim-structured-drive" etc.;
// options.scans is ignored (the drive's length sets the count). Throws robicp::Error for Environment::Unknown.
std::unique_ptr<SimulatedDataset> make_drive_dataset(Environment environment, std::uint64_t seed, SimOptions options = {});

}  // namespace robicp::study
