#include "experiments/figures.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "core/interrupt.hpp"
#include "core/json_file.hpp"
#include "core/params.hpp"
#include "core/process.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {

bool has(const std::string& dir, const char* name) {
  std::error_code ec;
  return fs::exists(fs::path(dir) / name, ec);
}

const char* script_of(ResultKind k) {
  switch (k) {
    case ResultKind::reproduction: return "plot_reproduction.py";
    case ResultKind::montecarlo: return "plot_montecarlo.py";
    case ResultKind::tune: return "plot_tune.py";
    case ResultKind::compare: return "plot_compare.py";
    case ResultKind::bench: return "plot_timing.py";
  }
  return "";
}

// compare's script takes the controllers' folder names after DIR.
std::vector<std::string> compare_names(const std::string& dir) {
  std::vector<std::string> names;
  const json j = load_json_file(dir + "/compare.json");
  const json& cs = j.at("controllers");
  for (const auto& c : cs) names.push_back(c.at("directory").get<std::string>());
  return names;
}

}  // namespace

const char* result_kind_name(ResultKind k) {
  switch (k) {
    case ResultKind::reproduction: return "reproduce";
    case ResultKind::montecarlo: return "montecarlo";
    case ResultKind::tune: return "tune";
    case ResultKind::compare: return "compare";
    case ResultKind::bench: return "bench";
  }
  return "";
}

ResultKind detect_result_kind(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError("figures: " + dir + " is not a folder");
  if (has(dir, "claims.json") && has(dir, "runs")) return ResultKind::reproduction;
  if (has(dir, "sweep.json") && has(dir, "runs.csv")) return ResultKind::montecarlo;
  if (has(dir, "compare.json")) return ResultKind::compare;
  if (has(dir, "history.csv") && has(dir, "best.json")) return ResultKind::tune;
  if (has(dir, "bench.json") && has(dir, "timing.csv")) return ResultKind::bench;
  throw InputError("figures: " + dir +
                   " holds no finished results of reproduce, montecarlo, merge, tune, compare or bench "
                   "(none of claims.json, runs.csv, compare.json, history.csv, timing.csv)");
}

std::string redraw_command(const std::string& dir) { return quote_argv({"usvbench", "figures", dir}); }

std::string FigureDraw::report_note(const std::string& dir) const {
  if (ok()) return "";
  return "The figures were not drawn (" + failure + "); the results above are complete. `" + redraw_command(dir) +
         "` draws them into figures/.";
}

FigureDraw draw_figures(ResultKind kind, const std::string& dir) {
  std::vector<std::string> argv = {USVBENCH_PYTHON, std::string(USVBENCH_SOURCE_DIR) + "/analysis/" + script_of(kind),
                                   dir};
  FigureDraw out;
  try {
    if (kind == ResultKind::compare)
      for (auto& n : compare_names(dir)) argv.push_back(std::move(n));
    fs::create_directories(fs::path(dir) / "figures");
    const ProgramExit e = run_program(argv);
    if (interrupted())
      out.failure = "stopped by a signal while drawing";
    else if (!e.ok())
      out.failure = quote_argv(argv) + " ended with " + e.describe() + "; is python3-matplotlib installed?";
  } catch (const std::exception& e) {
    out.failure = e.what();
  }
  out.interrupted = interrupted();
  if (!out.ok()) {
    std::fprintf(stderr, "usvbench: warning: figures not drawn: %s\n  the results in %s are complete; draw the figures with: %s\n",
                 printable(out.failure).c_str(), printable(dir).c_str(), printable(redraw_command(dir)).c_str());
    return out;
  }
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "figures", ec))
    if (e.path().extension() == ".png" && e.path().filename().string()[0] != '.')
      out.files.push_back(e.path().filename().string());
  std::sort(out.files.begin(), out.files.end());
  return out;
}

}  // namespace usv
