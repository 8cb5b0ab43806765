// exosim — located messages about a config: `file:line:col: key.path: message`
// (docs/config.md, "Errors").
#pragma once

#include <cstddef>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "key_path.hpp"

namespace exosim {

/// A position in a source file, 1-based; line 0 means "unknown" (e.g. a value that does
/// not come from the file).
struct SourceMark {
  int line = 0;
  int column = 0;
  /// 0: the config file; k > 0: the value of the k-th `--set` option, whose messages are
  /// located as `<--set k>:1:COL` with COL a column of that argument (docs/config.md,
  /// "Overrides (--set)").
  int origin = 0;
  bool known() const { return line > 0; }
};

/// The name under which messages about the k-th `--set` option are located: "<--set k>".
std::string overrideLabel(int origin);

/// One message. `path` is a KeyPath::str() or empty (e.g. a syntax error).
///
/// Most messages are about the config itself. A message about another file the config
/// refers to (a CSV table) names that file in `file` (its mark is then a position in that
/// file) and is sorted among the config's messages at `anchor`, the position in the config
/// of the key that names the file.
struct Diagnostic {
  SourceMark mark;
  std::string path;
  std::string message;
  std::string file;   ///< empty: the Diagnostics' source
  SourceMark anchor;  ///< where in the config `file` is named (when `file` is set)
  bool io = false;    ///< an input file that could not be read (exit code 4, not 2)
};

/// "file:line:col: path: message" (parts that are unknown are left out); `source` unless
/// the diagnostic names its own file.
std::string formatDiagnostic(const std::string& source, const Diagnostic& d);

/// Every message about one source, collected rather than thrown: the loader reports all
/// it finds and the caller prints them sorted by position.
class Diagnostics {
 public:
  explicit Diagnostics(std::string source = "") : source_(std::move(source)) {}

  void error(SourceMark mark, const std::string& path, const std::string& message) {
    items_.push_back({mark, path, message, std::string(), SourceMark{}});
  }
  void error(SourceMark mark, const KeyPath& path, const std::string& message) {
    error(mark, path.str(), message);
  }
  /// A message about another file (`file`, at `mark` in it), named in the config at `anchor`.
  void errorIn(const std::string& file, SourceMark mark, SourceMark anchor, const KeyPath& path,
               const std::string& message) {
    items_.push_back({mark, path.str(), message, file, anchor});
  }

  /// An input file named by the config could not be read (missing, unreadable, too large).
  void ioError(SourceMark mark, const KeyPath& path, const std::string& message) {
    items_.push_back({mark, path.str(), message, std::string(), SourceMark{}, true});
  }
  /// Every message is an ioError: the config is fine but a file it names cannot be read
  /// (exit code 4; any other message makes it 2).
  bool onlyIo() const {
    for (const Diagnostic& d : items_)
      if (!d.io) return false;
    return !items_.empty();
  }

  bool empty() const { return items_.empty(); }
  std::size_t size() const { return items_.size(); }
  const std::string& source() const { return source_; }
  /// The messages as collected, unsorted, for rewriting in place (the loader relocates
  /// those about `--set` values).
  std::vector<Diagnostic>& items() { return items_; }

  /// Sorted by line, then column (messages without a position last; a message about
  /// another file at its anchor, then by its own position); exact repeats dropped.
  std::vector<Diagnostic> sorted() const;
  /// The sorted messages, formatted, one a line.
  std::vector<std::string> lines() const;
  void print(std::ostream& os) const;

 private:
  std::string source_;
  std::vector<Diagnostic> items_;
};

/// Where each value of a loaded config came from, by key path: the mark of the value, or,
/// for a key that was left out (defaulted), nothing — find() then answers with the mark of
/// the nearest enclosing map that is in the file.
class SourceMarks {
 public:
  void set(const KeyPath& path, SourceMark mark) {
    if (mark.known()) marks_[path.str()] = mark;
  }
  /// The mark of `path`, else of its nearest ancestor; unknown if none is recorded.
  SourceMark find(const KeyPath& path) const;
  /// True if `path` itself was in the file.
  bool contains(const KeyPath& path) const { return marks_.count(path.str()) != 0; }
  /// Every recorded mark with its key path (KeyPath::str()), for rewriting in place (the
  /// marks of values that came from `--set`).
  std::map<std::string, SourceMark>& all() { return marks_; }

 private:
  std::map<std::string, SourceMark> marks_;
};

/// Damerau–Levenshtein distance (optimal string alignment), case-insensitive.
std::size_t editDistance(const std::string& a, const std::string& b);

/// The candidate the misspelt `word` most likely meant, or "" if none is close: the
/// nearest by edit distance if close enough for the word's length, else the only
/// candidate containing the word (e.g. "length" -> "rest_length").
std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace exosim
