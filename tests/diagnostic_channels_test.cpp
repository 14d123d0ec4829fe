// Named diagnostic channels (Controller::diagnostic_channels): the paper's
// controllers keep the documented trajectory columns; a controller declares
// its own channels, which become its columns; the run loop finds ue, ve,
// b_guarded and the divergence quantities by name; bad declarations are
// refused by build_scenario; the conformance check "channels" catches a
// compute() that does not write exactly the declared slots.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "experiments/run/conformance.hpp"
#include "experiments/run/recorder.hpp"
#include "experiments/run/run.hpp"
#include "test_util.hpp"

namespace usv {
namespace {

namespace fs = std::filesystem;

// docs/scenario.md, "Trajectory CSV": the columns of a controller on the paper's virtual law.
const std::string kPaperHeader =
    "t,x,y,psi,u,v,r,x_d,y_d,tau_u,tau_r,tau_du,tau_dv,tau_dr,tau_du_hat,tau_dv_hat,tau_dr_hat,s1,s2,"
    "e_p,ue,ve,alpha_u,alpha_v,tau_u_cmd,tau_r_cmd,b_guarded,x_hat,y_hat,psi_hat,u_hat,v_hat,r_hat";
// The harness columns alone: the same without the seven virtual-law channels.
const std::string kHarnessHeader =
    "t,x,y,psi,u,v,r,x_d,y_d,tau_u,tau_r,tau_du,tau_dv,tau_dr,tau_du_hat,tau_dv_hat,tau_dr_hat,"
    "e_p,tau_u_cmd,tau_r_cmd,x_hat,y_hat,psi_hat,u_hat,v_hat,r_hat";

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  return out;
}

struct Csv {
  std::string header;
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  double at(std::size_t row, const std::string& col) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == col) return rows.at(row).at(i);
    throw std::out_of_range(col);
  }
};

Csv run_csv(const std::vector<std::string>& sets, const std::string& tag) {
  const std::string dir = (fs::temp_directory_path() / ("usvbench_chan_" + tag + "_" + std::to_string(::getpid()))).string();
  fs::remove_all(dir);
  std::vector<std::string> all = sets;
  all.push_back("simulation.t_final=2");
  run_to_dir(test::with(test::paper_scenario("paper_straight"), all), dir);
  std::stringstream in(test::slurp(dir + "/trajectory.csv"));
  Csv c;
  std::getline(in, c.header);
  c.names = split(c.header);
  for (std::string line; std::getline(in, line);) {
    std::vector<double> r;
    for (const auto& f : split(line)) r.push_back(std::stod(f));
    c.rows.push_back(r);
  }
  fs::remove_all(dir);
  return c;
}

// b = m22 alpha_u - m11 u (eq. 41) from the recorded alpha_u and u, Table 1 masses.
void expect_b_column(const Csv& c) {
  for (std::size_t i = 0; i < c.rows.size(); i += 20) {
    const double b = 1.779e5 * c.at(i, "alpha_u") - 1.2e5 * c.at(i, "u");
    EXPECT_NEAR(c.at(i, "b"), b, 1e-9 * (1 + std::fabs(b))) << "row " << i;
  }
}

TEST(DiagnosticChannels, BinnNtsmKeepsThePaperColumnsThenXuXvB) {
  const Csv c = run_csv({}, "binn");
  EXPECT_EQ(c.header, kPaperHeader + ",Xu,Xv,b");
  ASSERT_EQ(c.rows.size(), 201u);
  EXPECT_EQ(c.at(0, "Xu"), 0.0);  // binn_init "zero": X(0) = 0
  EXPECT_EQ(c.at(0, "Xv"), 0.0);
  // Xu' = -A1 Xu + (B1 - Xu) alpha_u^+ - (D1 + Xu) alpha_u^- (eq. 29): alpha_u > 0 here, so Xu rises.
  EXPECT_GT(c.at(0, "alpha_u"), 0.0);
  EXPECT_GT(c.at(10, "Xu"), 0.0);
  expect_b_column(c);
  for (std::size_t i = 0; i < c.rows.size(); ++i) {  // eq. 10: ue = u - alpha_u
    EXPECT_NEAR(c.at(i, "ue"), c.at(i, "u") - c.at(i, "alpha_u"), 1e-9 * (1 + std::fabs(c.at(i, "u")))) << i;
    EXPECT_TRUE(c.at(i, "b_guarded") == 0.0 || c.at(i, "b_guarded") == 1.0) << i;
  }
}

