// The canvas against its own definition: world->pixel mapping, and the pixels cairo writes to PNG.
#include <cairo.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/figure.hpp"

namespace {

std::filesystem::path temp_dir() {
  auto dir = std::filesystem::temp_directory_path() / ("ef_figure_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
  std::filesystem::create_directories(dir);
  return dir;
}

// Reads a PNG back and returns the RGB at pixel (x, y).
ef::io::Rgb pixel_at(cairo_surface_t* s, int x, int y) {
  cairo_surface_flush(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  std::uint32_t v;
  std::memcpy(&v, data + y * stride + 4 * x, 4);
  return {((v >> 16) & 0xFF) / 255.0, ((v >> 8) & 0xFF) / 255.0, (v & 0xFF) / 255.0};
}

}  // namespace

TEST(Canvas, ToPixelMapsCornersWithYUp) {
  ef::io::Canvas c(200, 100);
  c.set_view({10, 20, 100, 50, -1.0, 1.0, 0.0, 5.0});
  auto p = c.to_pixel(-1.0, 0.0);
  EXPECT_DOUBLE_EQ(p[0], 10.0);
  EXPECT_DOUBLE_EQ(p[1], 70.0);
  p = c.to_pixel(1.0, 5.0);
  EXPECT_DOUBLE_EQ(p[0], 110.0);
  EXPECT_DOUBLE_EQ(p[1], 20.0);
  p = c.to_pixel(0.0, 2.5);
  EXPECT_DOUBLE_EQ(p[0], 60.0);
  EXPECT_DOUBLE_EQ(p[1], 45.0);
}

TEST(Canvas, ImageRowZeroIsAtTheBottomAndPngMatches) {
  const auto dir = temp_dir();
  ef::io::Canvas c(40, 40, {1, 1, 1});
  c.set_view({0, 0, 40, 40, 0, 2, 0, 2});
  // 2 x 2 raster: row 0 (bottom) red, green; row 1 (top) blue, black.
  c.image({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, 0}}, 2, 2);
  c.rectangle(1.5, 1.5, 2.0, 2.0, {1, 1, 0});  // world top-right quarter of the top-right block
  const auto png = dir / "img.png";
  c.write_png(png);
  c.write_svg(dir / "img.svg");
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.string().c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  EXPECT_EQ(cairo_image_surface_get_width(s), 40);
  auto bl = pixel_at(s, 5, 35);   // bottom-left -> red
  auto br = pixel_at(s, 35, 35);  // bottom-right -> green
  auto tl = pixel_at(s, 5, 5);    // top-left -> blue
  auto tr = pixel_at(s, 25, 15);  // top-right block, outside the yellow square -> black
  auto yl = pixel_at(s, 35, 5);   // yellow square
  EXPECT_NEAR(bl.r, 1.0, 1e-9);
  EXPECT_NEAR(bl.g, 0.0, 1e-9);
  EXPECT_NEAR(br.g, 1.0, 1e-9);
  EXPECT_NEAR(br.r, 0.0, 1e-9);
  EXPECT_NEAR(tl.b, 1.0, 1e-9);
  EXPECT_NEAR(tr.r + tr.g + tr.b, 0.0, 1e-9);
  EXPECT_NEAR(yl.r, 1.0, 1e-9);
  EXPECT_NEAR(yl.g, 1.0, 1e-9);
  EXPECT_NEAR(yl.b, 0.0, 1e-9);
  cairo_surface_destroy(s);
  std::ifstream svg(dir / "img.svg");
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_NE(text.str().find("<svg"), std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST(Canvas, MarkersAndDashedLinesDrawWhereTold) {
  const auto dir = temp_dir();
  ef::io::Canvas c(100, 100, {1, 1, 1});
  c.set_view({0, 0, 100, 100, 0, 10, 0, 10});
  c.marker(2.0, 8.0, ef::io::Marker::circle, 10.0, {1, 0, 0});
  c.marker(8.0, 2.0, ef::io::Marker::star, 14.0, {0, 0, 1});
  c.polyline({{{0.0, 5.0}, {10.0, 5.0}}}, {{0, 0, 0}, 3.0, true});
  const auto png = dir / "m.png";
  c.write_png(png);
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.string().c_str());
  ASSERT_EQ(cairo_surface_status(s), CAIRO_STATUS_SUCCESS);
  auto circle = pixel_at(s, 20, 20);
  EXPECT_GT(circle.r, 0.9);
  EXPECT_LT(circle.g, 0.1);
  auto star = pixel_at(s, 80, 80);
  EXPECT_GT(star.b, 0.9);
  EXPECT_LT(star.r, 0.1);
  auto away = pixel_at(s, 50, 20);
  EXPECT_GT(away.r + away.g + away.b, 2.9);
  // The dashed line at pixel row 50: some pixels dark (dash), some light (gap).
  int dark = 0, light = 0;
  for (int x = 2; x < 98; ++x) {
    auto p = pixel_at(s, x, 50);
    (p.r < 0.3 ? dark : light) += 1;
  }
  EXPECT_GT(dark, 30);
  EXPECT_GT(light, 15);
  cairo_surface_destroy(s);
  std::filesystem::remove_all(dir);
}

TEST(Canvas, ColormapIsClampedAndNaNSafe) {
  auto lo = ef::io::colormap(-3.0), nan = ef::io::colormap(std::nan("")), hi = ef::io::colormap(7.0);
  auto zero = ef::io::colormap(0.0), one = ef::io::colormap(1.0);
  EXPECT_DOUBLE_EQ(lo.r, zero.r);
  EXPECT_DOUBLE_EQ(nan.g, zero.g);
  EXPECT_DOUBLE_EQ(hi.b, one.b);
}

// Ticks at round values: inside the range, evenly spaced by 1, 2, 2.5 or 5 times a power of ten, every
// value a whole multiple of the step, and about as many as asked.
TEST(NiceTicks, RoundEvenlySpacedInsideTheRange) {
  struct Case {
    double lo, hi;
    int target;
  };
  for (const Case c : {Case{0, 3.30908, 5}, Case{-1.7, 2.2, 5}, Case{0, 1, 5}, Case{0.0012, 0.0047, 4}, Case{-250, 1e4, 6},
                       Case{3.9, 4.1, 5}, Case{0, 14.4, 5}, Case{-0.3, 0.3, 3}}) {
    const auto t = ef::io::nice_ticks(c.lo, c.hi, c.target);
    ASSERT_GE(t.size(), 2u) << c.lo << " " << c.hi;
    EXPECT_LE(std::abs(static_cast<int>(t.size()) - c.target), 2) << c.lo << " " << c.hi;
    const double step = t[1] - t[0];
    const double decade = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    const double mantissa = step / decade;
    EXPECT_TRUE(std::fabs(mantissa - 1) < 1e-9 || std::fabs(mantissa - 2) < 1e-9 || std::fabs(mantissa - 2.5) < 1e-9 ||
                std::fabs(mantissa - 5) < 1e-9)
        << "step " << step;
    for (std::size_t k = 0; k < t.size(); ++k) {
      EXPECT_GE(t[k], c.lo - 1e-9 * step);
      EXPECT_LE(t[k], c.hi + 1e-9 * step);
      EXPECT_NEAR(t[k] / step, std::round(t[k] / step), 1e-9);
      if (k > 0) {
        EXPECT_NEAR(t[k] - t[k - 1], step, 1e-9 * step);
      }
    }
  }
  // The range [0, 3.30908] of a flown path gets 0, 1, 2, 3, not raw fractions of the extremes.
  EXPECT_EQ(ef::io::nice_ticks(0, 3.30908, 5), (std::vector<double>{0, 1, 2, 3}));
  // Degenerate ranges: the ends.
  EXPECT_EQ(ef::io::nice_ticks(2, 2, 5).size(), 2u);
  EXPECT_EQ(ef::io::nice_ticks(0, std::nan(""), 5).size(), 2u);
}
