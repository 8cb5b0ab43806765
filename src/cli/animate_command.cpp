// exosim animate RUN_OUTPUT --config CONFIG -o run.html|run.gif|run.mp4|frame.png: a
// self-contained 3D viewer of a run, or its headless export (docs/viewer.md).
#include <algorithm>
#include <cctype>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "animate.hpp"
#include "commands.hpp"
#include "config_args.hpp"
#include "exit_codes.hpp"
#include "output_file.hpp"

namespace exosim {

namespace {

struct AnimateArgs {
  std::string input;
  ConfigArgs config;
  std::string output = "-";
  std::string format;
  std::size_t max_samples = 0;
  std::vector<std::string> columns;
  std::string plot, trace, size = "480x360", at, view, camera;
  double singular = 0.1, fps = 12, speed = 1, from = -1, to = -1;
  bool quiet = false;
};

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// "html", "gif", "mp4", "png" from -o's extension ("-": html), or empty.
std::string outputKind(const std::string& path) {
  if (path == "-") return "html";
  const std::size_t dot = path.rfind('.');
  const std::size_t slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  const std::string ext = lower(path.substr(dot + 1));
  if (ext == "html" || ext == "htm") return "html";
  if (ext == "gif" || ext == "mp4" || ext == "png") return ext;
  return "";
}

int usage(const std::string& msg) {
  std::cerr << "exosim animate: " << msg << '\n';
  return kExitUsage;
}

int runAnimate(const AnimateArgs& a) {
  const std::string kind = outputKind(a.output);
  if (kind.empty())
    return usage("-o '" + a.output + "': the output's extension says what to write: .html (the viewer), .gif, .mp4 or .png");
  if (a.output == "-" && kind != "html") return usage("-o -: only the HTML goes to standard output");
  ExportOptions ex;
  {
    int w = 0, h = 0;
    char x = 0;
    std::istringstream s(a.size);
    if (!(s >> w >> x >> h) || x != 'x' || !s.eof() || w < 16 || h < 16 || w > 4096 || h > 4096)
      return usage("--size '" + a.size + "': expected WIDTHxHEIGHT in pixels, each 16..4096 (e.g. 480x360)");
    if (kind == "mp4" && (w % 2 || h % 2)) return usage("--size " + a.size + ": an MP4 needs an even width and height");
    ex.width = w;
    ex.height = h;
  }
  if (!(a.fps > 0 && a.fps <= 60)) return usage("--fps must be in (0, 60]");
  if (!(a.speed > 0)) return usage("--speed must be > 0");
  if (!a.view.empty() && a.view != "front" && a.view != "side" && a.view != "top")
    return usage("--view '" + a.view + "': expected front, side or top");
  if (!a.at.empty()) {
    std::stringstream s(a.at);
    std::string item;
    while (std::getline(s, item, ',')) {
      try {
        std::size_t used = 0;
        ex.at.push_back(std::stod(item, &used));
        if (used != item.size()) throw std::invalid_argument(item);
      } catch (const std::exception&) {
        return usage("--at '" + a.at + "': expected times in s separated by commas (0,0.5,1), found '" + item + "'");
      }
    }
    if (kind != "png") return usage("--at gives the times of PNG frames: use it with -o FRAME.png");
  }
  for (char c : a.camera)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '=' || c == '&' || c == '.' || c == '-' || c == '_'))
      return usage("--camera '" + a.camera + "': expected yaw=RAD&pitch=RAD&dist=M");
  ex.fps = a.fps;
  ex.speed = a.speed;
  ex.from = a.from;
  ex.to = a.to;
  ex.view = a.view;
  ex.camera_fragment = a.camera;
  ex.quiet = a.quiet;

  OutputFormat format = OutputFormat::Csv;
  if (!a.format.empty()) {
    const auto f = formatFromName(a.format);
    if (!f) return usage("--format '" + a.format + "': expected csv, jsonl or sto");
    format = *f;
  } else if (a.input != "-") {
    std::string error;
    const auto f = formatFromPath(a.input, &error);
    if (!f) return usage(a.input + ": " + error + " (or give --format csv|jsonl|sto)");
    format = *f;
  }

  int rc = kExitOk;
  const std::optional<Config> cfg = loadConfigArgs(a.config, &rc);
  if (!cfg) return rc;

