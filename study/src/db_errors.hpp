#pragma once
// SQLite failures in words that name their real cause, shared by the results database and its runners.
#include <string>

struct sqlite3;

namespace robicp::study {

// SQLite's message (or `message`, sqlite3_exec's) with the system's reason when there is one ("disk I/O error
// (No space left on device) - the disk is full"), and what a lock held too long means.
std::string sqlite_error(sqlite3* db, const char* message = nullptr);
// The last failure was for lack of space: SQLITE_FULL, ENOSPC, EDQUOT, EFBIG.
bool sqlite_no_space(sqlite3* db);
// Throws StoreError("<path>: <what>: <sqlite_error>").
[[noreturn]] void throw_store_error(sqlite3* db, const std::string& path, const std::string& what, const char* message = nullptr);

// The network file system holding `path` (or its directory): "nfs", "cifs", "smb2", "fuse.sshfs", ...; "" if
// local. SQLite's locks and WAL are unreliable there. ROBICP_STUDY_ASSUME_NETWORK_FS=1 makes every path network
// (tests).
std::string network_fs_of(const std::string& path);

}  // namespace robicp::study
