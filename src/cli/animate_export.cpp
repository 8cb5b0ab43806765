// exosim animate — headless export (docs/viewer.md, "Export"): the viewer page drawn by
// headless Chromium (one screenshot of a sheet of frames for a GIF/MP4, one per time for
// PNGs), the sheet cut into frames and encoded by ffmpeg. Outputs are written atomically.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "animate.hpp"
#include "exit_codes.hpp"
#include "json.hpp"
#include "output_file.hpp"
#include "signals.hpp"

namespace exosim {

namespace {

namespace fs = std::filesystem;

/// The program `names` on PATH (or $ENV when set): its path, or empty.
std::string findTool(const char* env, const std::vector<std::string>& names) {
  if (const char* e = std::getenv(env); e && *e) return access(e, X_OK) == 0 ? std::string(e) : std::string();
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  std::vector<std::string> list;
  while (std::getline(dirs, dir, ':')) list.push_back(dir.empty() ? "." : dir);
  for (const std::string& name : names)
    for (const std::string& d : list) {
      const std::string p = d + "/" + name;
      struct stat st {};
      if (stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && access(p.c_str(), X_OK) == 0) return p;
    }
  return {};
}

/// findTool, or (empty) after saying on stderr what `output` needs, what was looked for
/// and which Debian package has it.
std::string requireTool(const char* env, const std::vector<std::string>& names, const std::string& what,
                        const std::string& package, const std::string& output) {
  std::string path = findTool(env, names);
  if (!path.empty()) return path;
  const char* value = std::getenv(env);
  std::string looked;
  for (const std::string& n : names) looked += (looked.empty() ? "" : ", ") + n;
  std::cerr << "exosim: -o " << output << " needs " << what << ", and none was found: "
            << (value && *value ? "$" + std::string(env) + " '" + value + "' is not an executable file"
                                : "no " + looked + " on PATH, and $" + env + " is unset")
            << " (Debian: apt-get install " << package << "; docs/viewer.md, \"Export\")"
            << (package == "chromium" ? ". `-o run.html` needs no browser.\n" : "\n");
  return {};
}

/// runTool's result when a SIGINT/SIGTERM came (deferred by exportViewer): the tool's process
/// group was killed and the caller returns 128 + the signal once its temporary directory is gone.
constexpr int kToolInterrupted = -3;

/// Ends the process group of `pid` (a tool runTool started) and reaps `pid`: SIGTERM and up to
/// `grace_s` for it to exit, then SIGKILL to the group (with `grace_s` 0 at once).
void stopGroup(pid_t pid, double grace_s) {
  int status = 0;
  bool reaped = false;
  if (grace_s > 0) {
    kill(-pid, SIGTERM);
    const auto asked = std::chrono::steady_clock::now();
    while (!(reaped = waitpid(pid, &status, WNOHANG) != 0) &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count() <= grace_s)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  kill(-pid, SIGKILL);  // the tool, or its helpers if any outlived it
  if (!reaped) waitpid(pid, &status, 0);
}

/// Runs argv with stdout and stderr into `log`, at most `timeout_s`; its exit status, -1 when
/// it could not be started, -2 on the timeout, kToolInterrupted on a signal.
int runTool(const std::vector<std::string>& argv, const std::string& log, double timeout_s) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    const int null = open("/dev/null", O_RDONLY);
    if (null >= 0) dup2(null, 0);
    setpgid(0, 0);  // its own process group: a timeout ends Chromium's helpers too
    execv(args[0], args.data());
    _exit(127);
  }
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    int status = 0;
    const pid_t r = waitpid(pid, &status, WNOHANG);
    if (r == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
    if (r < 0) return -1;
    if (pendingSignal() != 0) {  // the tool has its own process group: the terminal's ^C did not reach it
      stopGroup(pid, 3.0);  // SIGTERM first, so that Chromium removes what it made in $TMPDIR
      return kToolInterrupted;
    }
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() > timeout_s) {
      stopGroup(pid, 0.0);
      return -2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

std::string tail(const std::string& file, std::size_t max_lines = 8) {
  std::ifstream in(file);
  std::vector<std::string> ls;
  std::string l;
  while (std::getline(in, l)) ls.push_back(l);
  std::string out;
  for (std::size_t i = ls.size() > max_lines ? ls.size() - max_lines : 0; i < ls.size(); ++i) out += "  " + ls[i] + "\n";
  return out;
}

bool readBytes(const std::string& path, std::string* bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream s;
  s << in.rdbuf();
  *bytes = s.str();
  return true;
}

/// A temporary directory, removed with everything in it when this goes.
struct TempDir {
  std::string path;
  TempDir() {
    const char* base = std::getenv("TMPDIR");
    std::string tmpl = std::string(base && *base ? base : "/tmp") + "/exosim-animate.XXXXXX";
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (mkdtemp(buf.data())) path = buf.data();
  }
  ~TempDir() {
    if (path.empty()) return;
    std::error_code ec;
    // A Chromium stopped by a signal leaves its singleton directory in $TMPDIR; the profile's
    // SingletonSocket link names it (…/org.chromium.Chromium.XXXXXX/SingletonSocket).
    const fs::path socket = fs::read_symlink(fs::path(path) / "profile" / "SingletonSocket", ec);
    if (!ec && socket.parent_path().filename().string().rfind("org.chromium.Chromium.", 0) == 0)
      fs::remove_all(socket.parent_path(), ec);
    fs::remove_all(path, ec);
  }
};

int writeOutput(const std::string& bytes, const std::string& output) {
  OutputFile out;
  std::string error;
  if (!out.open(output, &error) || (out.write(bytes), !out.commit(&error))) {  // commit() names a failed write
    std::cerr << "exosim: " << (error.empty() ? "cannot write '" + output + "'" : error) << '\n';
    return kExitIo;
  }
  return kExitOk;
}

std::string num(double v) { return shortestDecimal(v); }

class Chromium {
 public:
  Chromium(std::string exe, const TempDir& tmp) : exe_(std::move(exe)), tmp_(tmp) {}
  /// Screenshots `url` in a w x h window into `png`. False with a message on stderr.
  bool screenshot(const std::string& url, int w, int h, const std::string& png) {
    std::vector<std::string> argv = {exe_,
                                     "--headless",
                                     "--disable-gpu",
                                     "--hide-scrollbars",
                                     "--no-first-run",
                                     "--no-default-browser-check",
                                     "--disable-extensions",
                                     "--mute-audio",
                                     "--force-device-scale-factor=1",
                                     "--host-resolver-rules=MAP * ~NOTFOUND",
                                     "--user-data-dir=" + tmp_.path + "/profile",
                                     "--window-size=" + std::to_string(w) + "," + std::to_string(h),
                                     "--virtual-time-budget=5000",
                                     "--screenshot=" + png,
                                     url};
    if (geteuid() == 0) argv.insert(argv.begin() + 1, "--no-sandbox");  // Chromium refuses root otherwise
    const std::string log = tmp_.path + "/chromium.log";
    const int rc = runTool(argv, log, 180);
    if (rc == kToolInterrupted) return false;  // exportViewer says so
    struct stat st {};
    if (rc != 0 || stat(png.c_str(), &st) != 0 || st.st_size == 0) {
      std::cerr << "exosim: headless Chromium (" << exe_ << ") did not draw the frames"
                << (rc == -2 ? " (timed out after 180 s)" : rc == 0 ? "" : " (exit " + std::to_string(rc) + ")")
                << "; its output:\n"
                << tail(log);
      return false;
    }
    return true;
  }

 private:
  std::string exe_;
  const TempDir& tmp_;
};

}  // namespace

int exportViewer(const std::string& html, const ViewerData& data, const std::string& kind, const std::string& output,
                 const ExportOptions& o) {
  const std::string chromium = requireTool(
      "EXOSIM_CHROMIUM", {"chromium", "chromium-browser", "google-chrome", "google-chrome-stable", "chrome"},
      "Chromium to draw the frames", "chromium", output);
  if (chromium.empty()) return kExitIo;
  std::string ffmpeg;
  if (kind != "png") {
    ffmpeg = requireTool("EXOSIM_FFMPEG", {"ffmpeg"}, "ffmpeg to encode the frames", "ffmpeg", output);
    if (ffmpeg.empty()) return kExitIo;
  }
  // From here a SIGINT/SIGTERM is deferred: the running tool is stopped, the temporary
  // directory (frames, Chromium's profile) removed, and exosim exits 128 + the signal.
  DeferSignals defer;
  const auto interrupted = [] {
    const int sig = pendingSignal();
    if (sig != 0) std::cerr << "exosim: interrupted by " << signalName(sig) << '\n';
    return sig != 0 ? 128 + sig : 0;
  };
  TempDir tmp;
  if (tmp.path.empty()) {
    std::cerr << "exosim: cannot create a temporary directory: " << std::strerror(errno) << '\n';
    return kExitIo;
  }
  const std::string page = tmp.path + "/view.html";
  {
    std::ofstream f(page, std::ios::binary);
    f << html;
    if (!f.flush()) {
      std::cerr << "exosim: cannot write the temporary page '" << page << "'\n";
      return kExitIo;
    }
  }
  Chromium browser(chromium, tmp);
  std::string frag = "ui=0";
  if (!o.view.empty()) frag += "&view=" + o.view;
  if (!o.camera_fragment.empty()) frag += "&" + o.camera_fragment;
  const std::string url = "file://" + page + "#";

  if (kind == "png") {
    std::vector<double> times = o.at.empty() ? std::vector<double>{data.t_first} : o.at;
    std::vector<std::string> names;
    const fs::path out(output);
    for (std::size_t k = 0; k < times.size(); ++k)
      names.push_back(times.size() == 1 ? output
                                        : (out.parent_path() / (out.stem().string() + "_" + std::to_string(k + 1) +
                                                                out.extension().string()))
                                              .string());
    std::vector<std::string> frames;
    for (std::size_t k = 0; k < times.size(); ++k) {
      const std::string png = tmp.path + "/frame" + std::to_string(k) + ".png";
      const bool drawn = browser.screenshot(url + frag + "&t=" + num(times[k]), o.width, o.height, png);
      if (const int rc = interrupted()) return rc;
      if (!drawn) return kExitIo;
      std::string bytes;
      if (!readBytes(png, &bytes)) return kExitIo;
      frames.push_back(std::move(bytes));
    }
    for (std::size_t k = 0; k < times.size(); ++k) {
      if (const int rc = interrupted()) return rc;  // the frames written so far are whole
      if (const int rc = writeOutput(frames[k], names[k]); rc != kExitOk) return rc;
      if (!o.quiet) std::cerr << "exosim: t = " << num(times[k]) << " s drawn to '" << names[k] << "'\n";
    }
    return kExitOk;
  }

  // GIF / MP4: one sheet of frames, cut by ffmpeg's untile.
  const double ta = o.from >= 0 ? o.from : data.t_first, tb = o.to >= 0 ? o.to : data.t_last;
  const double seconds = (tb - ta) / o.speed;
  int frames = static_cast<int>(std::floor(seconds * o.fps + 1e-9)) + 1;
  if (frames > 900) {
    std::cerr << "exosim: " << frames << " frames (" << num(seconds) << " s at " << num(o.fps)
              << " frames/s): more than 900; lower --fps, raise --speed or shorten --from/--to\n";
    return kExitUsage;
  }
  frames = std::max(frames, 1);
  const double tb_drawn = ta + (frames - 1) / o.fps * o.speed;
  int cols = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(frames))));
  while (cols * o.width > 16000 && cols > 1) --cols;
  const int rows = (frames + cols - 1) / cols;
  if (rows * o.height > 16000) {
    std::cerr << "exosim: " << frames << " frames of " << o.width << "x" << o.height
              << " do not fit on one sheet of 16000 x 16000 pixels; lower --fps or --size\n";
    return kExitUsage;
  }
  const std::string sheet = tmp.path + "/sheet.png";
  const std::string sheet_frag = frag + "&sheet=1&frames=" + std::to_string(frames) + "&cols=" + std::to_string(cols) +
                                 "&w=" + std::to_string(o.width) + "&h=" + std::to_string(o.height) + "&ta=" + num(ta) +
                                 "&tb=" + num(tb_drawn);
  if (!o.quiet)
    std::cerr << "exosim: drawing " << frames << " frames (t = " << num(ta) << " .. " << num(tb_drawn) << " s, "
              << num(o.fps) << " frames/s) with " << chromium << "\n";
  const bool drawn = browser.screenshot(url + sheet_frag, cols * o.width, rows * o.height, sheet);
  if (const int irc = interrupted()) return irc;
  if (!drawn) return kExitIo;
  const std::string encoded = tmp.path + "/out." + kind;
  const std::string cut = "untile=" + std::to_string(cols) + "x" + std::to_string(rows) + ",select='lt(n\\," +
                          std::to_string(frames) + ")',setpts=N/(" + num(o.fps) + "*TB)";
  std::vector<std::string> argv = {ffmpeg, "-v", "error", "-y", "-i", sheet};
  if (kind == "gif") {
    argv.insert(argv.end(), {"-vf", cut + ",split[a][b];[a]palettegen=max_colors=96:stats_mode=diff[p];[b][p]paletteuse=dither=none:diff_mode=rectangle",
                             "-r", num(o.fps), "-loop", "0", encoded});
  } else {
    argv.insert(argv.end(), {"-vf", cut + ",format=yuv420p", "-r", num(o.fps), "-c:v", "libx264", "-crf", "23",
                             "-movflags", "+faststart", encoded});
  }
  const std::string log = tmp.path + "/ffmpeg.log";
  const int rc = runTool(argv, log, 300);
  if (const int irc = interrupted()) return irc;
  std::string bytes;
  if (rc != 0 || !readBytes(encoded, &bytes) || bytes.empty()) {
    std::cerr << "exosim: ffmpeg (" << ffmpeg << ") did not encode the " << kind
              << (rc == -2 ? " (timed out after 300 s)" : rc > 0 ? " (exit " + std::to_string(rc) + ")" : "")
              << "; its output:\n"
              << tail(log);
    return kExitIo;
  }
  if (const int wr = writeOutput(bytes, output); wr != kExitOk) return wr;
  if (!o.quiet)
    std::cerr << "exosim: " << frames << " frames, " << o.width << "x" << o.height << ", written to '" << output
              << "' (" << bytes.size() << " bytes)\n";
  return kExitOk;
}

}  // namespace exosim