  std::string text, error;
  if (!readTextFile(a.input, &text, &error)) {
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  RunTable table;
  std::vector<std::string> errors;
  const std::string source = a.input == "-" ? "<stdin>" : a.input;
  ViewerOptions vo;
  vo.max_samples = a.max_samples;
  vo.columns = a.columns;
  vo.plot = a.plot;
  vo.singular_threshold = a.singular;
  if (!a.trace.empty()) {
    if (a.trace == "none") {
      vo.trace = -1;
    } else {
      const auto it = std::find(cfg->names.begin(), cfg->names.end(), a.trace);
      if (it != cfg->names.end()) {
        vo.trace = static_cast<int>(it - cfg->names.begin());
      } else {
        try {
          std::size_t used = 0;
          const int k = std::stoi(a.trace, &used);
          if (used != a.trace.size() || k < 1) throw std::invalid_argument(a.trace);
          vo.trace = k - 1;
        } catch (const std::exception&) {
          return usage("--trace '" + a.trace + "': expected a link's name or number (from 1), or none");
        }
      }
    }
  }
  ViewerData data;
  if (readRunTable(text, source, format, &table, &errors)) buildViewerData(*cfg, table, vo, &data, &errors);
  if (!errors.empty()) {
    for (const std::string& e : errors) std::cerr << e << '\n';
    return kExitUsage;
  }
  if (data.stride > 1 && !a.quiet)
    std::cerr << "exosim animate: " << data.samples << " samples: 1 in every " << data.stride << " is shown ("
              << data.kept << " kept, the last one included) to keep the file small; --max-samples N sets the "
              << "number kept (docs/viewer.md, \"Large runs\")\n";
  const std::string html = viewerHtml(data);
  if (kind != "html") return exportViewer(html, data, kind, a.output, ex);
  OutputFile out;
  if (!out.open(a.output, &error) || (out.write(html), !out.commit(&error))) {  // commit() names a failed write
    std::cerr << "exosim: " << error << '\n';
    return kExitIo;
  }
  if (!a.quiet && !out.isStdout())
    std::cerr << "exosim animate: " << data.kept << (data.kept == 1 ? " sample" : " samples") << " (t = " << data.t_first << " .. " << data.t_last
              << " s) written to '" << a.output << "' (" << html.size() << " bytes)\n";
  return kExitOk;
}

}  // namespace

CommandAction addAnimateCommand(CLI::App& app) {
  auto args = std::make_shared<AnimateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "animate",
      "writes a self-contained HTML 3D viewer of a run (no server, works offline), or exports it as a GIF, an MP4 "
      "or PNG frames through headless Chromium and ffmpeg (docs/viewer.md)");
  cmd->add_option("RUN_OUTPUT", args->input, "the run's trajectory as `exosim run` wrote it: .csv, .jsonl or .sto ('-': stdin)")
      ->required();
  cmd->add_option("--config", args->config.path, "the config of the run (its links, parents, COM ratios)")->required();
  cmd->add_option("--set", args->config.sets, "key.path=value: the same overrides as the run had (repeatable)");
  cmd->add_option("-o,--output", args->output,
                  "run.html (default '-': the HTML on stdout), run.gif, run.mp4 or frame.png; written atomically");
  cmd->add_option("--format", args->format, "the format of RUN_OUTPUT: csv, jsonl or sto (default: by its extension)");
  cmd->add_option("--max-samples", args->max_samples,
                  "embed at most N samples (every k-th row and the last); default: as many as fit about 1 MB");
  cmd->add_option("--column", args->columns, "one more column to embed for the time plot (repeatable)");
  cmd->add_option("--plot", args->plot, "the column the right-hand time plot shows first");
  cmd->add_option("--trace", args->trace, "the link whose distal end leaves a trace: a name, a number from 1, or none");
  cmd->add_option("--singular", args->singular, "flag a link whose |cos psi| is below this (default 0.1)");
  cmd->add_option("--size", args->size, "GIF/MP4/PNG: WIDTHxHEIGHT of a frame in pixels (default 480x360)");
  cmd->add_option("--fps", args->fps, "GIF/MP4: frames per second (default 12)");
  cmd->add_option("--speed", args->speed, "GIF/MP4: simulated seconds per second of animation (default 1)");
  cmd->add_option("--from", args->from, "GIF/MP4: the first simulated time drawn [s] (default: the run's first)");
  cmd->add_option("--to", args->to, "GIF/MP4: the last simulated time drawn [s] (default: the run's last)");
  cmd->add_option("--at", args->at, "PNG: the times of the frames, e.g. 0,0.5,1 (several: FRAME_1.png, FRAME_2.png, ...)");
  cmd->add_option("--view", args->view, "GIF/MP4/PNG: front, side or top (default: the viewer's oblique view)");
  cmd->add_option("--camera", args->camera, "GIF/MP4/PNG: the camera as yaw=RAD&pitch=RAD&dist=M");
  cmd->add_flag("--quiet", args->quiet, "no progress messages on stderr");
  cmd->footer(
      "The page is self-contained (no network): rods coloured by stretch dl/l0, COMs, forces, a trace, near-singular "
      "poses and a failed run's last state marked, an orbit camera, play/speed/scrubber, time plots. A GIF/MP4 is "
      "one headless-Chromium screenshot of a sheet of frames cut by ffmpeg; PNGs one screenshot per --at time. "
      "Chromium: chromium, chromium-browser or google-chrome on PATH, or $EXOSIM_CHROMIUM; ffmpeg: on PATH or "
      "$EXOSIM_FFMPEG. A bad run output (located file:line:col) or one that does not fit the config: exit 2; "
      "Chromium or ffmpeg missing or failing: exit 4 (docs/viewer.md).\n\n" +
      std::string(kExitCodesHelp));
  return [cmd, args]() { return cmd->parsed() ? runAnimate(*args) : -1; };
}

}  // namespace exosim
