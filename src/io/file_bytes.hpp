#pragma once
// Whole-file reads and writes: readers parse one memory buffer instead of streaming token by token.
#include <cstddef>
#include <new>
#include <stdexcept>
#include <string>
#include <string_view>

#include "robicp/util/memory.hpp"

namespace robicp::io_detail {

// A whole file in memory: mapped from the page cache (no copy, no zero-fill, its pages mapped in one call),
// or read into a buffer where it cannot be mapped (pipes, special files). Move-only.
class FileBytes {
 public:
  FileBytes() = default;
  FileBytes(FileBytes&& other) noexcept { swap(other); }
  FileBytes& operator=(FileBytes&& other) noexcept {
    swap(other);
    return *this;
  }
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  ~FileBytes();

  std::string_view view() const { return {data_, size_}; }
  operator std::string_view() const { return view(); }

 private:
  friend FileBytes map_file_bytes(const std::string& path);
  void swap(FileBytes& other) noexcept;
  const char* data_ = nullptr;
  std::size_t size_ = 0;
  bool mapped_ = false;
  std::string owned_;
};

// The file's bytes. Throws FileError "cannot open: <reason>" or "file is empty", MemoryError if holding it
// and the cloud parsed from it (about twice its size) would not fit in the memory available.
FileBytes map_file_bytes(const std::string& path);
// As map_file_bytes, copied into a string the caller owns.
std::string read_file_bytes(const std::string& path);
// Replaces the file with `data`. Throws FileError "cannot open for writing" or "write failed".
void write_file_bytes(const std::string& path, const std::string& data);
// Runs a reader; an allocation that fails anyway (a count in a header that the size check could not
// foresee, memory taken meanwhile) becomes a MemoryError naming the file instead of an abort.
template <class Parse>
auto guard_memory(const std::string& path, Parse&& parse) -> decltype(parse()) {
  try {
    return parse();
  } catch (const std::bad_alloc&) {
    throw MemoryError(path + ": out of memory while reading it (" + format_bytes(available_memory()) + " available)");
  } catch (const std::length_error&) {
    throw MemoryError(path + ": too large to hold in memory");
  }
}

// Lower-case extension with its dot (".ply"), or "" when there is none.
std::string lower_extension(const std::string& path);

}  // namespace robicp::io_detail
