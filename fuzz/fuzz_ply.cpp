// libFuzzer target: read_ply() on arbitrary bytes.
#include "fuzz_reader.hpp"
#include "robicp/io/ply.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return robicp::fuzz::read_input(data, size, ".ply", robicp::read_ply);
}
