// The closed loop's RK-stage evaluation: through TimeInputCache it is the
// plain ClosedLoop::derivative(t, ...) bit for bit whatever was evaluated
// before; the fused stage path (nothing recorded) is the recorded node path,
// control() then plant_derivative(), bit for bit, for every controller.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "controllers/controller.hpp"
#include "benchmarks/bench_states.hpp"
#include "experiments/sim/closed_loop.hpp"
#include "float_bits.hpp"

namespace usv {
namespace {

using test::same_bits;
using test::sweep_inputs;
using test::ulp_distance;

TEST(ClosedLoopStage, CachedInputsGiveThePlainDerivativeBitForBitAtRecordedStates) {
  for (const char* name : {"paper_straight", "paper_circle"}) {
    json j = paper_scenario_json(name);
    j["simulation"]["t_final"] = 10.0;
    const BenchLoop bl(j);
    const ClosedLoop& loop = *bl.loop;
    const RecordedStates rs = record_states(loop, 50);
    ASSERT_GT(rs.size(), 10u) << name;
    TimeInputCache cache(loop);
    StateVec plain(loop.size()), cached(loop.size()), other(loop.size());
    for (std::size_t i = 0; i < rs.size(); ++i) {
      const double t = rs.t[i];
      const StateVec& x = rs.x[i];
      loop.derivative(t, x, plain);
      // The cache filled at t by another state first.
      const StateVec& y = rs.x[(i + 1) % rs.size()];
      loop.derivative(cache.at(t), y, other);
      loop.derivative(cache.at(t), x, cached);
      for (int k = 0; k < loop.size(); ++k)
        ASSERT_TRUE(same_bits(plain[k], cached[k])) << name << " t=" << t << " entry " << k;
      const TimeInputs& in = cache.at(t);
      const TimeInputs fresh = loop.time_inputs(t);
      EXPECT_TRUE(same_bits(in.ref.xd, fresh.ref.xd) && same_bits(in.ref.yd2, fresh.ref.yd2));
      for (int c = 0; c < 3; ++c) EXPECT_TRUE(same_bits(in.tau_d[c], fresh.tau_d[c]));
    }
  }
}

// Every registered controller (binn_ntsm in its three derivative modes):
// the stage path calls Controller::compute_stage, the node paths compute().
TEST(ClosedLoopStage, FusedStageDerivativeEqualsTheRecordedNodePathBitForBit) {
  std::vector<std::pair<std::string, json>> cases;
  for (const char* name : {"paper_straight", "paper_circle"}) {
    for (const char* mode : {"binn", "exact", "filtered"}) {
      json j = paper_scenario_json(name);
      j["controller"]["derivatives"] = mode;
      cases.emplace_back(std::string(name) + "/binn_ntsm." + mode, j);
    }
    for (const auto& [type, doc] : controller_registry().list()) {
      if (type == "binn_ntsm") continue;
      json j = paper_scenario_json(name);
      j["controller"] = json{{"type", type}};
      cases.emplace_back(std::string(name) + "/" + type, j);
    }
  }
  ASSERT_GE(cases.size(), 10u);
  for (auto& [name, j] : cases) {
    j["simulation"]["t_final"] = 10.0;
    const BenchLoop bl(j);
    const ClosedLoop& loop = *bl.loop;
    const RecordedStates rs = record_states(loop, 50);
    ASSERT_GT(rs.size(), 10u) << name;
    StateVec stage(loop.size()), node(loop.size()), parts(loop.size());
    for (std::size_t i = 0; i < rs.size(); ++i) {
      const double t = rs.t[i];
      const StateVec& x = rs.x[i];
      const TimeInputs in = loop.time_inputs(t);
      stage.setConstant(std::numeric_limits<double>::quiet_NaN());  // every entry must be written
      loop.derivative(in, x, stage);
      StepInfo info;
      loop.derivative(in, x, node, nullptr, &info);
      parts.setZero();
      const Vec3 tau = loop.control(in, x, parts);
      loop.plant_derivative(in, x, tau, parts);
      for (int k = 0; k < loop.size(); ++k) {
        ASSERT_TRUE(same_bits(stage[k], node[k])) << name << " t=" << t << " entry " << k;
        ASSERT_TRUE(same_bits(stage[k], parts[k])) << name << " t=" << t << " entry " << k;
      }
    }
  }
}

// vessel_state moves the bits of every class of double unchanged (signed
// zeros, subnormals, infinities, a NaN payload) and forms the heading's pair.
TEST(ClosedLoopStage, VesselStateMovesTheBitsUnchanged) {
  const double nan_payload = [] {
    const std::uint64_t b = 0x7ff8000000000123ull;
    double d;
    std::memcpy(&d, &b, sizeof d);
    return d;
  }();
  const double vals[] = {1.5, -0.0, 0.0, 4.9e-324, -std::numeric_limits<double>::infinity(), nan_payload,
                         -2.5e300, 3.14159, 1e-310};
  for (int shift = 0; shift < 9; ++shift) {
    StateVec x(18);
    for (int i = 0; i < 18; ++i) x[i] = vals[(i + shift) % 9];
    const VesselState vs = vessel_state(x);
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(same_bits(vs.eta[i], x[i])) << "eta " << i << " shift " << shift;
      ASSERT_TRUE(same_bits(vs.nu[i], x[3 + i])) << "nu " << i << " shift " << shift;
    }
    const SinCos f = fast_sincos(x[2]);
    const CosSin cs = vs.heading();
    EXPECT_TRUE((same_bits(cs.c, f.c) && same_bits(cs.s, f.s)) || (std::isnan(f.c) && std::isnan(cs.c)));
  }
}

}  // namespace
}  // namespace usv
