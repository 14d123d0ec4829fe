// Constants and the JSON form of a number shared by the analysis sources: NaN
// marks a value left out, +-inf "never" / "diverged", and JSON has no spelling
// for either, so a non-finite number is written as null.
#pragma once

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

namespace usv {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace usv
