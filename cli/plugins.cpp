// The plug-in loader: checks the file, dlopen(RTLD_NOW | RTLD_LOCAL), reads the
// API version before it calls anything, collects the plug-in's types and
// registers them only when all of them can be (cli/plugins.hpp).
#include "cli/plugins.hpp"

#include <dlfcn.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <functional>
#include <set>

#include "cli/plugin_api.hpp"

namespace usv::cli {
namespace {

std::vector<LoadedPlugin>& plugins() {
  static std::vector<LoadedPlugin> p;
  return p;
}

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw InputError("plug-in " + path + ": " + why);  // InputError escapes non-printable bytes
}

// The file is a readable regular file that starts with the ELF magic.
void check_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) refuse(path, std::string("cannot be read (") + std::strerror(errno) + ")");
  if (!S_ISREG(st.st_mode)) refuse(path, "is not a regular file");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) refuse(path, std::string("cannot be read (") + std::strerror(errno) + ")");
  unsigned char magic[4] = {0, 0, 0, 0};
  const ssize_t n = ::read(fd, magic, sizeof magic);
  ::close(fd);
  if (n != 4 || std::memcmp(magic, "\x7f" "ELF", 4) != 0) refuse(path, "is not a shared object (no ELF header)");
}

// Collects the types; each add also records its registration for the commit.
class Collector final : public PluginRegistrar {
 public:
  explicit Collector(std::string origin) : origin_(std::move(origin)) {}
  void add_controller(const std::string& n, const std::string& d, ControllerRegistry::Factory f) override {
    add("controller", n, controller_registry().contains(n), controller_registry().origin(n),
        [=] { register_controller(n, d, f, origin_); });
  }
  void add_observer(const std::string& n, const std::string& d, ObserverRegistry::Factory f) override {
    add("observer", n, observer_registry().contains(n), observer_registry().origin(n),
        [=] { register_observer(n, d, f, origin_); });
  }
  void add_reference(const std::string& n, const std::string& d, ReferenceRegistry::Factory f) override {
    add("reference", n, reference_registry().contains(n), reference_registry().origin(n),
        [=] { register_reference(n, d, f, origin_); });
  }
  void add_disturbance(const std::string& n, const std::string& d, DisturbanceRegistry::Factory f) override {
    add("disturbance", n, disturbance_registry().contains(n), disturbance_registry().origin(n),
        [=] { register_disturbance(n, d, f, origin_); });
  }

  std::vector<std::string> types, problems;
  std::vector<std::function<void()>> commits;

 private:
  void add(const char* family, const std::string& name, bool taken, const std::string& by, std::function<void()> c) {
    const std::string type = std::string(family) + " " + name;
    if (name.empty())
      problems.push_back("an empty " + std::string(family) + " type name");
    else if (std::string(family) == "controller" && name == kReservedControllerType)
      problems.push_back("the controller type name \"" + name + "\" is reserved for controllers written in Python");
    else if (taken)
      problems.push_back("duplicate " + std::string(family) + " type \"" + name + "\" (already registered by " + by + ")");
    else if (!seen_.insert(type).second)
      problems.push_back("duplicate " + std::string(family) + " type \"" + name + "\" (added twice by this plug-in)");
    types.push_back(type);
    commits.push_back(std::move(c));
  }
  std::string origin_;
  std::set<std::string> seen_;
};

// FNV-1a 64 of the file's bytes in hex: a rebuilt plug-in of the same type names differs.
std::string plugin_file_digest(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) refuse(path, std::string("cannot be read (") + std::strerror(errno) + ")");
  std::uint64_t h = 1469598103934665603ULL;
  unsigned char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      refuse(path, std::string("cannot be read (") + std::strerror(err) + ")");
    }
    if (n == 0) break;
    for (ssize_t i = 0; i < n; ++i) {
      h ^= buf[i];
      h *= 1099511628211ULL;
    }
  }
  ::close(fd);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

