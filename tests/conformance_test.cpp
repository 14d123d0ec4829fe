// Conformance of every registered controller and observer plug-in: the checks
// of experiments/run/conformance.hpp (the ones `usvbench check-plugin` runs on
// a plug-in from outside), one test per (plug-in, check), instantiated over
// controller_registry().list() and observer_registry().list(), so a newly
// registered plug-in is picked up without touching this file. A failing check
// lists every failure it found.
#include <gtest/gtest.h>

#include <cstdlib>

#include "controllers/controller.hpp"
#include "experiments/run/conformance.hpp"
#include "observers/observer.hpp"

namespace usv {
namespace {

struct Case {
  std::string family, name, check;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.family << " " << c.name << " " << c.check; }

std::vector<Case> all_cases() {
  std::vector<Case> out;
  for (const auto& check : conformance::check_names()) {
    for (const auto& [name, desc] : controller_registry().list()) out.push_back({"controller", name, check});
    for (const auto& [name, desc] : observer_registry().list()) out.push_back({"observer", name, check});
  }
  return out;
}

class Conformance : public ::testing::TestWithParam<Case> {};

TEST_P(Conformance, Passes) {
  const Case& c = GetParam();
  for (const auto& f : conformance::run_check(c.family, c.name, c.check)) ADD_FAILURE() << f.check << ": " << f.message;
}

INSTANTIATE_TEST_SUITE_P(AllRegistered, Conformance, ::testing::ValuesIn(all_cases()),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return info.param.family + "_" + info.param.name + "_" + info.param.check;
                         });

// The checks can fail: a controller that ignores the reference (a zero command,
// no state) leaves e_p near its initial 53.9 m, and one whose parameters do not
// round-trip is caught; registered under names no other test lists.
class Idle final : public Controller {
 public:
  explicit Idle(double gain) : gain_(gain) {}
  int state_size() const override { return 0; }
  void init_state(const VesselState&, const RefPoint&, double*) const override {}
  Vec3 compute(double, const VesselState& x, const RefPoint&, const DisturbanceEstimate&, const double*, double*,
               ControlDiagnostics&) const override {
    return Vec3(-gain_ * x.nu[0], 0.0, 0.0);
  }
  json to_json() const override { return {{"type", "conformance_idle"}, {"gain", gain_ + 1.0}}; }

 private:
  double gain_;
};

// In a child process (a death test): the registration must not reach the other
// tests of this process, which iterate over every registered controller.
TEST(ConformanceChecks, FailAControllerThatDoesNotTrackOrRoundTrip) {
  EXPECT_EXIT(
      {
        register_controller("conformance_idle", "test: no tracking",
                            [](const json& j, const std::string&, const ControllerContext&) {
                              return std::make_unique<Idle>(j.value("gain", 1.0));
                            });
        const bool ok = !conformance::run_check("controller", "conformance_idle", "tracks").empty() &&
                        !conformance::run_check("controller", "conformance_idle", "round_trip").empty() &&
                        !conformance::run_check("controller", "conformance_idle", "unknown_key").empty() &&  // any key
                        conformance::run_check("controller", "conformance_idle", "repeatable").empty();
        std::exit(ok ? 0 : 1);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace usv
