// OUT/checkpoint.h5 (io/checkpoint.hpp, docs/checkpoint.md): every field written comes back bit for
// bit, and a file that is missing, not HDF5, truncated or damaged anywhere is refused with an error
// naming it, never read as if it were good. The reference of the round trip is the hand-chosen
// state written, with values picked to expose lost bits: a subnormal, -0.0, infinities, a NaN
// payload, numbers that differ in the last bit, integers beyond 32 bits.
#include "io/checkpoint.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "io/output_error.hpp"
#include "unit/io/checkpoint_version.hpp"
#include "unit/io/temporary_folder.hpp"

namespace runout::io {
namespace {

using testing::read_whole_file;
using testing::TemporaryFolder;

// Bit-for-bit equality: NaN equals itself, -0.0 differs from +0.0.
::testing::AssertionResult same_bits(double a, double b) {
  if (std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << a << " and " << b << " differ in their bits";
}

// Distinct for each (field, point, component), exact in binary, and nowhere else in the file.
double marker(int field, int point, int component) { return 1000.0 * field + 10.0 * point + component + 0.125; }

const double nan_with_payload = std::bit_cast<double>(std::uint64_t{0x7ff8000000012345});
const double subnormal = std::numeric_limits<double>::denorm_min() * 3.0;
const double just_above_one = std::nextafter(1.0, 2.0);

Checkpoint example_checkpoint(int n_points) {
  Checkpoint checkpoint;
  checkpoint.provenance = {"0.3.1", "abc1234-dirty", "0123456789abcdef", "2024-05-01T10:00:00Z",
                           "/sites/step collapse/site.toml", "runout run sites/x --set step.height_m=0.4",
                           "checkpoint.h5 at t = 0.1 s, step 12"};
  checkpoint.written_utc = "2024-05-01T10:05:00Z";
  checkpoint.status = RunStatus::interrupted;
  checkpoint.stop_reason = "interrupted (Ctrl-C, \xc3\xa9t\xc3\xa9)";  // UTF-8 survives
  auto& state = checkpoint.simulation;
  state.time = 98765.4321;
  state.n_steps = 5'000'000'123L;  // beyond 32 bits
  state.max_speed = just_above_one;
  state.grid_mass_error = subnormal;
  state.internal_work = -0.0;
  state.potential_at_release = -123.5;
  state.elastic_at_release = nan_with_payload;
  state.kinetic_at_release = std::numeric_limits<double>::infinity();
  state.transfer_dissipation = -marker(10, 0, 0);
  state.total_mass = 12345.678;
  state.initial_volume = 0.1125;
  state.energy_scale = 37.5 + 3.0 * std::numeric_limits<double>::epsilon();
  auto& points = state.points;
  for (int p = 0; p < n_points; ++p) {
    points.x.emplace_back(marker(1, p, 0), marker(1, p, 1));
    points.x_start.emplace_back(marker(2, p, 0), marker(2, p, 1));
    points.v.emplace_back(marker(3, p, 0), -marker(3, p, 1));
    Mat2 C;
    C << marker(4, p, 0), marker(4, p, 1), marker(4, p, 2), marker(4, p, 3);  // xz and zx differ
    points.C.push_back(C);
    points.J.push_back(p == 0 ? just_above_one : marker(5, p, 0));
    points.mass.push_back(marker(6, p, 0));
    points.volume0.push_back(marker(7, p, 0));
    points.sigma.push_back({-marker(8, p, 0), -marker(8, p, 1), marker(8, p, 2), -marker(8, p, 3)});
    points.eps_p.push_back(p == 0 ? subnormal : marker(9, p, 0));
    points.opening.push_back(marker(11, p, 0));
    points.material.push_back(p % 3);
    points.zone.push_back(-p);
    points.id.push_back(7 * p + 3);
    Mat2 edges;
    edges << marker(12, p, 0), -marker(12, p, 1), marker(12, p, 2), marker(12, p, 3);  // columns differ
    points.domain.push_back(edges);
  }
  core::WallState back;
  back.wall = {"back", 0, 0.0, +1, domain::WallKind::mirror, 0.0, 0.0, std::numeric_limits<double>::infinity()};
  back.node_line = 2;
  back.active = true;
  back.normal_force = 1.5e4;
  back.dissipated = 0.0;
  core::WallState gate;
  gate.wall = {"gate", 0, 0.2, -1, domain::WallKind::contact, std::numeric_limits<double>::infinity(), -0.25, 0.05};
  gate.wall.friction_follows_reaction = true;
  gate.wall.holding_cohesion = 512.5;  // finite, unlike the default (inf), so a dropped field shows
  gate.wall.holding_tan_friction = 0.375;
  gate.node_line = 6;
  gate.active = false;
  gate.normal_force = -0.0;
  gate.dissipated = 42.0625;
  gate.work = -3.0e-7;
  state.walls = {back, gate};
  checkpoint.relaxation = {1234, 3.5e-6, 1e-5, true};
  for (int k = 0; k < 3; ++k) {
    metrics::Sample s;
    s.time = 0.005 * k;
    s.step = 7L * k + (k == 2 ? 4'000'000'000L : 0);
    s.time_step = marker(20, k, 0);
    s.fronts = {marker(21, k, 0), marker(21, k, 1), marker(21, k, 2)};
    s.max_speed = marker(22, k, 0);
    s.energies = {marker(23, k, 0), marker(23, k, 1), marker(23, k, 2), marker(23, k, 3),
                  marker(23, k, 4), marker(23, k, 5), marker(23, k, 6), marker(23, k, 7),
                  -marker(23, k, 8)};
    s.static_area = marker(24, k, 0);
    s.flowing_area = marker(24, k, 1);
    s.total_volume = marker(24, k, 2);
    s.grid_mass_error = k == 1 ? nan_with_payload : marker(24, k, 3);
    checkpoint.samples.push_back(s);
  }
  checkpoint.initial_mass = 128.0 * 1.0 / 3.0;  // not exact in binary: all 53 bits must survive
  checkpoint.initial_volume = 0.08 + 0.0625 * std::numeric_limits<double>::epsilon();
  checkpoint.source_top = Vec2(1.0 / 3.0, 0.4 - std::numeric_limits<double>::epsilon());
  checkpoint.next_sample_time = 0.015;
  checkpoint.next_frame_time = 0.04;
  checkpoint.next_checkpoint_time = std::nextafter(0.25, 1.0);
  checkpoint.cost = {1234.5 + 1.0 / 3.0, 2345.25 / 7.0, 3};
  checkpoint.outputs.frames = {{0.0, "frames/points_0000.vtp", 0}, {0.0, "frames/grid_0000.vti", 1},
                               {0.02, "frames/points_0001.vtp", 0}, {0.02, "frames/grid_0001.vti", 1}};
  checkpoint.outputs.n_frames = 2;
  checkpoint.outputs.last_frame_time = 0.02;
  checkpoint.outputs.profile_rows = {{0.0, 0.025, 0.4, 0.4125}, {0.0, 0.075, 0.0, 0.0}, {0.02, 0.025, 0.39, subnormal}};
  return checkpoint;
}

void expect_same(const Checkpoint& a, const Checkpoint& b) {
  EXPECT_EQ(a.provenance.version, b.provenance.version);
  EXPECT_EQ(a.provenance.git_revision, b.provenance.git_revision);
  EXPECT_EQ(a.provenance.config_hash, b.provenance.config_hash);
  EXPECT_EQ(a.provenance.date_utc, b.provenance.date_utc);
  EXPECT_EQ(a.provenance.site_file, b.provenance.site_file);
  EXPECT_EQ(a.provenance.command_line, b.provenance.command_line);
  EXPECT_EQ(a.provenance.resumed_from, b.provenance.resumed_from);
  EXPECT_EQ(a.written_utc, b.written_utc);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.stop_reason, b.stop_reason);
  const auto& s = a.simulation;
  const auto& t = b.simulation;
  EXPECT_TRUE(same_bits(s.time, t.time));
  EXPECT_EQ(s.n_steps, t.n_steps);
  EXPECT_TRUE(same_bits(s.max_speed, t.max_speed));
  EXPECT_TRUE(same_bits(s.grid_mass_error, t.grid_mass_error));
  EXPECT_TRUE(same_bits(s.internal_work, t.internal_work));
  EXPECT_TRUE(same_bits(s.potential_at_release, t.potential_at_release));
  EXPECT_TRUE(same_bits(s.elastic_at_release, t.elastic_at_release));
  EXPECT_TRUE(same_bits(s.kinetic_at_release, t.kinetic_at_release));
  EXPECT_TRUE(same_bits(s.transfer_dissipation, t.transfer_dissipation));
  EXPECT_TRUE(same_bits(s.total_mass, t.total_mass));
  EXPECT_TRUE(same_bits(s.initial_volume, t.initial_volume));
  EXPECT_TRUE(same_bits(s.energy_scale, t.energy_scale));
  ASSERT_EQ(s.points.size(), t.points.size());
  ASSERT_EQ(t.points.x_start.size(), t.points.size());
  ASSERT_EQ(t.points.material.size(), t.points.size());
  for (std::size_t p = 0; p < s.points.size(); ++p) {
    SCOPED_TRACE("point " + std::to_string(p));
    for (int i = 0; i < 2; ++i) {
      EXPECT_TRUE(same_bits(s.points.x[p][i], t.points.x[p][i]));
      EXPECT_TRUE(same_bits(s.points.x_start[p][i], t.points.x_start[p][i]));
      EXPECT_TRUE(same_bits(s.points.v[p][i], t.points.v[p][i]));
      for (int j = 0; j < 2; ++j) {
        EXPECT_TRUE(same_bits(s.points.C[p](i, j), t.points.C[p](i, j)));
      }
    }
    EXPECT_TRUE(same_bits(s.points.J[p], t.points.J[p]));
    EXPECT_TRUE(same_bits(s.points.mass[p], t.points.mass[p]));
    EXPECT_TRUE(same_bits(s.points.volume0[p], t.points.volume0[p]));
    EXPECT_TRUE(same_bits(s.points.sigma[p].xx, t.points.sigma[p].xx));
    EXPECT_TRUE(same_bits(s.points.sigma[p].zz, t.points.sigma[p].zz));
    EXPECT_TRUE(same_bits(s.points.sigma[p].xz, t.points.sigma[p].xz));
    EXPECT_TRUE(same_bits(s.points.sigma[p].yy, t.points.sigma[p].yy));
    EXPECT_TRUE(same_bits(s.points.eps_p[p], t.points.eps_p[p]));
    EXPECT_TRUE(same_bits(s.points.opening[p], t.points.opening[p]));
    EXPECT_EQ(s.points.material[p], t.points.material[p]);
    EXPECT_EQ(s.points.zone[p], t.points.zone[p]);
    EXPECT_EQ(s.points.id[p], t.points.id[p]);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 2; ++j) {
        EXPECT_TRUE(same_bits(s.points.domain[p](i, j), t.points.domain[p](i, j)));
      }
    }
  }
  ASSERT_EQ(s.walls.size(), t.walls.size());
  for (std::size_t w = 0; w < s.walls.size(); ++w) {
    const auto& u = s.walls[w];
    const auto& v = t.walls[w];
    EXPECT_EQ(u.wall.name, v.wall.name);
    EXPECT_EQ(u.wall.axis, v.wall.axis);
    EXPECT_TRUE(same_bits(u.wall.position, v.wall.position));
    EXPECT_EQ(u.wall.material_side, v.wall.material_side);
    EXPECT_EQ(u.wall.kind, v.wall.kind);
    EXPECT_TRUE(same_bits(u.wall.friction_coefficient, v.wall.friction_coefficient));
    EXPECT_EQ(u.wall.friction_follows_reaction, v.wall.friction_follows_reaction);
    EXPECT_TRUE(same_bits(u.wall.normal_velocity, v.wall.normal_velocity));
    EXPECT_TRUE(same_bits(u.wall.removal_time, v.wall.removal_time));
    EXPECT_TRUE(same_bits(u.wall.holding_cohesion, v.wall.holding_cohesion));
    EXPECT_TRUE(same_bits(u.wall.holding_tan_friction, v.wall.holding_tan_friction));
    EXPECT_EQ(u.node_line, v.node_line);
    EXPECT_EQ(u.active, v.active);
    EXPECT_TRUE(same_bits(u.normal_force, v.normal_force));
    EXPECT_TRUE(same_bits(u.dissipated, v.dissipated));
    EXPECT_TRUE(same_bits(u.work, v.work));
  }
  EXPECT_EQ(a.relaxation.n_steps, b.relaxation.n_steps);
  EXPECT_TRUE(same_bits(a.relaxation.out_of_balance, b.relaxation.out_of_balance));
  EXPECT_TRUE(same_bits(a.relaxation.tolerance, b.relaxation.tolerance));
  EXPECT_EQ(a.relaxation.converged, b.relaxation.converged);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t k = 0; k < a.samples.size(); ++k) {
    SCOPED_TRACE("sample " + std::to_string(k));
    const auto& u = a.samples[k];
    const auto& v = b.samples[k];
    EXPECT_TRUE(same_bits(u.time, v.time));
    EXPECT_EQ(u.step, v.step);
    EXPECT_TRUE(same_bits(u.time_step, v.time_step));
    EXPECT_TRUE(same_bits(u.fronts.front, v.fronts.front));
    EXPECT_TRUE(same_bits(u.fronts.mass99, v.fronts.mass99));
    EXPECT_TRUE(same_bits(u.fronts.farthest, v.fronts.farthest));
    EXPECT_TRUE(same_bits(u.max_speed, v.max_speed));
    EXPECT_TRUE(same_bits(u.energies.kinetic, v.energies.kinetic));
    EXPECT_TRUE(same_bits(u.energies.potential, v.energies.potential));
    EXPECT_TRUE(same_bits(u.energies.elastic, v.energies.elastic));
    EXPECT_TRUE(same_bits(u.energies.internal_work, v.energies.internal_work));
    EXPECT_TRUE(same_bits(u.energies.plastic_dissipation, v.energies.plastic_dissipation));
    EXPECT_TRUE(same_bits(u.energies.contact_dissipation, v.energies.contact_dissipation));
    EXPECT_TRUE(same_bits(u.energies.transfer_dissipation, v.energies.transfer_dissipation));
    EXPECT_TRUE(same_bits(u.energies.gravity_work, v.energies.gravity_work));
    EXPECT_TRUE(same_bits(u.energies.residual, v.energies.residual));
    EXPECT_TRUE(same_bits(u.static_area, v.static_area));
    EXPECT_TRUE(same_bits(u.flowing_area, v.flowing_area));
    EXPECT_TRUE(same_bits(u.total_volume, v.total_volume));
    EXPECT_TRUE(same_bits(u.grid_mass_error, v.grid_mass_error));
  }
  EXPECT_TRUE(same_bits(a.initial_mass, b.initial_mass));
  EXPECT_TRUE(same_bits(a.initial_volume, b.initial_volume));
  EXPECT_TRUE(same_bits(a.source_top.x(), b.source_top.x()));
  EXPECT_TRUE(same_bits(a.source_top.y(), b.source_top.y()));
  EXPECT_TRUE(same_bits(a.next_sample_time, b.next_sample_time));
  EXPECT_TRUE(same_bits(a.next_frame_time, b.next_frame_time));
  EXPECT_TRUE(same_bits(a.next_checkpoint_time, b.next_checkpoint_time));
  EXPECT_TRUE(same_bits(a.cost.wall_s, b.cost.wall_s));
  EXPECT_TRUE(same_bits(a.cost.cpu_s, b.cost.cpu_s));
  EXPECT_EQ(a.cost.sessions, b.cost.sessions);
  ASSERT_EQ(a.outputs.frames.size(), b.outputs.frames.size());
  for (std::size_t k = 0; k < a.outputs.frames.size(); ++k) {
    EXPECT_TRUE(same_bits(a.outputs.frames[k].time, b.outputs.frames[k].time));
    EXPECT_EQ(a.outputs.frames[k].file, b.outputs.frames[k].file);
    EXPECT_EQ(a.outputs.frames[k].part, b.outputs.frames[k].part);
  }
  EXPECT_EQ(a.outputs.n_frames, b.outputs.n_frames);
  EXPECT_TRUE(same_bits(a.outputs.last_frame_time, b.outputs.last_frame_time));
  ASSERT_EQ(a.outputs.profile_rows.size(), b.outputs.profile_rows.size());
  for (std::size_t k = 0; k < a.outputs.profile_rows.size(); ++k) {
    ASSERT_EQ(b.outputs.profile_rows[k].size(), 4u);
    for (int c = 0; c < 4; ++c) EXPECT_TRUE(same_bits(a.outputs.profile_rows[k][c], b.outputs.profile_rows[k][c]));
  }
}

