#pragma once
// SQLite failures in words that name their real cause, shared by the results database and its runners.
#include <string>

struct sqlite3;

namespace robicp::study {

// The last failure of `db` for lack of space: why ("" if not) and what frees it.
struct Space {
  std::string why, remedy;
};
Space lack_of_space(sqlite3* db);
// SQLite's message (or `message`, sqlite3_exec's) with the system's reason when there is one ("disk I/O error
// (No space left on device) - is the disk full?"), and what a lock held too long means.
std::string sqlite_error(sqlite3* db, const char* message = nullptr);
// Throws StoreError("<path>: <what>: <sqlite_error>") with the remedy.
[[noreturn]] void throw_store_error(sqlite3* db, const std::string& path, const std::string& what, const char* message = nullptr);

// The network file system holding `path` (or its directory): "nfs", "cifs", "smb2", "fuse.sshfs", ...; "" if
// local. SQLite's locks and WAL are unreliable there. ROBICP_STUDY_ASSUME_NETWORK_FS=1 makes every path network
// (tests).
std::string network_fs_of(const std::string& path);

}  // namespace robicp::study
