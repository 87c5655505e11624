// Crash safety of `robicp study run`: killed with SIGKILL at random moments and resumed, the database
// always opens, never holds a partial or duplicated row, and ends equal to an uninterrupted run's.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>
#include <thread>
#include <vector>

#include "robicp/study/results_db.hpp"
#include "robicp/util/random.hpp"
#include "support/test_support.hpp"

using namespace robicp::study;

namespace {
std::string fresh_db(const std::string& name) {
  const std::string path = robicp::test::temp_dir() + "/" + name;
  for (const char* ext : {"", "-wal", "-shm"}) std::filesystem::remove(path + ext);
  return path;
}

// `robicp study run` on a small plan (1 environment, 2 pairs, 6 configurations, 128 perturbations).
pid_t start_study(const std::string& db) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    execl(ROBICP_CLI, ROBICP_CLI, "study", "run", "--preset", "smoke", "--source", "sim:structured", "--filter", "L2",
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
  const std::string reference = fresh_db("uninterrupted.db");
  ASSERT_EQ(wait_exit(start_study(reference)), 0);
  const std::vector<Row> expected = ResultsDb(reference).rows();
  ASSERT_EQ(expected.size(), 1536u);

  const std::string db = fresh_db("killed.db");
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
  const std::vector<Row> rows = ResultsDb(db).rows();
  ASSERT_EQ(rows.size(), expected.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].job_id, expected[i].job_id);
    EXPECT_TRUE(rows[i].final_.matrix() == expected[i].final_.matrix()) << "job " << rows[i].job_id;
    EXPECT_EQ(rows[i].iterations, expected[i].iterations);
  }
}
