#pragma once
// Sequences of scans with ground-truth poses for mapping: the simulator's indoor-outdoor route and drives, an ETH
// sequence, a KITTI odometry folder, or any clouds with a TUM/KITTI/CSV pose file.
#include <memory>
#include <string>

#include "robicp/datasets/dataset.hpp"

namespace robicp::mapping {

// "sim:route", "sim:structured", "sim:semi-structured", "sim:unstructured" (drives; seed `seed`), "eth:DIR", "kitti:DIR" (velodyne/*.bin, poses.txt, calib.txt), "list:POSEFILE".
// Throws robicp::Error listing the valid kinds for an unknown one.
std::shared_ptr<const study::Dataset> open_sequence(const std::string& spec, std::uint64_t seed = 1);

}  // namespace robicp::mapping