// The offset of the 8 bytes of `value` (little-endian, as HDF5 stores IEEE doubles here) in `bytes`.
std::size_t offset_of(const std::string& bytes, double value) {
  char pattern[sizeof value];
  std::memcpy(pattern, &value, sizeof value);
  const std::size_t at = bytes.find(std::string(pattern, sizeof value));
  EXPECT_NE(at, std::string::npos) << "the value " << value << " is not in the file";
  EXPECT_EQ(bytes.find(std::string(pattern, sizeof value), at + 1), std::string::npos) << "found twice";
  return at;
}

void write_bytes(const std::filesystem::path& file, const std::string& bytes) {
  std::ofstream stream(file, std::ios::binary | std::ios::trunc);
  stream.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Reading `file` must throw a CheckpointError whose message names the file and says `why`.
void expect_refused(const std::filesystem::path& file, const std::string& why) {
  try {
    read_checkpoint(file);
    FAIL() << "read a damaged checkpoint as if it were good (" << why << ")";
  } catch (const CheckpointError& error) {
    const std::string message = error.what();
    EXPECT_EQ(error.file(), file);
    EXPECT_NE(message.find(file.string()), std::string::npos) << message;
    EXPECT_NE(message.find(why), std::string::npos) << message;
  }
}

TEST(Checkpoint, EveryFieldComesBackBitForBit) {
  TemporaryFolder folder;
  const Checkpoint written = example_checkpoint(5);
  write_checkpoint(folder / "checkpoint.h5", written);
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"checkpoint.h5"});  // no temporary left
  expect_same(written, read_checkpoint(folder / "checkpoint.h5"));
}

