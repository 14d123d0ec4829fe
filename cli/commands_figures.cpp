// usvbench figures DIR: draws again the figures of a result folder, e.g. after
// matplotlib was missing or a Ctrl-C stopped the drawing (experiments/io/figures.hpp).
#include <cstdio>
#include <filesystem>
#include <string>

#include "cli/commands.hpp"
#include "core/interrupt.hpp"
#include "core/params.hpp"
#include "experiments/io/figures.hpp"
#include "experiments/io/output_lock.hpp"

namespace usv::cli {
namespace {

class FiguresCommand : public Command {
 public:
  std::string dir;

  int run() override {
    // The lock first (exit 5 while its command still runs, e.g. montecarlo --resume),
    // then the kind: a running command's folder holds no finished results yet.
    std::error_code ec;
    if (!std::filesystem::is_directory(dir, ec)) throw usv::InputError("figures: " + dir + " is not a folder");
    const usv::OutputLock lock(dir);
    const usv::ResultKind kind = usv::detect_result_kind(dir);
    const usv::FigureDraw d = usv::redraw_figures(dir);
    usv::throw_if_interrupted();
    if (!d.ok()) return kExitFailure;  // the warning names the reason
    std::printf("figures: %zu figure(s) of %s in %s/figures\n", d.files.size(), usv::result_kind_name(kind),
                usv::printable(dir).c_str());
    return kExitOk;
  }
};

}  // namespace

CommandPtr setup_figures(CLI::App& app) {
  auto c = std::make_unique<FiguresCommand>();
  auto* f = c->sub = app.add_subcommand(
      "figures",
      "Draw again the figures of a result folder of reproduce, montecarlo, merge, tune, bench or benchmark "
      "(e.g. after matplotlib was missing or the drawing was interrupted)");
  f->add_option("dir", c->dir, "The result folder")->required();
  return c;
}

}  // namespace usv::cli
