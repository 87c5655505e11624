#pragma once
// Any sequence written as a KITTI odometry folder, for KISS-ICP-style tools and for `kitti:DIR`.
#include <cstdint>
#include <string>

#include "robicp/datasets/dataset.hpp"

namespace robicp::mapping {

// Writes the first `scans` scans (0: all) of `sequence` to `folder`: velodyne/NNNNNN.bin (float32 x y z intensity,
// 0 without one), poses.txt (scanner poses relative to the first, which is the identity as in KITTI) and calib.txt
// (Tr identity: the scanner is the "camera"; P0-P3 [I | 0]). study::KittiSequence reads it back. Returns the scan
// count. Throws robicp::Error if a file cannot be written.
int write_kitti_folder(const study::Dataset& sequence, const std::string& folder, int scans = 0, bool progress = false);

}  // namespace robicp::mapping
