// libFuzzer target: read_pcd() on arbitrary bytes.
#include "fuzz_reader.hpp"
#include "robicp/io/pcd.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return robicp::fuzz::read_input(data, size, ".pcd", robicp::read_pcd);
}