TEST(DiagnosticChannels, FilteredModeNamesTheFilterStatesWhichStartAtTheirInput) {
  const Csv c = run_csv({"controller.derivatives=filtered"}, "filtered");
  EXPECT_EQ(c.header, kPaperHeader + ",Fu,Fv,b");
  EXPECT_EQ(c.at(0, "Fu"), c.at(0, "alpha_u"));
}

TEST(DiagnosticChannels, SmcAndNftsmRecordB) {
  for (const char* type : {"smc", "nftsm"}) {
    const Csv c = run_csv({std::string("controller.type=") + type}, type);
    EXPECT_EQ(c.header, kPaperHeader + ",b") << type;
    expect_b_column(c);
  }
}

TEST(DiagnosticChannels, ColumnsPlaceSlotChannelsAndAppendTheRest) {
  EXPECT_EQ(TrajectoryColumns({}).header(), kHarnessHeader);
  // "ue" takes its slot after e_p; q and w follow the harness in declaration order.
  const TrajectoryColumns cols({"q", "ue", "w"});
  EXPECT_EQ(cols.header(), "t,x,y,psi,u,v,r,x_d,y_d,tau_u,tau_r,tau_du,tau_dv,tau_dr,tau_du_hat,tau_dv_hat,"
                           "tau_dr_hat,e_p,ue,tau_u_cmd,tau_r_cmd,x_hat,y_hat,psi_hat,u_hat,v_hat,r_hat,q,w");
  Sample s;
  s.t = 3.0;
  s.diag[0] = 10.0;
  s.diag[1] = 11.0;
  s.diag[2] = 12.0;
  double row[TrajectoryColumns::kMaxColumns];
  cols.row(s, row);
  EXPECT_EQ(row[0], 3.0);
  EXPECT_EQ(row[18], 11.0);  // ue
  EXPECT_EQ(row[cols.size() - 2], 10.0);
  EXPECT_EQ(row[cols.size() - 1], 12.0);
  std::vector<std::string> many(ControlDiagnostics::kMaxChannels + 1, "x");
  EXPECT_THROW(TrajectoryColumns{many}, std::invalid_argument);
}

// A controller of the test: a P law on surge and heading towards the point, with
// the channels of its section ("channels"), of which compute writes the first
// "writes" (channel i = 100 + i, or NaN from t_nan on), and "divergence".
class Declared final : public Controller {
 public:
  explicit Declared(const json& j)
      : channels_(j.value("channels", std::vector<std::string>{})),
        divergence_(j.value("divergence", std::vector<std::string>{})),
        writes_(j.value("writes", static_cast<int>(channels_.size()))), t_nan_(j.value("t_nan", 1e9)) {}
  int state_size() const override { return 0; }
  void init_state(const VesselState&, const RefPoint&, double*) const override {}
  Vec3 compute(double t, const VesselState& x, const RefPoint& ref, const DisturbanceEstimate&, const double*, double*,
               ControlDiagnostics& d) const override {
    for (int i = 0; i < writes_; ++i) d[i] = t >= t_nan_ ? std::nan("") : 100.0 + i;
    const double psi_d = std::atan2(ref.yd - x.eta[1], ref.xd - x.eta[0]);
    return Vec3(5e4 * (8.0 - x.nu[0]), 0.0, 1e6 * std::remainder(psi_d - x.eta[2], 2 * 3.14159265358979323846) - 1e6 * x.nu[2]);
  }
  json to_json() const override { return {{"type", "declared"}}; }
  std::vector<std::string> diagnostic_channels() const override { return channels_; }
  std::vector<std::string> divergence_quantities() const override { return divergence_; }

 private:
  std::vector<std::string> channels_, divergence_;
  int writes_;
  double t_nan_;
};

void register_declared() {
  register_controller("declared", "test: declared channels",
                      [](const json& j, const std::string&, const ControllerContext&) {
                        return std::make_unique<Declared>(j);
                      });
}

json declared_scenario(const json& section, double t_final = 5.0) {
  json j = test::paper_scenario("paper_straight");
  j["controller"] = section;
  j["controller"]["type"] = "declared";
  j["observer"] = json{{"type", "ideal"}};
  j["simulation"]["t_final"] = t_final;
  return j;
}

