#include "file_bytes.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <utility>

#include "robicp/error.hpp"

namespace robicp::io_detail {

namespace {
struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

// Closes a descriptor on every path out of map_file_bytes.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

[[noreturn]] void cannot_open(const std::string& path, int err) {
  if (err == EISDIR) throw FileError(path, "", "cannot open: is a directory");
  throw FileError(path, "", std::string("cannot open: ") + std::strerror(err));
}

// Files of unknown size (pipes, /proc): read until the end.
std::string read_stream(const std::string& path, int fd) {
  std::string data;
  char buf[1 << 14];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n == 0) break;
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw FileError(path, "byte " + std::to_string(data.size()), "read failed");
    data.append(buf, static_cast<std::size_t>(n));
  }
  if (data.empty()) throw FileError(path, "", "file is empty");
  return data;
}
}  // namespace

FileBytes::~FileBytes() {
  if (mapped_) ::munmap(const_cast<char*>(data_), size_);
}

void FileBytes::swap(FileBytes& other) noexcept {
  std::swap(data_, other.data_);
  std::swap(size_, other.size_);
  std::swap(mapped_, other.mapped_);
  owned_.swap(other.owned_);
  // A short string lives inside the object: its view must follow the swap.
  if (!mapped_) data_ = owned_.data();
  if (!other.mapped_) other.data_ = other.owned_.data();
}

FileBytes map_file_bytes(const std::string& path) {
  const Descriptor fd{::open(path.c_str(), O_RDONLY | O_CLOEXEC)};
  if (fd.fd < 0) cannot_open(path, errno);
  struct stat st {};
  if (::fstat(fd.fd, &st) != 0) cannot_open(path, errno);
  if (S_ISDIR(st.st_mode)) cannot_open(path, EISDIR);
  FileBytes out;
  if (!S_ISREG(st.st_mode)) {
    out.owned_ = read_stream(path, fd.fd);
    out.data_ = out.owned_.data();
    out.size_ = out.owned_.size();
    return out;
  }
  if (st.st_size == 0) throw FileError(path, "", "file is empty");
  const auto size = static_cast<std::uint64_t>(st.st_size);
  require_memory(2 * size, path + ": reading this " + format_bytes(size) + " file",
                 " (the file's bytes and the cloud parsed from them)");
  void* p = ::mmap(nullptr, static_cast<std::size_t>(size), PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd.fd, 0);
  if (p == MAP_FAILED) {  // file systems without mmap: read it
    out.owned_ = read_stream(path, fd.fd);
    out.data_ = out.owned_.data();
    out.size_ = out.owned_.size();
    return out;
  }
  out.data_ = static_cast<const char*>(p);
  out.size_ = static_cast<std::size_t>(size);
  out.mapped_ = true;
  return out;
}

std::string read_file_bytes(const std::string& path) { return std::string(map_file_bytes(path).view()); }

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
