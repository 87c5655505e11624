// Writes small valid seeds for the fuzz targets with robicp's own writers: make_seeds <corpus dir>
// creates <dir>/<target>/valid_* for every target (a few points with normals and descriptors).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "robicp/io/io.hpp"
#include "robicp/pipeline/config.hpp"

using namespace robicp;

namespace {
// Eight corners of a unit cube with outward normals, an intensity and a 3-row descriptor.
PointCloud cube_corners() {
  PointCloud c;
  c.points.resize(3, 8);
  for (int i = 0; i < 8; ++i) c.points.col(i) = Eigen::Vector3f(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  c.normals = (c.points.array() - 0.5f).matrix().colwise().normalized();
  Eigen::MatrixXf intensity(1, 8), dirs(3, 8);
  for (int i = 0; i < 8; ++i) intensity(0, i) = 0.5f * static_cast<float>(i);
  dirs = -c.normals;
  c.set_descriptor("intensity", intensity);
  c.set_descriptor("observationDirections", dirs);
  return c;
}

std::string dir(const std::string& root, const std::string& target) {
  const std::string d = root + "/" + target;
  std::filesystem::create_directories(d);
  return d + "/";
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: make_seeds <corpus dir>\n";
    return 2;
  }
  const std::string root = argv[1];
  const PointCloud full = cube_corners();
  PointCloud bare;
  bare.points = full.points;
  write_ply(dir(root, "ply") + "valid_ascii.ply", full, PlyEncoding::Ascii);
  write_ply(dir(root, "ply") + "valid_le.ply", full, PlyEncoding::BinaryLittleEndian);
  write_ply(dir(root, "ply") + "valid_be.ply", full, PlyEncoding::BinaryBigEndian);
  write_pcd(dir(root, "pcd") + "valid_ascii.pcd", full, PcdEncoding::Ascii);
  write_pcd(dir(root, "pcd") + "valid_binary.pcd", full, PcdEncoding::Binary);
  write_vtk(dir(root, "vtk") + "valid.vtk", full);
  write_vtk(dir(root, "vtk") + "valid_points_only.vtk", bare);
  write_csv(dir(root, "csv") + "valid.csv", full);
  write_kitti_bin(dir(root, "kitti_bin") + "valid.bin", full);
  write_xyz(dir(root, "xyz") + "valid.xyz", full);
  write_xyz(dir(root, "xyz") + "valid_points_only.xyz", bare);
  std::ofstream(dir(root, "config") + "default.yaml") << default_config_yaml();
  return 0;
}
