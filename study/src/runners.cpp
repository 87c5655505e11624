#include "robicp/study/runners.hpp"

#include <signal.h>
#include <sqlite3.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <optional>

#include "db_errors.hpp"
#include "robicp/error.hpp"

namespace robicp::study {

namespace {
double now_seconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

struct Stmt {
  sqlite3_stmt* s = nullptr;
  Stmt(const ResultsDb& db, const char* sql) {
    if (sqlite3_prepare_v2(db.handle(), sql, -1, &s, nullptr) != SQLITE_OK) throw_store_error(db.handle(), db.path(), "SQLite");
  }
  ~Stmt() { sqlite3_finalize(s); }
  void done(const ResultsDb& db, const char* what) {
    if (sqlite3_step(s) != SQLITE_DONE) throw_store_error(db.handle(), db.path(), what);
  }
};

// db.transaction returning the body's value.
template <class F>
auto in_transaction(ResultsDb& db, F&& body) {
  decltype(body()) out{};
  db.transaction([&] { out = body(); });
  return out;
}

bool has_runners_table(const ResultsDb& db) {
  Stmt st(db, "SELECT COUNT(*) FROM sqlite_master WHERE name = 'runners'");
  return sqlite3_step(st.s) == SQLITE_ROW && sqlite3_column_int(st.s, 0) == 1;
}

std::vector<RunnerInfo> all_runners(const ResultsDb& db) {
  std::vector<RunnerInfo> out;
  if (!has_runners_table(db)) return out;
  Stmt st(db, "SELECT id, command, pid, host, started, heartbeat, exclusive FROM runners ORDER BY id");
  while (sqlite3_step(st.s) == SQLITE_ROW) {
    RunnerInfo r;
    r.id = sqlite3_column_int64(st.s, 0);
    r.command = reinterpret_cast<const char*>(sqlite3_column_text(st.s, 1));
    r.pid = static_cast<long>(sqlite3_column_int64(st.s, 2));
    r.host = reinterpret_cast<const char*>(sqlite3_column_text(st.s, 3));
    r.started = sqlite3_column_double(st.s, 4);
    r.heartbeat = sqlite3_column_double(st.s, 5);
    r.exclusive = sqlite3_column_int(st.s, 6) != 0;
    out.push_back(std::move(r));
  }
  return out;
}

// Gone: no such pid on this host (a pid equal to ours under another id is a previous life of it), or no
// heartbeat for kStaleSeconds (another host, or a pid reused on this one).
bool gone(const RunnerInfo& r) {
  if (now_seconds() - r.heartbeat > kStaleSeconds) return true;
  if (r.host != host_name()) return false;
  if (r.pid == static_cast<long>(getpid())) return true;
  return kill(static_cast<pid_t>(r.pid), 0) != 0 && errno == ESRCH;
}

// Drops gone runners (but `keep`) and their claims; returns the live others. Inside a transaction.
std::vector<RunnerInfo> drop_gone(ResultsDb& db, std::int64_t keep) {
  std::vector<RunnerInfo> live;
  for (RunnerInfo& r : all_runners(db)) {
    if (r.id == keep) continue;
    if (!gone(r)) {
      live.push_back(std::move(r));
      continue;
    }
    for (const char* sql : {"DELETE FROM claims WHERE runner = ?", "DELETE FROM runners WHERE id = ?"}) {
      Stmt st(db, sql);
      sqlite3_bind_int64(st.s, 1, r.id);
      st.done(db, "cannot drop the claims of a runner that is gone");
    }
  }
  return live;
}

std::string refusal(const ResultsDb& db, const RunnerInfo& me, const RunnerInfo& other) {
  std::string msg = db.path() + ": " + other.text() + " is writing this database; ";
  if (other.command != "study run" || me.command != "study run")
    return msg + "wait until it ends (or stop it), then run the same command again";
  const std::string fs = db.network_fs().empty() ? "as seen from " + other.host : db.network_fs();
  return msg + "it is on a network file system (" + fs + "), where SQLite's locks are unreliable, so only one " +
         "process may write it. Wait until it ends, or split the plan into shards, each on its own database: " +
         "`robicp study plan --shards N --out P`, then `robicp study slurm --plan P` (or `robicp study run --plan P " +
         "--shard I` per shard), then `robicp study merge`";
}

// The claims of other runners overlapping [first, end), sorted by first.
std::vector<std::pair<std::int64_t, std::int64_t>> claimed(const ResultsDb& db, std::int64_t first, std::int64_t end,
                                                           std::int64_t me, bool& by_others) {
  Stmt st(db, "SELECT first, end, runner FROM claims WHERE first < ? AND end > ? ORDER BY first");
  sqlite3_bind_int64(st.s, 1, end);
  sqlite3_bind_int64(st.s, 2, first);
  std::vector<std::pair<std::int64_t, std::int64_t>> out;
  by_others = false;
  while (sqlite3_step(st.s) == SQLITE_ROW) {
    out.emplace_back(sqlite3_column_int64(st.s, 0), sqlite3_column_int64(st.s, 1));
    by_others |= sqlite3_column_int64(st.s, 2) != me;
  }
  return out;
}

// Ids of [first, end) already stored, ascending.
std::vector<std::int64_t> stored(const ResultsDb& db, std::int64_t first, std::int64_t end) {
  Stmt st(db, "SELECT job_id FROM registrations WHERE job_id >= ? AND job_id < ? ORDER BY job_id");
  sqlite3_bind_int64(st.s, 1, first);
  sqlite3_bind_int64(st.s, 2, end);
  std::vector<std::int64_t> ids;
  while (sqlite3_step(st.s) == SQLITE_ROW) ids.push_back(sqlite3_column_int64(st.s, 0));
  return ids;
}

// Up to n ids of the first gap of [first, end) between claims that holds unstored ids.
std::vector<std::int64_t> free_ids(const ResultsDb& db, std::int64_t first, std::int64_t end, std::int64_t n,
                                   const std::vector<std::pair<std::int64_t, std::int64_t>>& claims) {
  std::vector<std::int64_t> ids;
  std::int64_t at = first;
  for (size_t c = 0; c <= claims.size() && ids.empty(); ++c) {
    const std::int64_t gap_end = c < claims.size() ? std::min(end, claims[c].first) : end;
    while (at < gap_end && static_cast<std::int64_t>(ids.size()) < n) {  // a window of n ids at a time
      const std::int64_t window = std::min(gap_end, at + n);
      const std::vector<std::int64_t> done = stored(db, at, window);
      for (std::int64_t id = at; id < window && static_cast<std::int64_t>(ids.size()) < n; ++id)
        if (!std::binary_search(done.begin(), done.end(), id)) ids.push_back(id);
      at = window;
    }
    if (c < claims.size()) at = std::max(at, claims[c].second);
  }
  return ids;
}
}  // namespace

std::string RunnerInfo::text() const {
  const std::time_t t = static_cast<std::time_t>(started);
  char when[64];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
  return "`robicp " + command + "` (pid " + std::to_string(pid) + " on host " + host + ", started " + when + ")";
}

std::vector<RunnerInfo> live_runners(const ResultsDb& db) {
  std::vector<RunnerInfo> live = all_runners(db);
  live.erase(std::remove_if(live.begin(), live.end(), gone), live.end());
  return live;
}

Runner::Runner(ResultsDb& db, const std::string& command) : db_(db) {
  me_.command = command;
  me_.pid = static_cast<long>(getpid());
  me_.host = host_name();
  me_.started = me_.heartbeat = now_seconds();
  me_.exclusive = !db.network_fs().empty() || command != "study run";
  // A blocker on another host whose heartbeat does not move may be the killed first copy of a requeued task:
  // wait until it moves (alive: refused) or goes stale (gone: its place is taken), at most kStaleSeconds.
  double seen = -1;
  while (const auto blocker = try_register()) {
    if (blocker->host == me_.host || (seen >= 0 && blocker->heartbeat != seen)) throw Error(refusal(db_, me_, *blocker));
    if (seen < 0)
      std::fprintf(stderr, "%s: %s holds it; waiting up to %.0f s for its heartbeat\n", db_.path().c_str(),
                   blocker->text().c_str(), kStaleSeconds);
    seen = blocker->heartbeat;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  heart_ = std::thread([this] { beat_until_stopped(); });
}

std::optional<RunnerInfo> Runner::try_register() {
  std::optional<RunnerInfo> blocker;
  db_.transaction([&] {
    for (const RunnerInfo& other : drop_gone(db_, -1))
      if (me_.exclusive || other.exclusive) {
        blocker = other;
        return;
      }
    Stmt st(db_, "INSERT INTO runners(command, pid, host, started, heartbeat, exclusive) VALUES(?, ?, ?, ?, ?, ?)");
    sqlite3_bind_text(st.s, 1, me_.command.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_int64(st.s, 2, me_.pid);
    sqlite3_bind_text(st.s, 3, me_.host.c_str(), -1, SQLITE_TRANSIENT);
    sqlite3_bind_double(st.s, 4, me_.started);
    sqlite3_bind_double(st.s, 5, me_.heartbeat);
    sqlite3_bind_int(st.s, 6, me_.exclusive);
    st.done(db_, "cannot register this process as a runner");
    me_.id = sqlite3_last_insert_rowid(db_.handle());
  });
  return blocker;
}

Runner::~Runner() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  heart_.join();
  for (const char* sql : {"DELETE FROM claims WHERE runner = ?", "DELETE FROM runners WHERE id = ?"}) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_.handle(), sql, -1, &s, nullptr) == SQLITE_OK) {
      sqlite3_bind_int64(s, 1, me_.id);
      sqlite3_step(s);  // if this fails, the claims go when the pid is seen gone
    }
    sqlite3_finalize(s);
  }
}

