// Fig. 3 drawing on the shared canvas.
#include "io/coverage_figure.hpp"

#include <algorithm>
#include <stdexcept>

#include "io/figure.hpp"

namespace ef::io {

void write_coverage_figure(const std::filesystem::path& dir, const std::string& stem, const Grid& grid,
                           const CoverageFigureData& data) {
  const int levels = static_cast<int>(data.owner.size());
  if (levels < 1) throw std::invalid_argument("write_coverage_figure: no regions");
  const int cols = grid.cells()[0];
  const int rows = grid.dims() >= 2 ? grid.cells()[1] : 1;
  const int layer = grid.dims() == 3 ? grid.cells()[2] / 2 : 0;
  const double x0 = grid.lo()[0], x1 = grid.hi()[0];
  const double y0 = grid.dims() >= 2 ? grid.lo()[1] : 0.0;
  const double y1 = grid.dims() >= 2 ? grid.hi()[1] : (x1 - x0) * 0.1;
  const double panel = 360.0;
  const double aspect = std::clamp((y1 - y0) / (x1 - x0), 0.05, 4.0);
  const double margin = 50.0, gap = 60.0, top = 60.0;
  const int width = static_cast<int>(2 * margin + levels * panel + (levels - 1) * gap);
  const int height = static_cast<int>(top + panel * aspect + 50.0);
  Canvas canvas(width, height);
  if (!data.title.empty()) canvas.text_px(margin, 24.0, data.title, 14.0);
  for (int m = 0; m < levels; ++m) {
    const double left = margin + m * (panel + gap);
    canvas.set_view({left, top, panel, panel * aspect, x0, x1, y0, y1});
    std::vector<Rgb> pixels(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows));
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        const int who = data.owner[static_cast<std::size_t>(m)][grid.index(c, r, layer)];
        pixels[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)] =
            who < 0 ? Rgb{0.35, 0.35, 0.35} : lighten(palette(who), 0.45);
      }
    canvas.image(pixels, cols, rows);
    for (std::size_t i = 0; i < data.paths.size(); ++i) {
      const auto& path = data.paths[i];
      if (path.empty()) continue;
      canvas.polyline(path, Stroke{{0, 0, 0}, 1.5, true});
      canvas.marker(path.front()[0], path.front()[1], Marker::star, 14.0, palette(static_cast<int>(i)));
      canvas.marker(path.back()[0], path.back()[1], Marker::circle, 11.0, palette(static_cast<int>(i)));
    }
    canvas.axes_box(5, 10.0);
    canvas.text_px(left + panel / 2.0, top - 8.0, "Z^" + std::to_string(m + 1), 13.0, Anchor::centre);
  }
  std::filesystem::create_directories(dir);
  canvas.write_png_and_svg(dir / stem);
}

}  // namespace ef::io
