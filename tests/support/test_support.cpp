#include "support/test_support.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "robicp/datasets/perturbation.hpp"
#include "robicp/util/random.hpp"

namespace robicp::test {

std::string data_path(const std::string& name) { return std::string(ROBICP_DATA_DIR) + "/" + name; }

std::string temp_dir() {
  static std::string dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("robicp_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

std::string fresh_path(const std::string& name) {
  const std::string path = temp_dir() + "/" + name;
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
  return path;
}

namespace {
struct Box {
  Eigen::Vector3f lo, hi;
  bool inward;  // room walls face inward, obstacles outward
};

// Samples a point on one of the 6 faces of a box, face chosen in proportion to its area.
void sample_box(const Box& b, Rng& rng, Eigen::Vector3f& p, Eigen::Vector3f& n) {
  const Eigen::Vector3f d = b.hi - b.lo;
  const float areas[3] = {d.y() * d.z(), d.x() * d.z(), d.x() * d.y()};
  const float total = 2 * (areas[0] + areas[1] + areas[2]);
  float u = static_cast<float>(rng.uniform()) * total;
  int axis = 0;
  for (; axis < 2 && u >= 2 * areas[axis]; ++axis) u -= 2 * areas[axis];
  const bool high = u >= areas[axis];
  for (int i = 0; i < 3; ++i) p[i] = b.lo[i] + static_cast<float>(rng.uniform()) * d[i];
  p[axis] = high ? b.hi[axis] : b.lo[axis];
  n.setZero();
  n[axis] = (high ? 1.f : -1.f) * (b.inward ? -1.f : 1.f);
}
}  // namespace

PointCloud make_room(int n, std::uint64_t seed) {
  Rng rng(seed);
  const Box boxes[] = {
      {{-4, -3, 0}, {4, 3, 3}, true},               // room
      {{1, 0.5f, 0}, {2.2f, 1.5f, 1.1f}, false},    // table-like box
      {{-2, -1.5f, 0}, {-1.6f, -1.1f, 3}, false},   // pillar
  };
  const float weights[] = {0.8f, 0.12f, 0.08f};
  PointCloud c;
  c.points.resize(3, n);
  c.normals.resize(3, n);
  for (int i = 0; i < n; ++i) {
    float u = static_cast<float>(rng.uniform());
    int k = 0;
    while (k < 2 && u >= weights[k]) u -= weights[k++];
    Eigen::Vector3f p, nn;
    sample_box(boxes[k], rng, p, nn);
    c.points.col(i) = p;
    c.normals.col(i) = nn;
  }
  return c;
}

void add_noise(PointCloud& cloud, double sigma, std::uint64_t seed) {
  Rng rng(seed);
  for (Index i = 0; i < cloud.size(); ++i)
    for (int r = 0; r < 3; ++r) cloud.points(r, i) += static_cast<float>(sigma * rng.normal());
}

Eigen::Isometry3d random_transform(std::uint64_t seed, double max_translation, double max_angle_deg) {
  return random_perturbation(seed, max_translation, max_angle_deg);
}

PointCloud cloud_of(const std::vector<Eigen::Vector3f>& points) {
  PointCloud c;
  c.points.resize(3, static_cast<Index>(points.size()));
  for (size_t i = 0; i < points.size(); ++i) c.points.col(static_cast<Index>(i)) = points[i];
  Eigen::MatrixXf id(1, c.size());
  for (Index i = 0; i < c.size(); ++i) id(0, i) = static_cast<float>(i);
  c.set_descriptor("id", id);
  return c;
}

std::vector<int> ids_of(const PointCloud& cloud) {
  std::vector<int> out;
  for (Index i = 0; i < cloud.size(); ++i) out.push_back(static_cast<int>(cloud.descriptor("id")(0, i)));
  return out;
}

}  // namespace robicp::test
