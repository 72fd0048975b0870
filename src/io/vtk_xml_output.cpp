#include "io/vtk_xml_output.hpp"

#include <vtkDataObject.h>
#include <vtkXMLWriter.h>

#include "io/atomic_file.hpp"
#include "io/output_error.hpp"
#include "io/vtk_error_capture.hpp"

namespace runout::io::detail {

void write_vtk_xml_atomically(vtkXMLWriter& writer, vtkDataObject& data, const std::filesystem::path& target) {
  write_file_atomically(target, [&](const std::filesystem::path& temporary) {
    VtkErrorCapture errors(writer);
    writer.SetInputDataObject(&data);
    writer.SetFileName(temporary.c_str());
    writer.SetDataModeToAppended();
    writer.EncodeAppendedDataOff();
    writer.SetCompressorTypeToZLib();
    writer.SetHeaderTypeToUInt64();
    const int written = writer.Write();
    writer.SetInputDataObject(nullptr);
    if (written != 1 || writer.GetErrorCode() != 0 || errors.has_error()) {
      throw OutputError(target, "VTK could not write it: " +
                                    (errors.messages().empty() ? std::string("unknown error") : errors.messages()));
    }
  });
}

}  // namespace runout::io::detail
