// An output file written under a temporary name in its target's directory and renamed onto the
// target when complete (the ensemble, analysis and discrete-gust writers): the target checked
// (a regular file or nothing; an existing one only with force), stale temporary files of ended
// processes removed, the temporary file created exclusively and locked while it is written.
#pragma once
#include <string>

namespace gustmc::io_detail {

/// The temporary name of `target`'s output for process `pid`: ".<name>.tmp-<pid>" in the same
/// directory, with <name> shortened to a prefix and a hash where the whole would exceed the
/// directory's NAME_MAX (a valid final name never makes an invalid temporary one).
std::string temporary_name(const std::string& target, long pid);

class TemporaryOutput {
 public:
  /// Checks `path` (not empty, its directory exists, nothing or a regular file there, which only
  /// `force` replaces), removes the stale temporary files of `path` (processes that no longer
  /// run), creates and locks the temporary file. Throws Error(io, field, ...).
  TemporaryOutput(const std::string& path, bool force, const std::string& field);
  ~TemporaryOutput();  ///< removes the temporary file unless committed
  TemporaryOutput(const TemporaryOutput&) = delete;
  TemporaryOutput& operator=(const TemporaryOutput&) = delete;

  const std::string& temporary_path() const noexcept { return temp_; }
  const std::string& path() const noexcept { return path_; }
  /// fsync of the temporary file (when `sync`), the target checked again, the rename, fsync of
  /// the directory (when `sync`). Throws Error(io, field, ...); the temporary file is then
  /// removed by the destructor.
  void commit(bool sync);

 private:
  std::string path_, temp_, field_;
  bool force_ = false, committed_ = false;
  int lock_fd_ = -1, slot_ = -1;
};

/// Throws Error(io, field, ...) unless `path` names nothing or a regular file (and without
/// `force`, nothing); also refuses an empty path and a missing directory.
void check_output_target(const std::string& path, bool force, const std::string& field);

}  // namespace gustmc::io_detail
