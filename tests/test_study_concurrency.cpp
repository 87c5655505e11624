// Several `robicp study run` on one results database: they share the plan's jobs (each run once), a killed one's
// claims are taken over, the rows equal one uninterrupted run's bit for bit; a network file system, a merge
// into a database being written and a report of one say what is going on.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "robicp/study/results_db.hpp"
#include "robicp/study/runners.hpp"
#include "support/test_support.hpp"

using namespace robicp::study;
using robicp::test::fresh_path;

namespace {

// The plan: smoke with one filter (3 sources x 2 pairs x 3 configurations x 32 perturbations).
constexpr int kPlanJobs = 576;

// `robicp args...` with stdout and stderr to `out`; `env` set in the child ("NAME=value", may be empty).
pid_t start_cli(const std::vector<std::string>& args, const std::string& out, const std::string& env = "") {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    if (!env.empty()) putenv(const_cast<char*>(env.c_str()));
    std::vector<char*> argv{const_cast<char*>(ROBICP_CLI)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(ROBICP_CLI, argv.data());
    _exit(127);
  }
  return pid;
}

pid_t start_run(const std::string& db, const std::string& out, const std::string& env = "", const std::string& threads = "1") {
  return start_cli({"study", "run", "--preset", "smoke", "--filter", "Cauchy MAD", "--db", db, "-j", threads, "--no-progress"},
                   out, env);
}

int wait_exit(pid_t pid) {
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// "ran N registrations" of a run's output; -1 if absent.
long ran_of(const std::string& output) {
  std::smatch m;
  return std::regex_search(output, m, std::regex("ran (\\d+) registrations")) ? std::stol(m[1]) : -1;
}

// One value of a query on `db` (read-only).
std::int64_t query(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  std::int64_t v = -1;
  if (sqlite3_open_v2(db.c_str(), &h, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
    sqlite3_busy_timeout(h, 5000);
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(h, sql.c_str(), -1, &s, nullptr) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW)
      v = sqlite3_column_int64(s, 0);
    sqlite3_finalize(s);
  }
  sqlite3_close(h);
  return v;
}

// Waits (at most 30 s) until `sql` on `db` gives at least `n`.
bool wait_for(const std::string& db, const std::string& sql, std::int64_t n) {
  for (int i = 0; i < 3000; ++i) {
    if (std::filesystem::exists(db) && query(db, sql) >= n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

bool same_double(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); }

// Every column but `seconds`, bit for bit.
void expect_same_rows(const std::vector<Row>& rows, const std::vector<Row>& expected) {
  ASSERT_EQ(rows.size(), expected.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const Row &a = rows[i], &b = expected[i];
    EXPECT_EQ(a.job_id, b.job_id);
    EXPECT_TRUE(a.dataset == b.dataset && a.environment == b.environment && a.filter == b.filter && a.status == b.status)
        << "job " << a.job_id;
    EXPECT_TRUE(a.pair == b.pair && a.reference == b.reference && a.reading == b.reading &&
                a.perturbation == b.perturbation && a.iterations == b.iterations) << "job " << a.job_id;
    EXPECT_TRUE(same_double(a.overlap, b.overlap) && same_double(a.parameter, b.parameter) && same_double(a.dt, b.dt) &&
                same_double(a.dtheta, b.dtheta)) << "job " << a.job_id;
    EXPECT_TRUE(a.initial.matrix() == b.initial.matrix() && a.final_.matrix() == b.final_.matrix()) << "job " << a.job_id;
  }
}

const std::vector<Row>& uninterrupted_rows() {
  static const std::vector<Row> rows = [] {
    const std::string db = fresh_path("single.db"), out = fresh_path("single.out");
    EXPECT_EQ(wait_exit(start_run(db, out, "", "2")), 0) << read_text(out);
    return ResultsDb(db, ResultsDb::Mode::ReadOnly).rows();
  }();
  return rows;
}

// N runs started together on one database: every job run by exactly one of them.
void run_together(int n) {
  const std::vector<Row>& expected = uninterrupted_rows();
  ASSERT_EQ(expected.size(), static_cast<size_t>(kPlanJobs));
  const std::string db = fresh_path("together" + std::to_string(n) + ".db");
  std::vector<pid_t> pids;
  std::vector<std::string> outs;
  for (int i = 0; i < n; ++i) {
    outs.push_back(fresh_path("together" + std::to_string(n) + "-" + std::to_string(i) + ".out"));
    pids.push_back(start_run(db, outs.back()));
  }
  long sum = 0;
  int busy = 0;
  for (int i = 0; i < n; ++i) {
    const int code = wait_exit(pids[static_cast<size_t>(i)]);
    const std::string out = read_text(outs[static_cast<size_t>(i)]);
    EXPECT_EQ(code, 0) << out;
    const long ran = ran_of(out);
    std::printf("process %d ran %ld registrations\n", i, ran);
    sum += ran;
    busy += ran > 0;
  }
  EXPECT_EQ(sum, kPlanJobs) << "each job run once";
  EXPECT_GE(busy, 2) << "the processes shared the work";
  expect_same_rows(ResultsDb(db, ResultsDb::Mode::ReadOnly).rows(), expected);
  EXPECT_EQ(query(db, "SELECT COUNT(*) FROM claims"), 0);
  EXPECT_EQ(query(db, "SELECT COUNT(*) FROM runners"), 0);
}
}  // namespace

TEST(StudyConcurrency, TwoRunsShareTheJobsAndEqualASingleRun) { run_together(2); }

TEST(StudyConcurrency, FourRunsShareTheJobsAndEqualASingleRun) { run_together(4); }

// A run killed with SIGKILL leaves its runner row and claims; a later run takes them over and completes the plan.
TEST(StudyConcurrency, KilledRunsClaimsAreTakenOverByALaterRun) {
  const std::vector<Row>& expected = uninterrupted_rows();
  const std::string db = fresh_path("killed.db"), out = fresh_path("killed.out"), later = fresh_path("later.out");
  const pid_t a = start_run(db, out);
  ASSERT_TRUE(wait_for(db, "SELECT COUNT(*) FROM registrations", 20));
  kill(a, SIGKILL);
  wait_exit(a);
  const std::int64_t stored = query(db, "SELECT COUNT(*) FROM registrations");
  EXPECT_EQ(query(db, "SELECT COUNT(*) FROM runners"), 1) << "the killed run's row stays";
  EXPECT_GE(query(db, "SELECT COUNT(*) FROM claims"), 1) << "and so do its claims";
  EXPECT_LT(stored, kPlanJobs);
  ASSERT_EQ(wait_exit(start_run(db, later)), 0) << read_text(later);
  EXPECT_EQ(ran_of(read_text(later)), kPlanJobs - stored);
  expect_same_rows(ResultsDb(db, ResultsDb::Mode::ReadOnly).rows(), expected);
  EXPECT_EQ(query(db, "SELECT COUNT(*) FROM claims"), 0);
}

// Two runs; one is killed while the other runs: the survivor takes its claims over and finishes the plan.
TEST(StudyConcurrency, KilledRunsClaimsAreTakenOverByARunningOne) {
  const std::vector<Row>& expected = uninterrupted_rows();
  const std::string db = fresh_path("survivor.db"), out_a = fresh_path("victim.out"), out_b = fresh_path("survivor.out");
  const pid_t a = start_run(db, out_a);
  ASSERT_TRUE(wait_for(db, "SELECT COUNT(*) FROM registrations", 1));
  const pid_t b = start_run(db, out_b);
  ASSERT_TRUE(wait_for(db, "SELECT COUNT(*) FROM runners", 2));
  ASSERT_TRUE(wait_for(db, "SELECT COUNT(*) FROM registrations", 150));
  kill(a, SIGKILL);
  wait_exit(a);
  const std::int64_t stored_at_kill = query(db, "SELECT COUNT(*) FROM registrations");
  ASSERT_EQ(wait_exit(b), 0) << read_text(out_b);
  const std::string out = read_text(out_b);
  EXPECT_NE(out.find(std::to_string(kPlanJobs) + " of " + std::to_string(kPlanJobs) + " done"), std::string::npos) << out;
  EXPECT_LT(stored_at_kill, kPlanJobs) << "killed before the end";
  expect_same_rows(ResultsDb(db, ResultsDb::Mode::ReadOnly).rows(), expected);
}

// On a network file system one process writes the database; a second is refused before any work, naming it.
TEST(StudyConcurrency, NetworkFileSystemRefusesASecondRunNamingTheFirst) {
  const std::string db = fresh_path("network.db"), out_a = fresh_path("network-a.out"), out_b = fresh_path("network-b.out");
  const std::string env = "ROBICP_STUDY_ASSUME_NETWORK_FS=1";
  const pid_t a = start_run(db, out_a, env);
  ASSERT_TRUE(wait_for(db, "SELECT COUNT(*) FROM runners", 1));
  const std::int64_t before = query(db, "SELECT COUNT(*) FROM registrations");
  const pid_t b = start_run(db, out_b, env);
  EXPECT_EQ(wait_exit(b), 1);
  const std::string msg = read_text(out_b);
  EXPECT_NE(msg.find("pid " + std::to_string(a) + " on host"), std::string::npos) << msg;
  EXPECT_NE(msg.find("network file system"), std::string::npos) << msg;
  EXPECT_NE(msg.find("study merge"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("ran "), std::string::npos) << "refused before any work: " << msg;
  EXPECT_EQ(query(db, "SELECT COUNT(*) FROM runners"), 1) << "the refused run left no row";
  ASSERT_EQ(wait_exit(a), 0);
  EXPECT_EQ(ran_of(read_text(out_a)), kPlanJobs);
  EXPECT_GE(kPlanJobs, before);
}

// `study merge` into a database a run is writing is refused, naming the run.
TEST(StudyConcurrency, MergeIntoADatabaseBeingWrittenIsRefused) {
  uninterrupted_rows();
  const std::string db = fresh_path("busy-out.db"), out = fresh_path("busy-run.out"), merge = fresh_path("merge.out");
  const pid_t a = start_run(db, out);
  ASSERT_TRUE(wait_for(db, "SELECT COUNT(*) FROM runners", 1));
  const std::string input = robicp::test::temp_dir() + "/single.db";
  EXPECT_EQ(wait_exit(start_cli({"study", "merge", input, "--out", db}, merge)), 1);
  const std::string msg = read_text(merge);
  EXPECT_NE(msg.find("`robicp study run` (pid " + std::to_string(a) + " on host"), std::string::npos) << msg;
  EXPECT_NE(msg.find("is writing this database"), std::string::npos) << msg;
  EXPECT_EQ(wait_exit(a), 0) << read_text(out);
  EXPECT_EQ(ran_of(read_text(out)), kPlanJobs) << "the run went on undisturbed";
}

// A report of a database being written reports the committed rows and says it is partial and who writes it.
TEST(StudyConcurrency, ReportOfADatabaseBeingWrittenSaysPartial) {
  const std::string db = fresh_path("reported.db"), out = fresh_path("reported-run.out"), rep = fresh_path("report.out");
  const pid_t a = start_run(db, out);
  ASSERT_TRUE(wait_for(db, "SELECT COUNT(*) FROM registrations", 20));
  const std::string dir = fresh_path("report-dir");
  EXPECT_EQ(wait_exit(start_cli({"report", db, "--out", dir}, rep)), 0) << read_text(rep);
  kill(a, SIGTERM);
  wait_exit(a);
  const std::string msg = read_text(rep);
  EXPECT_TRUE(std::regex_search(msg, std::regex("partial: \\d+ of 576 registrations; a run is writing this database: "
                                                "`robicp study run` \\(pid " + std::to_string(a) + " on host")))
      << msg;
  EXPECT_NE(read_text(dir + "/report.md").find("partial: "), std::string::npos);
}

// A really full disk (a 256 KiB tmpfs; needs root) is named as such, with "free space" as the remedy.
TEST(StudyStoreErrors, FullDiskIsNamedAndOnlyItSaysFreeSpace) {
  const std::string dir = fresh_path("tiny-disk"), out = fresh_path("tiny-disk.out");
  std::filesystem::create_directories(dir);
  if (geteuid() != 0 || std::system(("mount -t tmpfs -o size=256k tmpfs " + dir + " 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << "cannot mount a small tmpfs here";
  const int code = wait_exit(start_run(dir + "/results.db", out));
  const std::int64_t kept = query(dir + "/results.db", "SELECT COUNT(*) FROM registrations");
  std::system(("umount " + dir).c_str());
  const std::string msg = read_text(out);
  EXPECT_EQ(code, 1) << msg;
  EXPECT_NE(msg.find("database or disk is full - is the disk full?"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::to_string(kept) + " registrations stored before are kept; free space and run the same command again"),
            std::string::npos) << msg;
}

namespace {
void exec_sql(const std::string& db, const std::string& sql) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  sqlite3_busy_timeout(h, 5000);
  EXPECT_EQ(sqlite3_exec(h, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
  sqlite3_close(h);
}

double epoch_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

// A runner row of a process on another host, its heartbeat `age` seconds old.
void add_remote_runner(const std::string& db, double age) {
  { ResultsDb create(db); }
  exec_sql(db, "INSERT INTO runners(id, command, pid, host, started, heartbeat, exclusive) VALUES(77, 'study run', 4242, "
               "'elsewhere', " + std::to_string(epoch_now() - 60) + ", " + std::to_string(epoch_now() - age) + ", 1)");
  exec_sql(db, "INSERT INTO claims(first, end, runner) VALUES(0, 40, 77)");
}
}  // namespace

// On a network file system, a writer on another host whose heartbeat moves is alive: refused, named.
TEST(StudyConcurrency, NetworkFileSystemRefusesWhileARemoteHeartbeatMoves) {
  const std::string db = fresh_path("remote-live.db"), out = fresh_path("remote-live.out");
  add_remote_runner(db, 0);
  const pid_t b = start_run(db, out, "ROBICP_STUDY_ASSUME_NETWORK_FS=1");
  for (int i = 0; i < 6; ++i) {  // the remote process beats
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    exec_sql(db, "UPDATE runners SET heartbeat = " + std::to_string(epoch_now()) + " WHERE id = 77");
  }
  EXPECT_EQ(wait_exit(b), 1);
  const std::string msg = read_text(out);
  EXPECT_NE(msg.find("`robicp study run` (pid 4242 on host elsewhere"), std::string::npos) << msg;
  EXPECT_EQ(query(db, "SELECT COUNT(*) FROM registrations"), 0);
}

// A writer on another host silent for over 30 s is gone: its place and claims are taken at once.
TEST(StudyConcurrency, StaleRemoteRunnerIsTakenOver) {
  const std::string db = fresh_path("remote-stale.db"), out = fresh_path("remote-stale.out");
  add_remote_runner(db, kStaleSeconds + 1);
  ASSERT_EQ(wait_exit(start_run(db, out, "ROBICP_STUDY_ASSUME_NETWORK_FS=1")), 0) << read_text(out);
  EXPECT_EQ(ran_of(read_text(out)), kPlanJobs);
  EXPECT_EQ(query(db, "SELECT COUNT(*) FROM runners"), 0);
}
