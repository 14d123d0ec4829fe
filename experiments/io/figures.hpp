// The figures of a result folder, drawn by the matplotlib scripts of analysis/
// (plot_reproduction.py, plot_montecarlo.py, plot_tune.py,
// plot_timing.py, plot_benchmark.py) with /usr/bin/python3, started with an argument vector (no
// shell, core/process.hpp).
//
// Figures are an extra: the results (CSV, JSON) are written before them and
// stay complete whatever happens while drawing. A script that fails, is
// missing, or is stopped by Ctrl-C leaves a warning naming the reason and the
// command that draws them again later, `usvbench figures DIR`, which finds out
// from the folder's files which command wrote it.
#pragma once

#include <string>
#include <vector>

#include "experiments/io/result_kind.hpp"

namespace usv {

struct FigureDraw {
  std::vector<std::string> files;  // png names in DIR/figures, sorted; empty when not drawn
  std::string failure;             // why they were not drawn; empty on success
  bool interrupted = false;        // SIGINT/SIGTERM arrived while drawing (the caller exits 128 + signal)
  bool ok() const { return failure.empty(); }
  // The report's sentence when the figures were not drawn ("" when they were).
  std::string report_note(const std::string& dir) const;
};

// Draws the figures of `dir` (which holds the results of `kind`). Never throws
// for a failing or interrupted script: the returned failure says why, and a
// warning with the redraw command has gone to stderr.
FigureDraw draw_figures(ResultKind kind, const std::string& dir);

// `usvbench figures DIR`: the kind detected from the files. A report that says
// its figures were not drawn gets the images instead.
FigureDraw redraw_figures(const std::string& dir);

// "usvbench figures DIR", DIR quoted for a shell when it needs it.
std::string redraw_command(const std::string& dir);

}  // namespace usv
