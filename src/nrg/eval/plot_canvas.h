// A small 2-D drawing surface for the study plots, with two back ends: SVG text and an RGB
// raster written as PNG. Internal to the eval module.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace nrg::detail {

using Rgb = std::array<std::uint8_t, 3>;

/// Drawing commands in pixel coordinates (y down).
class Canvas {
 public:
  virtual ~Canvas() = default;
  virtual void line(double x0, double y0, double x1, double y1, const Rgb& colour, double width) = 0;
  /// Text of lower-case letters, digits and . - ( ) / at (x, y) = its baseline's start, centre or
  /// end (anchor −1, 0, 1), `size` pixels high.
  virtual void text(double x, double y, const std::string& s, const Rgb& colour, double size, int anchor) = 0;
};

/// Builds an SVG document.
class SvgCanvas : public Canvas {
 public:
  SvgCanvas(int width, int height);
  void line(double x0, double y0, double x1, double y1, const Rgb& colour, double width) override;
  void text(double x, double y, const std::string& s, const Rgb& colour, double size, int anchor) override;
  [[nodiscard]] std::string str() const;

 private:
  int width_, height_;
  std::string body_;
};

/// Draws into an RGB raster (white background) with a built-in 5×7 font; encodes it as PNG.
class RasterCanvas : public Canvas {
 public:
  RasterCanvas(int width, int height);
  void line(double x0, double y0, double x1, double y1, const Rgb& colour, double width) override;
  void text(double x, double y, const std::string& s, const Rgb& colour, double size, int anchor) override;
  /// The PNG file's bytes (8-bit RGB, zlib stored blocks).
  [[nodiscard]] std::string png() const;

 private:
  void dot(int x, int y, const Rgb& colour);
  int width_, height_;
  std::vector<std::uint8_t> pixels_;
};

}  // namespace nrg::detail
