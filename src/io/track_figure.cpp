// Figures of a track run, drawn on the shared canvas (io/figure.hpp).
#include "io/track_figure.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "io/figure.hpp"

namespace ef::io {

void write_track_figures(const TrackFigureData& result, const std::filesystem::path& dir) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  auto extend = [&](const Vec3& p) {
    x0 = std::min(x0, p.x()); x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y()); y1 = std::max(y1, p.y());
  };
  for (const auto& v : result.vehicles) for (const auto& p : v.reference) extend(p);
  for (const auto& row : result.positions) for (const auto& p : row) extend(p);
  const double pad = 0.1 * std::max(x1 - x0, y1 - y0) + 1e-3;
  {
    Canvas canvas(800, 640);
    canvas.set_view({60, 40, 700, 560, x0 - pad, x1 + pad, y0 - pad, y1 + pad});
    for (std::size_t i = 0; i < result.vehicles.size(); ++i) {
      const auto& v = result.vehicles[i];
      std::vector<std::array<double, 2>> ref, flown;
      for (const auto& p : v.reference) ref.push_back({p.x(), p.y()});
      for (const auto& row : result.positions) flown.push_back({row[i].x(), row[i].y()});
      canvas.polyline(ref, {lighten(palette(static_cast<int>(i)), 0.5), 1.0, true}, v.closed);
      canvas.polyline(flown, {palette(static_cast<int>(i)), 1.5, false});
      if (!flown.empty()) canvas.marker(flown.front()[0], flown.front()[1], Marker::star, 12, palette(static_cast<int>(i)));
    }
    canvas.axes_box();
    canvas.text_px(60, 25, "reference (dashed) and flown path, x-y (m)", 14);
    canvas.write_png_and_svg(dir / "track_paths");
  }
  {
    double e_max = 0.01;
    for (const auto& v : result.vehicles) e_max = std::max(e_max, v.max_cross_track);
    const double t_end = result.times.empty() ? 1.0 : std::max(result.times.back(), 1e-3);
    Canvas canvas(800, 400);
    canvas.set_view({60, 40, 700, 320, 0.0, t_end, 0.0, 1.1 * e_max});
    for (std::size_t i = 0; i < result.vehicles.size(); ++i) {
      std::vector<std::array<double, 2>> line;
      for (std::size_t k = 0; k < result.times.size(); ++k) line.push_back({result.times[k], result.vehicles[i].cross_track[k]});
      canvas.polyline(line, {palette(static_cast<int>(i)), 1.5, false});
      canvas.text_px(620, 60 + 16.0 * static_cast<double>(i),
                     fmt::format("{}: max {:.3f} m", result.vehicles[i].id, result.vehicles[i].max_cross_track), 12,
                     Anchor::left, palette(static_cast<int>(i)));
    }
    canvas.axes_box();
    canvas.text_px(60, 25, "cross-track error (m) over time (s)", 14);
    canvas.write_png_and_svg(dir / "track_cross_track");
  }
}

}  // namespace ef::io
