// Resource limits: a 10-million-point reading or a 2 GB file is processed or refused with a message about
// memory, never an allocator abort. The budget is ROBICP_MAX_MEMORY here (it works under AddressSanitizer);
// one test checks the real address-space limit (RLIMIT_AS) in a child process.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <memory>
#include <filesystem>
#include <fstream>

#include "robicp/io/io.hpp"
#include "robicp/pipeline/config.hpp"
#include "robicp/util/memory.hpp"
#include "robicp/util/random.hpp"
#include "support/test_support.hpp"

using namespace robicp;

#if defined(__SANITIZE_ADDRESS__)
#define ROBICP_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define ROBICP_ASAN 1
#endif
#endif

namespace {
// Sets ROBICP_MAX_MEMORY for the scope.
struct Budget {
  explicit Budget(const char* value) { setenv("ROBICP_MAX_MEMORY", value, 1); }
  ~Budget() { unsetenv("ROBICP_MAX_MEMORY"); }
};

// 10 million points on the surfaces of the test room (100 copies of a 100 000-point sampling, each jittered).
PointCloud ten_million_room_points() {
  const PointCloud base = test::make_room(100000, 3);
  PointCloud big;
  big.points.resize(3, 10000000);
  Rng rng(4);
  for (Index c = 0; c < 100; ++c)
    for (Index i = 0; i < base.size(); ++i)
      big.points.col(c * base.size() + i) =
          base.points.col(i) + 0.002f * Eigen::Vector3f(static_cast<float>(rng.normal()), static_cast<float>(rng.normal()),
                                                         static_cast<float>(rng.normal()));
  return big;
}

template <class F>
std::string memory_error_of(F&& f) {
  try {
    f();
  } catch (const MemoryError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(MemoryBudget, EnvironmentBudgetBoundsWhatIsAvailable) {
  {
    const Budget budget("64M");
    EXPECT_LE(available_memory(), 64u << 20);
    const std::string msg = memory_error_of([] { require_memory(1ull << 30, "a test step", ": do less"); });
    EXPECT_NE(msg.find("a test step needs about 1.0 GiB of memory"), std::string::npos) << msg;
    EXPECT_NE(msg.find("available: do less"), std::string::npos) << msg;
    EXPECT_NO_THROW(require_memory(1 << 10, "a small step"));
  }
  EXPECT_GT(available_memory(), 64u << 20) << "no budget once unset (this machine has more than 64 MiB)";
  EXPECT_EQ(format_bytes(1536ull << 20), "1.5 GiB");
  EXPECT_EQ(format_bytes(512), "512 bytes");
}

// A 2 GiB KITTI file (sparse: no disk used) would need 4 GiB to read; with 1 GiB it is refused at once.
TEST(Resources, TwoGigabyteFileIsRefusedWithAMemoryMessage) {
  const std::string path = test::fresh_path("huge.bin");
  std::ofstream(path).close();
  std::filesystem::resize_file(path, 2ull << 30);
  const Budget budget("1G");
  const std::string msg = memory_error_of([&] { read_cloud(path); });
  EXPECT_NE(msg.find(path + ": reading this 2.0 GiB file needs about 4.0 GiB of memory"), std::string::npos) << msg;
  std::filesystem::remove(path);
}

// The default pipeline starts with SurfaceNormal (20 neighbours per point: about 3 GiB for 10 M points):
// under a 2.5 GiB budget it is refused before it runs, naming the filter and the size, with the advice to
// subsample first.
TEST(Resources, TenMillionPointReadingIsRefusedBeforeTheFilterThatWouldNotFit) {
  const PointCloud reading = ten_million_room_points();
  const PointCloud reference = test::make_room(20000, 5);
  const Icp icp(default_pipeline());
  const Budget budget("2500M");
  const std::string msg = memory_error_of([&] { icp(reading, reference, Eigen::Isometry3d::Identity(), 1); });
  EXPECT_NE(msg.find("SurfaceNormalDataPointsFilter on 10000000 points needs about"), std::string::npos) << msg;
  EXPECT_NE(msg.find("subsample the cloud first"), std::string::npos) << msg;
}

// Subsampled first, the same reading fits in the same budget and registers to the truth.
TEST(Resources, TenMillionPointReadingIsProcessedWhenSubsampledFirst) {
  const Eigen::Isometry3d truth = test::random_transform(6, 0.2, 5);
  PointCloud reading = ten_million_room_points();
  reading.points = (truth.inverse().cast<float>() * reading.points.colwise().homogeneous()).topRows<3>();
  const PointCloud reference = test::make_room(40000, 5);
  // The default pipeline with a RandomSampling first in the reading's filters.
  std::string yaml = default_config_yaml();
  const std::string list = "readingDataPointsFilters:\n";
  yaml.insert(yaml.find(list) + list.size(), "  - RandomSamplingDataPointsFilter: {prob: 0.005}\n");
  const Icp icp(parse_pipeline(yaml, "subsample-first"));
  const Budget budget("2500M");  // less than SurfaceNormal needs on all 10 M points (above), with room for ASan
  const Result r = icp(reading, reference, Eigen::Isometry3d::Identity(), 1);
  EXPECT_EQ(r.status, Status::Converged) << r.message;
  EXPECT_LT(translation_error(truth, r.transform), 0.01);
  EXPECT_LT(rotation_error(truth, r.transform), 0.2 * M_PI / 180);
}

// The real limit: under an address-space limit of 1.5 GiB above what the process uses, the 10 M-point
// registration is refused with MemoryError (exit 0 of the child), not killed by an allocator abort.
TEST(Resources, AddressSpaceLimitIsRespected) {
#ifdef ROBICP_ASAN
  GTEST_SKIP() << "AddressSanitizer reserves terabytes of address space: RLIMIT_AS cannot be used under it";
#else
  const PointCloud reading = ten_million_room_points();
  const PointCloud reference = test::make_room(20000, 5);
  const pid_t pid = fork();
  if (pid == 0) {
    std::ifstream status("/proc/self/status");
    std::string key;
    std::uint64_t vm_kb = 0;
    while (status >> key)
      if (key == "VmSize:" && (status >> vm_kb)) break;
    const rlim_t limit = static_cast<rlim_t>(vm_kb * 1024 + (1536ull << 20));
    const rlimit as{limit, limit};
    if (setrlimit(RLIMIT_AS, &as) != 0) _exit(3);
    if (available_memory() > (1536ull << 20)) _exit(4);
    try {
      const Icp icp(default_pipeline());
      icp(reading, reference, Eigen::Isometry3d::Identity(), 1);
    } catch (const MemoryError&) {
      _exit(0);
    } catch (...) {
      _exit(5);
    }
    _exit(6);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "the child died of signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WEXITSTATUS(status), 0) << "3: setrlimit failed, 4: the limit is not seen, 5: another error, 6: no error";
#endif
}

#if !defined(ROBICP_ASAN) && defined(__GLIBC__)
// After retain_freed_memory, a freed 8 MiB buffer is reused: allocating and filling it again takes almost no
// page faults (2 048 per round if it went back to the kernel). Not under ASan, whose allocator is its own.
TEST(Memory, RetainedBuffersComeBackWithoutPageFaults) {
  retain_freed_memory();
  static char* volatile sink;
  auto round = [] {
    constexpr size_t kBytes = size_t(8) << 20;
    std::unique_ptr<char[]> p(new char[kBytes]);
    std::memset(p.get(), 1, kBytes);
    sink = p.get();
  };
  auto faults = [] {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_minflt;
  };
  round();
  const long before = faults();
  for (int i = 0; i < 5; ++i) round();
  EXPECT_LT(faults() - before, 200);
}
#endif
