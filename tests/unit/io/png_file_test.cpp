// PNG files (io/png_file.hpp): a pattern written and read back pixel for pixel (8-bit PNG is
// lossless).
#include "io/png_file.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <fstream>

#include <gtest/gtest.h>

#include "io/output_error.hpp"
#include "unit/io/temporary_folder.hpp"

namespace runout::io {
namespace {

using testing::read_whole_file;
using testing::TemporaryFolder;

// 7 x 5 pixels, red rising to the right, green upwards: no symmetry hides a flip or a swap.
RgbImage pattern() {
  RgbImage image(7, 5, Rgb{255, 255, 255});
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) {
      image.set(x, y, Rgb{static_cast<std::uint8_t>(30 * x), static_cast<std::uint8_t>(50 * y), 7});
    }
  }
  return image;
}

TEST(PngFile, APatternRoundTripsExactly) {
  TemporaryFolder folder;
  const RgbImage image = pattern();
  write_png_atomically(folder / "pattern.png", image);
  EXPECT_EQ(read_whole_file(folder / "pattern.png").substr(1, 3), "PNG");  // the PNG signature
  const RgbImage read = read_png(folder / "pattern.png");
  ASSERT_EQ(read.width(), 7);
  ASSERT_EQ(read.height(), 5);
  EXPECT_EQ(read.bytes(), image.bytes());
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"pattern.png"});
}

// The same file through a reader that is not ours, VTK's (libpng underneath; vtkImageData rows run
// from the bottom of the picture up, as RgbImage's): the bytes on disk are a PNG as others read it,
// rows in the right order (a flip or a swapped channel in both our writer and our reader would pass
// the round trip above, not this).
TEST(PngFile, VtksReaderSeesThePatternWritten) {
  TemporaryFolder folder;
  const RgbImage image = pattern();
  write_png_atomically(folder / "pattern.png", image);
  vtkNew<vtkPNGReader> reader;
  reader->SetFileName((folder / "pattern.png").c_str());
  reader->Update();
  vtkImageData* read = reader->GetOutput();
  int dimensions[3] = {0, 0, 0};
  read->GetDimensions(dimensions);
  ASSERT_EQ(dimensions[0], 7);
  ASSERT_EQ(dimensions[1], 5);
  ASSERT_GE(read->GetNumberOfScalarComponents(), 3);
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 7; ++x) {
      const auto* pixel = static_cast<const unsigned char*>(read->GetScalarPointer(x, y, 0));
      EXPECT_EQ(pixel[0], 30 * x) << x << ", " << y;
      EXPECT_EQ(pixel[1], 50 * y) << x << ", " << y;
      EXPECT_EQ(pixel[2], 7) << x << ", " << y;
    }
  }
}

TEST(PngFile, ReadingSomethingElseIsAnError) {
  TemporaryFolder folder;
  EXPECT_THROW(read_png(folder / "missing.png"), OutputError);
  std::ofstream(folder / "fake.png") << "not a png";
  EXPECT_THROW(read_png(folder / "fake.png"), OutputError);
}

}  // namespace
}  // namespace runout::io