TEST(Checkpoint, EmptyTablesComeBackEmpty) {
  // No walls, no samples, no frames, no profile rows: zero-row datasets, which cannot be chunked.
  TemporaryFolder folder;
  Checkpoint written = example_checkpoint(1);
  written.simulation.walls.clear();
  written.samples.clear();
  written.outputs = {};
  written.provenance.resumed_from.clear();
  write_checkpoint(folder / "checkpoint.h5", written);
  expect_same(written, read_checkpoint(folder / "checkpoint.h5"));
}

TEST(Checkpoint, ReplacesThePreviousOne) {
  TemporaryFolder folder;
  Checkpoint first = example_checkpoint(40);
  write_checkpoint(folder / "checkpoint.h5", first);
  Checkpoint second = example_checkpoint(3);
  second.status = RunStatus::running;
  second.simulation.n_steps = 7;
  write_checkpoint(folder / "checkpoint.h5", second);
  expect_same(second, read_checkpoint(folder / "checkpoint.h5"));
  EXPECT_EQ(folder.entries(), std::vector<std::string>{"checkpoint.h5"});
}

TEST(Checkpoint, EveryStatusIsKept) {
  TemporaryFolder folder;
  for (const RunStatus status : {RunStatus::running, RunStatus::interrupted, RunStatus::failed, RunStatus::finished}) {
    Checkpoint checkpoint = example_checkpoint(1);
    checkpoint.status = status;
    write_checkpoint(folder / "checkpoint.h5", checkpoint);
    EXPECT_EQ(read_checkpoint(folder / "checkpoint.h5").status, status) << to_string(status);
  }
}

