// A small drawing canvas for the product's figures: world->pixel views, raster images, polylines,
// markers and labels, written as PNG and SVG from the same recorded drawing (cairo).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

struct _cairo;

namespace ef::io {

struct Rgb {
  double r = 0.0, g = 0.0, b = 0.0;  // each in [0, 1]
};

// A qualitative colour for item `i` (UAV i, path i); cycles after 10.
Rgb palette(int i);
// `c` mixed with white: amount 0 keeps c, 1 gives white (light backgrounds for regions).
Rgb lighten(Rgb c, double amount);
// A perceptually ordered colour map value for t in [0, 1] (dark blue -> yellow); t is clamped.
Rgb colormap(double t);

// Maps the world rectangle [x_min, x_max] x [y_min, y_max] onto a pixel rectangle whose top-left
// corner is (left, top); world y grows upwards, pixel y downwards.
struct View {
  double left = 0.0, top = 0.0, width = 100.0, height = 100.0;  // pixels
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;    // world
};

struct Stroke {
  Rgb colour{0, 0, 0};
  double width = 1.5;   // pixels
  bool dashed = false;  // 6 px on, 4 px off
};

enum class Marker { circle, star, cross, square };

enum class Anchor { left, centre, right };

// Records drawing operations; write_png/write_svg replay them onto a fresh cairo surface, so both
// files show the same picture. Coordinates are world coordinates of the current view unless a
// function says pixels.
class Canvas {
 public:
  Canvas(int width_px, int height_px, Rgb background = {1, 1, 1});

  int width() const { return width_; }
  int height() const { return height_; }

  // Sets the view used by the following calls (each call captures the view at call time).
  void set_view(const View& view) { view_ = view; }
  const View& view() const { return view_; }
  // World -> pixel under the current view.
  std::array<double, 2> to_pixel(double x, double y) const;

  // A raster filling the view's world rectangle: `cols` x `rows` colours, row 0 at y_min, x fastest.
  // Drawn without smoothing, one block per value.
  void image(const std::vector<Rgb>& pixels, int cols, int rows);
  // A heat map of `values` (same layout as image) through colormap(), scaled from v_min to v_max.
  void heat_map(const std::vector<double>& values, int cols, int rows, double v_min, double v_max);
  void polyline(const std::vector<std::array<double, 2>>& points, const Stroke& stroke, bool closed = false);
  // A filled world-space rectangle.
  void rectangle(double x0, double y0, double x1, double y1, Rgb fill);
  // A marker of `size` pixels (diameter) at a world point, filled with `fill`, outlined in `edge`.
  void marker(double x, double y, Marker kind, double size, Rgb fill, Rgb edge = {0, 0, 0});
  // Text at a world point (or, with text_px, at a pixel point), `size` in pixels.
  void text(double x, double y, const std::string& label, double size = 12.0, Anchor anchor = Anchor::left,
            Rgb colour = {0, 0, 0});
  void text_px(double px, double py, const std::string& label, double size = 12.0, Anchor anchor = Anchor::left,
               Rgb colour = {0, 0, 0});
  // The frame of the current view with about `ticks` numbered ticks on each axis, at round values
  // (nice_ticks).
  void axes_box(int ticks = 5, double label_size = 10.0);

  // Write the recorded drawing. Throw std::runtime_error when the file cannot be written.
  void write_png(const std::filesystem::path& file) const;
  void write_svg(const std::filesystem::path& file) const;
  // STEM.png and STEM.svg, each written to a temporary file beside it and renamed into place, so that
  // a reader never sees half a figure.
  void write_png_and_svg(const std::filesystem::path& stem) const;

 private:
  using Op = std::function<void(_cairo*)>;
  void replay(_cairo* cr) const;
  int width_, height_;
  Rgb background_;
  View view_;
  std::vector<Op> ops_;
};

// Tick values for an axis over [lo, hi]: the multiples of a step of 1, 2, 2.5 or 5 times a power of ten
// that lie in [lo, hi], the step chosen so that their count is closest to `target` (at least 2 where the
// range allows; lo and hi themselves when it is empty or not finite).
std::vector<double> nice_ticks(double lo, double hi, int target);

}  // namespace ef::io
