#include "output_target.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "gustmc/interrupt.hpp"
#include "hdf5_support.hpp"

namespace gustmc::io_detail {
namespace fs = std::filesystem;
namespace {

std::string directory_of(const std::string& path) {
  const fs::path dir = fs::path(path).parent_path();
  return dir.empty() ? std::string(".") : dir.string();
}

std::string stem_for(const std::string& dir, const std::string& name) {
  long name_max = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  if (name_max <= 0) name_max = 255;
  constexpr std::size_t overhead = 1 + 5 + 12;  // '.', ".tmp-", the pid and a retry suffix
  if (name.size() + overhead <= std::size_t(name_max)) return name;
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  const std::size_t keep = std::size_t(name_max) - overhead - 17;
  return name.substr(0, keep) + "~" + hex;
}

/// An open file description lock held by some process (F_OFD_GETLK).
bool locked(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return false;
  struct flock fl {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  const bool held = ::fcntl(fd, F_OFD_GETLK, &fl) == 0 && fl.l_type != F_UNLCK;
  ::close(fd);
  return held;
}

/// ".<stem>.tmp-<pid>" or ".<stem>.tmp-<pid>-<k>": the pid, or -1 for another name.
long temporary_pid(const std::string& entry, const std::string& prefix) {
  if (entry.size() <= prefix.size() || entry.compare(0, prefix.size(), prefix) != 0) return -1;
  const char* p = entry.c_str() + prefix.size();
  char* end = nullptr;
  errno = 0;
  const long pid = std::strtol(p, &end, 10);
  if (end == p || errno != 0 || pid <= 0) return -1;
  if (*end == '-') {
    const char* q = end + 1;
    std::strtol(q, &end, 10);
    if (end == q) return -1;
  }
  return *end == '\0' ? pid : -1;
}

/// Removes the temporary files of `path` that no process is writing: named for a process that
/// no longer exists (or for this one, which has not created its own yet: a PID reused in a new
/// container) and not locked by a live writer.
void remove_stale_temporaries(const std::string& dir, const std::string& prefix) {
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    const std::string entry = e->d_name;
    const long pid = temporary_pid(entry, prefix);
    if (pid < 0) continue;
    const bool ended = pid == ::getpid() || (::kill(pid_t(pid), 0) != 0 && errno == ESRCH);
    const std::string full = (fs::path(dir) / entry).string();
    if (!ended || locked(full)) continue;
    struct stat st {};
    if (::lstat(full.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    if (::unlink(full.c_str()) == 0)
      std::fprintf(stderr, "gustmc: note: removed '%s', left by an ended run (process %ld)\n",
                   full.c_str(), pid);
  }
  ::closedir(d);
}

}  // namespace

std::string temporary_name(const std::string& target, long pid) {
  const std::string dir = directory_of(target);
  std::string name = ".";  // appended: GCC 12 reports a false -Wrestrict for "literal" + std::string
  name.append(stem_for(dir, fs::path(target).filename().string())).append(".tmp-").append(std::to_string(pid));
  return (fs::path(dir) / name).string();
}

void check_output_target(const std::string& path, bool force, const std::string& field) {
  if (path.empty()) h5::fail(field, "the output path is empty");
  const std::string dir = directory_of(path);
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
    h5::fail(field, "directory '" + dir + "' of '" + path + "' does not exist");
  if (fs::path(path).filename().empty() || ::lstat(path.c_str(), &st) != 0) {
    if (fs::path(path).filename().empty()) h5::fail(field, "'" + path + "' is a directory");
    return;  // nothing there
  }
  if (S_ISDIR(st.st_mode)) h5::fail(field, "'" + path + "' is a directory");
  if (!S_ISREG(st.st_mode))
    h5::fail(field, "'" + path + "' exists and is not a regular file (" +
                        (S_ISLNK(st.st_mode)   ? "a symbolic link"
                         : S_ISCHR(st.st_mode) ? "a character device"
                         : S_ISBLK(st.st_mode) ? "a block device"
                         : S_ISFIFO(st.st_mode) ? "a FIFO"
                                               : "a socket") +
                        "): gustmc replaces regular files only, even with --force");
  if (!force) h5::fail(field, "'" + path + "' exists (use --force to overwrite it)");
}

TemporaryOutput::TemporaryOutput(const std::string& path, bool force, const std::string& field)
    : path_(path), field_(field), force_(force) {
  check_output_target(path, force, field);
  const std::string dir = directory_of(path);
  const std::string base = temporary_name(path, ::getpid());
  remove_stale_temporaries(dir, fs::path(base).filename().string().substr(
                                    0, fs::path(base).filename().string().rfind('-') + 1));
  for (int k = 0; k < 8 && lock_fd_ < 0; ++k) {
    temp_ = k == 0 ? base : base + "-" + std::to_string(k);
    lock_fd_ = ::open(temp_.c_str(), O_CREAT | O_EXCL | O_RDWR | O_CLOEXEC, 0644);
    if (lock_fd_ < 0 && errno != EEXIST) break;  // EEXIST: a live writer of this PID elsewhere
  }
  if (lock_fd_ < 0) {
    const int err = errno;
    temp_.clear();  // not ours: never unlink it
    h5::fail(field, "cannot create a file in '" + dir + "'", err);
  }
  struct flock fl {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  (void)::fcntl(lock_fd_, F_OFD_SETLK, &fl);  // best effort: a file system without locks
  slot_ = interrupt_detail::register_temporary(temp_, path_);
}

TemporaryOutput::~TemporaryOutput() {
  if (!committed_ && !temp_.empty()) ::unlink(temp_.c_str());
  interrupt_detail::unregister_temporary(slot_);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

namespace {
void fsync_path(const std::string& path, int flags, const std::string& field) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) h5::fail(field, "cannot open '" + path + "' to sync it", errno);
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0 && err != EINVAL) h5::fail(field, "fsync of '" + path + "' failed", err);
}
}  // namespace

void TemporaryOutput::commit(bool sync) {
  if (sync) fsync_path(temp_, O_RDONLY, field_);
  struct stat st {};
  if (::lstat(path_.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode)) check_output_target(path_, force_, field_);  // throws
    if (!force_) h5::fail(field_, "'" + path_ + "' appeared during the run (use --force to overwrite it)");
  }
  interrupt_detail::begin_commit();
  if (std::rename(temp_.c_str(), path_.c_str()) != 0)
    h5::fail(field_, "cannot rename '" + temp_ + "' to '" + path_ + "'", errno);
  committed_ = true;
  interrupt_detail::unregister_temporary(slot_);
  slot_ = -1;
  if (sync) fsync_path(directory_of(path_), O_RDONLY | O_DIRECTORY, field_);
}

}  // namespace gustmc::io_detail
