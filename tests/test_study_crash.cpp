// Crash safety of `robicp study run`: killed with SIGKILL at random moments and resumed, the database
// always opens, never holds a partial or duplicated row, and ends equal to an uninterrupted run's.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <thread>
#include <vector>

#include "robicp/study/results_db.hpp"
#include "robicp/util/random.hpp"
#include "support/test_support.hpp"

using namespace robicp::study;
using robicp::test::fresh_path;

namespace {

// `robicp study run` on a small plan (1 environment, 2 pairs, 6 configurations, 128 perturbations).
// `in_child` runs in the child before exec (limits, another user); stderr goes to `err` (or /dev/null); `cli` is
// the robicp executable.
pid_t start_study(const std::string& db, const std::function<void()>& in_child = {}, const std::string& err = "",
                  const std::string& cli = ROBICP_CLI) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(err.empty() ? null : ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644), 2);
    if (in_child) in_child();
    execl(cli.c_str(), cli.c_str(), "study", "run", "--preset", "smoke", "--source", "sim:structured", "--filter", "L2",
          "--filter", "Cauchy MAD", "--filter", "Var. Trim.", "--perturbations", "128", "--db", db.c_str(),
          "--no-progress", "-j", "2", static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The rows of one uninterrupted run of the plan above (run once, shared by the tests).
const std::vector<Row>& uninterrupted_rows() {
  static const std::vector<Row> rows = [] {
    const std::string db = fresh_path("uninterrupted.db");
    EXPECT_EQ(wait_exit(start_study(db)), 0);
    return ResultsDb(db).rows();
  }();
  return rows;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void expect_same_rows(const std::vector<Row>& rows, const std::vector<Row>& expected) {
  ASSERT_EQ(rows.size(), expected.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].job_id, expected[i].job_id);
    EXPECT_TRUE(rows[i].final_.matrix() == expected[i].final_.matrix()) << "job " << rows[i].job_id;
    EXPECT_EQ(rows[i].iterations, expected[i].iterations);
  }
}

// Every row whole: finite transforms, a known status, errors that match nothing absurd.
void expect_whole(const std::vector<Row>& rows) {
  std::set<std::int64_t> ids;
  for (const Row& r : rows) {
    EXPECT_TRUE(ids.insert(r.job_id).second) << "duplicated job " << r.job_id;
    EXPECT_TRUE(r.final_.matrix().allFinite() && r.initial.matrix().allFinite()) << "job " << r.job_id;
    EXPECT_TRUE(r.status == "converged" || r.status == "max-iterations" || r.status == "failed") << r.status;
    EXPECT_FALSE(r.filter.empty());
    EXPECT_GE(r.dt, 0);
    EXPECT_GT(r.iterations, 0);
  }
}
}  // namespace

TEST(StudyCrash, TwentySigkillsThenResumeEqualsAnUninterruptedRun) {
  const std::vector<Row>& expected = uninterrupted_rows();
  ASSERT_EQ(expected.size(), 1536u);

  const std::string db = fresh_path("killed.db");
  robicp::Rng rng(2024);
  size_t before = 0;
  int kills = 0;
  for (int attempt = 0; attempt < 40 && kills < 20; ++attempt) {
    const pid_t pid = start_study(db);
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(rng.uniform(150, 1200))));
    if (kill(pid, SIGKILL) == 0) ++kills;
    wait_exit(pid);
    const std::vector<Row> rows = ResultsDb(db).rows();  // opens after every kill
    expect_whole(rows);
    EXPECT_GE(rows.size(), before) << "a kill lost committed rows";
    before = rows.size();
    if (rows.size() == expected.size()) break;  // finished before the kill
  }
  std::printf("%d SIGKILLs; %zu of %zu rows committed before the final resume\n", kills, before, expected.size());
  EXPECT_GE(kills, 20) << "the run should be long enough to be killed 20 times";
  ASSERT_EQ(wait_exit(start_study(db)), 0);
  expect_same_rows(ResultsDb(db).rows(), expected);
}

// A full disk (simulated by a file size limit: writes past it fail as on a full disk) stops the run at the
// failing write with a clear message and a normal exit; the rows committed before stay, and the same
// command, with space again, ends with exactly the rows of an uninterrupted run.
TEST(StudyCrash, FullDiskStopsAtTheFailingWriteAndLosesNothing) {
  const std::vector<Row>& expected = uninterrupted_rows();
  const std::string db = fresh_path("full.db"), err = fresh_path("full.err");
  const int code = wait_exit(start_study(db, [] {
    std::signal(SIGXFSZ, SIG_IGN);  // the write then fails with EFBIG instead of killing the process
    const rlimit limit{400 * 1024, 400 * 1024};  // past the first commits (the WAL holds the plan, claims and heartbeats too)
    setrlimit(RLIMIT_FSIZE, &limit);
  }, err));
  const std::string message = read_text(err);
  EXPECT_EQ(code, 1) << "a clean error exit, not a crash; stderr:\n" << message;
  EXPECT_NE(message.find("is the disk full?"), std::string::npos) << message;
  EXPECT_NE(message.find("run the same command again"), std::string::npos) << message;
  const std::vector<Row> kept = ResultsDb(db).rows();
  expect_whole(kept);
  EXPECT_GT(kept.size(), 0u) << "rows committed before the disk filled up";
  EXPECT_LT(kept.size(), expected.size());
  ASSERT_EQ(wait_exit(start_study(db)), 0);
  expect_same_rows(ResultsDb(db).rows(), expected);
}

// A read-only output directory is refused before any work, naming the directory.
TEST(StudyCrash, ReadOnlyDirectoryIsRefusedBeforeWork) {
  const std::string dir = robicp::test::temp_dir() + "/read-only";
  std::filesystem::create_directories(dir);
  std::filesystem::permissions(dir, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec |
                                        std::filesystem::perms::group_read | std::filesystem::perms::group_exec |
                                        std::filesystem::perms::others_read | std::filesystem::perms::others_exec);
  // temp_dir() must be searchable by the unprivileged user the child becomes when the test runs as root.
  std::filesystem::permissions(robicp::test::temp_dir(), std::filesystem::perms::others_exec, std::filesystem::perm_options::add);
  // ... and so must the CLI: the build tree may sit in a directory only its owner can enter (mktemp -d), so the
  // child runs a copy from temp_dir().
  const std::string cli = fresh_path("robicp-cli");
  std::filesystem::copy_file(ROBICP_CLI, cli);
  std::filesystem::permissions(cli, std::filesystem::perms::others_read | std::filesystem::perms::others_exec,
                               std::filesystem::perm_options::add);
  const std::string err = fresh_path("read-only.err");
  const auto t0 = std::chrono::steady_clock::now();
  const int code = wait_exit(start_study(dir + "/results.db", [] {
    if (geteuid() == 0 && (setgid(65534) != 0 || setuid(65534) != 0)) _exit(126);  // root ignores permissions
  }, err, cli));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string message = read_text(err);
  ASSERT_NE(code, 126) << "could not drop root privileges";
  EXPECT_EQ(code, 1) << message;
  EXPECT_NE(message.find("directory " + dir + " is not writable"), std::string::npos) << message;
  EXPECT_LT(seconds, 10) << "refused before the registrations start";
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "nothing written";
}
