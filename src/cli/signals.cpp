#include "signals.hpp"

#include <pthread.h>
#include <unistd.h>

#include <cstring>

namespace exosim {

namespace {

volatile std::sig_atomic_t g_signal = 0;
volatile std::sig_atomic_t g_abort = 0;
volatile std::sig_atomic_t g_defer = 0;  ///< how many signals only set a flag (0, 1 or 2)

constexpr std::size_t kSlots = 16;
constexpr std::size_t kPathMax = 4096;
char g_temp[kSlots][kPathMax];
volatile std::sig_atomic_t g_used[kSlots] = {};

void say(const char* s) {
  const std::size_t n = std::strlen(s);
  ssize_t unused = ::write(2, s, n);
  (void)unused;
}

extern "C" void onSignal(int sig) {
  if (g_defer >= 1 && g_signal == 0) {
    g_signal = sig;
    return;
  }
  if (g_defer >= 2 && g_abort == 0) {
    g_abort = sig;
    return;
  }
  for (std::size_t k = 0; k < kSlots; ++k)
    if (g_used[k]) ::unlink(g_temp[k]);
  say("exosim: interrupted by ");
  say(signalName(sig));
  say("\n");
  ::_exit(128 + sig);
}

}  // namespace

const char* signalName(int sig) {
  return sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal";
}

void installSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sigaddset(&sa.sa_mask, SIGINT);
  sigaddset(&sa.sa_mask, SIGTERM);
  // SA_RESTART: a write blocked on a full pipe resumes after a deferred signal instead of
  // failing with EINTR (which would turn an interruption into exit 4).
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGXFSZ, SIG_IGN);
}

volatile std::sig_atomic_t* signalFlag() { return &g_signal; }

volatile std::sig_atomic_t* abortFlag() { return &g_abort; }

DeferSignals::DeferSignals(int count) {
  g_signal = 0;
  g_abort = 0;
  g_defer = count;
}
DeferSignals::~DeferSignals() { g_defer = 0; }

BlockSignals::BlockSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, &old_);
}
BlockSignals::~BlockSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }

IgnoreSigpipe::IgnoreSigpipe() {
  struct sigaction ign {};
  ign.sa_handler = SIG_IGN;
  sigemptyset(&ign.sa_mask);
  sigaction(SIGPIPE, &ign, &old_);
}
IgnoreSigpipe::~IgnoreSigpipe() { sigaction(SIGPIPE, &old_, nullptr); }

int registerTemporary(const std::string& path) {
  if (path.empty() || path.size() + 1 > kPathMax) return -1;
  for (std::size_t k = 0; k < kSlots; ++k)
    if (!g_used[k]) {
      std::memcpy(g_temp[k], path.c_str(), path.size() + 1);
      g_used[k] = 1;
      return static_cast<int>(k);
    }
  return -1;
}

void forgetTemporary(int slot) {
  if (slot >= 0 && static_cast<std::size_t>(slot) < kSlots) g_used[slot] = 0;
}

}  // namespace exosim
