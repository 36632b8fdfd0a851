// Figure of planned grid paths, drawn on the shared canvas (io/figure.hpp).
#include "io/plan_figure.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "io/figure.hpp"

namespace ef::io {

void write_plan_figure(const std::filesystem::path& dir, const Grid& grid, const std::vector<PlannedPathFigure>& paths,
                       const std::string& title) {
  if (grid.dims() != 2) throw std::invalid_argument("write_plan_figure: 2-D grids only");
  const int nx = grid.cells()[0], ny = grid.cells()[1];
  const double x0 = grid.lo()[0], x1 = grid.hi()[0], y0 = grid.lo()[1], y1 = grid.hi()[1];
  const double plot = 560.0;
  const double aspect = (y1 - y0) / (x1 - x0);
  const double w = aspect <= 1.0 ? plot : plot / aspect, h = aspect <= 1.0 ? plot * aspect : plot;
  Canvas canvas(static_cast<int>(w) + 260, static_cast<int>(h) + 90);
  canvas.set_view({60, 45, w, h, x0, x1, y0, y1});
  // Free cells white, blocked cells grey, one block per cell.
  std::vector<Rgb> cells(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny), Rgb{1, 1, 1});
  for (int y = 0; y < ny; ++y)
    for (int x = 0; x < nx; ++x)
      if (grid.blocked(grid.index(x, y, 0))) cells[static_cast<std::size_t>(y) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(x)] = {0.45, 0.45, 0.5};
  canvas.image(cells, nx, ny);
  for (std::size_t i = 0; i < paths.size(); ++i) {
    const auto& p = paths[i];
    const Rgb colour = palette(static_cast<int>(i));
    if (p.points.empty()) continue;
    canvas.polyline(p.points, {colour, 2.0, false});
    canvas.marker(p.points.front()[0], p.points.front()[1], Marker::star, 14, colour);
    canvas.marker(p.points.back()[0], p.points.back()[1], Marker::circle, 10, colour);
  }
  canvas.axes_box(5, 10.0);
  canvas.text_px(60, 28, title, 14);
  for (std::size_t i = 0; i < paths.size(); ++i)
    canvas.text_px(w + 80, 60 + 18.0 * static_cast<double>(i),
                   paths[i].points.empty() ? fmt::format("{}: no path", paths[i].id)
                                           : fmt::format("{}: length {:.4g}", paths[i].id, paths[i].length),
                   12, Anchor::left, palette(static_cast<int>(i)));
  canvas.write_png_and_svg(dir / "plan");
}

}  // namespace ef::io
