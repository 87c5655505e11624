#include "robicp/datasets/cloud_pair.hpp"

#include <sstream>
#include <vector>

#include "robicp/error.hpp"
#include "robicp/util/transform_file.hpp"

namespace robicp::study {

CloudPair parse_cloud_pair(const std::string& arg) {
  std::vector<std::string> parts;
  std::stringstream s(arg);
  for (std::string part; std::getline(s, part, ',');) parts.push_back(part);
  bool empty = false;
  for (const auto& p : parts) empty |= p.empty();
  if ((parts.size() != 2 && parts.size() != 3) || empty)
    throw Error("bad source 'pair:" + arg + "'; expected pair:REF,READ or pair:REF,READ,T.txt (T: reading -> reference, 4x4)");
  return {parts[0], parts[1], parts.size() == 3 ? parts[2] : ""};
}

std::optional<Eigen::Isometry3d> cloud_pair_truth(const CloudPair& pair) {
  if (pair.transform.empty()) return std::nullopt;
  return read_transform(pair.transform);
}

}  // namespace robicp::study
