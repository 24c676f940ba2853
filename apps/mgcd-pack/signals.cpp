#include "signals.hpp"

#include <atomic>
#include <csignal>

namespace mgcd::apps {

namespace {

std::atomic<int> g_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the handler may only touch lock-free atomics");

extern "C" void on_stop_signal(int sig) { g_signal.store(sig, std::memory_order_relaxed); }

}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // one-shot: a second signal takes the default action
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // A file that outgrows RLIMIT_FSIZE (`ulimit -f`) would kill the run by SIGXFSZ, in the
  // middle of a write; ignored, the write fails with EFBIG and the run stops with its error
  // (the last checkpoint intact), as on a full disk.
  std::signal(SIGXFSZ, SIG_IGN);
}

int stop_signal() noexcept { return g_signal.load(std::memory_order_relaxed); }

}  // namespace mgcd::apps
