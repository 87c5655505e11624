#include "robicp/filters/add_descriptor.hpp"

#include <algorithm>
#include <cstdlib>
#include <memory>

#include "robicp/error.hpp"

namespace robicp {

namespace {

// "[2.2, 3, 6.1]" (libpointmatcher's list syntax; a YAML list arrives in this form) to its numbers.
std::vector<float> parse_list(const std::string& text, const std::string& where) {
  const size_t open = text.find_first_not_of(' '), close = text.find_last_not_of(' ');
  if (open == std::string::npos || text[open] != '[' || text[close] != ']')
    throw ConfigError(where + " = '" + text + "' must be a list in brackets, e.g. [2.2, 3.0, 6.1]");
  std::vector<float> out;
  size_t pos = open + 1;
  while (text.find_first_not_of(' ', pos) != close) {
    const size_t comma = std::min(text.find(',', pos), close);
    const std::string item = text.substr(pos, comma - pos);
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (end == item.c_str() ||
        item.find_first_not_of(' ', static_cast<size_t>(end - item.c_str())) != std::string::npos)
      throw ConfigError(where + ": '" + item + "' is not a number");
    out.push_back(static_cast<float>(v));
    pos = comma + (comma < close ? 1 : 0);
  }
  return out;
}

}  // namespace

void AddDescriptorFilter::apply(PointCloud& cloud, Rng&) const {
  const Index dim = static_cast<Index>(values_.size());
  if (dim == 0)
    throw Error(name() + ": descriptorValues is empty; give descriptorDimension values, e.g. [2.2, 3.0, 6.1]");
  // libpointmatcher's normals are a descriptor too, of dimension 3.
  const Index rows = descriptor_ == "normals" ? 3 : cloud.has(descriptor_) ? cloud.descriptor(descriptor_).rows() : -1;
  if (rows >= 0 && rows != dim)
    throw Error(name() + ": cannot overwrite the descriptor '" + descriptor_ + "' of dimension " +
                std::to_string(rows) + " with one of dimension " + std::to_string(dim));
  Eigen::MatrixXf d = Eigen::Map<const Eigen::VectorXf>(values_.data(), dim).replicate(1, cloud.size());
  if (descriptor_ == "normals") cloud.normals = d;
  else cloud.set_descriptor(descriptor_, std::move(d));
}

ModuleSpec AddDescriptorFilter::spec() {
  return {"AddDescriptorDataPointsFilter",
          "Adds (or overwrites) descriptor descriptorName with the values descriptorValues on every point",
          {string_param("descriptorName", "testDescriptor", "name of the descriptor"),
           int_param("descriptorDimension", 1, "number of rows of the descriptor", 1, 4294967295.0),
           string_param("descriptorValues", "", "its descriptorDimension values, e.g. [2.2, 3.0, 6.1]")}};
}

std::unique_ptr<DataFilter> AddDescriptorFilter::create(const Params& p) {
  const std::string& text = p.get_string("descriptorValues");
  std::vector<float> values;
  if (!text.empty()) {  // libpointmatcher rejects its own empty default when built; here, when applied
    values = parse_list(text, "AddDescriptorDataPointsFilter: descriptorValues");
    if (static_cast<long>(values.size()) != p.get_int("descriptorDimension"))
      throw ConfigError("AddDescriptorDataPointsFilter: descriptorValues has " + std::to_string(values.size()) +
                        " values, descriptorDimension " + std::to_string(p.get_int("descriptorDimension")));
  }
  return std::make_unique<AddDescriptorFilter>(p.get_string("descriptorName"), std::move(values));
}

}  // namespace robicp