// The plug-in's references to the library resolve against the global scope.
// The executables export their symbols there (ENABLE_EXPORTS). A shared object
// that links the library (the Python module _usvbench, which Python loads with
// RTLD_LOCAL) is not in it: it is promoted once, by reopening itself with
// RTLD_NOLOAD | RTLD_GLOBAL, before its first plug-in. In an executable this
// finds nothing or the executable itself, already global: no change.
void make_library_global() {
  static const char anchor = 0;  // an object of the library, to find the file it is in
  static const bool done = [] {
    Dl_info info{};
    if (::dladdr(&anchor, &info) != 0 && info.dli_fname)
      if (void* self = ::dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL)) (void)self;  // kept open
    ::dlerror();  // a miss leaves no error behind for the plug-in's dlopen
    return true;
  }();
  (void)done;
}

}  // namespace

void load_plugin(const std::string& path) {
  check_file(path);
  const std::string digest = plugin_file_digest(path);
  make_library_global();
  // A name without a slash would be searched for on the library path: load the file named.
  const std::string file = path.find('/') == std::string::npos ? "./" + path : path;
  void* h = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    const char* e = ::dlerror();
    refuse(path, std::string("cannot be loaded: ") + (e ? e : "unknown dlopen error"));
  }
  struct Closer {  // a refused plug-in is unloaded again
    void* h;
    bool keep = false;
    ~Closer() {
      if (!keep) ::dlclose(h);
    }
  } closer{h};
  const auto* version = static_cast<const int*>(::dlsym(h, USVBENCH_PLUGIN_VERSION_SYMBOL));
  if (!version) refuse(path, "has no symbol " USVBENCH_PLUGIN_VERSION_SYMBOL " (not a usvbench plug-in?)");
  if (*version != kPluginApiVersion)
    refuse(path, "was built against plug-in API version " + std::to_string(*version) + ", this usvbench has version " +
                     std::to_string(kPluginApiVersion) + "; rebuild it against this usvbench");
  using RegisterFn = int (*)(PluginRegistrar&, int);
  void* sym = ::dlsym(h, USVBENCH_PLUGIN_REGISTER_SYMBOL);
  if (!sym) refuse(path, "has no symbol " USVBENCH_PLUGIN_REGISTER_SYMBOL);
  RegisterFn reg;
  static_assert(sizeof reg == sizeof sym, "function and object pointers differ in size");
  std::memcpy(&reg, &sym, sizeof reg);

  Collector c("plug-in " + path);
  int rc = 0;
  try {
    rc = reg(c, kPluginApiVersion);
  } catch (const std::exception& e) {
    refuse(path, std::string("its registration failed: ") + e.what());
  }
  if (rc != 0) refuse(path, "its registration function returned " + std::to_string(rc));
  if (!c.problems.empty()) refuse(path, c.problems.front() + "; nothing of it is registered");
  if (c.types.empty()) refuse(path, "registered no type");
  for (auto& commit : c.commits) commit();
  closer.keep = true;  // its factories and vtables live in it until the process ends
  plugins().push_back({path, c.types, digest});
}

const std::vector<LoadedPlugin>& loaded_plugins() { return plugins(); }

json plugin_digests() {
  json d = json::array();
  for (const auto& p : plugins()) d.push_back(p.digest);
  return d;
}

bool loaded_before(const std::string& path, std::size_t first_n) {
  const auto& p = plugins();
  for (std::size_t i = 0; i < first_n && i < p.size(); ++i) {
    std::error_code ec;
    if (p[i].path != path && !std::filesystem::equivalent(p[i].path, path, ec)) continue;
    // The same file again: its types are registered. A file rebuilt since cannot replace
    // them in this process (the old code stays mapped), so it is refused, not ignored.
    if (plugin_file_digest(path) != p[i].digest)
      refuse(path, "has changed on disk since it was loaded in this process (its types are the old file's); "
                   "start a new process to load the new file");
    return true;
  }
  return false;
}

}  // namespace usv::cli
