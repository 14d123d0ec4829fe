// The column layout of trajectory.csv (docs/mathematics.md section 10). The
// harness columns (time, state, reference, inputs, disturbances, e_p, the
// commands, the state estimate) are in every trajectory. Between them sit the
// slots of the channels a controller on the paper's virtual law declares
// (s1, s2, ue, ve, alpha_u, alpha_v, b_guarded): each appears at its place
// when the controller declares a channel of that name and is absent
// otherwise. Every other declared channel follows the harness columns, in the
// controller's declaration order.
#pragma once

#include <string>

namespace usv {

struct TrajectoryColumn {
  const char* name;
  bool channel_slot;  // a controller's channel, written when declared
};

inline constexpr TrajectoryColumn kTrajectoryColumns[] = {
    {"t", false},          {"x", false},          {"y", false},          {"psi", false},        {"u", false},
    {"v", false},          {"r", false},          {"x_d", false},        {"y_d", false},        {"tau_u", false},
    {"tau_r", false},      {"tau_du", false},     {"tau_dv", false},     {"tau_dr", false},     {"tau_du_hat", false},
    {"tau_dv_hat", false}, {"tau_dr_hat", false}, {"s1", true},          {"s2", true},          {"e_p", false},
    {"ue", true},          {"ve", true},          {"alpha_u", true},     {"alpha_v", true},     {"tau_u_cmd", false},
    {"tau_r_cmd", false},  {"b_guarded", true},   {"x_hat", false},      {"y_hat", false},      {"psi_hat", false},
    {"u_hat", false},      {"v_hat", false},      {"r_hat", false}};
inline constexpr int kTrajectoryLayoutColumns = sizeof kTrajectoryColumns / sizeof kTrajectoryColumns[0];
inline constexpr int kHarnessColumns = 26;  // the entries of kTrajectoryColumns that are not channel slots
constexpr int harness_entries() {
  int n = 0;
  for (const auto& c : kTrajectoryColumns) n += c.channel_slot ? 0 : 1;
  return n;
}
static_assert(harness_entries() == kHarnessColumns, "kHarnessColumns counts the harness entries");

// A name of a harness column: no controller channel may take it.
inline bool is_harness_column(const std::string& name) {
  for (const auto& c : kTrajectoryColumns)
    if (!c.channel_slot && name == c.name) return true;
  return false;
}

}  // namespace usv
