#include "io/vtk_grid.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataWriter.h>

#include <cmath>

#include "io/output_error.hpp"
#include "io/vtk_field_arrays.hpp"
#include "io/vtk_xml_output.hpp"

namespace runout::io {

void write_grid_vti(const std::filesystem::path& target, const NodeGrid& grid,
                    const std::vector<PointField>& node_fields, const std::vector<IntegerField>& integer_fields,
                    const Provenance& provenance) {
  if (grid.n_nodes_x < 1 || grid.n_nodes_z < 1) {
    throw OutputError(target, "the grid has " + std::to_string(grid.n_nodes_x) + " x " +
                                  std::to_string(grid.n_nodes_z) + " nodes");
  }
  if (!(grid.spacing > 0.0) || !std::isfinite(grid.spacing)) {
    throw OutputError(target, "the grid spacing must be positive and finite");
  }
  vtkNew<vtkImageData> image;
  image->SetDimensions(grid.n_nodes_x, 1, grid.n_nodes_z);
  image->SetOrigin(grid.origin_x, 0.0, grid.origin_z);
  image->SetSpacing(grid.spacing, grid.spacing, grid.spacing);
  const auto n_nodes = static_cast<std::size_t>(grid.n_nodes_x) * static_cast<std::size_t>(grid.n_nodes_z);
  detail::add_fields(*image->GetPointData(), n_nodes, node_fields, integer_fields, target);
  detail::add_provenance(*image->GetFieldData(), provenance);

  vtkNew<vtkXMLImageDataWriter> writer;
  detail::write_vtk_xml_atomically(*writer, *image, target);
}

}  // namespace runout::io
