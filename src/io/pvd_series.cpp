#include "io/pvd_series.hpp"

#include <vtkNew.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>

#include <charconv>
#include <cmath>
#include <system_error>

#include "io/atomic_file.hpp"
#include "io/output_error.hpp"
#include "io/vtk_error_capture.hpp"

namespace runout::io {
namespace {

// Shortest text that reads back to the same double, so a series read back keeps its times.
std::string exact_text(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string escape_attribute(const std::string& text) {
  std::string escaped;
  for (const char c : text) {
    switch (c) {
      case '&': escaped += "&amp;"; break;
      case '<': escaped += "&lt;"; break;
      case '>': escaped += "&gt;"; break;
      case '"': escaped += "&quot;"; break;
      default: escaped += c;
    }
  }
  return escaped;
}

double parse_double(const char* text, const std::filesystem::path& file, const std::string& what) {
  double value = 0.0;
  const std::string_view view = text == nullptr ? std::string_view{} : std::string_view{text};
  const auto result = std::from_chars(view.data(), view.data() + view.size(), value);
  if (view.empty() || result.ec != std::errc{} || result.ptr != view.data() + view.size()) {
    throw OutputError(file, what + " '" + std::string(view) + "' is not a number");
  }
  return value;
}

}  // namespace

PvdSeries::PvdSeries(std::filesystem::path pvd_file) : pvd_file_(std::move(pvd_file)) {}

PvdSeries PvdSeries::read(const std::filesystem::path& pvd_file) {
  std::error_code status;
  if (!std::filesystem::is_regular_file(pvd_file, status)) {
    throw OutputError(pvd_file, "no such file");
  }
  vtkNew<vtkXMLDataParser> parser;
  detail::VtkErrorCapture errors(*parser);
  parser->SetFileName(pvd_file.c_str());
  if (parser->Parse() != 1 || errors.has_error()) {
    throw OutputError(pvd_file, "not valid XML: " + errors.messages());
  }
  vtkXMLDataElement* root = parser->GetRootElement();
  if (root == nullptr || std::string_view(root->GetName()) != "VTKFile" || root->GetAttribute("type") == nullptr ||
      std::string_view(root->GetAttribute("type")) != "Collection") {
    throw OutputError(pvd_file, "not a VTKFile of type Collection");
  }
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  if (collection == nullptr) {
    throw OutputError(pvd_file, "has no Collection element");
  }
  PvdSeries series(pvd_file);
  for (int i = 0; i < collection->GetNumberOfNestedElements(); ++i) {
    vtkXMLDataElement* data_set = collection->GetNestedElement(i);
    if (std::string_view(data_set->GetName()) != "DataSet") {
      continue;
    }
    const std::string which = "DataSet " + std::to_string(i);
    const char* file = data_set->GetAttribute("file");
    if (file == nullptr || *file == '\0') {
      throw OutputError(pvd_file, which + " names no file");
    }
    PvdFrame frame;
    frame.time = parse_double(data_set->GetAttribute("timestep"), pvd_file, which + " timestep");
    frame.file = file;
    if (const char* part = data_set->GetAttribute("part"); part != nullptr) {
      const double part_value = parse_double(part, pvd_file, which + " part");
      frame.part = static_cast<int>(part_value);
      if (frame.part != part_value) {
        throw OutputError(pvd_file, which + " part is not an integer");
      }
    }
    series.frames_.push_back(std::move(frame));
  }
  return series;
}

void PvdSeries::add(double time, const std::filesystem::path& file, int part) {
  if (!std::isfinite(time)) {
    throw OutputError(pvd_file_, "frame time is not finite");
  }
  if (!frames_.empty() && time < frames_.back().time) {
    throw OutputError(pvd_file_, "frame time " + exact_text(time) + " s comes before the last one, " +
                                     exact_text(frames_.back().time) + " s");
  }
  if (file.empty()) {
    throw OutputError(pvd_file_, "frame file name is empty");
  }
  frames_.push_back({time, file.generic_string(), part});
  write();
}

void PvdSeries::remove_after(double time) {
  std::erase_if(frames_, [time](const PvdFrame& frame) { return frame.time > time; });
  write();
}

void PvdSeries::write() const { write_text_atomically(pvd_file_, xml()); }

std::string PvdSeries::xml() const {
  std::string text =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      "  <Collection>\n";
  for (const auto& frame : frames_) {
    text += "    <DataSet timestep=\"" + exact_text(frame.time) + "\" group=\"\" part=\"" +
            std::to_string(frame.part) + "\" file=\"" + escape_attribute(frame.file) + "\"/>\n";
  }
  text +=
      "  </Collection>\n"
      "</VTKFile>\n";
  return text;
}

}  // namespace runout::io
