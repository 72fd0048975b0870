// Terrain polylines and zone polygons (io/vtk_lines.hpp), read back with VTK's reader.
#include "io/vtk_lines.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkIdList.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <gtest/gtest.h>

#include "io/output_error.hpp"
#include "unit/io/temporary_folder.hpp"

namespace runout::io {
namespace {

using testing::TemporaryFolder;

vtkSmartPointer<vtkPolyData> read_vtp(const std::filesystem::path& file) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  return reader->GetOutput();
}

TEST(VtkLines, APolylineIsOneLineCellThroughItsVertices) {
  TemporaryFolder folder;
  const auto file = folder / "terrain.vtp";
  // Back wall down to the base, then the base: the lab terrain of a step collapse.
  write_polyline_vtp(file, std::vector<double>{0.0, 0.8, 0.0, 0.0, 2.5, 0.0});
  const auto data = read_vtp(file);
  ASSERT_EQ(data->GetNumberOfPoints(), 3);
  ASSERT_EQ(data->GetNumberOfLines(), 1);
  vtkNew<vtkIdList> ids;
  data->GetLines()->GetCellAtId(0, ids);
  ASSERT_EQ(ids->GetNumberOfIds(), 3);
  double point[3];
  data->GetPoint(ids->GetId(2), point);
  EXPECT_EQ(point[0], 2.5);
  EXPECT_EQ(point[1], 0.0);
  EXPECT_EQ(point[2], 0.0);
  data->GetPoint(ids->GetId(0), point);
  EXPECT_EQ(point[2], 0.8);
}

TEST(VtkLines, SeveralPolylinesAreSeveralCells) {
  TemporaryFolder folder;
  const auto file = folder / "walls.vtp";
  write_polylines_vtp(file, {{0.0, 0.0, 3.0, 0.0}, {0.0, 0.0, 0.0, 1.0}, {0.2, 0.0, 0.2, 1.0}});
  const auto data = read_vtp(file);
  EXPECT_EQ(data->GetNumberOfLines(), 3);
  EXPECT_EQ(data->GetNumberOfPoints(), 6);
}

TEST(VtkLines, PolygonsDropARepeatedClosingVertexAndCarryTheirIds) {
  TemporaryFolder folder;
  const auto file = folder / "zones.vtp";
  const std::vector<std::vector<double>> rings{{0.0, 0.0, 1.0, 0.0, 1.0, 1.0, 0.0, 1.0, 0.0, 0.0},  // closed
                                               {2.0, 0.0, 3.0, 0.0, 2.5, 0.5}};
  write_polygons_vtp(file, rings, {7, 3}, "zone");
  const auto data = read_vtp(file);
  ASSERT_EQ(data->GetNumberOfPolys(), 2);
  vtkNew<vtkIdList> ids;
  data->GetPolys()->GetCellAtId(0, ids);
  EXPECT_EQ(ids->GetNumberOfIds(), 4);  // the square, its first vertex not repeated
  data->GetPolys()->GetCellAtId(1, ids);
  EXPECT_EQ(ids->GetNumberOfIds(), 3);
  vtkDataArray* zone = data->GetCellData()->GetArray("zone");
  ASSERT_NE(zone, nullptr);
  EXPECT_EQ(zone->GetTuple1(0), 7.0);
  EXPECT_EQ(zone->GetTuple1(1), 3.0);
}

TEST(VtkLines, DegenerateShapesAreRefused) {
  TemporaryFolder folder;
  EXPECT_THROW(write_polyline_vtp(folder / "a.vtp", std::vector<double>{0.0, 0.0}), OutputError);
  EXPECT_THROW(write_polyline_vtp(folder / "a.vtp", std::vector<double>{0.0, 0.0, 1.0}), OutputError);
  EXPECT_THROW(write_polygons_vtp(folder / "a.vtp", {{0.0, 0.0, 1.0, 0.0, 0.0, 0.0}}), OutputError);  // 2 distinct
  EXPECT_THROW(write_polygons_vtp(folder / "a.vtp", {{0.0, 0.0, 1.0, 0.0, 1.0, 1.0}}, {1, 2}), OutputError);
  EXPECT_TRUE(folder.entries().empty());
}

}  // namespace
}  // namespace runout::io
