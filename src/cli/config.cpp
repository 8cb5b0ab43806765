// exosim — the config file: loadConfig() parses the YAML, resolves its merge keys
// (yaml_merge.hpp), applies the --set overrides, reads the document (loader.hpp) and
// locates the overrides' messages; and Config's names.
#include "config.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <mutex>

#include <exodyn/names.hpp>
#include <exodyn/sim/options.hpp>

#include "loader.hpp"
#include "overrides.hpp"
#include "yaml_merge.hpp"

namespace exosim {

std::vector<std::string> Config::coordinateNames() const { return exodyn::coordinateNames(nlinks()); }

std::vector<std::string> Config::stateNames() const { return exodyn::sim::stateNames(model, inputs); }

std::string Config::linkLabel(int i) const {
  return exodyn::linkLabel(i, names[static_cast<std::size_t>(i)]);
}

KeyPath Config::linkPath(int i) {
  return KeyPath().key("links").index(static_cast<std::size_t>(i));
}

namespace {

std::string tabHint(const std::string& text, const YAML::Mark& mark) {
  if (mark.line < 0) return "";
  std::size_t pos = 0;
  for (int l = 0; l < mark.line && pos != std::string::npos; ++l) {
    pos = text.find('\n', pos);
    if (pos != std::string::npos) ++pos;
  }
  if (pos == std::string::npos) return "";
  for (; pos < text.size() && (text[pos] == ' ' || text[pos] == '\t'); ++pos)
    if (text[pos] == '\t') return " (a tab in the indentation: YAML indents with spaces only)";
  return "";
}

/// Why `text` is not YAML text, "" if it may be: "BYTE: a NUL byte (a binary file?)" or
/// "BYTE: invalid UTF-8 (byte 0xff)", BYTE the offset of the first bad byte. YAML is
/// UTF-8 (or UTF-16/32 with a BOM, which exosim does not take); checked before yaml-cpp,
/// which would report binary garbage as odd syntax ("unknown escape character").
std::string notYamlText(const std::string& text) {
  static const char* const hex = "0123456789abcdef";
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == 0) return std::to_string(i) + ": a NUL byte (a binary file?)";
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    bool ok = len > 0 && i + len <= n;
    for (std::size_t k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(text[i + k]) & 0xc0) == 0x80;
    if (ok && len == 3) {  // no overlong forms, no surrogates
      const auto c1 = static_cast<unsigned char>(text[i + 1]);
      ok = !(c == 0xe0 && c1 < 0xa0) && !(c == 0xed && c1 >= 0xa0);
    }
    if (ok && len == 4) {
      const auto c1 = static_cast<unsigned char>(text[i + 1]);
      ok = !(c == 0xf0 && c1 < 0x90) && !(c == 0xf4 && c1 >= 0x90);
    }
    if (!ok) return std::to_string(i) + ": invalid UTF-8 (byte 0x" + hex[c >> 4] + hex[c & 15] + "; YAML files are UTF-8)";
    i += len;
  }
  return "";
}

/// The line and column of the byte offset that starts `why` (notYamlText).
SourceMark textMark(const std::string& text, const std::string& why) {
  const std::size_t at = std::stoul(why.substr(0, why.find(':')));
  SourceMark m{1, 1};
  for (std::size_t i = 0; i < at && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++m.line;
      m.column = 1;
    } else if ((static_cast<unsigned char>(text[i]) & 0xc0) != 0x80) {
      ++m.column;
    }
  }
  return m;
}

/// The directory part of a file name ("" for a bare name).
std::string directoryOf(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  if (slash == std::string::npos) return "";
  return slash == 0 ? "/" : path.substr(0, slash);
}

}  // namespace

bool checkYamlText(const std::string& text, Diagnostics& diag) {
  const std::string why = notYamlText(text);
  if (why.empty()) return true;
  diag.error(textMark(text, why), "", "not a YAML text file: " + why.substr(why.find(':') + 2));
  return false;
}

/// What parsing a config's text gives (ParsedConfig): the tree, with the messages so far.
struct ParsedConfig::Parsed {
  std::string source;
  Diagnostics diagnostics;  ///< of the text and its merge keys
  bool readable = false;    ///< a non-empty YAML document: the loader reads `doc`
  YAML::Node doc;           ///< merge keys resolved
  /// For loads with --set: `doc` with each shared value given a place of its own (made on
  /// first use), and what that reported.
  mutable std::once_flag unshare_once;
  mutable YAML::Node unshared;
  mutable Diagnostics unshare_diagnostics;
  mutable SharedNodes unshared_shared;  ///< sharedNodes(unshared), for its copies
  bool owned = false;  ///< loadConfig(text, ...)'s own: its trees may be changed in place
  std::string base_dir;  ///< LoadOptions::base_dir's default: the directory of `source`
  const YAML::Node& withOverrides() const {
    std::call_once(unshare_once, [this]() {
      unshared = owned ? doc : deepCopy(doc);
      unshareAliases(unshared, unshare_diagnostics);
      if (!owned) unshared_shared = sharedNodes(unshared);
    });
    return unshared;
  }
};

