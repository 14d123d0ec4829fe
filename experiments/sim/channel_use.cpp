// Controller::diagnostic_channels checked and resolved by name (experiments/sim/scenario.hpp).
#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include "core/trajectory_columns.hpp"
#include "experiments/sim/scenario.hpp"

namespace usv {

ChannelUse channel_use(const Controller& c) {
  const std::string type = c.to_json().value("type", std::string("?"));
  const auto fail = [&](const std::string& what) { throw InputError("controller \"" + type + "\": " + what); };
  const auto ch = c.diagnostic_channels();
  if (ch.size() > static_cast<std::size_t>(ControlDiagnostics::kMaxChannels))
    fail("declares " + std::to_string(ch.size()) + " diagnostic channels, at most " +
         std::to_string(ControlDiagnostics::kMaxChannels));
  ChannelUse use;
  for (std::size_t i = 0; i < ch.size(); ++i) {
    if (ch[i].empty()) fail("diagnostic channel " + std::to_string(i) + " has an empty name");
    // A channel is a trajectory.csv column and a JSON key: letters, digits and '_' only, so
    // that no name can split or quote the CSV header.
    if (ch[i].size() > 64 || !std::all_of(ch[i].begin(), ch[i].end(), [](char x) {
          return (x >= 'a' && x <= 'z') || (x >= 'A' && x <= 'Z') || (x >= '0' && x <= '9') || x == '_';
        }))
      fail("diagnostic channel " + std::to_string(i) + " \"" + ch[i].substr(0, 64) +
           "\" is not a name of at most 64 letters, digits and '_'");
    if (is_harness_column(ch[i])) fail("diagnostic channel \"" + ch[i] + "\" is a trajectory column of the harness");
    if (std::find(ch.begin(), ch.begin() + static_cast<std::ptrdiff_t>(i), ch[i]) != ch.begin() + static_cast<std::ptrdiff_t>(i))
      fail("diagnostic channel \"" + ch[i] + "\" is declared twice");
    const int k = static_cast<int>(i);
    if (ch[i] == "ue") use.ue = k;
    if (ch[i] == "ve") use.ve = k;
    if (ch[i] == "b_guarded") use.b_guarded = k;
  }
  if (use.ue < 0 || use.ve < 0) use.ue = use.ve = -1;
  for (const auto& q : c.divergence_quantities()) {
    const auto it = std::find(ch.begin(), ch.end(), q);
    if (it == ch.end()) fail("divergence quantity \"" + q + "\" is not one of its diagnostic channels");
    use.divergence_mask |= 1u << (it - ch.begin());
  }
  return use;
}

}  // namespace usv