// Child processes (death tests): the registration must not reach the other
// tests of this process, which iterate over every registered controller.
TEST(DiagnosticChannels, BadDeclarationsAreRefusedNamingTheController) {
  EXPECT_EXIT(
      {
        register_declared();
        const auto refused = [](const json& section, const std::string& reason) {
          try {
            build_scenario(declared_scenario(section));
          } catch (const InputError& e) {
            const std::string m = e.what();
            return m.find("controller \"declared\"") != std::string::npos && m.find(reason) != std::string::npos;
          }
          return false;
        };
        int code = 0;
        if (!refused({{"channels", {"q", "q"}}}, "\"q\" is declared twice")) code |= 1;
        if (!refused({{"channels", {"q", ""}}}, "channel 1 has an empty name")) code |= 2;
        if (!refused({{"channels", {"tau_u"}}}, "\"tau_u\" is a trajectory column of the harness")) code |= 4;
        if (!refused({{"channels", {"q"}}, {"divergence", {"s1"}}}, "\"s1\" is not one of its diagnostic channels"))
          code |= 8;
        if (!refused({{"channels", std::vector<std::string>(13, "q")}}, "declares 13 diagnostic channels, at most 12"))
          code |= 16;
        // A comma or a line break would split trajectory.csv's header (29 fields over rows of 28).
        if (!refused({{"channels", {"q", "a,b"}}}, "channel 1 \"a,b\" is not a name of at most 64 letters")) code |= 64;
        if (!refused({{"channels", {"a\nb"}}}, "is not a name of at most 64 letters")) code |= 128;
        // The conformance check reports the same.
        register_controller("declared_twice", "test: a duplicate channel", [](const json&, const std::string&,
                                                                              const ControllerContext&) {
          return std::make_unique<Declared>(json{{"channels", {"q", "q"}}});
        });
        const auto f = conformance::run_check("controller", "declared_twice", "channels");
        if (f.empty() || f[0].message.find("\"q\" is declared twice") == std::string::npos) code |= 32;
        std::exit(code);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(DiagnosticChannels, TheConformanceCheckWantsExactlyTheDeclaredSlotsWritten) {
  EXPECT_EXIT(
      {
        register_declared();
        register_controller("declared_short", "test: writes 1 of 2", [](const json&, const std::string&, const ControllerContext&) {
          return std::make_unique<Declared>(json{{"channels", {"q", "w"}}, {"writes", 1}});
        });
        register_controller("declared_long", "test: writes 3 of 2", [](const json&, const std::string&, const ControllerContext&) {
          return std::make_unique<Declared>(json{{"channels", {"q", "w"}}, {"writes", 3}});
        });
        register_controller("declared_ok", "test: writes 2 of 2", [](const json&, const std::string&, const ControllerContext&) {
          return std::make_unique<Declared>(json{{"channels", {"q", "w"}}});
        });
        const auto first = [](const std::string& name) {
          const auto f = conformance::run_check("controller", name, "channels");
          return f.empty() ? std::string() : f[0].message;
        };
        int code = 0;
        if (first("declared_short").find("channel \"w\" (slot 1) not written") == std::string::npos) code |= 1;
        if (first("declared_long").find("slot 2 written, but only 2 channels are declared") == std::string::npos) code |= 2;
        if (!first("declared_ok").empty()) code |= 4;
        std::exit(code);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(DiagnosticChannels, WithoutUeVeTheVelocityMetricsAreNullAndTheGuardCountsZero) {
  EXPECT_EXIT(
      {
        register_declared();
        const RunOutcome r = run_in_memory(build_scenario(declared_scenario({{"channels", {"q"}}})));
        int code = 0;
        if (r.status.diverged) code |= 1;
        if (!std::isnan(r.metrics[Metric::iae_ue]) || !std::isnan(r.metrics[Metric::iae_ve])) code |= 2;
        if (!std::isnan(r.metrics[Metric::settling_time_velocity])) code |= 4;
        if (r.metrics[Metric::b_guarded_steps] != 0.0) code |= 8;
        if (!(r.metrics[Metric::iae] > 0.0)) code |= 16;  // the harness's metrics are there
        std::exit(code);
      },
      ::testing::ExitedWithCode(0), "");
}

TEST(DiagnosticChannels, ADeclaredDivergenceQuantityStopsTheRunByName) {
  EXPECT_EXIT(
      {
        register_declared();
        // q goes NaN from t = 1 s on: the first node at or after it diverges; w (not declared
        // as a divergence quantity) going NaN too would not stop a run by itself.
        const RunOutcome r = run_in_memory(build_scenario(
            declared_scenario({{"channels", {"w", "q"}}, {"divergence", {"q"}}, {"t_nan", 1.0}})));
        int code = 0;
        if (!r.status.diverged) code |= 1;
        if (r.status.diverged_reason.find("controller quantity q is not finite") == std::string::npos) code |= 2;
        if (!(r.status.diverged_time >= 1.0 && r.status.diverged_time <= 1.0 + 1e-3 + 1e-12)) code |= 4;
        const RunOutcome free_run = run_in_memory(build_scenario(
            declared_scenario({{"channels", {"w", "q"}}, {"t_nan", 1.0}})));
        if (free_run.status.diverged) code |= 8;
        std::exit(code);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace usv
