// Progress of a long run on stderr: a bar with rate and ETA redrawn at least once a second on a
// terminal; otherwise (log files, batch jobs, CI) one plain line at every 10 % and at least every
// 30 s; nothing when quiet.
#pragma once
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

namespace gustmc {

class ProgressReporter {
 public:
  enum class Mode { quiet, bar, lines };
  /// quiet, else bar when `out` is a terminal, lines otherwise.
  static Mode mode_for(std::FILE* out, bool quiet = false);
  /// `mode` defaults to mode_for(out). `tick_s`: the bar's redraw and the lines' check interval;
  /// `line_interval_s`: the longest gap between two plain lines.
  explicit ProgressReporter(std::int64_t total, std::FILE* out = stderr);
  ProgressReporter(std::int64_t total, std::FILE* out, Mode mode, double line_interval_s = 30.0,
                   double tick_s = 1.0);
  ~ProgressReporter();
  ProgressReporter(const ProgressReporter&) = delete;
  ProgressReporter& operator=(const ProgressReporter&) = delete;

  /// Realizations done so far (any thread). The bar is redrawn at most 10 times a second from
  /// here, and once a second by the reporter's own thread while nothing is reported.
  void update(std::int64_t done);
  /// Final state: the bar's last draw, or the lines' 100 % line; stops the reporter's thread.
  void finish(std::int64_t done);
  Mode mode() const noexcept { return mode_; }

  /// "[#####-----]  52.0 %  520/1000 realizations  260.1 /s  ETA 1.8 s" (for tests and logs).
  static std::string format(std::int64_t done, std::int64_t total, double elapsed_s, int width);
  /// Lines mode: a line is due when `done` has reached the next multiple of 10 % since the last
  /// line (`last_done`), or `since_last_s` >= `interval_s`.
  static bool line_due(std::int64_t done, std::int64_t last_done, std::int64_t total,
                       double since_last_s, double interval_s);

 private:
  void draw(bool final_draw);            // with mutex_ held
  bool draw_due(bool from_ticker) const;  // with mutex_ held
  void tick_loop();

  std::int64_t total_;
  std::FILE* out_;
  Mode mode_;
  double interval_s_, tick_s_;
  std::chrono::steady_clock::time_point start_, last_draw_, last_line_;
  std::atomic<std::int64_t> done_{0};
  std::int64_t last_line_done_ = -1;
  bool drawn_ = false, finished_ = false;
  std::mutex mutex_;
  std::condition_variable stop_cv_;
  std::thread ticker_;
};

}  // namespace gustmc
