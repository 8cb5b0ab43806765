// exosim — exit codes (docs/config.md, "Exit codes"; shown by --help).
#pragma once

namespace exosim {

constexpr int kExitOk = 0;          ///< success
constexpr int kExitInternal = 1;    ///< an internal error (a bug)
constexpr int kExitUsage = 2;       ///< bad usage or bad config (messages on stderr)
constexpr int kExitSimulation = 3;  ///< the simulation failed (`run`)
constexpr int kExitIo = 4;          ///< an input could not be read or an output not written
// `run` interrupted by a signal: 128 + its number (130 for SIGINT, 143 for SIGTERM).

constexpr const char* kExitCodesHelp =
    "Exit codes:\n"
    "  0  success\n"
    "  1  an internal error (a bug in exosim: please report it)\n"
    "  2  bad usage or bad config (messages on stderr, nothing on stdout, no output touched)\n"
    "  3  the simulation failed (the rows up to the failure are written)\n"
    "  4  an input file could not be read or an output could not be written (no partial\n"
    "     output is left, an existing file keeps its content)\n"
    "  130  run interrupted by SIGINT (143: SIGTERM); the rows so far are written\n";

}  // namespace exosim
