// exosim — one line of stderr redrawn in place with '\r': the progress lines of `exosim run`
// and `exosim sweep` (docs/config.md, "The progress line"; docs/sweep.md).
#pragma once

#include <sys/ioctl.h>

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <string>

namespace exosim {

/// The time left of a progress line: "H:MM:SS" (rounded to the second), "1.2e+04 h" from
/// 10^9 s on, "-" for a negative or undefined one.
inline std::string etaText(double seconds) {
  char buf[48];
  if (!(seconds >= 0)) return "-";
  if (seconds >= 1e9) {
    std::snprintf(buf, sizeof buf, "%.3g h", seconds / 3600);
  } else {
    const long long s = static_cast<long long>(seconds + 0.5);
    std::snprintf(buf, sizeof buf, "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
  }
  return buf;
}

class TerminalLine {
 public:
  /// Draws `line` (`len` characters, as snprintf returned: it may exceed `capacity - 1`, the
  /// buffer's room), never wider than the terminal: a wrapped line could not be redrawn.
  void draw(const char* line, int len, std::size_t capacity) {
    if (len <= 0) return;
    std::size_t width = std::min<std::size_t>(static_cast<std::size_t>(len), capacity - 1);
    struct winsize ws {};
    if (::ioctl(2, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 1) width = std::min<std::size_t>(width, ws.ws_col - 1u);
    std::string text = "\r";
    text.append(line, width);
    // Blank out the rest of a longer previous line.
    if (text.size() - 1 < shown_) text.append(shown_ - (text.size() - 1), ' ');
    shown_ = text.size() - 1;
    std::fwrite(text.data(), 1, text.size(), stderr);
    std::fflush(stderr);
  }

  /// Erases the line (before any message, and at the end), leaving the cursor at column 0.
  void clear() {
    if (shown_ == 0) return;
    const std::string text = "\r" + std::string(shown_, ' ') + "\r";
    std::fwrite(text.data(), 1, text.size(), stderr);
    std::fflush(stderr);
    shown_ = 0;
  }

  bool shown() const { return shown_ > 0; }

 private:
  std::size_t shown_ = 0;  ///< the length of the line on screen (0: none)
};

}  // namespace exosim
