// A small RGB raster used by every picture the tool writes (param.png,
// samples.png, spectrum.png, legends): anti-aliased lines, filled triangles,
// colour maps, a 5x7 bitmap font, and PNG output through stb_image_write.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace meshwave::plot {

struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
};

inline constexpr Color kWhite{255, 255, 255};
inline constexpr Color kBlack{0, 0, 0};
inline constexpr Color kGray{160, 160, 160};
inline constexpr Color kRed{220, 40, 40};
inline constexpr Color kBlue{40, 90, 220};

class Image {
 public:
  Image(int width, int height, Color background = kWhite);

  int width() const { return width_; }
  int height() const { return height_; }
  Color at(int x, int y) const;
  void set(int x, int y, Color color);
  // Blends `color` over the pixel with coverage `alpha` in [0, 1].
  void blend(int x, int y, Color color, double alpha);

  // Anti-aliased line in pixel coordinates (x right, y down).
  void line(double x0, double y0, double x1, double y1, Color color, double alpha = 1.0);
  // Filled triangle in pixel coordinates (no anti-aliasing; top-left rule).
  void fill_triangle(double x0, double y0, double x1, double y1, double x2, double y2, Color color);
  // Text in a 5x7 pixel font scaled by `scale`, top-left at (x, y).
  void text(int x, int y, const std::string& text, Color color, int scale = 1);

  // Writes the image as PNG, atomically (temporary file + rename). Throws IoError.
  void write_png(const std::filesystem::path& path) const;
  const std::vector<std::uint8_t>& pixels() const { return pixels_; }

 private:
  int width_, height_;
  std::vector<std::uint8_t> pixels_;  // RGB, row-major, top row first
};

// Maps t in [0, 1] to a perceptual colour map (viridis-like).
Color colormap(double t);

// Maps [0,1]^2 uv (v up) to pixel coordinates of a square plot with margin.
struct UvFrame {
  int size = 1024;   // width and height of the plot in pixels
  int margin = 16;   // blank border in pixels
  double px(double u) const { return margin + u * (size - 2 * margin); }
  double py(double v) const { return margin + (1.0 - v) * (size - 2 * margin); }
};

}  // namespace meshwave::plot