namespace {

std::shared_ptr<ParsedConfig::Parsed> parseConfig(const std::string& text, const std::string& source) {
  auto p = std::make_shared<ParsedConfig::Parsed>();
  p->source = source;
  p->diagnostics = Diagnostics(source);
  p->unshare_diagnostics = Diagnostics(source);
  p->base_dir = directoryOf(source == "<stdin>" ? "" : source);
  Diagnostics& diag = p->diagnostics;
  if (!checkYamlText(text, diag)) return p;
  try {
    bool stuck = false;
    const std::vector<YAML::Mark> starts = documentStarts(text, &stuck);
    if (stuck) {
      diag.error(markOf(starts[0]), "",
                 "syntax error: unexpected text (a stray ','? commas separate items "
                 "only inside [...] and {...})");
      return p;
    }
    if (starts.size() > 1)
      diag.error(markOf(starts[1]), "",
                 "the file holds more than one YAML document; a config is one "
                 "(remove the '---' separators)");
    p->doc = YAML::Load(text);  // the first document
  } catch (const YAML::Exception& e) {
    diag.error(markOf(e.mark), "", "syntax error: " + e.msg + tabHint(text, e.mark));
    return p;
  }
  if (!p->doc.IsDefined() || p->doc.IsNull()) {
    if (diag.empty()) diag.error({1, 1}, "", "the config is empty; it needs at least a list of 'links'");
    return p;
  }
  // Merge keys first, so that a --set applies to the merged maps (links[1].mass of a link
  // that merges it); then (withOverrides) each shared value gets a place of its own, so
  // that a --set of one place (a merged key, an alias) changes that place only.
  resolveMergeKeys(p->doc, diag);
  p->readable = true;
  return p;
}

LoadResult loadParsed(const ParsedConfig::Parsed& parsed, const LoadOptions& options) {
  LoadResult res{std::nullopt, parsed.diagnostics};
  if (!parsed.readable) return res;
  Config cfg;
  cfg.source = parsed.source;
  ReadContext ctx{res.diagnostics, cfg.marks};
  const std::string& base_dir = !options.base_dir.empty() ? options.base_dir : parsed.base_dir;
  std::vector<Override> overrides;
  if (options.overrides.empty()) {
    readConfigDocument(ctx, cfg, base_dir, parsed.owned ? parsed.doc : deepCopy(parsed.doc));
  } else {
    const YAML::Node& tree = parsed.withOverrides();
    for (const Diagnostic& d : parsed.unshare_diagnostics.items()) res.diagnostics.items().push_back(d);
    YAML::Node doc = parsed.owned ? tree : deepCopy(tree, parsed.unshared_shared);
    overrides = applyOverrides(doc, options.overrides, res.diagnostics);
    readConfigDocument(ctx, cfg, base_dir, doc);
  }
  relocateOverrides(overrides, res.diagnostics, cfg.marks);
  if (res.diagnostics.empty()) res.config = std::move(cfg);
  return res;
}

}  // namespace

ParsedConfig::ParsedConfig(const std::string& text, const std::string& source)
    : parsed_(parseConfig(text, source)) {}

const std::string& ParsedConfig::source() const { return parsed_->source; }

LoadResult loadConfig(const ParsedConfig& parsed, const LoadOptions& options) {
  return loadParsed(*parsed.parsed_, options);
}

LoadResult loadConfig(const std::string& text, const std::string& source, const LoadOptions& options) {
  const std::shared_ptr<ParsedConfig::Parsed> parsed = parseConfig(text, source);
  parsed->owned = true;  // loaded once: no copies
  return loadParsed(*parsed, options);
}

bool readTextFile(const std::string& path, std::string* text, std::string* error, std::size_t max_bytes,
                  const char* what_kind) {
  const bool is_stdin = path == "-";
  const std::string what = is_stdin ? std::string("standard input") : "'" + path + "'";
  errno = 0;
  std::FILE* f = is_stdin ? stdin : std::fopen(path.c_str(), "rb");
  if (!f) {
    *error = "cannot read " + what + ": " + std::strerror(errno);
    return false;
  }
  std::string out;
  char buf[1 << 16];
  std::size_t k = 0;
  while ((k = std::fread(buf, 1, sizeof buf, f)) > 0) {
    out.append(buf, k);
    if (max_bytes > 0 && out.size() > max_bytes) {
      if (!is_stdin) std::fclose(f);
      *error = "cannot read " + what + ": more than " + std::to_string(max_bytes >> 20) + " MiB, the most " +
               what_kind + " may have";
      return false;
    }
  }
  const bool failed = std::ferror(f) != 0;
  const int err = errno;
  if (!is_stdin) std::fclose(f);
  if (failed) {
    *error = "cannot read " + what + ": " + std::strerror(err ? err : EIO);
    return false;
  }
  *text = std::move(out);
  return true;
}

}  // namespace exosim