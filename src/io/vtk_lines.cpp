#include "io/vtk_lines.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include "io/output_error.hpp"
#include "io/vtk_field_arrays.hpp"
#include "io/vtk_xml_output.hpp"

namespace runout::io {
namespace {

enum class CellShape { polyline, polygon };

// Appends the vertices of xz to points and one cell through them to cells.
void add_cell(vtkPoints& points, vtkCellArray& cells, std::span<const double> xz, CellShape shape,
              std::size_t index, const std::filesystem::path& target) {
  const std::string which = (shape == CellShape::polyline ? "polyline " : "polygon ") + std::to_string(index);
  if (xz.size() % 2 != 0) {
    throw OutputError(target, which + " holds " + std::to_string(xz.size()) + " values, not (x, z) pairs");
  }
  auto n_vertices = static_cast<vtkIdType>(xz.size() / 2);
  if (shape == CellShape::polygon && n_vertices > 1 && xz[0] == xz[xz.size() - 2] && xz[1] == xz[xz.size() - 1]) {
    --n_vertices;
  }
  const vtkIdType minimum = shape == CellShape::polyline ? 2 : 3;
  if (n_vertices < minimum) {
    throw OutputError(target, which + " has " + std::to_string(n_vertices) + " vertices, needs at least " +
                                  std::to_string(minimum));
  }
  cells.InsertNextCell(n_vertices);
  for (vtkIdType i = 0; i < n_vertices; ++i) {
    cells.InsertCellPoint(points.InsertNextPoint(xz[2 * i], 0.0, xz[2 * i + 1]));
  }
}

void write_cells(const std::filesystem::path& target, const std::vector<std::vector<double>>& cells_xz,
                 CellShape shape, const std::vector<std::int32_t>& ids, const std::string& id_name,
                 const Provenance& provenance) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> cells;
  for (std::size_t index = 0; index < cells_xz.size(); ++index) {
    add_cell(*points, *cells, cells_xz[index], shape, index, target);
  }
  vtkNew<vtkPolyData> poly_data;
  poly_data->SetPoints(points);
  if (shape == CellShape::polyline) {
    poly_data->SetLines(cells);
  } else {
    poly_data->SetPolys(cells);
  }
  if (!ids.empty()) {
    if (ids.size() != cells_xz.size()) {
      throw OutputError(target, std::to_string(ids.size()) + " ids for " + std::to_string(cells_xz.size()) +
                                    " polygons");
    }
    if (id_name.empty()) {
      throw OutputError(target, "the id field has no name");
    }
    vtkNew<vtkIntArray> id_array;
    id_array->SetName(id_name.c_str());
    id_array->SetNumberOfValues(static_cast<vtkIdType>(ids.size()));
    std::copy(ids.begin(), ids.end(), id_array->GetPointer(0));
    poly_data->GetCellData()->AddArray(id_array);
  }
  detail::add_provenance(*poly_data->GetFieldData(), provenance);
  vtkNew<vtkXMLPolyDataWriter> writer;
  detail::write_vtk_xml_atomically(*writer, *poly_data, target);
}

}  // namespace

void write_polyline_vtp(const std::filesystem::path& target, std::span<const double> xz,
                        const Provenance& provenance) {
  write_cells(target, {std::vector<double>(xz.begin(), xz.end())}, CellShape::polyline, {}, {}, provenance);
}

void write_polylines_vtp(const std::filesystem::path& target, const std::vector<std::vector<double>>& lines_xz,
                         const Provenance& provenance) {
  write_cells(target, lines_xz, CellShape::polyline, {}, {}, provenance);
}

void write_polygons_vtp(const std::filesystem::path& target, const std::vector<std::vector<double>>& rings_xz,
                        const std::vector<std::int32_t>& ids, const std::string& id_name,
                        const Provenance& provenance) {
  write_cells(target, rings_xz, CellShape::polygon, ids, id_name, provenance);
}

}  // namespace runout::io
