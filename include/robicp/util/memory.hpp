#pragma once
// Memory budget: large inputs are checked before the work that would exhaust memory, so that a too large
// reading gets a clear message instead of an allocator abort or the kernel's OOM killer.
#include <cstddef>
#include <cstdint>
#include <string>

#include "robicp/error.hpp"

namespace robicp {

// Not enough memory for a step; the message says how much it needs, how much there is, and what to do.
struct MemoryError : Error {
  using Error::Error;
};

// Bytes this process can still allocate: the least of the system's available memory (MemAvailable +
// SwapFree), what the address-space limit (RLIMIT_AS) leaves, and what the budget ROBICP_MAX_MEMORY
// (bytes, or with a K, M, G suffix) leaves above the resident size. UINT64_MAX where none is known.
std::uint64_t available_memory();

// "1.5 GiB", "640 MiB", "12 KiB".
std::string format_bytes(std::uint64_t bytes);

// Throws MemoryError "<what> needs about N of memory, M available<advice>" if `bytes` > available_memory().
void require_memory(std::uint64_t bytes, const std::string& what, const std::string& advice = "");

// require_memory's advice for a cloud too large for a stage: subsample it first.
extern const char* const kSubsampleAdvice;

// Keeps the memory this process frees for its own reuse instead of returning it to the kernel (glibc: blocks
// up to 32 MiB come from the heap, which is trimmed only above 1 GiB free). A registration allocates and frees
// a few MiB of buffers; given back each time, they returned as page faults, which cost 17 % of a study on
// this VM class (measured). The study runner and the CLI call it; a program with many registrations may too.
void retain_freed_memory();

// Grows the heap by `bytes` of address space and asks for it in transparent huge pages (glibc, Linux with THP
// in "madvise" mode or "always"): the next `bytes` of allocations of the calling thread take a page fault per
// 2 MiB instead of per 4 KiB. A fresh 4 KiB page costs 6 to 10 us on this VM class (shadow paging), a 2 MiB
// one about 0.3 us per 4 KiB (measured), which was a third of a `robicp register` on two 25 000 point scans.
// Call once, at start-up, after retain_freed_memory (which keeps the heap from being trimmed).
void map_heap_in_huge_pages(std::size_t bytes);
// Every thread allocates from the main heap (glibc: one arena), so that the threads of one registration get its
// huge pages too (a thread's own arena has 4 KiB pages: a second thread filtering a cloud ran 2x slower). For
// commands that run one registration at a time on several threads, not for the study's many registrations.
void share_main_heap_between_threads();

}  // namespace robicp
