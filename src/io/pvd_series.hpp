#pragma once
// A ParaView time series (.pvd, "Collection" file): the list of (time, file) frames of a run.
// Every change rewrites the .pvd atomically (atomic_file.hpp), so a run killed at any moment
// leaves a valid run.pvd listing exactly the frames written so far. Write each frame's file
// before adding it here, so that the .pvd never names a file that does not exist yet.
#include <filesystem>
#include <string>
#include <vector>

namespace runout::io {

struct PvdFrame {
  double time = 0.0;  // s
  std::string file;   // as written in the .pvd: relative to its folder, '/' separated
  int part = 0;       // several parts at one time (points and grid) open as one multiblock
};

class PvdSeries {
 public:
  // An empty series to be written at pvd_file; nothing is written until the first change.
  explicit PvdSeries(std::filesystem::path pvd_file);

  // Reads back a .pvd that this class (or ParaView) wrote, e.g. to resume a run. Throws
  // OutputError when the file is missing or is not a VTK Collection.
  static PvdSeries read(const std::filesystem::path& pvd_file);

  // Appends a frame and rewrites the file. file is relative to the .pvd's folder (as VTK and
  // ParaView resolve it). Times must not decrease (equal times are the parts of one frame).
  // Throws OutputError on a non-finite or decreasing time or a failed write.
  void add(double time, const std::filesystem::path& file, int part = 0);

  // Drops every frame later than time and rewrites the file: resuming from a checkpoint taken at
  // that time forgets the frames a killed run wrote after it.
  void remove_after(double time);

  // Rewrites the file with the frames held.
  void write() const;

  // The .pvd text (what write() puts in the file).
  std::string xml() const;

  const std::filesystem::path& file() const { return pvd_file_; }
  const std::vector<PvdFrame>& frames() const { return frames_; }

 private:
  std::filesystem::path pvd_file_;
  std::vector<PvdFrame> frames_;
};

}  // namespace runout::io
