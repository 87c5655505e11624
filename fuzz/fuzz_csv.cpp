// libFuzzer target: read_csv() on arbitrary bytes.
#include "fuzz_reader.hpp"
#include "robicp/io/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return robicp::fuzz::read_input(data, size, ".csv", robicp::read_csv);
}
