#pragma once
// The study's results: SQLite, one row per registration, written in transactions so that a killed run
// loses only the registrations in flight and a re-run skips the ids already present.
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "robicp/error.hpp"

struct sqlite3;

namespace robicp::study {

struct Row {
  std::int64_t job_id = 0;
  std::string dataset, environment;
  int pair = 0, reference = 0, reading = 0;
  double overlap = 0;
  std::string filter;       // the paper's name, e.g. "Cauchy MAD"
  double parameter = 0;     // the studied parameter (NaN for L1, L2)
  int perturbation = 0;     // index of the start: the plan's first_perturbation + [0, perturbations)
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity(), final_ = Eigen::Isometry3d::Identity();
  double dt = 0, dtheta = 0;  // |Delta_T| (m) and theta (rad) of T_gt^-1 T_final (paper, Experiments)
  int iterations = 0;
  std::string status;       // converged, max-iterations, failed
  double seconds = 0;
};

// A failed write, with what to do about it ("free space", "raise the file size limit (ulimit -f)", ...).
struct StoreError : Error {
  StoreError(const std::string& what, std::string remedy) : Error(what), remedy(std::move(remedy)) {}
  std::string remedy;
};

class ResultsDb {
 public:
  enum class Mode { ReadWrite, ReadOnly };
  // Opens or creates (ReadWrite), or opens an existing results database without changing it (ReadOnly:
  // reports, merges). Throws robicp::Error with the path and SQLite's message (read-only dir, full disk,
  // not a results database...).
  explicit ResultsDb(const std::string& path, Mode mode = Mode::ReadWrite);
  ~ResultsDb();
  ResultsDb(const ResultsDb&) = delete;
  ResultsDb& operator=(const ResultsDb&) = delete;

  // Key/value metadata (the plan, the robicp version).
  void set_meta(const std::string& key, const std::string& value);
  std::string meta(const std::string& key) const;  // "" if absent

  // Job ids already stored, sorted.
  std::vector<std::int64_t> done_ids() const;
  std::int64_t count() const;
  // All rows in one transaction: either all land or none. Rows whose job id is already stored are skipped
  // (a job's row depends only on the job); returns how many were new. Throws StoreError.
  std::int64_t insert(const std::vector<Row>& rows);
  // Every row, by job id.
  std::vector<Row> rows() const;
  // Copies every row of another results database in one transaction (SQLite ATTACH: no rows in memory).
  // Throws, adding nothing, if a job id is already here.
  void copy_rows_from(const std::string& other_path);
  const std::string& path() const { return path_; }
  // The network file system the database is on ("nfs", "cifs", "fuse.sshfs"...), "" on a local one.
  const std::string& network_fs() const { return network_fs_; }
  sqlite3* handle() const { return db_; }
  // Runs `sql` (several statements allowed); throws StoreError with the path and SQLite's reason.
  void exec(const char* sql) const;
  // `body` inside BEGIN IMMEDIATE ... COMMIT (rolled back if it throws): one writer at a time.
  void transaction(const std::function<void()>& body);

 private:
  std::string path_, network_fs_;
  sqlite3* db_ = nullptr;
};

}  // namespace robicp::study
