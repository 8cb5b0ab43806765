// exosim — exit codes: the one table (kExitCodes) that `exosim --help` prints and that
// README.md and docs/config.md ("Exit codes") repeat word for word (test cli.exit_codes.docs).
#pragma once

#include <string>

namespace exosim {

constexpr int kExitOk = 0;          ///< success
constexpr int kExitInternal = 1;    ///< an internal error (a bug)
constexpr int kExitUsage = 2;       ///< bad usage or bad config (messages on stderr)
constexpr int kExitSimulation = 3;  ///< the simulation failed (`run`), runs missing (`sweep --merge`)
constexpr int kExitIo = 4;          ///< an input could not be read or an output not written
constexpr int kExitLimit = 5;       ///< a size or memory limit: too large to do
// Interrupted by a signal: 128 + its number (130 for SIGINT, 143 for SIGTERM).
constexpr int kExitSigint = 130;

/// One row of the table: the code(s) as printed and what they mean.
struct ExitCodeInfo {
  const char* code;
  const char* meaning;
};

/// Every exit code of every subcommand.
constexpr ExitCodeInfo kExitCodes[] = {
    {"0", "success"},
    {"1", "an internal error (a bug in exosim: please report it)"},
    {"2",
     "bad usage or a bad input: a config (including an initial state that admits no "
     "answer, a vertical link), a study, a motion or run output; messages on stderr, "
     "nothing on stdout, no output touched"},
    {"3",
     "the simulation failed (exosim run: a solver failure, a coordinate singularity, the "
     "step budget; the rows up to the failure are written), or runs are missing from the "
     "tables of exosim sweep --merge (the merged table is written)"},
    {"4",
     "an input file (a config, a table, a study, a motion) could not be read (missing, "
     "unreadable, over its size cap: 16 MiB for a config or a study, 256 MiB for a "
     "table) or an output could not be written; no partial output is left, an existing "
     "file keeps its content"},
    {"5",
     "a limit: out of memory, or an output estimated beyond --max-output or the free disk "
     "space; nothing is written"},
    {"130",
     "interrupted by SIGINT (143: SIGTERM), in any subcommand at any moment; exosim run "
     "keeps the rows so far, exosim sweep the table of the runs done"},
};

/// "Exit codes:" and one line per code (wrapped at 92 columns), for --help.
inline std::string exitCodesHelp() {
  std::string out = "Exit codes:\n";
  for (const ExitCodeInfo& e : kExitCodes) {
    std::string line = std::string("  ") + e.code + std::string(5 - std::string(e.code).size(), ' ');
    const std::string indent(line.size(), ' ');
    std::string word;
    const std::string meaning = std::string(e.meaning) + " ";
    std::size_t used = line.size();
    bool first = true;
    for (char c : meaning) {
      if (c != ' ') {
        word += c;
        continue;
      }
      if (!first && used + 1 + word.size() > 92) {
        out += line + "\n";
        line = indent;
        used = line.size();
        first = true;
      }
      line += (first ? "" : " ") + word;
      used += (first ? 0 : 1) + word.size();
      first = false;
      word.clear();
    }
    out += line + "\n";
  }
  return out;
}

/// The table as --help prints it.
inline const std::string kExitCodesHelp = exitCodesHelp();

}  // namespace exosim
