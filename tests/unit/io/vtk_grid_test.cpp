// The grid as .vti (io/vtk_grid.hpp), read back with VTK's image reader. Exact comparisons:
// 64-bit floats in raw binary come back bit for bit, and the node coordinates VTK computes are
// origin + index * spacing with numbers exact in binary (multiples of 0.5).
#include "io/vtk_grid.hpp"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataReader.h>

#include <gtest/gtest.h>

#include "io/output_error.hpp"
#include "unit/io/temporary_folder.hpp"

namespace runout::io {
namespace {

using testing::TemporaryFolder;

TEST(VtkGrid, NodesLieInTheXZPlaneWithXFastest) {
  TemporaryFolder folder;
  const NodeGrid grid{1.0, -2.0, 0.5, 4, 3};
  std::vector<double> mass, velocity;
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 4; ++i) {
      mass.push_back(i + 10.0 * k);
      velocity.insert(velocity.end(), {static_cast<double>(i), static_cast<double>(-k)});
    }
  }
  std::vector<std::int32_t> active(12, 1);
  active[5] = 0;
  const auto file = folder / "grid_0000.vti";
  write_grid_vti(file, grid, {scalar_field("mass", mass), vector_xz_field("velocity", velocity)}, {{"active", active}});

  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dimensions[3];
  image->GetDimensions(dimensions);
  EXPECT_EQ(dimensions[0], 4);
  EXPECT_EQ(dimensions[1], 1);
  EXPECT_EQ(dimensions[2], 3);
  double origin[3];
  image->GetOrigin(origin);
  EXPECT_EQ(origin[0], 1.0);
  EXPECT_EQ(origin[1], 0.0);
  EXPECT_EQ(origin[2], -2.0);
  EXPECT_EQ(image->GetSpacing()[0], 0.5);
  EXPECT_EQ(image->GetSpacing()[2], 0.5);

  vtkDataArray* mass_read = image->GetPointData()->GetArray("mass");
  vtkDataArray* velocity_read = image->GetPointData()->GetArray("velocity");
  vtkDataArray* active_read = image->GetPointData()->GetArray("active");
  ASSERT_NE(mass_read, nullptr);
  ASSERT_NE(velocity_read, nullptr);
  ASSERT_NE(active_read, nullptr);
  EXPECT_EQ(velocity_read->GetNumberOfComponents(), 3);
  // Node (i, k) = (3, 2): tuple 3 + 4 * 2 = 11, at (1 + 3 * 0.5, 0, -2 + 2 * 0.5) = (2.5, 0, -1).
  double point[3];
  image->GetPoint(11, point);
  EXPECT_EQ(point[0], 2.5);
  EXPECT_EQ(point[1], 0.0);
  EXPECT_EQ(point[2], -1.0);
  EXPECT_EQ(mass_read->GetTuple1(11), 23.0);
  EXPECT_EQ(velocity_read->GetComponent(11, 0), 3.0);
  EXPECT_EQ(velocity_read->GetComponent(11, 1), 0.0);
  EXPECT_EQ(velocity_read->GetComponent(11, 2), -2.0);
  EXPECT_EQ(active_read->GetTuple1(5), 0.0);
  EXPECT_EQ(active_read->GetTuple1(6), 1.0);
}

TEST(VtkGrid, BadShapesAreRefused) {
  TemporaryFolder folder;
  const auto file = folder / "grid.vti";
  EXPECT_THROW(write_grid_vti(file, NodeGrid{0.0, 0.0, 0.5, 0, 3}, {}), OutputError);
  EXPECT_THROW(write_grid_vti(file, NodeGrid{0.0, 0.0, 0.0, 2, 3}, {}), OutputError);
  EXPECT_THROW(write_grid_vti(file, NodeGrid{0.0, 0.0, 0.5, 2, 3}, {scalar_field("mass", std::vector<double>(5))}),
               OutputError);
  EXPECT_TRUE(folder.entries().empty());
}

}  // namespace
}  // namespace runout::io
