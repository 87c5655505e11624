#include "robicp/datasets/sim/simulated_dataset.hpp"

#include <atomic>
#include <thread>
#include <vector>

#include "robicp/error.hpp"
#include "robicp/util/random.hpp"

namespace robicp::study {
namespace {
constexpr std::uint64_t kScanSalt = 0x5CA7;  // keeps scan noise streams apart from the scene's
}

SimOptions SimOptions::small() {
  SimOptions o;
  o.scans = 10;
  o.lidar.beams = 32;
  o.lidar.azimuth_steps = 120;
  return o;
}

SimOptions SimOptions::route() {
  SimOptions o;
  o.scans = 360;
  return o;
}

SimulatedDataset::SimulatedDataset(Environment environment, std::uint64_t seed, SimOptions options)
    : environment_(environment), name_(std::string("sim-") + to_string(environment)), seed_(seed), options_(options) {
  validate(options_.lidar);
  world_ = sim::make_world(environment, seed, options_.scans);
}

SimulatedDataset::SimulatedDataset(sim::World world, std::string name, Environment environment, std::uint64_t seed,
                                   SimOptions options)
    : environment_(environment), name_(std::move(name)), seed_(seed), options_(options), world_(std::move(world)) {
  validate(options_.lidar);
  if (world_.path.empty()) throw Error(name_ + ": a world needs at least one scan pose");
}

std::string SimulatedDataset::name() const { return name_; }

void SimulatedDataset::check_index(int i) const {
  if (i < 0 || i >= size())
    throw Error(name() + ": scan " + std::to_string(i) + " out of range [0, " + std::to_string(size()) + ")");
}

PointCloud SimulatedDataset::scan(int i) const {
  check_index(i);
  return sim::scan(world_.scene, world_.path[static_cast<size_t>(i)], options_.lidar,
                   derive_seed(derive_seed(seed_, kScanSalt), static_cast<std::uint64_t>(i)));
}

Eigen::Isometry3d SimulatedDataset::pose(int i) const {
  check_index(i);
  return world_.path[static_cast<size_t>(i)];
}

const Eigen::MatrixXd& SimulatedDataset::overlap_matrix() const {
  std::call_once(overlap_once_, [this] {
    const int n = size();
    overlap_ = Eigen::MatrixXd::Identity(n, n);
    std::atomic<int> next{0};
    auto column = [&] {  // each column (reading) on its own: the result does not depend on the threads
      for (int c; (c = next++) < n;) {
        PointCloud reading = scan(c);
        reading.transform(pose(c));
        for (int r = 0; r < n; ++r)
          if (r != c) overlap_(r, c) = sim::visible_fraction(world_.scene, pose(r), options_.lidar, reading.points, 8);
      }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < std::max(1u, std::thread::hardware_concurrency()); ++t) pool.emplace_back(column);
    column();
    for (auto& t : pool) t.join();
  });
  return overlap_;
}

std::unique_ptr<SimulatedDataset> make_simulated_dataset(Environment environment, std::uint64_t seed,
                                                         SimOptions options) {
  return std::make_unique<SimulatedDataset>(environment, seed, options);
}

std::unique_ptr<SimulatedDataset> make_route_dataset(std::uint64_t seed, SimOptions options) {
  return std::make_unique<SimulatedDataset>(sim::make_route(seed, options.scans), "sim-route", Environment::Unknown,
                                            seed, options);
}

std::unique_ptr<SimulatedDataset> make_drive_dataset(Environment environment, std::uint64_t seed, SimOptions options) {
  sim::World world = sim::make_drive(environment, seed);
  options.scans = static_cast<int>(world.path.size());
  return std::make_unique<SimulatedDataset>(std::move(world), std::string("sim-") + to_string(environment) + "-drive",
                                            environment, seed, options);
}

}  // namespace robicp::study
