#pragma once
// Internal to io: runs a VTK XML writer on a data set, atomically (atomic_file.hpp), with the
// encoding every runout VTK file shares. Only VTK base classes are named (forward declared).
#include <filesystem>

class vtkDataObject;
class vtkXMLWriter;

namespace runout::io::detail {

// Appended raw binary data, zlib-compressed, 64-bit headers: the most compact layout that
// ParaView (5.x) and VTK readers open; files of more than 4 GiB stay valid. Throws OutputError
// carrying VTK's own message on failure.
void write_vtk_xml_atomically(vtkXMLWriter& writer, vtkDataObject& data, const std::filesystem::path& target);

}  // namespace runout::io::detail
