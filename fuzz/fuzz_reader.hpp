#pragma once
// Shared body of the reader fuzz targets: the readers take a path, so each input is written to one file per
// process (in /dev/shm when it exists, to keep the disk out of the loop) and read back.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "robicp/cloud.hpp"
#include "robicp/error.hpp"

namespace robicp::fuzz {

// The per-process input file, removed when libFuzzer exits normally.
struct InputFile {
  std::string path;
  explicit InputFile(const char* extension) {
    const char* dir = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
    path = std::string(dir) + "/robicp_fuzz_" + std::to_string(::getpid()) + extension;
  }
  ~InputFile() { std::remove(path.c_str()); }
};

// Reads `data` as a file with `extension`. A robicp::Error is the expected answer to bad input; anything
// else escapes and libFuzzer reports it. A cloud the reader returns must be consistent.
template <typename Reader>
int read_input(const std::uint8_t* data, std::size_t size, const char* extension, Reader read) {
  static const InputFile file(extension);
  const std::string& path = file.path;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) __builtin_trap();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
  std::fclose(f);
  PointCloud cloud;
  try {
    cloud = read(path);
  } catch (const robicp::Error&) {
    return 0;
  }
  try {
    cloud.check_consistent();
  } catch (const robicp::Error&) {
    __builtin_trap();  // a reader returned normals or descriptors that do not match the points
  }
  return 0;
}

}  // namespace robicp::fuzz
