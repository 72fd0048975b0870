// Material points written as .vtp (io/vtk_points.hpp) and read back with VTK's own reader, as
// ParaView reads them. Values go through as 64-bit floats in raw binary, so they must come back
// bit for bit: the comparisons are exact.
#include "io/vtk_points.hpp"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkType.h>
#include <vtkXMLPolyDataReader.h>

#include <gtest/gtest.h>

#include "io/output_error.hpp"
#include "unit/io/temporary_folder.hpp"

namespace runout::io {
namespace {

using testing::read_whole_file;
using testing::TemporaryFolder;

vtkSmartPointer<vtkPolyData> read_vtp(const std::filesystem::path& file) {
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(file.c_str());
  reader->Update();
  return reader->GetOutput();
}

std::vector<double> tuple(vtkDataArray* array, vtkIdType i) {
  std::vector<double> values(static_cast<std::size_t>(array->GetNumberOfComponents()));
  array->GetTuple(i, values.data());
  return values;
}

class VtkPoints : public ::testing::Test {
 protected:
  // Three points with one field of each kind; numbers chosen so that every component differs.
  TemporaryFolder folder;
  const std::vector<double> positions{0.5, 1.5, 2.0, -0.25, 3.0, 0.125};
  const std::vector<PointField> fields{
      scalar_field("mass", {10.0, 20.0, 30.0}),
      vector_xz_field("velocity", {1.0, 2.0, 3.0, 4.0, 5.0, 6.0}),
      // (xx, zz, xz, yy) a point
      plane_strain_tensor_field("effective_stress", {-1.0, -2.0, 0.3, -1.4, -5.0, -6.0, 0.7, -5.4, -9.0, -10.0, 1.1, -9.4}),
      components_field("deformation_gradient", 4, {1.0, 0.1, 0.2, 0.9, 1.1, 0.0, 0.0, 1.2, 0.8, -0.1, 0.3, 1.3})};
  const std::vector<IntegerField> integer_fields{{"material", {0, 2, 1}}};
  const Provenance provenance{{"git_revision", "0123456789ab"}, {"config_hash", "feed"}};
};

TEST_F(VtkPoints, PositionsLieInTheXZPlaneWithOneVertexEach) {
  const auto file = folder / "points_0000.vtp";
  write_points_vtp(file, positions, fields, integer_fields, provenance);
  const auto data = read_vtp(file);
  ASSERT_EQ(data->GetNumberOfPoints(), 3);
  for (vtkIdType i = 0; i < 3; ++i) {
    double point[3];
    data->GetPoint(i, point);
    EXPECT_EQ(point[0], positions[2 * i]);
    EXPECT_EQ(point[1], 0.0);
    EXPECT_EQ(point[2], positions[2 * i + 1]);
  }
  EXPECT_EQ(data->GetNumberOfVerts(), 3);
  EXPECT_EQ(data->GetNumberOfCells(), 3);
  EXPECT_EQ(data->GetVerts()->GetMaxCellSize(), 1);
}

TEST_F(VtkPoints, FieldsComeBackWithVtkComponentLayout) {
  const auto file = folder / "points_0000.vtp";
  write_points_vtp(file, positions, fields, integer_fields, provenance);
  const auto data = read_vtp(file);
  vtkPointData* point_data = data->GetPointData();
  ASSERT_EQ(point_data->GetNumberOfArrays(), 5);

  vtkDataArray* mass = point_data->GetArray("mass");
  ASSERT_NE(mass, nullptr);
  EXPECT_EQ(mass->GetNumberOfComponents(), 1);
  EXPECT_EQ(mass->GetTuple1(2), 30.0);

  // (v_x, v_z) -> (v_x, 0, v_z)
  vtkDataArray* velocity = point_data->GetArray("velocity");
  ASSERT_NE(velocity, nullptr);
  EXPECT_EQ(velocity->GetNumberOfComponents(), 3);
  EXPECT_EQ(tuple(velocity, 1), (std::vector<double>{3.0, 0.0, 4.0}));

  // (xx, zz, xz, yy) -> VTK (XX, YY, ZZ, XY, YZ, XZ) = (xx, yy, zz, 0, 0, xz)
  vtkDataArray* stress = point_data->GetArray("effective_stress");
  ASSERT_NE(stress, nullptr);
  EXPECT_EQ(stress->GetNumberOfComponents(), 6);
  EXPECT_EQ(tuple(stress, 0), (std::vector<double>{-1.0, -1.4, -2.0, 0.0, 0.0, 0.3}));
  EXPECT_EQ(tuple(stress, 2), (std::vector<double>{-9.0, -9.4, -10.0, 0.0, 0.0, 1.1}));

  vtkDataArray* gradient = point_data->GetArray("deformation_gradient");
  ASSERT_NE(gradient, nullptr);
  EXPECT_EQ(gradient->GetNumberOfComponents(), 4);
  EXPECT_EQ(tuple(gradient, 2), (std::vector<double>{0.8, -0.1, 0.3, 1.3}));

  vtkDataArray* material = point_data->GetArray("material");
  ASSERT_NE(material, nullptr);
  EXPECT_EQ(material->GetDataType(), VTK_INT);
  EXPECT_EQ(material->GetNumberOfComponents(), 1);
  EXPECT_EQ(tuple(material, 0)[0], 0.0);
  EXPECT_EQ(tuple(material, 1)[0], 2.0);
  EXPECT_EQ(tuple(material, 2)[0], 1.0);
}

TEST_F(VtkPoints, ProvenanceIsFieldData) {
  const auto file = folder / "points_0000.vtp";
  write_points_vtp(file, positions, fields, integer_fields, provenance);
  const auto data = read_vtp(file);
  auto* revision = vtkStringArray::SafeDownCast(data->GetFieldData()->GetAbstractArray("git_revision"));
  ASSERT_NE(revision, nullptr);
  EXPECT_EQ(revision->GetValue(0), "0123456789ab");
}

TEST_F(VtkPoints, TheFileIsCompressedAppendedBinary) {
  const auto file = folder / "points_0000.vtp";
  write_points_vtp(file, positions, fields, integer_fields, provenance);
  const std::string text = read_whole_file(file);
  EXPECT_EQ(text.rfind("<VTKFile type=\"PolyData\"", 0), 0u);
  EXPECT_NE(text.find("<AppendedData encoding=\"raw\">"), std::string::npos);
  EXPECT_NE(text.find("compressor=\"vtkZLibDataCompressor\""), std::string::npos);
  EXPECT_NE(text.find("header_type=\"UInt64\""), std::string::npos);
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"points_0000.vtp"});
}

