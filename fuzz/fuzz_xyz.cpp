// libFuzzer target: read_xyz() on arbitrary bytes.
#include "fuzz_reader.hpp"
#include "robicp/io/xyz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return robicp::fuzz::read_input(data, size, ".xyz", robicp::read_xyz);
}