TEST(Checkpoint, AMissingFolderIsAnOutputErrorAndAMissingFileACheckpointError) {
  TemporaryFolder folder;
  EXPECT_THROW(write_checkpoint(folder / "no_such_folder" / "checkpoint.h5", example_checkpoint(1)), OutputError);
  expect_refused(folder / "checkpoint.h5", "no such file");
}

TEST(Checkpoint, AnotherFormatVersionIsRefusedNamingItAndTheRunoutThatWroteIt) {
  TemporaryFolder folder;
  Checkpoint written = example_checkpoint(3);
  written.provenance.version = "0.0.9";
  written.provenance.git_revision = "0123456789ab";
  write_checkpoint(folder / "checkpoint.h5", written);
  for (const std::int64_t other : {std::int64_t{checkpoint_format_version - 1}, std::int64_t{checkpoint_format_version + 1}}) {
    testing::set_format_version(folder / "checkpoint.h5", other);
    try {
      read_checkpoint(folder / "checkpoint.h5");
      FAIL() << "read format " << other << " as if it were " << checkpoint_format_version;
    } catch (const CheckpointVersionError& error) {
      const std::string message = error.what();
      EXPECT_EQ(error.version(), other);
      EXPECT_EQ(error.file(), folder / "checkpoint.h5");
      EXPECT_NE(message.find("written in checkpoint format " + std::to_string(other) +
                             " by runout 0.0.9 (git 0123456789ab)"),
                std::string::npos)
          << message;
      EXPECT_NE(message.find("reads format " + std::to_string(checkpoint_format_version) + " only"), std::string::npos)
          << message;
    }
  }
  testing::set_format_version(folder / "checkpoint.h5", checkpoint_format_version);  // whole again
  expect_same(written, read_checkpoint(folder / "checkpoint.h5"));
}

