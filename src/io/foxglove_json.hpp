// Pieces of the Foxglove schemas' JSON (foxglove/schemas: Vector3, Pose, Color) and the palette the
// figures, the page and Foxglove share: used by the live Foxglove view (server/foxglove.cpp) and the MCAP
// log (commands/mcap_log.cpp).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>

#include <nlohmann/json.hpp>

namespace ef::io::foxglove {

inline nlohmann::json vec3(double x, double y, double z) { return {{"x", x}, {"y", y}, {"z", z}}; }
inline nlohmann::json identity_pose(double x, double y, double z) {
  return {{"position", vec3(x, y, z)}, {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}, {"w", 1.0}}}};
}
inline nlohmann::json colour(double r, double g, double b, double a) { return {{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }

// A qualitative palette of ten (matplotlib's tab10), one colour per vehicle index or region owner.
inline nlohmann::json palette_colour(int index, double alpha) {
  static constexpr std::array<std::array<double, 3>, 10> palette{{{0.12, 0.47, 0.71},
                                                                   {1.00, 0.50, 0.05},
                                                                   {0.17, 0.63, 0.17},
                                                                   {0.84, 0.15, 0.16},
                                                                   {0.58, 0.40, 0.74},
                                                                   {0.55, 0.34, 0.29},
                                                                   {0.89, 0.47, 0.76},
                                                                   {0.50, 0.50, 0.50},
                                                                   {0.74, 0.74, 0.13},
                                                                   {0.09, 0.75, 0.81}}};
  const auto& c = palette[static_cast<std::size_t>(std::max(index, 0)) % palette.size()];
  return colour(c[0], c[1], c[2], alpha);
}

}  // namespace ef::io::foxglove
