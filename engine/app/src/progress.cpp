#include "gustmc/progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

namespace gustmc {
namespace {
double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
std::string duration(double s) {
  char buf[32];
  if (!std::isfinite(s)) return "?";
  if (s < 120) std::snprintf(buf, sizeof buf, "%.1f s", s);
  else if (s < 7200) std::snprintf(buf, sizeof buf, "%.1f min", s / 60);
  else std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  return buf;
}
}  // namespace

ProgressReporter::Mode ProgressReporter::mode_for(std::FILE* out, bool quiet) {
  if (quiet) return Mode::quiet;
  return isatty(fileno(out)) ? Mode::bar : Mode::lines;
}

ProgressReporter::ProgressReporter(std::int64_t total, std::FILE* out)
    : ProgressReporter(total, out, mode_for(out)) {}

ProgressReporter::ProgressReporter(std::int64_t total, std::FILE* out, Mode mode,
                                   double line_interval_s, double tick_s)
    : total_(std::max<std::int64_t>(total, 1)), out_(out), mode_(mode),
      interval_s_(line_interval_s), tick_s_(tick_s), start_(std::chrono::steady_clock::now()),
      last_draw_(start_), last_line_(start_) {
  if (mode_ != Mode::quiet) ticker_ = std::thread([this] { tick_loop(); });
}

ProgressReporter::~ProgressReporter() {
  {
    std::lock_guard lock(mutex_);
    finished_ = true;
  }
  stop_cv_.notify_all();
  if (ticker_.joinable()) ticker_.join();
}

std::string ProgressReporter::format(std::int64_t done, std::int64_t total, double elapsed_s,
                                     int width) {
  const double frac = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total - done) / rate : INFINITY;
  std::string bar;
  if (width > 0) {
    const int fill = static_cast<int>(std::lround(frac * width));
    bar.assign(1, '[');
    bar.append(static_cast<std::size_t>(fill), '#');
    bar.append(static_cast<std::size_t>(width - fill), '-');
    bar += "] ";
  }
  char buf[200];
  std::snprintf(buf, sizeof buf, "%5.1f %%  %lld/%lld realizations  %.1f /s  elapsed %s  ETA %s",
                100 * frac, static_cast<long long>(done), static_cast<long long>(total), rate,
                duration(elapsed_s).c_str(), duration(eta).c_str());
  return bar + buf;
}

bool ProgressReporter::line_due(std::int64_t done, std::int64_t last_done, std::int64_t total,
                                double since_last_s, double interval_s) {
  if (since_last_s >= interval_s) return true;
  if (total <= 0 || done <= last_done) return false;
  // The tenth reached: floor(10 done / total) with integers (no rounding at the boundaries).
  const auto tenth = [&](std::int64_t d) { return d < 0 ? -1 : (10 * d) / total; };
  return tenth(done) > tenth(last_done);
}

void ProgressReporter::draw(bool final_draw) {
  const std::int64_t done = done_.load();
  if (mode_ == Mode::bar) {
    std::fprintf(out_, "\r%s\033[K%s", format(done, total_, since(start_), 30).c_str(),
                 final_draw ? "\n" : "");
    drawn_ = true;
    last_draw_ = std::chrono::steady_clock::now();
  } else {
    std::fprintf(out_, "gustmc: %s\n", format(done, total_, since(start_), 0).c_str());
    last_line_done_ = done;
    last_line_ = std::chrono::steady_clock::now();
  }
  std::fflush(out_);
}

bool ProgressReporter::draw_due(bool from_ticker) const {
  if (mode_ == Mode::lines)
    return line_due(done_.load(), last_line_done_, total_, since(last_line_), interval_s_);
  // The bar: at most 10 draws a second from update(), and one a tick while nothing arrives.
  return from_ticker ? since(last_draw_) >= 0.5 * tick_s_ : !drawn_ || since(last_draw_) >= 0.1;
}

void ProgressReporter::tick_loop() {
  std::unique_lock lock(mutex_);
  while (!finished_) {
    stop_cv_.wait_for(lock, std::chrono::duration<double>(tick_s_));
    if (!finished_ && draw_due(true)) draw(false);
  }
}

void ProgressReporter::update(std::int64_t done) {
  if (mode_ == Mode::quiet) return;
  done_.store(done);
  std::lock_guard lock(mutex_);
  if (!finished_ && draw_due(false)) draw(false);
}

void ProgressReporter::finish(std::int64_t done) {
  if (mode_ == Mode::quiet) return;
  done_.store(done);
  {
    std::lock_guard lock(mutex_);
    if (finished_) return;
    finished_ = true;
    if (mode_ == Mode::bar || last_line_done_ != done) draw(true);
  }
  stop_cv_.notify_all();
  if (ticker_.joinable()) ticker_.join();
}

}  // namespace gustmc