TEST(Checkpoint, GarbageIsRefused) {
  TemporaryFolder folder;
  std::mt19937 random(12345);
  std::string bytes(4096, '\0');
  for (char& byte : bytes) byte = static_cast<char>(random() & 0xff);
  write_bytes(folder / "checkpoint.h5", bytes);
  expect_refused(folder / "checkpoint.h5", "not an HDF5 file");
  write_bytes(folder / "checkpoint.h5", "");
  expect_refused(folder / "checkpoint.h5", "not an HDF5 file");
}

TEST(Checkpoint, ATruncatedFileIsRefusedAtAnyLength) {
  TemporaryFolder folder;
  write_checkpoint(folder / "good.h5", example_checkpoint(200));
  const std::string bytes = read_whole_file(folder / "good.h5");
  ASSERT_GT(bytes.size(), 10000u);  // 200 points x 26 doubles alone are 41.6 kB
  // What a torn write would leave: the first bytes only. The HDF5 signature is 8 bytes, so fewer
  // is "not HDF5"; with the signature, the superblock's end-of-file address exceeds the size.
  for (const std::size_t length : {std::size_t{4}, std::size_t{100}, bytes.size() / 2, bytes.size() - 1}) {
    SCOPED_TRACE("first " + std::to_string(length) + " of " + std::to_string(bytes.size()) + " bytes");
    write_bytes(folder / "checkpoint.h5", bytes.substr(0, length));
    expect_refused(folder / "checkpoint.h5", "not a readable runout checkpoint");
  }
}

