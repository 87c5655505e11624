#pragma once
// `pair:REF,READ[,T.txt]`: two clouds of the user's as one scan pair; the reading -> reference transform read
// from a 4x4 text file (as `register --initial` reads it) when given, else unknown (no ground truth).
#include <Eigen/Geometry>
#include <optional>
#include <string>

#include "robicp/cloud.hpp"

namespace robicp::study {

struct CloudPair {
  std::string reference, reading;                // cloud files
  std::string transform;                         // "" when the pair has no known transform
};

// Parses "REF,READ" or "REF,READ,T.txt" (the text after "pair:"); throws robicp::Error naming the format.
CloudPair parse_cloud_pair(const std::string& arg);
// The known transform (reading -> reference), or nullopt without one; throws FileError for a bad file.
std::optional<Eigen::Isometry3d> cloud_pair_truth(const CloudPair& pair);

}  // namespace robicp::study
