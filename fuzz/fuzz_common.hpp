// The fuzzers' shared checks (fuzz/*.cpp): a broken promise aborts with its name, so that
// libFuzzer keeps the input as a crash; messages must be well-formed UTF-8.
#pragma once

#include <cstddef>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace exofuzz {

/// The fuzzer's name in the abort message ("fuzz_config", ...): each fuzzer defines it.
extern const char* const kFuzzerName;

[[noreturn]] inline void broken(const char* what) {
  std::fprintf(stderr, "%s: broken invariant: %s\n", kFuzzerName, what);
  std::abort();
}

/// Well-formed UTF-8 (what exosim's messages must be, whatever the input's bytes).
inline bool validUtf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    const std::size_t len = c < 0x80 ? 1 : c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    if (len == 0 || i + len > s.size()) return false;
    for (std::size_t k = 1; k < len; ++k)
      if ((static_cast<unsigned char>(s[i + k]) & 0xc0) != 0x80) return false;
    i += len;
  }
  return true;
}

}  // namespace exofuzz
