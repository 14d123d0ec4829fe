// A program of its own that links the installed usvbench::usvbench.
//   consumer run NAME T_FINAL   runs scenarios/NAME.json of the package's data folder
//                               (usvbench_DATA_DIR) shortened to T_FINAL s, in memory,
//                               and prints its metrics as `usvbench simulate` writes
//                               metrics.json, so that the test can cmp the two.
//   consumer data-dir           prints usv::data_dir() (USVBENCH_DATA_DIR for a program
//                               outside the prefix).
// Exit 2 on bad input (the message names the key), 1 otherwise.
#include <cstdio>
#include <exception>
#include <string>

#include "core/data_dir.hpp"
#include "core/params.hpp"
#include "experiments/run/run.hpp"
#include "experiments/sim/scenario.hpp"

int main(int argc, char** argv) {
  try {
    const std::string mode = argc > 1 ? argv[1] : "";
    if (mode == "data-dir" && argc == 2) {
      std::printf("%s\n", usv::data_dir().c_str());
      return 0;
    }
    if (mode != "run" || argc != 4) {
      std::fprintf(stderr, "usage: consumer run NAME T_FINAL | consumer data-dir\n");
      return 2;
    }
    usv::json j = usv::load_json_file(std::string(CONSUMER_DATA_DIR) + "/scenarios/" + argv[2] + ".json");
    usv::apply_override(j, std::string("simulation.t_final=") + argv[3]);
    const usv::RunOutcome r = usv::run_in_memory(usv::build_scenario(j));
    const std::string text = r.metrics_json.dump(2) + "\n";
    return std::fwrite(text.data(), 1, text.size(), stdout) == text.size() && std::fflush(stdout) == 0 ? 0 : 1;
  } catch (const usv::InputError& e) {
    std::fprintf(stderr, "consumer: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: failure: %s\n", e.what());
    return 1;
  }
}
