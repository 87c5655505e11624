#include "robicp/util/memory.hpp"

#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>
#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace robicp {

namespace {
constexpr std::uint64_t kUnknown = std::numeric_limits<std::uint64_t>::max();

// The "Key:   123 kB" fields of /proc/meminfo or /proc/self/status, in bytes (kUnknown where absent): one
// read of the file, no streams (the check runs before every data filter and file read).
template <std::size_t N>
std::array<std::uint64_t, N> proc_fields(const char* file, const std::array<const char*, N>& keys) {
  std::array<std::uint64_t, N> out;
  out.fill(kUnknown);
  std::FILE* f = std::fopen(file, "r");
  if (!f) return out;
  char text[8192];
  const std::size_t n = std::fread(text, 1, sizeof text - 1, f);
  std::fclose(f);
  text[n] = '\0';
  for (const char* line = text; *line;) {
    for (std::size_t k = 0; k < N; ++k) {
      const std::size_t len = std::strlen(keys[k]);
      if (std::strncmp(line, keys[k], len) != 0 || line[len] != ':') continue;
      char* end = nullptr;
      const unsigned long long kb = std::strtoull(line + len + 1, &end, 10);
      if (end != line + len + 1) out[k] = static_cast<std::uint64_t>(kb) * 1024;
    }
    const char* next = std::strchr(line, '\n');
    if (!next) break;
    line = next + 1;
  }
  return out;
}

// ROBICP_MAX_MEMORY: "2G", "512M", "1048576"; kUnknown if unset or malformed.
std::uint64_t env_budget() {
  const char* text = std::getenv("ROBICP_MAX_MEMORY");
  if (!text || !*text) return kUnknown;
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || value < 0) return kUnknown;
  double scale = 1;
  switch (*end) {
    case 'k': case 'K': scale = 1024.0; break;
    case 'm': case 'M': scale = 1024.0 * 1024; break;
    case 'g': case 'G': scale = 1024.0 * 1024 * 1024; break;
    case '\0': break;
    default: return kUnknown;
  }
  return static_cast<std::uint64_t>(value * scale);
}

std::uint64_t left(std::uint64_t limit, std::uint64_t used) {
  if (limit == kUnknown) return kUnknown;
  return used == kUnknown ? limit : (limit > used ? limit - used : 0);
}
}  // namespace

std::uint64_t available_memory() {
  std::uint64_t avail = kUnknown;
  const auto [mem, swap] = proc_fields<2>("/proc/meminfo", {"MemAvailable", "SwapFree"});
  if (mem != kUnknown) avail = mem + (swap == kUnknown ? 0 : swap);
  rlimit as{};
  const bool limited = getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY;
  const std::uint64_t budget = env_budget();
  if (!limited && budget == kUnknown) return avail;  // /proc/self/status is needed only for a limit
  const auto [size, rss] = proc_fields<2>("/proc/self/status", {"VmSize", "VmRSS"});
  if (limited) avail = std::min(avail, left(static_cast<std::uint64_t>(as.rlim_cur), size));
  return std::min(avail, left(budget, rss));
}

std::string format_bytes(std::uint64_t bytes) {
  const char* units[] = {"bytes", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024 && u < 4) {
    v /= 1024;
    ++u;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", v, units[u]);
  return buf;
}

const char* const kSubsampleAdvice =
    ": subsample the cloud first (RandomSamplingDataPointsFilter or VoxelGridDataPointsFilter at the start of its"
    " filter list) or give robicp more memory";

void require_memory(std::uint64_t bytes, const std::string& what, const std::string& advice) {
  const std::uint64_t avail = available_memory();
  if (bytes <= avail) return;
  throw MemoryError(what + " needs about " + format_bytes(bytes) + " of memory, " + format_bytes(avail) +
                    " available" + advice);
}

void retain_freed_memory() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's maximum
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
}

// The block held by map_heap_in_huge_pages; external, so that the compiler keeps the allocation of a block
// that nothing reads.
void* small_page_heap = nullptr;

void share_main_heap_between_threads() {
#if defined(__GLIBC__)
  mallopt(M_ARENA_MAX, 1);
#endif
}

void map_heap_in_huge_pages(std::size_t bytes) {
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t huge = 2u << 20;  // the x86-64 and arm64 (4 KiB granule) huge page
  // More than the heap's free top at start-up (under glibc's 128 KiB top pad), so it grows the heap, by
  // `bytes` more with this top pad; the new top's header, written at the block's end, is the only page touched.
  constexpr std::size_t probe = 256u << 10;
  mallopt(M_TOP_PAD, static_cast<int>(std::min<std::size_t>(bytes, 1u << 30)));
  void* block = std::malloc(probe);
  mallopt(M_TOP_PAD, 128 << 10);  // glibc's default again
  if (!block) return;
  const auto at = reinterpret_cast<std::uintptr_t>(block);
  const std::uintptr_t begin = (at + probe + 64 + huge - 1) & ~(huge - 1);
  const std::uintptr_t end = reinterpret_cast<std::uintptr_t>(sbrk(0)) & ~(huge - 1);
  std::free(block);
  if (end <= begin || madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE) != 0) return;
  // The heap below the first huge page stays allocated, untouched (address space only), so that the next
  // allocations start on huge pages.
  small_page_heap = std::malloc(begin - at - 64);
#else
  (void)bytes;
#endif
}

}  // namespace robicp
