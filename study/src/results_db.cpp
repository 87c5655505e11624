#include "robicp/study/results_db.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "db_errors.hpp"
#include "robicp/error.hpp"

namespace robicp::study {

namespace {
const char* kSchema = R"(
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS registrations (
  job_id INTEGER PRIMARY KEY, dataset TEXT NOT NULL, environment TEXT NOT NULL,
  pair INTEGER NOT NULL, reference INTEGER NOT NULL, reading INTEGER NOT NULL, overlap REAL NOT NULL,
  filter TEXT NOT NULL, parameter REAL, perturbation INTEGER NOT NULL,
  initial TEXT NOT NULL, final TEXT NOT NULL, dt REAL NOT NULL, dtheta REAL NOT NULL,
  iterations INTEGER NOT NULL, status TEXT NOT NULL, seconds REAL NOT NULL);
CREATE TABLE IF NOT EXISTS runners (
  id INTEGER PRIMARY KEY, command TEXT NOT NULL, pid INTEGER NOT NULL, host TEXT NOT NULL,
  started REAL NOT NULL, heartbeat REAL NOT NULL, exclusive INTEGER NOT NULL);
CREATE TABLE IF NOT EXISTS claims (first INTEGER PRIMARY KEY, end INTEGER NOT NULL, runner INTEGER NOT NULL);
)";

// 16 numbers, row-major, printed so they read back to the same doubles.
std::string matrix_text(const Eigen::Isometry3d& T) {
  std::string s;
  char buf[32];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      std::snprintf(buf, sizeof buf, "%.17g", T(r, c));
      s += (s.empty() ? "" : " ") + std::string(buf);
    }
  return s;
}

Eigen::Isometry3d parse_matrix(const char* text) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  const char* p = text;
  for (int i = 0; i < 16 && p && *p; ++i) {
    char* end = nullptr;
    M(i / 4, i % 4) = std::strtod(p, &end);
    p = end;
  }
  Eigen::Isometry3d T;
  T.matrix() = M;
  return T;
}

// A prepared statement that finalizes itself.
struct Stmt {
  sqlite3_stmt* s = nullptr;
  Stmt(sqlite3* db, const char* sql, const std::string& path) {
    if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK)
      throw Error(path + ": SQLite: " + sqlite3_errmsg(db));
  }
  ~Stmt() { sqlite3_finalize(s); }
};

// Why a results database cannot be written there, before SQLite tries: "" if it can.
std::string unwritable(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(path, ec)) return ::access(path.c_str(), W_OK) == 0 ? "" : std::string("the file is not writable (") + std::strerror(errno) + ")";
  const fs::path dir = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  if (!fs::is_directory(dir, ec)) return "directory " + dir.string() + " does not exist";
  return ::access(dir.c_str(), W_OK) == 0 ? "" : "directory " + dir.string() + " is not writable (" + std::strerror(errno) + ")";
}

std::string text_col(sqlite3_stmt* s, int i) {
  const auto* t = sqlite3_column_text(s, i);
  return t ? reinterpret_cast<const char*>(t) : "";
}
}  // namespace