TEST(Checkpoint, AFlippedBitInThePointsIsCaughtByTheChecksum) {
  TemporaryFolder folder;
  const Checkpoint written = example_checkpoint(20);
  write_checkpoint(folder / "good.h5", written);
  std::string bytes = read_whole_file(folder / "good.h5");
  // sigma_xz of point 7: a value the file holds once; its lowest mantissa bit flipped is a
  // plausible stress, which only the Fletcher-32 checksum of /points/sigma can tell from the truth.
  bytes[offset_of(bytes, marker(8, 7, 2))] ^= 0x01;
  write_bytes(folder / "checkpoint.h5", bytes);
  expect_refused(folder / "checkpoint.h5", "Fletcher32");
}

TEST(Checkpoint, AFlippedBitInTheClockIsCaughtByTheMetadataChecksum) {
  TemporaryFolder folder;
  write_checkpoint(folder / "good.h5", example_checkpoint(20));
  std::string bytes = read_whole_file(folder / "good.h5");
  // The attribute /time_s lives in the root group's object header, checksummed in the 1.10 format.
  bytes[offset_of(bytes, 98765.4321)] ^= 0x01;
  write_bytes(folder / "checkpoint.h5", bytes);
  expect_refused(folder / "checkpoint.h5", "checksum");
}

TEST(Checkpoint, AProcessKilledWhileWritingLeavesTheLastCompleteCheckpoint) {
  // A child rewrites the checkpoint in a loop, each time with one more step counted, and is killed
  // at 10 moments spread over its writes; after each kill the file must read back whole, as the
  // child wrote it at some step.
  TemporaryFolder folder;
  const auto file = folder / "checkpoint.h5";
  Checkpoint base = example_checkpoint(20000);  // about 4 MB, so that a kill often lands mid-write
  write_checkpoint(file, base);
  std::mt19937 random(2024);
  std::uniform_int_distribution<int> delay_ms(5, 120);
  for (int kill = 0; kill < 10; ++kill) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      Checkpoint checkpoint = base;
      for (long step = 1;; ++step) {
        checkpoint.simulation.n_steps = step;
        write_checkpoint(file, checkpoint);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms(random)));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status));
    Checkpoint found;
    ASSERT_NO_THROW(found = read_checkpoint(file)) << "kill " << kill;
    base.simulation.n_steps = found.simulation.n_steps;  // whichever write completed last
    expect_same(base, found);
    for (const auto& name : folder.entries()) {  // the killed write's temporary, if any, is hidden
      EXPECT_TRUE(name == "checkpoint.h5" || name.rfind(".checkpoint.h5.tmp.", 0) == 0) << name;
    }
  }
}

}  // namespace
}  // namespace runout::io
