#include "references/circle.hpp"
#include "references/figure8.hpp"
#include "references/straight.hpp"
#include "references/waypoints.hpp"

namespace usv {

namespace {
// The family's one registry: the built-in types on first use, then those registered from outside.
ReferenceRegistry& mutable_reference_registry() {
  static ReferenceRegistry reg = [] {
    ReferenceRegistry r("reference");
    r.add("straight", "x_d = x0 + a t, y_d = y0 + b t (section 4.1)",
          [](const json& j, const std::string& path, const NoContext&) {
            return std::make_unique<StraightReference>(read_params<StraightParams>(j, path));
          });
    r.add("circle", "x_d = cx + dir R sin(w t + phase), y_d = cy + R cos(w t + phase) (section 4.2)",
          [](const json& j, const std::string& path, const NoContext&) {
            return std::make_unique<CircleReference>(read_params<CircleParams>(j, path));
          });
    r.add("figure8",
          "lemniscate of Gerono: x_d = cx + A sin(th), y_d = cy + B sin(th) cos(th), th = 2 pi t / period + phase",
          [](const json& j, const std::string& path, const NoContext&) {
            return std::make_unique<Figure8Reference>(read_params<Figure8Params>(j, path));
          });
    r.add("waypoints",
          "C3 septic spline through [[x, y], ...] at a cruise speed (or one per leg), from and to rest or cruise",
          [](const json& j, const std::string& path, const NoContext&) {
            return std::make_unique<WaypointsReference>(read_waypoints_params(j, path));
          });
    return r;
  }();
  return reg;
}
}  // namespace

const ReferenceRegistry& reference_registry() { return mutable_reference_registry(); }

void register_reference(const std::string& name, const std::string& description, ReferenceRegistry::Factory factory,
                 const std::string& origin) {
  mutable_reference_registry().add_external(name, description, std::move(factory), origin);
}

}  // namespace usv