ResultsDb::ResultsDb(const std::string& path, Mode mode) : path_(path) {
  if (mode == Mode::ReadWrite) {
    const std::string why = unwritable(path);
    if (!why.empty()) throw Error(path + ": cannot create or update the results database: " + why);
  }
  const int flags = mode == Mode::ReadOnly ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE;
  if (sqlite3_open_v2(path.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string msg = sqlite_error(db_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw Error(path + ": cannot open results database: " + msg);
  }
  sqlite3_busy_timeout(db_, 10000);
  if (mode == Mode::ReadOnly) {
    try {
      Stmt st(db_, "SELECT COUNT(*) FROM sqlite_master WHERE name IN ('meta', 'registrations')", path_);
      if (sqlite3_step(st.s) != SQLITE_ROW || sqlite3_column_int(st.s, 0) != 2)
        throw Error(path + ": not a robicp results database (no meta and registrations tables)");
    } catch (...) {
      sqlite3_close(db_);
      db_ = nullptr;
      throw;
    }
    return;
  }
  // WAL + synchronous=NORMAL: a committed transaction survives a killed process. WAL needs shared memory
  // between the processes, which a network file system does not give: a rollback journal there.
  network_fs_ = network_fs_of(path);
  exec(network_fs_.empty() ? "PRAGMA journal_mode=WAL; PRAGMA synchronous=NORMAL;" : "PRAGMA journal_mode=DELETE; PRAGMA synchronous=FULL;");
  exec(kSchema);
}

ResultsDb::~ResultsDb() { sqlite3_close(db_); }

void ResultsDb::exec(const char* sql) const {
  char* err = nullptr;
  if (sqlite3_exec(db_, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string msg = err ? err : "";
    sqlite3_free(err);
    throw_store_error(db_, path_, "SQLite", msg.empty() ? nullptr : msg.c_str());
  }
}

void ResultsDb::transaction(const std::function<void()>& body) {
  exec("BEGIN IMMEDIATE");
  try {
    body();
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

void ResultsDb::set_meta(const std::string& key, const std::string& value) {
  Stmt st(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES(?, ?)", path_);
  sqlite3_bind_text(st.s, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(st.s, 2, value.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(st.s) != SQLITE_DONE) throw_store_error(db_, path_, "cannot store " + key);
}

std::string ResultsDb::meta(const std::string& key) const {
  Stmt st(db_, "SELECT value FROM meta WHERE key = ?", path_);
  sqlite3_bind_text(st.s, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  return sqlite3_step(st.s) == SQLITE_ROW ? text_col(st.s, 0) : "";
}

std::vector<std::int64_t> ResultsDb::done_ids() const {
  Stmt st(db_, "SELECT job_id FROM registrations ORDER BY job_id", path_);
  std::vector<std::int64_t> ids;
  while (sqlite3_step(st.s) == SQLITE_ROW) ids.push_back(sqlite3_column_int64(st.s, 0));
  return ids;
}

std::int64_t ResultsDb::count() const {
  Stmt st(db_, "SELECT COUNT(*) FROM registrations", path_);
  return sqlite3_step(st.s) == SQLITE_ROW ? sqlite3_column_int64(st.s, 0) : 0;
}

std::int64_t ResultsDb::insert(const std::vector<Row>& rows) {
  if (rows.empty()) return 0;
  exec("BEGIN IMMEDIATE");
  std::int64_t added = 0;
  try {
    Stmt st(db_,
            "INSERT OR IGNORE INTO registrations VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)", path_);
    for (const Row& r : rows) {
      sqlite3_reset(st.s);
      int i = 0;
      sqlite3_bind_int64(st.s, ++i, r.job_id);
      sqlite3_bind_text(st.s, ++i, r.dataset.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(st.s, ++i, r.environment.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_int(st.s, ++i, r.pair);
      sqlite3_bind_int(st.s, ++i, r.reference);
      sqlite3_bind_int(st.s, ++i, r.reading);
      sqlite3_bind_double(st.s, ++i, r.overlap);
      sqlite3_bind_text(st.s, ++i, r.filter.c_str(), -1, SQLITE_TRANSIENT);
      if (std::isnan(r.parameter)) sqlite3_bind_null(st.s, ++i); else sqlite3_bind_double(st.s, ++i, r.parameter);
      sqlite3_bind_int(st.s, ++i, r.perturbation);
      sqlite3_bind_text(st.s, ++i, matrix_text(r.initial).c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_text(st.s, ++i, matrix_text(r.final_).c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_double(st.s, ++i, r.dt);
      sqlite3_bind_double(st.s, ++i, r.dtheta);
      sqlite3_bind_int(st.s, ++i, r.iterations);
      sqlite3_bind_text(st.s, ++i, r.status.c_str(), -1, SQLITE_TRANSIENT);
      sqlite3_bind_double(st.s, ++i, r.seconds);
      if (sqlite3_step(st.s) != SQLITE_DONE) throw_store_error(db_, path_, "cannot store job " + std::to_string(r.job_id));
      added += sqlite3_changes(db_);
    }
    // COMMIT writes the pages (a full disk fails here): inside the try, so a failed one is rolled back.
    if (sqlite3_exec(db_, "COMMIT", nullptr, nullptr, nullptr) != SQLITE_OK)
      throw_store_error(db_, path_, "cannot commit " + std::to_string(rows.size()) + " rows");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
  return added;
}

void ResultsDb::copy_rows_from(const std::string& other) {
  Stmt attach(db_, "ATTACH DATABASE ? AS source", path_);
  sqlite3_bind_text(attach.s, 1, other.c_str(), -1, SQLITE_TRANSIENT);
  if (sqlite3_step(attach.s) != SQLITE_DONE) throw Error(other + ": cannot attach: " + sqlite3_errmsg(db_));
  try {
    exec("BEGIN IMMEDIATE");
    char* err = nullptr;
    if (sqlite3_exec(db_, "INSERT INTO main.registrations SELECT * FROM source.registrations", nullptr, nullptr, &err) != SQLITE_OK) {
      const std::string msg = err ? err : sqlite3_errmsg(db_);
      sqlite3_free(err);
      try {
        throw_store_error(db_, path_, "cannot copy the rows of " + other, msg.c_str());
      } catch (...) {
        sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
        throw;
      }
    }
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "DETACH DATABASE source", nullptr, nullptr, nullptr);
    throw;
  }
  exec("DETACH DATABASE source");
}

std::vector<Row> ResultsDb::rows() const {
  Stmt st(db_, "SELECT * FROM registrations ORDER BY job_id", path_);
  std::vector<Row> out;
  while (sqlite3_step(st.s) == SQLITE_ROW) {
    Row r;
    int i = 0;
    r.job_id = sqlite3_column_int64(st.s, i++);
    r.dataset = text_col(st.s, i++);
    r.environment = text_col(st.s, i++);
    r.pair = sqlite3_column_int(st.s, i++);
    r.reference = sqlite3_column_int(st.s, i++);
    r.reading = sqlite3_column_int(st.s, i++);
    r.overlap = sqlite3_column_double(st.s, i++);
    r.filter = text_col(st.s, i++);
    r.parameter = sqlite3_column_type(st.s, i) == SQLITE_NULL ? std::numeric_limits<double>::quiet_NaN()
                                                                : sqlite3_column_double(st.s, i);
    ++i;
    r.perturbation = sqlite3_column_int(st.s, i++);
    r.initial = parse_matrix(text_col(st.s, i++).c_str());
    r.final_ = parse_matrix(text_col(st.s, i++).c_str());
    r.dt = sqlite3_column_double(st.s, i++);
    r.dtheta = sqlite3_column_double(st.s, i++);
    r.iterations = sqlite3_column_int(st.s, i++);
    r.status = text_col(st.s, i++);
    r.seconds = sqlite3_column_double(st.s, i++);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace robicp::study
