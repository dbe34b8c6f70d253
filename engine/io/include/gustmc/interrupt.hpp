// SIGINT / SIGTERM for the command-line tool. Before an output is committed, an interrupt removes
// the temporary file being written, says so and exits 128 + signal (130 for SIGINT, 143 for
// SIGTERM) at once, whatever the process is doing (set-up, preallocation, generation, the final
// fsync): the final name is never touched. From the rename on (the commit point) it only sets the
// flag: the output is complete and the command finishes normally.
#pragma once
#include <atomic>
#include <string>

namespace gustmc {

/// Installs the handlers (idempotent). Without them a signal kills the process by default; the
/// temporary file it leaves is removed by the next write to the same name.
void install_interrupt_handlers();

/// Set by the handlers once the commit has begun (a run loop may poll it).
const std::atomic<bool>& interrupt_requested() noexcept;

namespace interrupt_detail {
/// Registers a temporary file for removal by the handlers; `final_name` is the path it becomes.
/// Returns a slot (-1 when all are in use: the file is then only removed by the destructor of its
/// writer or by a later run). Async-signal-safe on the handler side only.
int register_temporary(const std::string& temp_path, const std::string& final_name);
void unregister_temporary(int slot) noexcept;
/// Called just before the rename: from now on an interrupt no longer exits. When a handler is
/// already exiting, this call does not return.
void begin_commit() noexcept;
}  // namespace interrupt_detail

}  // namespace gustmc
