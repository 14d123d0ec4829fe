#include "experiments/io/figures.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/data_dir.hpp"
#include "core/interrupt.hpp"
#include "core/params.hpp"
#include "core/process.hpp"
#include "analysis/report.hpp"
#include "core/io.hpp"
#include "experiments/io/output_dir.hpp"

namespace usv {

namespace fs = std::filesystem;

namespace {

const char* script_of(ResultKind k) {
  switch (k) {
    case ResultKind::reproduction: return "plot_reproduction.py";
    case ResultKind::montecarlo: return "plot_montecarlo.py";
    case ResultKind::tune: return "plot_tune.py";
    case ResultKind::bench: return "plot_timing.py";
    case ResultKind::benchmark: return "plot_benchmark.py";
    case ResultKind::simulate: break;
  }
  return "";
}

// The reason a script failed, from its exit status and the last line it wrote to stderr.
std::string failure_reason(const ProgramExit& e, const std::string& err, const std::vector<std::string>& argv) {
  std::string last;
  std::size_t end = err.find_last_not_of(" \n\r\t");
  if (end != std::string::npos) {
    const std::size_t begin = err.find_last_of('\n', end);
    last = err.substr(begin == std::string::npos ? 0 : begin + 1, end + 1 - (begin == std::string::npos ? 0 : begin + 1));
    if (last.size() > 400) last = last.substr(0, 400) + "...";
  }
  std::string r = quote_argv(argv) + " ended with " + e.describe();
  if (!last.empty())
    r += ": " + last;
  else if (e.exited && e.exit_code == 3)  // plot_common.py's status for a missing matplotlib/numpy
    r += " (apt-get install python3-matplotlib python3-numpy)";
  return r;
}

std::string read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in && !in.eof()) throw IoError("cannot read " + path);
  return ss.str();
}

// Replaces the marked "not drawn" section of DIR/report.md and report.html (if
// there is one) by the images now drawn.
void update_report(const std::string& dir, const std::vector<std::string>& files) {
  for (const char* name : {"report.md", "report.html", "timing.md"}) {
    const std::string path = dir + "/" + name;
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) continue;
    std::string doc = read_text_file(path);
    const std::size_t a = doc.find(kFiguresBegin);
    const std::size_t b = a == std::string::npos ? a : doc.find(kFiguresEnd, a);
    if (b == std::string::npos) continue;
    std::size_t stop = b + std::string(kFiguresEnd).size();
    while (stop < doc.size() && doc[stop] == '\n') ++stop;
    const bool md = std::string(name) != "report.html";
    doc.replace(a, stop - a, md ? Report::figures_markdown(files) : Report::figures_html(files));
    write_file_atomic(path, doc);
  }
}

FigureDraw draw_one(ResultKind kind, const std::string& dir, bool hint) {
  std::vector<std::string> argv;
  FigureDraw out;
  try {
    // Inside the try: a missing data folder is a figure failure, after complete results.
    argv = {USVBENCH_PYTHON, data_path(std::string("analysis/") + script_of(kind)), dir};
    std::error_code lec;
    if (fs::is_symlink(fs::path(dir) / "figures", lec))
      throw std::runtime_error((fs::path(dir) / "figures").string() + " is a symbolic link; figures are not drawn through it");
    fs::create_directories(fs::path(dir) / "figures");
    std::string err;
    const ProgramExit e = run_program(argv, &err);
    if (interrupted())
      out.failure = "stopped by a signal while drawing";
    else if (!e.ok())
      out.failure = failure_reason(e, err, argv);
  } catch (const std::exception& e) {
    out.failure = e.what();
  }
  out.interrupted = interrupted();
  if (!out.ok()) {
    std::fprintf(stderr, "usvbench: warning: figures not drawn: %s\n", printable(out.failure).c_str());
    if (hint)
      std::fprintf(stderr, "  the results in %s are complete; draw the figures with: %s\n", printable(dir).c_str(),
                   printable(redraw_command(dir)).c_str());
    return out;
  }
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / "figures", ec))
    if (e.path().extension() == ".png" && e.path().filename().string()[0] != '.')
      out.files.push_back(e.path().filename().string());
  std::sort(out.files.begin(), out.files.end());
  return out;
}

}  // namespace

std::string redraw_command(const std::string& dir) { return quote_argv({"usvbench", "figures", dir}); }

std::string FigureDraw::report_note(const std::string& dir) const {
  if (ok()) return "";
  return "The figures were not drawn (" + failure + "); the results above are complete. `" + redraw_command(dir) +
         "` draws them into figures/.";
}

FigureDraw draw_figures(ResultKind kind, const std::string& dir) { return draw_one(kind, dir, true); }

FigureDraw redraw_figures(const std::string& dir) {
  const ResultKind kind = detect_result_kind(dir);
  if (kind == ResultKind::simulate)
    throw InputError("figures: " + dir + " holds one simulate run, which has no figures (plot trajectory.csv yourself)");
  FigureDraw f = draw_one(kind, dir, false);
  if (f.ok()) update_report(dir, f.files);
  return f;
}

}  // namespace usv
