// Signal handling for clean stops: the handler only stores to a lock-free atomic.
#include "common/cancel.h"

#include <atomic>
#include <csignal>

namespace pavetwin {
namespace {

std::atomic<bool> g_cancel{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void on_interrupt(int sig) {
  if (g_cancel.load(std::memory_order_relaxed)) {
    // Second interrupt: the user insists; fall back to the default action.
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    return;
  }
  g_cancel.store(true, std::memory_order_relaxed);
}

}  // namespace

void install_interrupt_handler() {
  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
}

bool cancel_requested() { return g_cancel.load(std::memory_order_relaxed); }
void request_cancel() { g_cancel.store(true, std::memory_order_relaxed); }
void reset_cancel() { g_cancel.store(false, std::memory_order_relaxed); }

}  // namespace pavetwin
