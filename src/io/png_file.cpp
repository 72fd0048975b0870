#include "io/png_file.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPointData.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>

#include "io/atomic_file.hpp"
#include "io/output_error.hpp"
#include "io/vtk_error_capture.hpp"

namespace runout::io {

void write_png_atomically(const std::filesystem::path& target, const RgbImage& image) {
  vtkNew<vtkUnsignedCharArray> pixels;
  pixels->SetNumberOfComponents(3);
  pixels->SetNumberOfTuples(static_cast<vtkIdType>(image.width()) * image.height());
  std::copy(image.bytes().begin(), image.bytes().end(), pixels->GetPointer(0));
  vtkNew<vtkImageData> data;
  data->SetDimensions(image.width(), image.height(), 1);
  data->GetPointData()->SetScalars(pixels);

  write_file_atomically(target, [&](const std::filesystem::path& temporary) {
    vtkNew<vtkPNGWriter> writer;
    const detail::VtkErrorCapture errors(*writer);
    writer->SetFileName(temporary.c_str());
    writer->SetInputData(data);
    writer->Write();
    if (writer->GetErrorCode() != 0 || errors.has_error()) {
      throw OutputError(target, "VTK could not write the PNG: " + errors.messages());
    }
  });
}

RgbImage read_png(const std::filesystem::path& file) {
  std::error_code status;
  if (!std::filesystem::is_regular_file(file, status)) {
    throw OutputError(file, "no such file");
  }
  vtkNew<vtkPNGReader> reader;
  const detail::VtkErrorCapture errors(*reader);
  if (reader->CanReadFile(file.c_str()) == 0) {
    throw OutputError(file, "not a PNG file");
  }
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkImageData* data = reader->GetOutput();
  if (errors.has_error() || data == nullptr || data->GetPointData()->GetScalars() == nullptr) {
    throw OutputError(file, "cannot read the PNG: " + errors.messages());
  }
  if (data->GetScalarType() != VTK_UNSIGNED_CHAR) {
    throw OutputError(file, "not an 8-bit PNG");
  }
  int dimensions[3];
  data->GetDimensions(dimensions);
  const int n_components = data->GetNumberOfScalarComponents();
  const auto* in = static_cast<const unsigned char*>(data->GetScalarPointer());
  RgbImage image(dimensions[0], dimensions[1], Rgb{});
  for (int y = 0; y < dimensions[1]; ++y) {
    for (int x = 0; x < dimensions[0]; ++x) {
      const unsigned char* pixel = in + (static_cast<std::size_t>(y) * dimensions[0] + x) * n_components;
      // Grey (and grey + alpha) images have the grey value first; colour ones have RGB first.
      image.set(x, y, n_components >= 3 ? Rgb{pixel[0], pixel[1], pixel[2]} : Rgb{pixel[0], pixel[0], pixel[0]});
    }
  }
  return image;
}

}  // namespace runout::io
