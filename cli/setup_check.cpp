// check_same_setup of cli/commands.hpp: the set-up items of montecarlo, tune
// and benchmark, compared over the ranks of an MPI job by the installed
// TaskDistributor before anything is written.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

#include "cli/commands.hpp"
#include "cli/plugins.hpp"
#include "controllers/controller.hpp"
#include "disturbances/disturbance.hpp"
#include "experiments/exec/task_distributor.hpp"
#include "integrators/integrator.hpp"
#include "observers/observer.hpp"
#include "references/reference.hpp"

namespace usv::cli {

namespace {

// FNV-1a 64 over a stream of bytes.
struct Fnv {
  std::uint64_t h = 1469598103934665603ULL;
  void add(const char* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      h ^= static_cast<unsigned char>(p[i]);
      h *= 1099511628211ULL;
    }
  }
  std::string hex() const {
    char b[17];
    std::snprintf(b, sizeof b, "%016llx", static_cast<unsigned long long>(h));
    return b;
  }
};

// The FNV-1a digest of a file's bytes ("unreadable" when it cannot be read: the rank's own check named it).
std::string file_digest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "unreadable";
  Fnv f;
  std::string buf(1 << 20, '\0');
  long long bytes = 0;
  while (in.read(buf.data(), static_cast<std::streamsize>(buf.size())) || in.gcount() > 0) {
    f.add(buf.data(), static_cast<std::size_t>(in.gcount()));
    bytes += in.gcount();
  }
  return in.bad() ? "unreadable" : f.hex() + " (" + std::to_string(bytes) + " bytes)";
}

template <class Registry>
std::string names(const char* what, const Registry& r) {
  std::string s = std::string(what) + ":";
  for (const auto& [name, help] : r.list()) s += " " + name;
  return s;
}

}  // namespace

std::string digest(const std::string& text) {
  Fnv f;
  f.add(text.data(), text.size());
  return f.hex();
}

void check_same_setup(const Command& c, int threads, const std::vector<std::string>& files,
                      const std::vector<std::pair<std::string, std::string>>& resolved) {
  TaskDistributor& d = task_distributor(threads);
  TaskDistributor::SetupItems items;
  if (d.processes() > 1) {
    items.emplace_back("the command", c.sub->get_name());
    items.emplace_back("the version", kVersion);
    items.emplace_back("the executable (FNV-1a of its bytes)", file_digest("/proc/self/exe"));
    items.emplace_back("the plug-ins", names("controllers", controller_registry()) + "; " +
                                           names("observers", observer_registry()) + "; " +
                                           names("disturbances", disturbance_registry()) + "; " +
                                           names("references", reference_registry()) + "; " +
                                           names("integrators", integrator_registry()));
    // --plugin: every rank loaded the same files (by their bytes), in the same order.
    std::string loaded;
    for (const LoadedPlugin& p : loaded_plugins()) loaded += (loaded.empty() ? "" : "; ") + p.path + " " + file_digest(p.path);
    items.emplace_back("the plug-in files (--plugin)", loaded.empty() ? "(none)" : loaded);
    // Every option but those that may differ per rank (threads) or that only rank 0 uses.
    for (const CLI::Option* o : c.sub->get_options()) {
      const std::string name = o->get_name();
      if (name == "--threads" || name == "--out" || name == "--progress" || name == "--help") continue;
      std::string v;
      for (const auto& r : o->results()) v += (v.empty() ? "" : ", ") + r;
      items.emplace_back(o->nonpositional() ? name : "the argument " + name, o->count() ? v : "(not given)");
    }
    for (const auto& f : files) items.emplace_back("the content of " + f, file_digest(f));
    items.insert(items.end(), resolved.begin(), resolved.end());
  }
  d.check_same_setup(items);
}

}  // namespace usv::cli
