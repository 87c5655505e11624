#include "robicp/io/kitti_bin.hpp"

#include "binary.hpp"
#include "file_bytes.hpp"
#include "robicp/error.hpp"

namespace robicp {

using namespace io_detail;

// The reader proper; read_kitti_bin adds the memory guard.
static PointCloud parse_kitti_bin(const std::string& path) {
  const FileBytes file = map_file_bytes(path);
  const std::string_view bytes = file.view();
  constexpr std::size_t record = 16;
  const std::size_t n = bytes.size() / record;
  if (bytes.size() % record != 0)
    throw FileError(path, "byte " + std::to_string(n * record),
                    "expected records of 16 bytes (float32 x y z intensity), found " +
                        std::to_string(bytes.size() % record) + " trailing bytes (file size " +
                        std::to_string(bytes.size()) + ")");
  PointCloud cloud;
  cloud.points.resize(3, static_cast<Index>(n));
  Eigen::MatrixXf intensity(1, static_cast<Index>(n));
  const bool swap = host_is_big_endian();
  for (std::size_t i = 0; i < n; ++i) {
    const char* p = bytes.data() + i * record;
    const auto j = static_cast<Index>(i);
    for (int r = 0; r < 3; ++r) cloud.points(r, j) = load<float>(p + 4 * r, swap);
    intensity(0, j) = load<float>(p + 12, swap);
  }
  cloud.descriptors["intensity"] = std::move(intensity);
  return cloud;
}

void write_kitti_bin(const std::string& path, const PointCloud& cloud) {
  cloud.check_consistent();
  const Eigen::MatrixXf* intensity =
      cloud.has("intensity") && cloud.descriptor("intensity").rows() > 0 ? &cloud.descriptor("intensity") : nullptr;
  std::string out;
  out.reserve(static_cast<std::size_t>(cloud.size()) * 16);
  const bool swap = host_is_big_endian();
  for (Index i = 0; i < cloud.size(); ++i) {
    for (int r = 0; r < 3; ++r) store<float>(out, cloud.points(r, i), swap);
    store<float>(out, intensity ? (*intensity)(0, i) : 0.f, swap);
  }
  write_file_bytes(path, out);
}

PointCloud read_kitti_bin(const std::string& path) {
  return guard_memory(path, [&] { return parse_kitti_bin(path); });
}

}  // namespace robicp
