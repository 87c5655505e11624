#include "file_bytes.hpp"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include "robicp/error.hpp"

namespace robicp::io_detail {

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;
}  // namespace

std::string read_file_bytes(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw FileError(path, "", "cannot open: is a directory");
  File f(std::fopen(path.c_str(), "rb"));
  if (!f) throw FileError(path, "", std::string("cannot open: ") + std::strerror(errno));
  std::string data;
  // Size first, so the file is read in one call; the loop copes with files whose size is unknown (pipes).
  if (std::fseek(f.get(), 0, SEEK_END) == 0) {
    const long size = std::ftell(f.get());
    std::rewind(f.get());
    if (size > 0) {
      require_memory(2 * static_cast<std::uint64_t>(size), path + ": reading this " + format_bytes(static_cast<std::uint64_t>(size)) + " file",
                     " (the file's bytes and the cloud parsed from them)");
      data.resize(static_cast<std::size_t>(size));
      data.resize(std::fread(data.data(), 1, data.size(), f.get()));
    }
  }
  char buf[1 << 14];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) data.append(buf, n);
  if (std::ferror(f.get())) throw FileError(path, "byte " + std::to_string(data.size()), "read failed");
  if (data.empty()) throw FileError(path, "", "file is empty");
  return data;
}

void write_file_bytes(const std::string& path, const std::string& data) {
  File f(std::fopen(path.c_str(), "wb"));
  if (!f) throw FileError(path, "", std::string("cannot open for writing: ") + std::strerror(errno));
  if (std::fwrite(data.data(), 1, data.size(), f.get()) != data.size() || std::fflush(f.get()) != 0)
    throw FileError(path, "", std::string("write failed: ") + std::strerror(errno));
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

}  // namespace robicp::io_detail
