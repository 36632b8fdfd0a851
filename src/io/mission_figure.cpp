// The mission's figures; see mission_figure.hpp.
#include "io/mission_figure.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>

namespace ef::io {

namespace {

std::array<double, 2> xy(const Vec3& p) { return {p[0], p[1]}; }

}  // namespace

void draw_snapshot(Canvas& canvas, const Grid& grid, const MissionSnapshot& s, const View& view) {
  canvas.set_view(view);
  const int cols = grid.cells()[0];
  const int rows = grid.dims() >= 2 ? grid.cells()[1] : 1;
  std::vector<Rgb> pixels(static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows), Rgb{1, 1, 1});
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      const std::size_t c = grid.index(i, j, 0);
      Rgb colour{1, 1, 1};
      if (grid.blocked(c))
        colour = {0.25, 0.25, 0.25};
      else if (c < s.owner.size() && s.owner[c] >= 0)
        colour = lighten(palette(s.owner[c]), 0.65);
      pixels[static_cast<std::size_t>(j) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(i)] = colour;
    }
  canvas.image(pixels, cols, rows);
  for (std::size_t k = 0; k < s.uavs.size(); ++k) {
    const auto& u = s.uavs[k];
    if (u.path.empty()) continue;
    std::vector<std::array<double, 2>> line{xy(u.position)};
    for (const Vec3& p : u.path) line.push_back(xy(p));
    canvas.polyline(line, Stroke{{0, 0, 0}, 1.5, true});
  }
  for (const auto& e : s.events) {
    canvas.marker(e.position[0], e.position[1], Marker::cross, 14, e.served ? Rgb{0.1, 0.6, 0.1} : Rgb{0.85, 0.1, 0.1},
                  e.served ? Rgb{0.1, 0.6, 0.1} : Rgb{0.85, 0.1, 0.1});
    if (e.uavs > 1) canvas.text(e.position[0], e.position[1], fmt::format("  x{}", e.uavs), 10);
  }
  for (std::size_t k = 0; k < s.uavs.size(); ++k) {
    const auto& u = s.uavs[k];
    const Rgb fill = u.status == SnapshotUav::Status::failed ? Rgb{0.5, 0.5, 0.5} : palette(static_cast<int>(k));
    const Marker kind = u.status == SnapshotUav::Status::free ? Marker::circle : Marker::square;
    canvas.marker(u.position[0], u.position[1], kind, 10, fill);
    canvas.text(u.position[0], u.position[1], "  " + u.id, 9);
  }
  canvas.axes_box(5, 9);
  canvas.text_px(view.left, view.top - 6, s.caption, 12);
}

namespace {

View view_for(const Grid& grid, double left, double top, double size) {
  View v;
  v.left = left;
  v.top = top;
  const double w = grid.hi()[0] - grid.lo()[0];
  const double h = grid.dims() >= 2 ? grid.hi()[1] - grid.lo()[1] : w * 0.1;
  const double scale = size / std::max(w, h);
  v.width = w * scale;
  v.height = h * scale;
  v.x_min = grid.lo()[0];
  v.x_max = grid.hi()[0];
  v.y_min = grid.dims() >= 2 ? grid.lo()[1] : 0.0;
  v.y_max = grid.dims() >= 2 ? grid.hi()[1] : h;
  return v;
}

}  // namespace

void write_snapshot(const std::filesystem::path& stem, const Grid& grid, const MissionSnapshot& snapshot) {
  Canvas canvas(560, 580);
  draw_snapshot(canvas, grid, snapshot, view_for(grid, 50, 40, 480));
  canvas.write_png_and_svg(stem);
}

void write_snapshot_sheet(const std::filesystem::path& stem, const Grid& grid,
                          const std::vector<MissionSnapshot>& snapshots, int columns) {
  const int n = std::max<int>(1, static_cast<int>(snapshots.size()));
  columns = std::clamp(columns, 1, n);
  const int rows = (n + columns - 1) / columns;
  const double panel = 340;
  Canvas canvas(static_cast<int>(columns * (panel + 60) + 20), static_cast<int>(rows * (panel + 70) + 20));
  for (int k = 0; k < static_cast<int>(snapshots.size()); ++k) {
    MissionSnapshot s = snapshots[static_cast<std::size_t>(k)];
    s.caption = fmt::format("({}) {}", static_cast<char>('a' + k % 26), s.caption);
    draw_snapshot(canvas, grid, s, view_for(grid, 50 + (k % columns) * (panel + 60), 40 + (k / columns) * (panel + 70), panel));
  }
  canvas.write_png_and_svg(stem);
}

std::vector<double> histogram_edges(const std::vector<double>& values, int bins) {
  bins = std::max(1, bins);
  double top = 1e-9;
  for (double v : values)
    if (std::isfinite(v)) top = std::max(top, v);
  std::vector<double> edges(static_cast<std::size_t>(bins) + 1);
  for (int k = 0; k <= bins; ++k) edges[static_cast<std::size_t>(k)] = top * k / bins;
  return edges;
}

std::vector<int> histogram_counts(const std::vector<double>& values, const std::vector<double>& edges) {
  const std::size_t bins = edges.size() > 1 ? edges.size() - 1 : 0;
  std::vector<int> counts(bins, 0);
  if (bins == 0) return counts;
  for (double v : values) {
    if (!std::isfinite(v) || v < edges.front() || v > edges.back()) continue;
    auto it = std::upper_bound(edges.begin(), edges.end(), v);
    std::size_t bin = static_cast<std::size_t>(it - edges.begin());
    bin = bin == 0 ? 0 : bin - 1;
    counts[std::min(bin, bins - 1)] += 1;
  }
  return counts;
}

void write_histogram(const std::filesystem::path& stem, const std::vector<double>& values, const std::string& title,
                     const std::string& x_label, int bins) {
  const auto edges = histogram_edges(values, bins);
  const auto counts = histogram_counts(values, edges);
  const int top = std::max(1, counts.empty() ? 1 : *std::max_element(counts.begin(), counts.end()));
  Canvas canvas(640, 420);
  View v;
  v.left = 60;
  v.top = 40;
  v.width = 540;
  v.height = 320;
  v.x_min = 0;
  v.x_max = edges.back();
  v.y_min = 0;
  v.y_max = top * 1.1;
  canvas.set_view(v);
  for (std::size_t k = 0; k < counts.size(); ++k)
    if (counts[k] > 0) canvas.rectangle(edges[k], 0, edges[k + 1], counts[k], palette(0));
  if (!values.empty()) {
    const double mean = std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
    canvas.polyline({{mean, 0}, {mean, top * 1.1}}, Stroke{{0.8, 0.1, 0.1}, 2.0, true});
    canvas.text(mean, top * 1.05, fmt::format(" mean {:.2f}", mean), 11);
  }
  canvas.axes_box(5, 10);
  canvas.text_px(v.left, 25, title, 13);
  canvas.text_px(v.left + v.width / 2, v.top + v.height + 38, x_label, 11, Anchor::centre);
  canvas.text_px(10, v.top + v.height / 2, "events", 11);
  canvas.write_png_and_svg(stem);
}

}  // namespace ef::io
