#include "gustmc/interrupt.hpp"

#include <signal.h>
#include <unistd.h>

#include <cstring>

namespace gustmc {
namespace {

constexpr int kSlots = 4;
constexpr std::size_t kPath = 4096;

struct Slot {
  std::atomic<bool> used{false};
  char temp[kPath] = {};
  char message[kPath + 64] = {};
};
Slot g_slots[kSlots];
std::atomic<bool> g_requested{false};
// 0: an interrupt exits now; 1: a handler is exiting; 2: a commit has begun (flag only).
std::atomic<int> g_state{0};
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<bool>::is_always_lock_free,
              "the signal handlers need lock-free atomics");

void write_all(const char* s) {
  std::size_t n = std::strlen(s);
  while (n > 0) {
    const ssize_t w = ::write(STDERR_FILENO, s, n);
    if (w <= 0) return;
    s += w, n -= std::size_t(w);
  }
}

extern "C" void on_interrupt(int sig) {
  g_requested.store(true);
  int expected = 0;
  if (!g_state.compare_exchange_strong(expected, 1)) return;  // committing: the output is complete
  bool any = false;
  for (Slot& s : g_slots)
    if (s.used.load()) {
      ::unlink(s.temp);
      write_all(s.message);
      any = true;
    }
  if (!any) write_all("\ngustmc: interrupted\n");
  ::_exit(128 + sig);
}

}  // namespace

void install_interrupt_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
}

const std::atomic<bool>& interrupt_requested() noexcept { return g_requested; }

namespace interrupt_detail {

int register_temporary(const std::string& temp_path, const std::string& final_name) {
  if (temp_path.size() >= kPath) return -1;
  // A new output: interrupts exit again (a previous output of this process was committed).
  int committed = 2;
  if (g_state.compare_exchange_strong(committed, 0)) g_requested.store(false);
  for (int i = 0; i < kSlots; ++i) {
    Slot& s = g_slots[i];
    if (s.used.load()) continue;
    std::memcpy(s.temp, temp_path.c_str(), temp_path.size() + 1);
    const std::string m = "\ngustmc: interrupted; '" + final_name.substr(0, kPath - 1) +
                          "' was not written or changed\n";
    std::memcpy(s.message, m.c_str(), m.size() + 1);
    s.used.store(true);
    return i;
  }
  return -1;
}

void unregister_temporary(int slot) noexcept {
  if (slot >= 0 && slot < kSlots) g_slots[slot].used.store(false);
}

void begin_commit() noexcept {
  int expected = 0;
  if (g_state.compare_exchange_strong(expected, 2) || expected == 2) return;
  for (;;) ::pause();  // a handler is removing the temporary file and exiting
}

}  // namespace interrupt_detail
}  // namespace gustmc
