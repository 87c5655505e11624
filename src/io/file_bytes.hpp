#pragma once
// Whole-file reads and writes: readers parse one memory buffer instead of streaming token by token.
#include <new>
#include <stdexcept>
#include <string>

#include "robicp/util/memory.hpp"

namespace robicp::io_detail {

// The file's bytes. Throws FileError "cannot open: <reason>" or "file is empty", MemoryError if holding it
// and the cloud parsed from it (about twice its size) would not fit in the memory available.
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
