// libFuzzer target: read_vtk() on arbitrary bytes.
#include "fuzz_reader.hpp"
#include "robicp/io/vtk.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return robicp::fuzz::read_input(data, size, ".vtk", robicp::read_vtk);
}
