// exosim — SIGINT and SIGTERM from the first instruction (docs/config.md, "Signals").
//
// main() installs the handlers before anything else. A signal then ends exosim at once,
// in any subcommand and at any moment (loading, checking, writing): the handler removes
// every temporary output file (OutputFile registers them), prints "exosim: interrupted by
// SIGINT" and exits with 128 + the signal's number. Only while a DeferSignals is alive
// does the first signal merely set a flag: exosim run's integration then stops within a
// solver step and keeps its rows; a second one ends exosim at once as above. exosim sweep
// defers two: the first starts no further run, the second stops the running ones (the
// abort flag), a third ends exosim at once (docs/sweep.md, "Resuming, interrupting").
// The handler calls only async-signal-safe functions (unlink, write, _exit).
#pragma once

#include <csignal>
#include <cstddef>
#include <string>

namespace exosim {

/// Installs the handlers of SIGINT and SIGTERM (SA_RESTART) and ignores SIGXFSZ, so that
/// a write beyond `ulimit -f` fails with EFBIG (exit 4) instead of killing exosim.
void installSignalHandlers();

/// The flag a deferred signal sets: its number, 0 before (SimulationOptions::stop_flag).
volatile std::sig_atomic_t* signalFlag();
inline int pendingSignal() { return *signalFlag(); }

/// "SIGINT", "SIGTERM" or "a signal".
const char* signalName(int sig);

/// The flag that a second deferred signal sets (DeferSignals(2)): its number, 0 before.
volatile std::sig_atomic_t* abortFlag();

/// While alive, the first SIGINT/SIGTERM only sets signalFlag(), and with `count` 2 the
/// second abortFlag() (both cleared on construction); the next one ends exosim at once.
class DeferSignals {
 public:
  explicit DeferSignals(int count = 1);
  ~DeferSignals();
  DeferSignals(const DeferSignals&) = delete;
  DeferSignals& operator=(const DeferSignals&) = delete;
};

/// While alive, SIGINT and SIGTERM are blocked (held pending, delivered when it ends): for the
/// few instructions between creating a temporary file and registering it (or unlinking it),
/// so that no signal can come in between and leave the file behind.
class BlockSignals {
 public:
  BlockSignals();
  ~BlockSignals();
  BlockSignals(const BlockSignals&) = delete;
  BlockSignals& operator=(const BlockSignals&) = delete;

 private:
  sigset_t old_;
};

/// While alive, SIGPIPE is ignored (a write to a closed pipe fails with EPIPE instead).
class IgnoreSigpipe {
 public:
  IgnoreSigpipe();
  ~IgnoreSigpipe();
  IgnoreSigpipe(const IgnoreSigpipe&) = delete;
  IgnoreSigpipe& operator=(const IgnoreSigpipe&) = delete;

 private:
  struct sigaction old_ {};
};

/// A temporary file the handler removes before exiting: a slot (or -1 when all slots are
/// taken or the name is too long: then the file may be left behind on a signal).
int registerTemporary(const std::string& path);
void forgetTemporary(int slot);

}  // namespace exosim
