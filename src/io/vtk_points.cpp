#include "io/vtk_points.hpp"

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

#include <numeric>

#include "io/output_error.hpp"
#include "io/vtk_field_arrays.hpp"
#include "io/vtk_xml_output.hpp"

namespace runout::io {

void write_points_vtp(const std::filesystem::path& target, std::span<const double> positions_xz,
                      const std::vector<PointField>& fields, const std::vector<IntegerField>& integer_fields,
                      const Provenance& provenance) {
  if (positions_xz.size() % 2 != 0) {
    throw OutputError(target, "positions hold " + std::to_string(positions_xz.size()) +
                                  " values, not (x, z) pairs");
  }
  const auto n_points = static_cast<vtkIdType>(positions_xz.size() / 2);

  vtkNew<vtkDoubleArray> coordinates;
  coordinates->SetNumberOfComponents(3);
  coordinates->SetNumberOfTuples(n_points);
  for (vtkIdType i = 0; i < n_points; ++i) {
    const double point[3] = {positions_xz[2 * i], 0.0, positions_xz[2 * i + 1]};
    coordinates->SetTypedTuple(i, point);
  }
  vtkNew<vtkPoints> points;
  points->SetData(coordinates);

  // One vertex a point: offsets 0, 1, ..., n and connectivity 0, 1, ..., n - 1.
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(n_points + 1);
  std::iota(offsets->GetPointer(0), offsets->GetPointer(0) + n_points + 1, vtkIdType{0});
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(n_points);
  std::iota(connectivity->GetPointer(0), connectivity->GetPointer(0) + n_points, vtkIdType{0});
  vtkNew<vtkCellArray> vertices;
  vertices->SetData(offsets, connectivity);

  vtkNew<vtkPolyData> poly_data;
  poly_data->SetPoints(points);
  poly_data->SetVerts(vertices);
  detail::add_fields(*poly_data->GetPointData(), static_cast<std::size_t>(n_points), fields, integer_fields, target);
  detail::add_provenance(*poly_data->GetFieldData(), provenance);

  vtkNew<vtkXMLPolyDataWriter> writer;
  detail::write_vtk_xml_atomically(*writer, *poly_data, target);
}

}  // namespace runout::io
