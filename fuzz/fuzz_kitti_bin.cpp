// libFuzzer target: read_kitti_bin() on arbitrary bytes.
#include "fuzz_reader.hpp"
#include "robicp/io/kitti_bin.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return robicp::fuzz::read_input(data, size, ".bin", robicp::read_kitti_bin);
}
