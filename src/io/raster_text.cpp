#include "io/raster_text.hpp"

#include <vtkFreeTypeTools.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkStdString.h>
#include <vtkTextProperty.h>
#include <vtkUnicodeString.h>
#include <vtkVersionMacros.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "io/vtk_error_capture.hpp"

namespace runout::io {
namespace {

constexpr int pixels_per_inch = 72;  // so that a font size in points is a size in pixels

// DejaVu Sans (Debian's fonts-dejavu-core, matplotlib's default font) covers Greek and the
// mathematical signs the key numbers use (phi, Delta, degree); the Arial compiled into VTK lacks
// lower-case Greek. The compiled font is the fallback where DejaVu is not installed.
const std::filesystem::path dejavu_folder = "/usr/share/fonts/truetype/dejavu";

void choose_font(vtkTextProperty& property, bool bold) {
  const std::filesystem::path file = dejavu_folder / (bold ? "DejaVuSans-Bold.ttf" : "DejaVuSans.ttf");
  std::error_code status;
  if (std::filesystem::is_regular_file(file, status)) {
    property.SetFontFamily(VTK_FONT_FILE);
    property.SetFontFile(file.c_str());
  } else {
    property.SetFontFamilyToArial();
    property.SetBold(bold);
  }
}

// Replaces every byte that does not belong to a well-formed UTF-8 sequence by '?', because VTK
// prints a warning and renders nothing for a string that is not UTF-8.
std::string valid_utf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    const auto lead = static_cast<unsigned char>(text[i]);
    const int length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 0;
    bool well_formed = length > 0 && i + length <= text.size();
    for (int k = 1; well_formed && k < length; ++k) {
      well_formed = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    }
    if (well_formed) {
      out.append(text.substr(i, length));
      i += length;
    } else {
      out += '?';
      ++i;
    }
  }
  return out;
}

// The two FreeType calls, on text made valid UTF-8.
#if VTK_VERSION_NUMBER < VTK_VERSION_CHECK(9, 2, 0)
// VTK 9.1's vtkStdString overloads of RenderString and GetBoundingBox stop at the first
// non-ASCII character (seen with Debian 12's VTK 9.1: "a\u00f6b" renders as "a"); its deprecated
// vtkUnicodeString overloads decode UTF-8 correctly, so they are used before VTK 9.2.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wdeprecated-declarations"
bool render_string(vtkFreeTypeTools& freetype, vtkTextProperty& property, std::string_view text, vtkImageData& out) {
  return freetype.RenderString(&property, vtkUnicodeString::from_utf8(valid_utf8(text)), pixels_per_inch, &out);
}
bool bounding_box(vtkFreeTypeTools& freetype, vtkTextProperty& property, std::string_view text, int box[4]) {
  return freetype.GetBoundingBox(&property, vtkUnicodeString::from_utf8(valid_utf8(text)), pixels_per_inch, box);
}
#pragma GCC diagnostic pop
#else
bool render_string(vtkFreeTypeTools& freetype, vtkTextProperty& property, std::string_view text, vtkImageData& out) {
  return freetype.RenderString(&property, vtkStdString(valid_utf8(text)), pixels_per_inch, &out);
}
bool bounding_box(vtkFreeTypeTools& freetype, vtkTextProperty& property, std::string_view text, int box[4]) {
  return freetype.GetBoundingBox(&property, vtkStdString(valid_utf8(text)), pixels_per_inch, box);
}
#endif

void configure(vtkTextProperty& property, const TextStyle& style, bool rotated) {
  choose_font(property, style.bold);
  property.SetFontSize(style.size_px);
  property.SetColor(style.colour.r / 255.0, style.colour.g / 255.0, style.colour.b / 255.0);
  property.SetOpacity(1.0);
  property.SetBackgroundOpacity(0.0);
  property.SetOrientation(rotated ? style.rotation_deg : 0.0);
  switch (style.horizontal) {
    case HorizontalAnchor::left: property.SetJustificationToLeft(); break;
    case HorizontalAnchor::centre: property.SetJustificationToCentered(); break;
    case HorizontalAnchor::right: property.SetJustificationToRight(); break;
  }
  switch (style.vertical) {
    case VerticalAnchor::bottom: property.SetVerticalJustificationToBottom(); break;
    case VerticalAnchor::centre: property.SetVerticalJustificationToCentered(); break;
    case VerticalAnchor::top: property.SetVerticalJustificationToTop(); break;
  }
}

}  // namespace

void draw_text(Canvas& canvas, std::string_view text, double x, double y, const TextStyle& style) {
  if (text.empty()) {
    return;
  }
  vtkNew<vtkTextProperty> property;
  configure(*property, style, true);
  vtkNew<vtkImageData> glyphs;
  vtkFreeTypeTools& freetype = *vtkFreeTypeTools::GetInstance();
  const detail::VtkErrorCapture errors(freetype);
  if (!render_string(freetype, *property, text, *glyphs) || errors.has_error()) {
    throw std::runtime_error("FreeType could not render the text '" + std::string(text) + "': " + errors.messages());
  }
  // The image's extent is placed so that index (0, 0) is the anchor; its alpha channel is the
  // glyph coverage (colour channels hold the text colour), RGBA bytes.
  int extent[6];
  glyphs->GetExtent(extent);
  if (glyphs->GetNumberOfScalarComponents() != 4 || glyphs->GetScalarType() != VTK_UNSIGNED_CHAR) {
    throw std::runtime_error("FreeType returned an unexpected image for '" + std::string(text) + "'");
  }
  const int anchor_x = static_cast<int>(std::lround(x));
  const int anchor_y = static_cast<int>(std::lround(y));
  for (int j = extent[2]; j <= extent[3]; ++j) {
    for (int i = extent[0]; i <= extent[1]; ++i) {
      const auto* rgba = static_cast<const unsigned char*>(glyphs->GetScalarPointer(i, j, 0));
      if (rgba[3] != 0) {
        canvas.blend(anchor_x + i, anchor_y + j, style.colour, rgba[3] / 255.0);
      }
    }
  }
}

TextSize measure_text(std::string_view text, const TextStyle& style) {
  if (text.empty()) {
    return {};
  }
  vtkNew<vtkTextProperty> property;
  configure(*property, style, false);
  int box[4] = {0, 0, 0, 0};  // xmin, xmax, ymin, ymax
  vtkFreeTypeTools& freetype = *vtkFreeTypeTools::GetInstance();
  const detail::VtkErrorCapture errors(freetype);
  if (!bounding_box(freetype, *property, text, box) || errors.has_error()) {
    throw std::runtime_error("FreeType could not measure the text '" + std::string(text) + "': " + errors.messages());
  }
  return {box[1] - box[0] + 1, box[3] - box[2] + 1};
}

}  // namespace runout::io
