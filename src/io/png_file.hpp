#pragma once
// PNG files of RgbImage rasters (the summary figure), through VTK's libpng bindings.
#include <filesystem>

#include "io/rgb_image.hpp"

namespace runout::io {

// Writes image as an 8-bit RGB PNG, its row 0 at the bottom of the picture. Atomic
// (atomic_file.hpp); throws OutputError.
void write_png_atomically(const std::filesystem::path& target, const RgbImage& image);

// Reads an 8-bit PNG (grey, grey + alpha, RGB or RGBA; alpha is dropped) into an RgbImage with
// row 0 at the bottom of the picture. Throws OutputError when the file is missing or is not
// such a PNG.
RgbImage read_png(const std::filesystem::path& file);

}  // namespace runout::io
