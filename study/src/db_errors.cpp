#include "db_errors.hpp"

#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/statfs.h>
#include <sys/statvfs.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "robicp/study/results_db.hpp"

namespace robicp::study {

namespace {

// Kernel file systems whose locking SQLite cannot rely on (statfs f_type, linux/magic.h).
const char* network_magic(long type) {
  switch (static_cast<unsigned long>(type) & 0xffffffffUL) {
    case 0x6969: return "nfs";
    case 0x517B: return "smb";
    case 0xFF534D42: return "cifs";
    case 0xFE534D42: return "smb2";
    case 0x564c: return "ncp";
    case 0x5346414F: return "afs";
    case 0x73757245: return "coda";
    case 0x00C36400: return "ceph";
    case 0x01021997: return "9p";
    case 0x0BD00BD0: return "lustre";
    case 0x47504653: return "gpfs";
    case 0x01161970: return "gfs2";
    case 0x7461636f: return "ocfs2";
    default: return nullptr;
  }
}

// The FUSE file system type of the mount holding `dir` ("fuse.sshfs"), from /proc/self/mountinfo.
std::string fuse_type(const std::string& dir) {
  std::ifstream in("/proc/self/mountinfo");
  std::string line, best_type;
  size_t best = 0;
  while (std::getline(in, line)) {
    std::istringstream f(line);
    std::string id, parent, dev, root, mount, field;
    f >> id >> parent >> dev >> root >> mount;
    while (f >> field && field != "-") {}
    std::string type;
    f >> type;
    const bool inside = dir.compare(0, mount.size(), mount) == 0 &&
                        (dir.size() == mount.size() || mount == "/" || dir[mount.size()] == '/');
    if (inside && mount.size() >= best) best = mount.size(), best_type = type;
  }
  return best_type;
}
}  // namespace

// Why a write failed for lack of space, "" if it did not: SQLITE_FULL or ENOSPC (disk full), EDQUOT (quota),
// EFBIG or a file of the database at RLIMIT_FSIZE (file size limit; SQLite does not always keep the errno).
Space lack_of_space(sqlite3* db) {
  const int code = sqlite3_errcode(db) & 0xff, sys = sqlite3_system_errno(db);
  if (code == SQLITE_FULL || (code == SQLITE_IOERR && sys == ENOSPC)) return {"is the disk full?", "free space"};
  if (code != SQLITE_IOERR) return {};
  if (sys == EDQUOT) return {"the disk quota is used up", "free space in the quota"};
  const char* file = sqlite3_db_filename(db, "main");
  rlimit limit{};
  if (file && *file && getrlimit(RLIMIT_FSIZE, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
    std::error_code ec;
    std::uintmax_t largest = 0;
    for (const char* suffix : {"", "-wal", "-journal"}) {
      const auto size = std::filesystem::file_size(std::string(file) + suffix, ec);
      if (!ec) largest = std::max(largest, size);
    }
    if (sys == EFBIG || largest + 65536 >= limit.rlim_cur)
      return {"is the disk full? No: the file size limit (ulimit -f) of " + std::to_string(limit.rlim_cur) + " bytes is reached",
              "raise the file size limit (ulimit -f)"};
  }
  struct statvfs fs {};
  if (file && *file && ::statvfs(std::filesystem::path(file).parent_path().c_str(), &fs) == 0 &&
      static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize) < 1 << 20)
    return {"is the disk full? Yes: less than 1 MiB is free", "free space"};
  return {};
}

std::string sqlite_error(sqlite3* db, const char* message) {
  if (!db) return "out of memory";
  std::string msg = message ? message : sqlite3_errmsg(db);
  const int sys = sqlite3_system_errno(db);
  const int code = sqlite3_errcode(db) & 0xff;
  if (sys != 0 && (code == SQLITE_IOERR || code == SQLITE_FULL || code == SQLITE_CANTOPEN)) msg += std::string(" (") + std::strerror(sys) + ")";
  if (const Space space = lack_of_space(db); !space.why.empty()) msg += " - " + space.why;
  else if (code == SQLITE_BUSY || code == SQLITE_LOCKED) msg += " - another process held the database's lock for over 10 s";
  else if (code == SQLITE_READONLY) msg += " - the database or its directory is no longer writable";
  return msg;
}

void throw_store_error(sqlite3* db, const std::string& path, const std::string& what, const char* message) {
  const std::string remedy = lack_of_space(db).remedy;
  throw StoreError(path + ": " + what + ": " + sqlite_error(db, message), remedy.empty() ? "remove the cause above" : remedy);
}

std::string network_fs_of(const std::string& path) {
  if (const char* v = std::getenv("ROBICP_STUDY_ASSUME_NETWORK_FS"); v && std::string(v) == "1") return "nfs (assumed)";
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  if (!fs::exists(p, ec)) p = p.parent_path();
  struct statfs s {};
  if (::statfs(p.c_str(), &s) != 0) return "";
  if (const char* name = network_magic(static_cast<long>(s.f_type))) return name;
  if (static_cast<unsigned long>(s.f_type) != 0x65735546UL) return "";  // FUSE_SUPER_MAGIC
  const std::string type = fuse_type(fs::canonical(p, ec).string());
  for (const char* net : {"sshfs", "rclone", "s3fs", "gcsfuse", "glusterfs", "davfs", "smbnetfs", "cephfs", "juicefs"})
    if (type == std::string("fuse.") + net) return type;
  return "";
}

}  // namespace robicp::study