// Its own connection: the owner's may be inside a long transaction. A failed beat is retried at the next.
// Re-inserts the row if another process dropped it (this one was stopped, e.g. by SIGSTOP, for too long).
void Runner::beat_until_stopped() {
  try {
    ResultsDb own(db_.path());
    std::unique_lock<std::mutex> lock(mutex_);
    while (!cv_.wait_for(lock, std::chrono::duration<double>(kHeartbeatSeconds), [this] { return stop_; })) {
      Stmt st(own, "INSERT OR REPLACE INTO runners(id, command, pid, host, started, heartbeat, exclusive) VALUES(?, ?, ?, ?, ?, ?, ?)");
      sqlite3_bind_int64(st.s, 1, me_.id);
      sqlite3_bind_text(st.s, 2, me_.command.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_int64(st.s, 3, me_.pid);
      sqlite3_bind_text(st.s, 4, me_.host.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_double(st.s, 5, me_.started);
      sqlite3_bind_double(st.s, 6, now_seconds());
      sqlite3_bind_int(st.s, 7, me_.exclusive);
      sqlite3_step(st.s);
    }
  } catch (const Error&) {  // no own connection: the owner's writes fail too and say why
  }
}

std::vector<std::int64_t> Runner::claim(std::int64_t first, std::int64_t end, std::int64_t n, bool alone) {
  return in_transaction(db_, [&] {
    drop_gone(db_, me_.id);
    bool by_others = false;
    const auto claims = claimed(db_, first, end, me_.id, by_others);
    std::vector<std::int64_t> ids;
    if (alone && by_others) return ids;
    ids = free_ids(db_, first, end, n, claims);
    if (ids.empty()) return ids;
    Stmt st(db_, "INSERT INTO claims(first, end, runner) VALUES(?, ?, ?)");
    sqlite3_bind_int64(st.s, 1, ids.front());
    sqlite3_bind_int64(st.s, 2, ids.back() + 1);
    sqlite3_bind_int64(st.s, 3, me_.id);
    st.done(db_, "cannot claim jobs");
    return ids;
  });
}

void Runner::release(std::int64_t first, std::int64_t end) {
  Stmt st(db_, "DELETE FROM claims WHERE runner = ? AND first >= ? AND first < ?");
  sqlite3_bind_int64(st.s, 1, me_.id);
  sqlite3_bind_int64(st.s, 2, first);
  sqlite3_bind_int64(st.s, 3, end);
  st.done(db_, "cannot release claims");
}

}  // namespace robicp::study
