// exosim — output files that are never seen torn: written to a temporary file in the
// target's directory and renamed into place when complete (docs/config.md, "exosim run").
#pragma once

#include <cstddef>
#include <cstdio>
#include <string>

namespace exosim {

/// An output that is either standard output (path "-") or a file written atomically:
/// open() creates a hidden temporary `.NAME.XXXXXX` beside NAME, commit() flushes, syncs
/// and renames it over NAME; anything else (abandon(), the destructor, a failed write) removes the
/// temporary file, so an existing NAME is never half-overwritten and no partial file is
/// left behind. The new file gets the permissions 0666 less the umask, like a plain open.
/// A symbolic link is followed (the file it names is replaced, the link kept). An existing
/// target that is not a regular file (/dev/null, a FIFO) is written to directly.
class OutputFile {
 public:
  OutputFile() = default;
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;
  ~OutputFile() { abandon(); }

  /// False, with `error` set ("cannot write 'x.csv': No such file or directory"), if the
  /// temporary file cannot be created (or `path` is a directory).
  bool open(const std::string& path, std::string* error);
  bool isStdout() const { return stdout_; }
  const std::string& path() const { return path_; }
  /// The temporary file's name (empty for stdout or when not open).
  const std::string& tempPath() const { return temp_; }

  /// Appends; false once any write has failed (the error is kept for commit()).
  bool write(const char* data, std::size_t size);
  bool write(const std::string& s) { return write(s.data(), s.size()); }
  bool failed() const { return failed_; }

  /// Completes the file (flush, fsync, rename into place; for stdout, flush). False, with
  /// `error` set, on any failure; the temporary file is then removed. With `replace` false,
  /// an existing file is never replaced, even one created while this was written: the
  /// temporary is hard-linked to NAME (which fails with "File exists") and then removed;
  /// on a file system without hard links it falls back to the rename.
  bool commit(std::string* error, bool replace = true);
  /// Removes the temporary file (if any) and forgets the output.
  void abandon();

 private:
  std::string describeError(int err) const;

  std::string path_, target_, temp_;
  std::FILE* file_ = nullptr;
  bool stdout_ = false;
  bool direct_ = false;  ///< not a regular file: no temporary, no rename
  bool failed_ = false;
  int errno_ = 0;
  int slot_ = -1;  ///< the temporary's slot in the signal handler's list (signals.hpp)
};

/// A scratch file for text that must be written after other text that is known only
/// later (the rows of an OpenSim .sto file, whose header gives their number): created in
/// `dir` and unlinked at once, so that nothing is left behind whatever happens, and copied
/// into an OutputFile at the end. Keeps the memory of a long run bounded.
class Spool {
 public:
  Spool() = default;
  Spool(const Spool&) = delete;
  Spool& operator=(const Spool&) = delete;
  ~Spool();
  /// The directory of `output_path` ("-": $TMPDIR, else /tmp). False, `error` set, on failure.
  bool open(const std::string& output_path, std::string* error);
  bool write(const std::string& s);
  bool failed() const { return failed_; }
  /// Copies everything written into `out` (then closes); false if a read or write failed.
  bool copyTo(OutputFile& out, std::string* error);

 private:
  std::FILE* file_ = nullptr;
  bool failed_ = false;
  int errno_ = 0;
  std::string what_;  ///< the output, as messages name it
};

/// Writes `text` to standard output and flushes it: kExitOk, or kExitIo after saying on
/// stderr "exosim: cannot write to standard output" (a closed pipe, /dev/full).
int writeStdout(const std::string& text);

}  // namespace exosim
