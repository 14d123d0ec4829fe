// Loading `--plugin PATH.so` (cli/plugin_api.hpp, docs/extending.md).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "core/params.hpp"

namespace usv::cli {

struct LoadedPlugin {
  std::string path;                // as given on the command line
  std::vector<std::string> types;  // "controller los_pid", ... in registration order
  std::string digest;              // FNV-1a 64 of the file's bytes, 16 hex digits (benchmark's resume fingerprint)
};

// Loads the plug-in at `path` and registers its types. Every failure is an
// InputError "plug-in PATH: REASON" (unreadable, not a shared object, a symbol
// it needs that the executable does not have, no or another API version, no
// registration function, a refusal, a duplicate type name); nothing is
// registered then.
void load_plugin(const std::string& path);

// The plug-ins loaded so far, in loading order.
const std::vector<LoadedPlugin>& loaded_plugins();

// The digests of the loaded plug-ins in loading order (a JSON array, empty without any): part
// of what a --resume of benchmark, tune and montecarlo must find unchanged.
json plugin_digests();

// Whether one of the first `first_n` loaded plug-ins is the file at `path`; an
// InputError when it is but the file's bytes have changed since.
bool loaded_before(const std::string& path, std::size_t first_n);

}  // namespace usv::cli
