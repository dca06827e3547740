#pragma once
// Unit conversions shared by the editors (one definition for the unity build's batches).
#include <numbers>

namespace mavrisk::widgets {
inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;
}  // namespace mavrisk::widgets
