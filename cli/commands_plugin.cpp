// usvbench check-plugin PATH.so: loads the plug-in (as --plugin does) and runs
// on each controller and observer it registers the conformance checks every
// in-tree plug-in passes (experiments/run/conformance.hpp). Writes nothing.
// Exit 0 when every check passes, 1 when one fails (each failure on stderr),
// 2 when the plug-in cannot be loaded.
#include <cstdio>
#include <string>

#include "cli/commands.hpp"
#include "cli/plugins.hpp"
#include "core/params.hpp"
#include "experiments/run/conformance.hpp"

namespace usv::cli {
namespace {

class CheckPluginCommand : public Command {
 public:
  std::string path;

  int run() override {
    load_plugin(path);
    const LoadedPlugin& p = loaded_plugins().back();
    int failed = 0, checked = 0;
    for (const std::string& type : p.types) {
      const std::string family = type.substr(0, type.find(' ')), name = type.substr(type.find(' ') + 1);
      if (family != "controller" && family != "observer") {
        std::printf("%-30s no conformance checks for this family\n", type.c_str());
        continue;
      }
      for (const auto& check : conformance::check_names()) {
        const auto failures = conformance::run_check(family, name, check);
        ++checked;
        std::printf("%-30s %-16s %s\n", type.c_str(), check.c_str(), failures.empty() ? "ok" : "FAILED");
        for (const auto& f : failures) std::fprintf(stderr, "usvbench: check-plugin: %s: %s\n", check.c_str(), printable(f.message).c_str());
        failed += failures.empty() ? 0 : 1;
      }
    }
    std::printf("%d of %d checks passed\n", checked - failed, checked);
    return failed == 0 ? kExitOk : kExitFailure;
  }
};

}  // namespace

CommandPtr setup_check_plugin(CLI::App& app) {
  auto c = std::make_unique<CheckPluginCommand>();
  c->sub = app.add_subcommand("check-plugin",
                              "Load a plug-in and run the conformance checks of every in-tree plug-in on its "
                              "controllers and observers (docs/extending.md); writes nothing");
  c->sub->add_option("plugin", c->path, "The plug-in, a shared object")->required()->type_name("PATH.so");
  return c;
}

}  // namespace usv::cli
