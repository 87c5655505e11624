// libFuzzer target: parse_pipeline() on arbitrary YAML text, then the Icp built from it.
#include <cstddef>
#include <cstdint>
#include <string>

#include "robicp/error.hpp"
#include "robicp/pipeline/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const robicp::Icp icp(robicp::parse_pipeline(text, "<fuzz>"));
  } catch (const robicp::Error&) {
  }
  return 0;
}
