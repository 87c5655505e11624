#include "robicp/mapping/sequence.hpp"

#include "robicp/datasets/eth.hpp"
#include "robicp/datasets/kitti_sequence.hpp"
#include "robicp/datasets/scan_list.hpp"
#include "robicp/datasets/sim/simulated_dataset.hpp"
#include "robicp/error.hpp"

namespace robicp::mapping {

std::shared_ptr<const study::Dataset> open_sequence(const std::string& spec, std::uint64_t seed) {
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon), arg = colon == std::string::npos ? "" : spec.substr(colon + 1);
  if (kind == "sim" && arg == "route") return study::make_route_dataset(seed);
  for (auto env : {study::Environment::Structured, study::Environment::SemiStructured, study::Environment::Unstructured})
    if (kind == "sim" && arg == study::to_string(env)) return study::make_drive_dataset(env, seed);
  if (kind == "eth") return std::make_shared<study::EthDataset>(arg);
  if (kind == "kitti") return std::make_shared<study::KittiSequence>(arg);
  if (kind == "list") return std::make_shared<study::ScanListDataset>(arg);
  throw Error("unknown sequence '" + spec + "'; valid: sim:route, sim:structured, sim:semi-structured, sim:unstructured, eth:DIR, kitti:DIR, list:POSEFILE");
}

}  // namespace robicp::mapping
