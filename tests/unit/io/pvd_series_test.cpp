// ParaView time series (io/pvd_series.hpp): after every add the .pvd on disk is a valid VTK
// Collection listing exactly the frames added so far; read back, it gives the same frames.
#include "io/pvd_series.hpp"

#include <vtkNew.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>

#include <gtest/gtest.h>

#include "io/output_error.hpp"
#include "io/vtk_points.hpp"
#include "unit/io/temporary_folder.hpp"

namespace runout::io {
namespace {

using testing::TemporaryFolder;

struct ListedFrame {
  std::string timestep, part, file;
};

// The DataSet entries of a .pvd, parsed by VTK's XML parser (independent of PvdSeries::read).
std::vector<ListedFrame> parse_pvd(const std::filesystem::path& file) {
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(file.c_str());
  EXPECT_EQ(parser->Parse(), 1);
  vtkXMLDataElement* root = parser->GetRootElement();
  EXPECT_STREQ(root->GetName(), "VTKFile");
  EXPECT_STREQ(root->GetAttribute("type"), "Collection");
  vtkXMLDataElement* collection = root->FindNestedElementWithName("Collection");
  std::vector<ListedFrame> frames;
  if (collection == nullptr) {
    ADD_FAILURE() << "no Collection";
    return frames;
  }
  for (int i = 0; i < collection->GetNumberOfNestedElements(); ++i) {
    vtkXMLDataElement* data_set = collection->GetNestedElement(i);
    EXPECT_STREQ(data_set->GetName(), "DataSet");
    frames.push_back({data_set->GetAttribute("timestep"), data_set->GetAttribute("part"), data_set->GetAttribute("file")});
  }
  return frames;
}

TEST(PvdSeries, EveryAddLeavesAValidFileListingTheFramesSoFar) {
  TemporaryFolder folder;
  std::filesystem::create_directory(folder / "frames");
  PvdSeries series(folder / "run.pvd");
  EXPECT_FALSE(std::filesystem::exists(folder / "run.pvd"));

  write_points_vtp(folder / "frames/points_0000.vtp", std::vector<double>{0.0, 0.0}, {});
  series.add(0.0, "frames/points_0000.vtp");
  auto frames = parse_pvd(folder / "run.pvd");
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].timestep, "0");
  EXPECT_EQ(frames[0].file, "frames/points_0000.vtp");
  EXPECT_TRUE(std::filesystem::exists(folder / frames[0].file));  // resolved from the .pvd's folder

  series.add(0.05, "frames/points_0001.vtp", 0);
  series.add(0.05, "frames/grid_0001.vti", 1);
  frames = parse_pvd(folder / "run.pvd");
  ASSERT_EQ(frames.size(), 3u);
  EXPECT_EQ(frames[1].timestep, "0.05");
  EXPECT_EQ(frames[2].timestep, "0.05");
  EXPECT_EQ(frames[1].part, "0");
  EXPECT_EQ(frames[2].part, "1");
  EXPECT_EQ(frames[2].file, "frames/grid_0001.vti");
  EXPECT_EQ(folder.entries(), (std::vector<std::string>{"frames", "run.pvd"}));  // no temporary left
}

TEST(PvdSeries, ReadingBackGivesTheSameFramesAndTimesExactly) {
  TemporaryFolder folder;
  PvdSeries series(folder / "run.pvd");
  const double third = 1.0 / 3.0;  // not a short decimal: written in its shortest exact form
  series.add(0.1, "frames/a & b.vtp");  // a name that needs escaping in XML
  series.add(third, "frames/c.vtp", 1);
  const PvdSeries read = PvdSeries::read(folder / "run.pvd");
  ASSERT_EQ(read.frames().size(), 2u);
  EXPECT_EQ(read.frames()[0].time, 0.1);
  EXPECT_EQ(read.frames()[0].file, "frames/a & b.vtp");
  EXPECT_EQ(read.frames()[1].time, third);
  EXPECT_EQ(read.frames()[1].part, 1);
}

TEST(PvdSeries, ResumingDropsTheFramesAfterTheCheckpoint) {
  TemporaryFolder folder;
  PvdSeries series(folder / "run.pvd");
  for (int k = 0; k <= 4; ++k) {
    series.add(0.25 * k, "frames/points_000" + std::to_string(k) + ".vtp");
  }
  PvdSeries resumed = PvdSeries::read(folder / "run.pvd");
  resumed.remove_after(0.5);  // checkpoint at t = 0.5 s: frames at 0.75 and 1.0 go
  EXPECT_EQ(parse_pvd(folder / "run.pvd").size(), 3u);
  resumed.add(0.75, "frames/points_0003.vtp");
  const auto frames = parse_pvd(folder / "run.pvd");
  ASSERT_EQ(frames.size(), 4u);
  EXPECT_EQ(frames[3].timestep, "0.75");
}

TEST(PvdSeries, TimeMustNotGoBack) {
  TemporaryFolder folder;
  PvdSeries series(folder / "run.pvd");
  series.add(1.0, "a.vtp");
  EXPECT_THROW(series.add(0.5, "b.vtp"), OutputError);
  EXPECT_THROW(series.add(std::numeric_limits<double>::quiet_NaN(), "b.vtp"), OutputError);
  EXPECT_EQ(series.frames().size(), 1u);
}

TEST(PvdSeries, ReadingSomethingElseIsAnError) {
  TemporaryFolder folder;
  EXPECT_THROW(PvdSeries::read(folder / "missing.pvd"), OutputError);
  write_points_vtp(folder / "points.vtp", std::vector<double>{0.0, 0.0}, {});
  EXPECT_THROW(PvdSeries::read(folder / "points.vtp"), OutputError);  // a VTKFile, not a Collection
}

}  // namespace
}  // namespace runout::io