TEST_F(VtkPoints, NoPointsGiveAValidEmptyFile) {
  const auto file = folder / "empty.vtp";
  write_points_vtp(file, {}, {scalar_field("mass", {})});
  const auto data = read_vtp(file);
  EXPECT_EQ(data->GetNumberOfPoints(), 0);
  ASSERT_NE(data->GetPointData()->GetArray("mass"), nullptr);
}

TEST_F(VtkPoints, AFieldOfTheWrongSizeIsRefusedAndNothingIsWritten) {
  const auto file = folder / "bad.vtp";
  EXPECT_THROW(write_points_vtp(file, positions, {scalar_field("mass", {1.0, 2.0})}), OutputError);
  EXPECT_THROW(write_points_vtp(file, std::vector<double>{1.0, 2.0, 3.0}, {}), OutputError);  // not (x, z) pairs
  EXPECT_THROW(write_points_vtp(file, positions, {PointField{"velocity", FieldKind::vector_xz, 3, std::vector<double>(9)}}),
               OutputError);  // a vector_xz field has 2 components
  EXPECT_THROW(write_points_vtp(file, positions, {scalar_field("mass", {1, 2, 3})}, {{"mass", {0, 0, 0}}}),
               OutputError);  // two fields of one name
  EXPECT_THROW(write_points_vtp(file, positions, {}, {{"material", {0, 1}}}), OutputError);
  EXPECT_TRUE(folder.entries().empty());
}

}  // namespace
}  // namespace runout::io
