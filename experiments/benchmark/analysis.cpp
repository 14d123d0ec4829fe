// write_benchmark_analysis: read the folder's run files, write the leaderboard
// and the verdicts (committed together), then the figures, then the report
// that shows them (or says why they are missing).
#include "experiments/benchmark/analysis.hpp"

#include "core/interrupt.hpp"
#include "experiments/benchmark/analysis_internal.hpp"
#include "experiments/io/figures.hpp"
#include "experiments/io/output_dir.hpp"

namespace usv {

void write_benchmark_analysis(const std::string& dir, const BenchmarkAnalysisOptions& opt) {
  using namespace bench_analysis;
  const Inputs in = read_inputs(dir);
  const json lb = leaderboard_json(in);
  const json v = verdicts_json(in);
  {
    OutputDir out(dir);
    out.write_json("leaderboard.json", lb);
    out.write_text("leaderboard.csv", leaderboard_csv(lb));
    out.write_json("verdicts.json", v);
    out.commit();
  }
  FigureDraw drawn;
  std::string note;
  if (opt.figures) {
    drawn = draw_figures(ResultKind::benchmark, dir);
    note = drawn.report_note(dir);
  } else {
    note = "The figures were not drawn (--no-figures); the results above are complete. `" + redraw_command(dir) +
           "` draws them into figures/.";
  }
  const auto [md, html] = report_documents(in, lb, v, drawn.files, note);
  OutputDir out(dir);
  out.write_text("report.md", md);
  out.write_text("report.html", html);
  out.commit();
  throw_if_interrupted();
}

}  // namespace usv
