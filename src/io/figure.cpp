// Cairo-backed canvas: operations are recorded once and replayed for each output format.
#include "io/figure.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <stdexcept>

namespace ef::io {

namespace {

void set_colour(cairo_t* cr, Rgb c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

std::uint8_t to_byte(double v) { return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

std::string tick_label(double v) {
  char buf[32];
  if (std::fabs(v) < 1e-12) v = 0.0;
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

Rgb palette(int i) {
  // Tableau 10 colours: distinct for the first ten items.
  static constexpr std::array<std::array<int, 3>, 10> kColours{{{31, 119, 180},
                                                              {255, 127, 14},
                                                              {44, 160, 44},
                                                              {214, 39, 40},
                                                              {148, 103, 189},
                                                              {140, 86, 75},
                                                              {227, 119, 194},
                                                              {127, 127, 127},
                                                              {188, 189, 34},
                                                              {23, 190, 207}}};
  const auto& c = kColours[static_cast<std::size_t>(((i % 10) + 10) % 10)];
  return {c[0] / 255.0, c[1] / 255.0, c[2] / 255.0};
}

Rgb lighten(Rgb c, double amount) {
  const double a = std::clamp(amount, 0.0, 1.0);
  return {c.r + (1.0 - c.r) * a, c.g + (1.0 - c.g) * a, c.b + (1.0 - c.b) * a};
}

Rgb colormap(double t) {
  // Piecewise-linear through five stops of a viridis-like ramp.
  static constexpr std::array<std::array<double, 3>, 5> kStops{{{0.267, 0.005, 0.329},
                                                               {0.230, 0.322, 0.546},
                                                               {0.128, 0.567, 0.551},
                                                               {0.369, 0.789, 0.383},
                                                               {0.993, 0.906, 0.144}}};
  if (!(t >= 0.0)) t = 0.0;  // also maps NaN to the first stop
  t = std::min(t, 1.0) * 4.0;
  const int k = std::min(static_cast<int>(t), 3);
  const double f = t - k;
  const auto& a = kStops[static_cast<std::size_t>(k)];
  const auto& b = kStops[static_cast<std::size_t>(k + 1)];
  return {a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), a[2] + f * (b[2] - a[2])};
}

Canvas::Canvas(int width_px, int height_px, Rgb background)
    : width_(width_px), height_(height_px), background_(background) {
  view_ = View{0, 0, static_cast<double>(width_px), static_cast<double>(height_px), 0, 1, 0, 1};
}

std::array<double, 2> Canvas::to_pixel(double x, double y) const {
  const View& v = view_;
  const double sx = v.width / (v.x_max - v.x_min);
  const double sy = v.height / (v.y_max - v.y_min);
  return {v.left + (x - v.x_min) * sx, v.top + v.height - (y - v.y_min) * sy};
}

void Canvas::image(const std::vector<Rgb>& pixels, int cols, int rows) {
  if (cols <= 0 || rows <= 0 || pixels.size() != static_cast<std::size_t>(cols) * static_cast<std::size_t>(rows))
    throw std::invalid_argument("Canvas::image: pixel count does not match cols x rows");
  // Pre-pack as cairo ARGB32 rows, top row first (world y_max), so the replay only copies.
  auto packed = std::make_shared<std::vector<std::uint32_t>>(pixels.size());
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const Rgb& p = pixels[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)];
      const std::uint32_t argb = 0xFF000000u | (std::uint32_t{to_byte(p.r)} << 16) |
                                 (std::uint32_t{to_byte(p.g)} << 8) | std::uint32_t{to_byte(p.b)};
      (*packed)[static_cast<std::size_t>(rows - 1 - r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c)] =
          argb;
    }
  const View v = view_;
  ops_.push_back([packed, cols, rows, v](cairo_t* cr) {
    const int stride = cairo_format_stride_for_width(CAIRO_FORMAT_ARGB32, cols);
    std::vector<unsigned char> data(static_cast<std::size_t>(stride) * static_cast<std::size_t>(rows));
    for (int r = 0; r < rows; ++r)
      std::copy_n(packed->data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(cols),
                  static_cast<std::size_t>(cols),
                  reinterpret_cast<std::uint32_t*>(data.data() + static_cast<std::size_t>(r) * static_cast<std::size_t>(stride)));
    cairo_surface_t* img = cairo_image_surface_create_for_data(data.data(), CAIRO_FORMAT_ARGB32, cols, rows, stride);
    cairo_save(cr);
    cairo_rectangle(cr, v.left, v.top, v.width, v.height);
    cairo_clip(cr);
    cairo_translate(cr, v.left, v.top);
    cairo_scale(cr, v.width / cols, v.height / rows);
    cairo_set_source_surface(cr, img, 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_paint(cr);
    cairo_restore(cr);
    cairo_surface_destroy(img);
  });
}

void Canvas::heat_map(const std::vector<double>& values, int cols, int rows, double v_min, double v_max) {
  std::vector<Rgb> pixels(values.size());
  const double span = v_max > v_min ? v_max - v_min : 1.0;
  for (std::size_t i = 0; i < values.size(); ++i) pixels[i] = colormap((values[i] - v_min) / span);
  image(pixels, cols, rows);
}

void Canvas::polyline(const std::vector<std::array<double, 2>>& points, const Stroke& stroke, bool closed) {
  if (points.size() < 2) return;
  std::vector<std::array<double, 2>> px;
  px.reserve(points.size());
  for (const auto& p : points) px.push_back(to_pixel(p[0], p[1]));
  ops_.push_back([px = std::move(px), stroke, closed](cairo_t* cr) {
    cairo_save(cr);
    set_colour(cr, stroke.colour);
    cairo_set_line_width(cr, stroke.width);
    cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    if (stroke.dashed) {
      const double dashes[2] = {6.0, 4.0};
      cairo_set_dash(cr, dashes, 2, 0.0);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    }
    cairo_move_to(cr, px[0][0], px[0][1]);
    for (std::size_t i = 1; i < px.size(); ++i) cairo_line_to(cr, px[i][0], px[i][1]);
    if (closed) cairo_close_path(cr);
    cairo_stroke(cr);
    cairo_restore(cr);
  });
}

void Canvas::rectangle(double x0, double y0, double x1, double y1, Rgb fill) {
  const auto a = to_pixel(x0, y0);
  const auto b = to_pixel(x1, y1);
  ops_.push_back([a, b, fill](cairo_t* cr) {
    set_colour(cr, fill);
    cairo_rectangle(cr, std::min(a[0], b[0]), std::min(a[1], b[1]), std::fabs(b[0] - a[0]), std::fabs(b[1] - a[1]));
    cairo_fill(cr);
  });
}

void Canvas::marker(double x, double y, Marker kind, double size, Rgb fill, Rgb edge) {
  const auto p = to_pixel(x, y);
  ops_.push_back([p, kind, size, fill, edge](cairo_t* cr) {
    const double r = size / 2.0;
    cairo_save(cr);
    cairo_new_path(cr);
    switch (kind) {
      case Marker::circle:
        cairo_arc(cr, p[0], p[1], r, 0.0, 2.0 * M_PI);
        break;
      case Marker::square:
        cairo_rectangle(cr, p[0] - r, p[1] - r, size, size);
        break;
      case Marker::star:
        // Five-pointed star, inner radius 0.45 r, first point up.
        for (int k = 0; k < 10; ++k) {
          const double rad = (k % 2 == 0) ? r : 0.45 * r;
          const double a = -M_PI / 2.0 + k * M_PI / 5.0;
          if (k == 0)
            cairo_move_to(cr, p[0] + rad * std::cos(a), p[1] + rad * std::sin(a));
          else
            cairo_line_to(cr, p[0] + rad * std::cos(a), p[1] + rad * std::sin(a));
        }
        cairo_close_path(cr);
        break;
      case Marker::cross:
        cairo_move_to(cr, p[0] - r, p[1] - r);
        cairo_line_to(cr, p[0] + r, p[1] + r);
        cairo_move_to(cr, p[0] - r, p[1] + r);
        cairo_line_to(cr, p[0] + r, p[1] - r);
        set_colour(cr, fill);
        cairo_set_line_width(cr, std::max(1.5, size / 6.0));
        cairo_stroke(cr);
        cairo_restore(cr);
        return;
    }
    set_colour(cr, fill);
    cairo_fill_preserve(cr);
    set_colour(cr, edge);
    cairo_set_line_width(cr, 1.0);
    cairo_stroke(cr);
    cairo_restore(cr);
  });
}

void Canvas::text(double x, double y, const std::string& label, double size, Anchor anchor, Rgb colour) {
  const auto p = to_pixel(x, y);
  text_px(p[0], p[1], label, size, anchor, colour);
}

void Canvas::text_px(double px, double py, const std::string& label, double size, Anchor anchor, Rgb colour) {
  ops_.push_back([px, py, label, size, anchor, colour](cairo_t* cr) {
    cairo_save(cr);
    cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, size);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, label.c_str(), &ext);
    double x = px;
    if (anchor == Anchor::centre) x -= ext.x_advance / 2.0;
    if (anchor == Anchor::right) x -= ext.x_advance;
    set_colour(cr, colour);
    cairo_move_to(cr, x, py);
    cairo_show_text(cr, label.c_str());
    cairo_restore(cr);
  });
}

void Canvas::axes_box(int ticks, double label_size) {
  const View v = view_;
  ops_.push_back([v](cairo_t* cr) {
    cairo_save(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.0);
    cairo_rectangle(cr, v.left, v.top, v.width, v.height);
    cairo_stroke(cr);
    cairo_restore(cr);
  });
  if (ticks < 2) return;
  const auto saved = view_;
  const auto stroke = [this](double x0, double y0, double x1, double y1) {
    ops_.push_back([x0, y0, x1, y1](cairo_t* cr) {
      cairo_save(cr);
      cairo_set_source_rgb(cr, 0, 0, 0);
      cairo_set_line_width(cr, 1.0);
      cairo_move_to(cr, x0, y0);
      cairo_line_to(cr, x1, y1);
      cairo_stroke(cr);
      cairo_restore(cr);
    });
  };
  const double x_span = v.x_max - v.x_min, y_span = v.y_max - v.y_min;
  for (const double wx : nice_ticks(v.x_min, v.x_max, ticks)) {
    const double px = v.left + (x_span > 0.0 ? (wx - v.x_min) / x_span : 0.0) * v.width;
    stroke(px, v.top + v.height, px, v.top + v.height + 4.0);
    text_px(px, v.top + v.height + 6.0 + label_size, tick_label(wx), label_size, Anchor::centre);
  }
  for (const double wy : nice_ticks(v.y_min, v.y_max, ticks)) {
    const double py = v.top + v.height - (y_span > 0.0 ? (wy - v.y_min) / y_span : 0.0) * v.height;
    stroke(v.left, py, v.left - 4.0, py);
    text_px(v.left - 6.0, py + label_size / 3.0, tick_label(wy), label_size, Anchor::right);
  }
  view_ = saved;
}

std::vector<double> nice_ticks(double lo, double hi, int target) {
  if (!(std::isfinite(lo) && std::isfinite(hi)) || !(hi > lo)) return {lo, hi};
  target = std::max(target, 2);
  std::vector<double> best;
  const int first_decade = static_cast<int>(std::floor(std::log10((hi - lo) / target))) - 1;
  for (int decade = first_decade; decade <= first_decade + 2; ++decade)
    for (const double mantissa : {1.0, 2.0, 2.5, 5.0}) {
      const double step = mantissa * std::pow(10.0, decade);
      const double k0 = std::ceil(lo / step - 1e-9), k1 = std::floor(hi / step + 1e-9);
      if (k1 - k0 > 1000) continue;
      std::vector<double> values;
      for (double k = k0; k <= k1; k += 1.0) values.push_back(std::fabs(k) < 0.5 ? 0.0 : k * step);
      const auto miss = [target](std::size_t count) { return std::abs(static_cast<int>(count) - target) + (count < 2 ? 100 : 0); };
      if (best.empty() || miss(values.size()) < miss(best.size())) best = std::move(values);
    }
  return best;
}

void Canvas::replay(cairo_t* cr) const {
  set_colour(cr, background_);
  cairo_paint(cr);
  for (const auto& op : ops_) op(cr);
}

void Canvas::write_png(const std::filesystem::path& file) const {
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_, height_);
  cairo_t* cr = cairo_create(surface);
  replay(cr);
  cairo_destroy(cr);
  const cairo_status_t status = cairo_surface_write_to_png(surface, file.string().c_str());
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cannot write " + file.string() + ": " + cairo_status_to_string(status));
}

void Canvas::write_png_and_svg(const std::filesystem::path& stem) const {
  for (const bool png : {true, false}) {
    const std::string ext = png ? ".png" : ".svg";
    const std::filesystem::path final_path = stem.string() + ext, temp = stem.string() + ".tmp" + ext;
    if (png)
      write_png(temp);
    else
      write_svg(temp);
    std::filesystem::rename(temp, final_path);
  }
}

void Canvas::write_svg(const std::filesystem::path& file) const {
  cairo_surface_t* surface = cairo_svg_surface_create(file.string().c_str(), width_, height_);
  if (cairo_surface_status(surface) != CAIRO_STATUS_SUCCESS) {
    const std::string msg = cairo_status_to_string(cairo_surface_status(surface));
    cairo_surface_destroy(surface);
    throw std::runtime_error("cannot write " + file.string() + ": " + msg);
  }
  cairo_t* cr = cairo_create(surface);
  replay(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cannot write " + file.string() + ": " + cairo_status_to_string(status));
}

}  // namespace ef::io
