#pragma once
// An 8-bit RGB raster, rows stored bottom to top (row 0 is the bottom of the picture, as in
// VTK's image data and in a plot's axes), three bytes a pixel.
#include <cstdint>
#include <vector>

namespace runout::io {

struct Rgb {
  std::uint8_t r = 0;
  std::uint8_t g = 0;
  std::uint8_t b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

class RgbImage {
 public:
  RgbImage() = default;
  RgbImage(int width, int height, Rgb background);

  int width() const { return width_; }
  int height() const { return height_; }
  // Pixel in column x (from the left) and row y (from the bottom); no bounds check.
  Rgb at(int x, int y) const;
  void set(int x, int y, Rgb colour);
  // width * height * 3 bytes, row by row from the bottom.
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace runout::io
