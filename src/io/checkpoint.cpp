#include "io/checkpoint.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdint>
#include <system_error>
#include <utility>

#include "io/atomic_file.hpp"
#include "io/output_error.hpp"

namespace runout::io {
namespace {

constexpr const char* format_name = "runout checkpoint";

// Any failure inside this file; the API turns it into OutputError (write) or CheckpointError (read).
class Failure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// With H5E_WALK_UPWARD the first entry is the most specific: the reason itself ("truncated
// file: eof = ...", "file signature not found", "data error detected by Fletcher32 checksum").
herr_t keep_innermost(unsigned n, const H5E_error2_t* error, void* data) {
  if (n == 0 && error->desc != nullptr) *static_cast<std::string*>(data) = error->desc;
  return 0;
}

[[noreturn]] void fail(const std::string& what) {
  std::string reason;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, keep_innermost, &reason);
  H5Eclear2(H5E_DEFAULT);
  throw Failure(reason.empty() ? what : what + " (" + reason + ")");
}

void check(herr_t status, const std::string& what) {
  if (status < 0) fail(what);
}

// HDF5 prints its error stack to stderr by default; library code prints nothing, so the stack is
// silenced for the duration of a call and read back into the exception's message instead.
class QuietErrors {
 public:
  QuietErrors() {
    H5Eget_auto2(H5E_DEFAULT, &function_, &data_);
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
  ~QuietErrors() { H5Eset_auto2(H5E_DEFAULT, function_, data_); }
  QuietErrors(const QuietErrors&) = delete;
  QuietErrors& operator=(const QuietErrors&) = delete;

 private:
  H5E_auto2_t function_ = nullptr;
  void* data_ = nullptr;
};

// An HDF5 identifier closed when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close_function)(hid_t), const std::string& what) : id_(id), close_(close_function) {
    if (id_ < 0) fail(what);
  }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(Handle&& other) noexcept : id_(std::exchange(other.id_, -1)), close_(other.close_) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle& operator=(Handle&&) = delete;
  operator hid_t() const { return id_; }
  // Closing a file flushes it: its failure must be reported, not ignored as in the destructor.
  void close(const std::string& what) {
    const herr_t status = close_(id_);
    id_ = -1;
    check(status, what);
  }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

template <class T>
struct Stored;
template <>
struct Stored<double> {
  static hid_t memory() { return H5T_NATIVE_DOUBLE; }
  static hid_t file() { return H5T_IEEE_F64LE; }
  static constexpr H5T_class_t kind = H5T_FLOAT;
};
template <>
struct Stored<std::int32_t> {
  static hid_t memory() { return H5T_NATIVE_INT32; }
  static hid_t file() { return H5T_STD_I32LE; }
  static constexpr H5T_class_t kind = H5T_INTEGER;
};
template <>
struct Stored<std::int64_t> {
  static hid_t memory() { return H5T_NATIVE_INT64; }
  static hid_t file() { return H5T_STD_I64LE; }
  static constexpr H5T_class_t kind = H5T_INTEGER;
};

Handle text_type() {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose, "string type");
  check(H5Tset_size(type, H5T_VARIABLE), "string type");
  check(H5Tset_cset(type, H5T_CSET_UTF8), "string type");
  return type;
}

// ---- writing ----------------------------------------------------------------------------------

Handle create_group(hid_t parent, const char* name) {
  return Handle(H5Gcreate2(parent, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose,
                std::string("cannot create group ") + name);
}

template <class T>
void set_scalar(hid_t object, const char* name, T value) {
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar dataspace");
  Handle attribute(H5Acreate2(object, name, Stored<T>::file(), space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                   std::string("cannot create attribute ") + name);
  check(H5Awrite(attribute, Stored<T>::memory(), &value), std::string("cannot write attribute ") + name);
}

void set_real(hid_t object, const char* name, double value) { set_scalar<double>(object, name, value); }
void set_integer(hid_t object, const char* name, std::int64_t value) { set_scalar<std::int64_t>(object, name, value); }

void set_text(hid_t object, const char* name, const std::string& value) {
  Handle type = text_type();
  Handle space(H5Screate(H5S_SCALAR), H5Sclose, "scalar dataspace");
  Handle attribute(H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose,
                   std::string("cannot create attribute ") + name);
  const char* text = value.c_str();
  check(H5Awrite(attribute, type, &text), std::string("cannot write attribute ") + name);
}

// A rows x columns table, row-major, in chunks of at most 64 KiB each with a Fletcher-32 checksum
// (a zero-row dataset cannot be chunked and holds nothing to check). `fill(first, count, out)`
// writes rows first .. first + count - 1 into out (count * columns values): the table passes
// through one chunk-sized buffer, chunk by chunk, so that writing a field of the points never
// holds a second copy of it (docs/performance.md, "Memory per point").
template <class T, class Fill>
void write_table(hid_t parent, const char* name, hsize_t rows, hsize_t columns, Fill&& fill,
                 const std::string& units = "", const std::string& column_names = "") {
  const int rank = columns == 1 ? 1 : 2;
  const hsize_t dims[2] = {rows, columns};
  Handle space(H5Screate_simple(rank, dims, nullptr), H5Sclose, std::string("dataspace of ") + name);
  Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose, "dataset properties");
  constexpr hsize_t chunk_bytes = 1 << 16;  // small, so that the buffer and HDF5's filter and cache hold little
  const hsize_t chunk_rows = std::clamp<hsize_t>(chunk_bytes / (columns * sizeof(T)), 1, std::max<hsize_t>(rows, 1));
  if (rows > 0) {
    const hsize_t chunk[2] = {chunk_rows, columns};
    check(H5Pset_chunk(properties, rank, chunk), "chunked layout");
    check(H5Pset_fletcher32(properties), "Fletcher-32 filter");
  }
  Handle dataset(H5Dcreate2(parent, name, Stored<T>::file(), space, H5P_DEFAULT, properties, H5P_DEFAULT), H5Dclose,
                 std::string("cannot create dataset ") + name);
  if (rows > 0) {
    std::vector<T> buffer(std::min(rows, chunk_rows) * columns);
    for (hsize_t first = 0; first < rows; first += chunk_rows) {
      const hsize_t count = std::min(chunk_rows, rows - first);
      fill(first, count, buffer.data());
      const hsize_t start[2] = {first, 0};
      const hsize_t block[2] = {count, columns};
      check(H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, block, nullptr), "hyperslab");
      Handle memory(H5Screate_simple(rank, block, nullptr), H5Sclose, std::string("memory dataspace of ") + name);
      check(H5Dwrite(dataset, Stored<T>::memory(), memory, space, H5P_DEFAULT, buffer.data()),
            std::string("cannot write dataset ") + name);
    }
  }
  if (!units.empty()) set_text(dataset, "units", units);
  if (!column_names.empty()) set_text(dataset, "columns", column_names);
}

// A table whose rows are the values (columns == 1) or consecutive groups of `columns` values.
template <class T>
void write_array(hid_t parent, const char* name, const std::vector<T>& values, hsize_t columns,
                 const std::string& units = "", const std::string& column_names = "") {
  write_table<T>(
      parent, name, values.size() / columns, columns,
      [&](hsize_t first, hsize_t count, T* out) {
        std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(first * columns), count * columns, out);
      },
      units, column_names);
}

void write_texts(hid_t parent, const char* name, const std::vector<std::string>& values) {
  Handle type = text_type();
  const hsize_t dims[1] = {values.size()};
  Handle space(H5Screate_simple(1, dims, nullptr), H5Sclose, std::string("dataspace of ") + name);
  Handle dataset(H5Dcreate2(parent, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Dclose,
                 std::string("cannot create dataset ") + name);
  std::vector<const char*> texts;
  for (const auto& value : values) texts.push_back(value.c_str());
  if (!texts.empty()) {
    check(H5Dwrite(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, texts.data()),
          std::string("cannot write dataset ") + name);
  }
}

// The rows of a field of the points, for write_table.
void write_vectors(hid_t parent, const char* name, const std::vector<Vec2>& values, const std::string& units) {
  write_table<double>(parent, name, values.size(), 2, [&](hsize_t first, hsize_t count, double* out) {
    for (hsize_t k = first; k < first + count; ++k, out += 2) {
      out[0] = values[k].x();
      out[1] = values[k].y();
    }
  }, units, "x z");
}

void write_matrices(hid_t parent, const char* name, const std::vector<Mat2>& values, const std::string& units) {
  write_table<double>(parent, name, values.size(), 4, [&](hsize_t first, hsize_t count, double* out) {
    for (hsize_t k = first; k < first + count; ++k, out += 4) {  // row-major: xx, xz, zx, zz
      out[0] = values[k](0, 0);
      out[1] = values[k](0, 1);
      out[2] = values[k](1, 0);
      out[3] = values[k](1, 1);
    }
  }, units, "xx xz zx zz");
}

void write_stresses(hid_t parent, const char* name, const std::vector<Sym3>& values, const std::string& units) {
  write_table<double>(parent, name, values.size(), 4, [&](hsize_t first, hsize_t count, double* out) {
    for (hsize_t k = first; k < first + count; ++k, out += 4) {  // xx, zz, xz, yy as in Sym3 and the frames
      out[0] = values[k].xx;
      out[1] = values[k].zz;
      out[2] = values[k].xz;
      out[3] = values[k].yy;
    }
  }, units, "xx zz xz yy");
}

// The Recorder's samples as columns named as in timeseries.csv (plus internal work, which the CSV
// leaves out); the step count is stored apart as an integer.
using SampleField = double& (*)(metrics::Sample&);
const std::pair<const char*, SampleField> sample_columns[] = {
    {"time_s", [](metrics::Sample& s) -> double& { return s.time; }},
    {"time_step_s", [](metrics::Sample& s) -> double& { return s.time_step; }},
    {"front_m", [](metrics::Sample& s) -> double& { return s.fronts.front; }},
    {"front_mass99_m", [](metrics::Sample& s) -> double& { return s.fronts.mass99; }},
    {"farthest_point_m", [](metrics::Sample& s) -> double& { return s.fronts.farthest; }},
    {"max_speed_m_s", [](metrics::Sample& s) -> double& { return s.max_speed; }},
    {"kinetic_J_m", [](metrics::Sample& s) -> double& { return s.energies.kinetic; }},
    {"potential_J_m", [](metrics::Sample& s) -> double& { return s.energies.potential; }},
    {"elastic_J_m", [](metrics::Sample& s) -> double& { return s.energies.elastic; }},
    {"internal_work_J_m", [](metrics::Sample& s) -> double& { return s.energies.internal_work; }},
    {"plastic_dissipation_J_m", [](metrics::Sample& s) -> double& { return s.energies.plastic_dissipation; }},
    {"contact_dissipation_J_m", [](metrics::Sample& s) -> double& { return s.energies.contact_dissipation; }},
    {"transfer_dissipation_J_m", [](metrics::Sample& s) -> double& { return s.energies.transfer_dissipation; }},
    {"gravity_work_J_m", [](metrics::Sample& s) -> double& { return s.energies.gravity_work; }},
    {"energy_residual_J_m", [](metrics::Sample& s) -> double& { return s.energies.residual; }},
    {"static_area_m2", [](metrics::Sample& s) -> double& { return s.static_area; }},
    {"flowing_area_m2", [](metrics::Sample& s) -> double& { return s.flowing_area; }},
    {"total_volume_m2", [](metrics::Sample& s) -> double& { return s.total_volume; }},
    {"grid_mass_error", [](metrics::Sample& s) -> double& { return s.grid_mass_error; }},
};

void write_points(hid_t file, const core::Points& points) {
  Handle group = create_group(file, "points");
  write_vectors(group, "x", points.x, "m");
  write_vectors(group, "x_start", points.x_start, "m");
  write_vectors(group, "v", points.v, "m/s");
  write_matrices(group, "C", points.C, "1/s");
  write_array(group, "J", points.J, 1, "1 (volume ratio V / V0)");
  write_array(group, "mass", points.mass, 1, "kg/m");
  write_array(group, "volume0", points.volume0, 1, "m2");
  write_stresses(group, "sigma", points.sigma, "Pa");
  write_array(group, "eps_p", points.eps_p, 1, "1");
  write_array(group, "opening", points.opening, 1, "1 (volumetric strain opened at the tension cut-off)");
  write_array(group, "material", points.material, 1, "index into the scene's materials");
  write_array(group, "zone", points.zone, 1, "index into the scene's zones");
  write_array(group, "id", points.id, 1, "the point's number (seeding order, then split halves)");
  write_matrices(group, "domain", points.domain, "m (edges of the point's share of material, columns)");
}

void write_walls(hid_t file, const std::vector<core::WallState>& walls) {
  Handle group = create_group(file, "walls");
  std::vector<std::string> name, kind;
  std::vector<std::int32_t> axis, material_side, node_line, active, friction_follows_reaction;
  std::vector<double> position, friction, normal_velocity, removal_time, holding_cohesion, holding_tan_friction;
  std::vector<double> normal_force, dissipated, work;
  for (const auto& state : walls) {
    const auto& wall = state.wall;
    name.push_back(wall.name);
    kind.push_back(wall.kind == domain::WallKind::mirror ? "mirror" : "contact");
    axis.push_back(wall.axis);
    material_side.push_back(wall.material_side);
    node_line.push_back(state.node_line);
    active.push_back(state.active ? 1 : 0);
    position.push_back(wall.position);
    friction.push_back(wall.friction_coefficient);
    friction_follows_reaction.push_back(wall.friction_follows_reaction ? 1 : 0);
    normal_velocity.push_back(wall.normal_velocity);
    removal_time.push_back(wall.removal_time);
    holding_cohesion.push_back(wall.holding_cohesion);
    holding_tan_friction.push_back(wall.holding_tan_friction);
    normal_force.push_back(state.normal_force);
    dissipated.push_back(state.dissipated);
    work.push_back(state.work);
  }
  write_texts(group, "name", name);
  write_texts(group, "kind", kind);
  write_array(group, "axis", axis, 1, "0: x = position, 1: z = position");
  write_array(group, "material_side", material_side, 1, "+1: material at larger coordinates, -1: smaller");
  write_array(group, "position_m", position, 1);
  write_array(group, "friction_coefficient", friction, 1);
  write_array(group, "friction_follows_reaction", friction_follows_reaction, 1,
              "1: the friction is shared among the nodes the normal reaction reaches (base.friction_nodes)");
  write_array(group, "normal_velocity_m_s", normal_velocity, 1);
  write_array(group, "removal_time_s", removal_time, 1);
  write_array(group, "holding_cohesion_Pa", holding_cohesion, 1,
              "the most shear the wall holds the material with is holding_cohesion + holding_tan_friction * "
              "sigma_n (inf: held whatever it takes)");
  write_array(group, "holding_tan_friction", holding_tan_friction, 1);
  write_array(group, "node_line", node_line, 1, "grid index of the wall line");
  write_array(group, "active", active, 1, "1: in place, 0: removed");
  write_array(group, "normal_force_N_m", normal_force, 1);
  write_array(group, "dissipated_J_m", dissipated, 1);
  write_array(group, "work_J_m", work, 1);
}

void write_samples(hid_t file, const Checkpoint& checkpoint) {
  std::vector<metrics::Sample> samples = checkpoint.samples;  // a copy: sample_columns name fields by reference
  Handle recorder = create_group(file, "recorder");
  set_real(recorder, "initial_mass_kg_m", checkpoint.initial_mass);
  set_real(recorder, "initial_volume_m2", checkpoint.initial_volume);
  set_real(recorder, "source_top_x_m", checkpoint.source_top.x());
  set_real(recorder, "source_top_z_m", checkpoint.source_top.y());
  Handle group = create_group(recorder, "samples");
  std::vector<std::int64_t> steps;
  for (const auto& sample : samples) steps.push_back(sample.step);
  write_array(group, "step", steps, 1);
  std::vector<double> column(samples.size());
  for (const auto& [name, field] : sample_columns) {
    for (std::size_t k = 0; k < samples.size(); ++k) column[k] = field(samples[k]);
    write_array(group, name, column, 1);
  }
}

void write_outputs(hid_t file, const WrittenOutputs& outputs) {
  Handle group = create_group(file, "outputs");
  set_integer(group, "n_frames", outputs.n_frames);
  set_real(group, "last_frame_time_s", outputs.last_frame_time);
  Handle frames = create_group(group, "frames");
  std::vector<double> time;
  std::vector<std::int32_t> part;
  std::vector<std::string> name;
  for (const auto& frame : outputs.frames) {
    time.push_back(frame.time);
    part.push_back(frame.part);
    name.push_back(frame.file);
  }
  write_array(frames, "time_s", time, 1);
  write_array(frames, "part", part, 1);
  write_texts(frames, "file", name);
  std::vector<double> rows;
  for (const auto& row : outputs.profile_rows) {
    if (row.size() != 4) throw Failure("a profile row holds " + std::to_string(row.size()) + " values, not 4");
    rows.insert(rows.end(), row.begin(), row.end());
  }
  write_array(group, "profiles", rows, 4, "", "time_s x_m thickness_m surface_m");
}

void write_run(hid_t file, const Checkpoint& checkpoint) {
  Handle group = create_group(file, "run");
  set_text(group, "status", to_string(checkpoint.status));
  set_text(group, "stop_reason", checkpoint.stop_reason);
  set_real(group, "next_sample_time_s", checkpoint.next_sample_time);
  set_real(group, "next_frame_time_s", checkpoint.next_frame_time);
  set_real(group, "next_checkpoint_time_s", checkpoint.next_checkpoint_time);
  const auto& relaxation = checkpoint.relaxation;
  set_integer(group, "relaxation_steps", relaxation.n_steps);
  set_real(group, "relaxation_out_of_balance", relaxation.out_of_balance);
  set_real(group, "relaxation_tolerance", relaxation.tolerance);
  set_integer(group, "relaxation_converged", relaxation.converged ? 1 : 0);
  set_real(group, "wall_time_s", checkpoint.cost.wall_s);
  set_real(group, "cpu_time_s", checkpoint.cost.cpu_s);
  set_integer(group, "sessions", checkpoint.cost.sessions);
}

void write_root(hid_t file, const Checkpoint& checkpoint) {
  const auto& provenance = checkpoint.provenance;
  set_text(file, "format", format_name);
  set_integer(file, "format_version", checkpoint_format_version);
  set_text(file, "runout_version", provenance.version);
  set_text(file, "git_revision", provenance.git_revision);
  set_text(file, "config_hash", provenance.config_hash);
  set_text(file, "site_file", provenance.site_file);
  set_text(file, "command_line", provenance.command_line);
  set_text(file, "run_started_utc", provenance.date_utc);
  set_text(file, "resumed_from", provenance.resumed_from);
  set_text(file, "written_utc", checkpoint.written_utc);
  const auto& state = checkpoint.simulation;
  set_real(file, "time_s", state.time);
  set_integer(file, "n_steps", state.n_steps);
  set_real(file, "max_speed_m_s", state.max_speed);
  set_real(file, "grid_mass_error", state.grid_mass_error);
  set_real(file, "internal_work_J_m", state.internal_work);
  set_real(file, "potential_at_release_J_m", state.potential_at_release);
  set_real(file, "elastic_at_release_J_m", state.elastic_at_release);
  set_real(file, "kinetic_at_release_J_m", state.kinetic_at_release);
  set_real(file, "transfer_dissipation_J_m", state.transfer_dissipation);
  set_real(file, "total_mass_kg_m", state.total_mass);
  set_real(file, "initial_volume_m2", state.initial_volume);
  set_real(file, "energy_scale_J_m", state.energy_scale);
}

// ---- reading ----------------------------------------------------------------------------------

// Reads one file; `where` names the object in messages ("/points").
class Reader {
 public:
  Handle open_group(hid_t parent, const std::string& where, const char* name) const {
    require(H5Lexists(parent, name, H5P_DEFAULT), "group " + join(where, name));
    return Handle(H5Gopen2(parent, name, H5P_DEFAULT), H5Gclose, "cannot open group " + join(where, name));
  }

  template <class T>
  T scalar(hid_t object, const std::string& where, const char* name) const {
    Handle attribute = open_attribute(object, where, name);
    Handle type(H5Aget_type(attribute), H5Tclose, "attribute type");
    Handle space(H5Aget_space(attribute), H5Sclose, "attribute dataspace");
    if (H5Tget_class(type) != Stored<T>::kind || H5Sget_simple_extent_npoints(space) != 1) {
      throw Failure("attribute " + join(where, name) + " is not a single " +
                    (Stored<T>::kind == H5T_FLOAT ? "real number" : "integer"));
    }
    T value{};
    check(H5Aread(attribute, Stored<T>::memory(), &value), "cannot read attribute " + join(where, name));
    return value;
  }
  double real(hid_t object, const std::string& where, const char* name) const {
    return scalar<double>(object, where, name);
  }
  std::int64_t integer(hid_t object, const std::string& where, const char* name) const {
    return scalar<std::int64_t>(object, where, name);
  }

  std::string text(hid_t object, const std::string& where, const char* name) const {
    Handle attribute = open_attribute(object, where, name);
    Handle stored(H5Aget_type(attribute), H5Tclose, "attribute type");
    if (H5Tget_class(stored) != H5T_STRING || H5Tis_variable_str(stored) <= 0) {
      throw Failure("attribute " + join(where, name) + " is not a string");
    }
    Handle type = text_type();
    char* value = nullptr;
    check(H5Aread(attribute, type, &value), "cannot read attribute " + join(where, name));
    std::string out = value != nullptr ? value : "";
    H5free_memory(value);
    return out;
  }

  // A dataset of `columns` columns (1-D when 1) and `rows` rows (any when negative).
  template <class T>
  std::vector<T> array(hid_t parent, const std::string& where, const char* name, hsize_t columns,
                       long long rows = -1) const {
    const std::string path = join(where, name);
    Handle dataset = open_dataset(parent, path, name);
    Handle type(H5Dget_type(dataset), H5Tclose, "dataset type");
    if (H5Tget_class(type) != Stored<T>::kind) {
      throw Failure("dataset " + path + " holds " + (Stored<T>::kind == H5T_FLOAT ? "no real numbers" : "no integers"));
    }
    const hsize_t found_rows = checked_shape(dataset, path, columns, rows);
    std::vector<T> values(found_rows * columns);
    if (!values.empty()) {
      check(H5Dread(dataset, Stored<T>::memory(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
            "cannot read dataset " + path);
    }
    return values;
  }

  std::vector<std::string> texts(hid_t parent, const std::string& where, const char* name, long long rows) const {
    const std::string path = join(where, name);
    Handle dataset = open_dataset(parent, path, name);
    Handle stored(H5Dget_type(dataset), H5Tclose, "dataset type");
    if (H5Tget_class(stored) != H5T_STRING || H5Tis_variable_str(stored) <= 0) {
      throw Failure("dataset " + path + " holds no strings");
    }
    const hsize_t found_rows = checked_shape(dataset, path, 1, rows);
    std::vector<std::string> out;
    if (found_rows == 0) return out;
    Handle type = text_type();
    Handle space(H5Dget_space(dataset), H5Sclose, "dataspace of " + path);
    std::vector<char*> values(found_rows, nullptr);
    check(H5Dread(dataset, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), "cannot read dataset " + path);
    for (const char* value : values) out.emplace_back(value != nullptr ? value : "");
#if H5_VERSION_GE(1, 12, 0)
    H5Treclaim(type, space, H5P_DEFAULT, values.data());
#else
    H5Dvlen_reclaim(type, space, H5P_DEFAULT, values.data());
#endif
    return out;
  }

 private:
  // An object found missing (0) says so; a failure to look (negative: damaged metadata) says why.
  static void require(htri_t exists, const std::string& what) {
    if (exists < 0) fail("cannot look for " + what);
    if (exists == 0) throw Failure("no " + what);
  }

  static std::string join(const std::string& where, const char* name) {
    return (where == "/" ? "/" : where + "/") + name;
  }

  Handle open_attribute(hid_t object, const std::string& where, const char* name) const {
    require(H5Aexists(object, name), "attribute " + join(where, name));
    return Handle(H5Aopen(object, name, H5P_DEFAULT), H5Aclose, "cannot open attribute " + join(where, name));
  }

  Handle open_dataset(hid_t parent, const std::string& path, const char* name) const {
    require(H5Lexists(parent, name, H5P_DEFAULT), "dataset " + path);
    return Handle(H5Dopen2(parent, name, H5P_DEFAULT), H5Dclose, "cannot open dataset " + path);
  }

  static hsize_t checked_shape(hid_t dataset, const std::string& path, hsize_t columns, long long rows) {
    Handle space(H5Dget_space(dataset), H5Sclose, "dataspace of " + path);
    const int rank = H5Sget_simple_extent_ndims(space);
    hsize_t dims[2] = {0, 1};
    if (rank < 1 || rank > 2 || H5Sget_simple_extent_dims(space, dims, nullptr) < 0) {
      throw Failure("dataset " + path + " is not a table");
    }
    const hsize_t found_columns = rank == 2 ? dims[1] : 1;
    if ((columns == 1 && rank != 1) || (columns > 1 && rank != 2) || found_columns != columns) {
      throw Failure("dataset " + path + " has " + std::to_string(found_columns) + " columns, expected " +
                    std::to_string(columns));
    }
    if (rows >= 0 && dims[0] != static_cast<hsize_t>(rows)) {
      throw Failure("dataset " + path + " has " + std::to_string(dims[0]) + " rows, expected " + std::to_string(rows));
    }
    return dims[0];
  }
};

std::vector<Vec2> unflatten_vectors(const std::vector<double>& flat) {
  std::vector<Vec2> values(flat.size() / 2);
  for (std::size_t p = 0; p < values.size(); ++p) values[p] = Vec2(flat[2 * p], flat[2 * p + 1]);
  return values;
}

std::vector<Mat2> unflatten_matrices(const std::vector<double>& flat) {
  std::vector<Mat2> values(flat.size() / 4);
  for (std::size_t p = 0; p < values.size(); ++p) {
    values[p] << flat[4 * p], flat[4 * p + 1], flat[4 * p + 2], flat[4 * p + 3];  // row-major
  }
  return values;
}

std::vector<Sym3> unflatten_stresses(const std::vector<double>& flat) {
  std::vector<Sym3> values(flat.size() / 4);
  for (std::size_t p = 0; p < values.size(); ++p) {
    values[p] = {flat[4 * p], flat[4 * p + 1], flat[4 * p + 2], flat[4 * p + 3]};
  }
  return values;
}

core::Points read_points(const Reader& reader, hid_t file) {
  const std::string where = "/points";
  Handle group = reader.open_group(file, "/", "points");
  core::Points points;
  const auto x = reader.array<double>(group, where, "x", 2);
  const long long n = static_cast<long long>(x.size() / 2);
  points.x = unflatten_vectors(x);
  points.x_start = unflatten_vectors(reader.array<double>(group, where, "x_start", 2, n));
  points.v = unflatten_vectors(reader.array<double>(group, where, "v", 2, n));
  points.C = unflatten_matrices(reader.array<double>(group, where, "C", 4, n));
  points.J = reader.array<double>(group, where, "J", 1, n);
  points.mass = reader.array<double>(group, where, "mass", 1, n);
  points.volume0 = reader.array<double>(group, where, "volume0", 1, n);
  points.sigma = unflatten_stresses(reader.array<double>(group, where, "sigma", 4, n));
  points.eps_p = reader.array<double>(group, where, "eps_p", 1, n);
  points.opening = reader.array<double>(group, where, "opening", 1, n);
  points.material = reader.array<std::int32_t>(group, where, "material", 1, n);
  points.zone = reader.array<std::int32_t>(group, where, "zone", 1, n);
  points.id = reader.array<std::int32_t>(group, where, "id", 1, n);
  // Written since grid.split_spacing_cells (2026-12-21); before it no point split, and the edges
  // are taken as a square of the point's present area.
  if (H5Lexists(group, "domain", H5P_DEFAULT) > 0) {
    points.domain = unflatten_matrices(reader.array<double>(group, where, "domain", 4, n));
  } else {
    points.domain.resize(points.x.size());
    for (std::size_t p = 0; p < points.x.size(); ++p) {
      points.domain[p] = core::square_edges(points.volume(p));
    }
  }
  return points;
}

std::vector<core::WallState> read_walls(const Reader& reader, hid_t file) {
  const std::string where = "/walls";
  Handle group = reader.open_group(file, "/", "walls");
  const auto name = reader.texts(group, where, "name", -1);
  const long long n = static_cast<long long>(name.size());
  const auto kind = reader.texts(group, where, "kind", n);
  const auto axis = reader.array<std::int32_t>(group, where, "axis", 1, n);
  const auto material_side = reader.array<std::int32_t>(group, where, "material_side", 1, n);
  const auto position = reader.array<double>(group, where, "position_m", 1, n);
  const auto friction = reader.array<double>(group, where, "friction_coefficient", 1, n);
  // Written since base.friction_nodes (2026-12-20); a checkpoint from before holds the only friction
  // there was then, on the wall's line of nodes.
  const auto friction_follows_reaction =
      H5Lexists(group, "friction_follows_reaction", H5P_DEFAULT) > 0
          ? reader.array<std::int32_t>(group, where, "friction_follows_reaction", 1, n)
          : std::vector<std::int32_t>(static_cast<std::size_t>(n), 0);
  const auto normal_velocity = reader.array<double>(group, where, "normal_velocity_m_s", 1, n);
  const auto removal_time = reader.array<double>(group, where, "removal_time_s", 1, n);
  const auto holding_cohesion = reader.array<double>(group, where, "holding_cohesion_Pa", 1, n);
  const auto holding_tan_friction = reader.array<double>(group, where, "holding_tan_friction", 1, n);
  const auto node_line = reader.array<std::int32_t>(group, where, "node_line", 1, n);
  const auto active = reader.array<std::int32_t>(group, where, "active", 1, n);
  const auto normal_force = reader.array<double>(group, where, "normal_force_N_m", 1, n);
  const auto dissipated = reader.array<double>(group, where, "dissipated_J_m", 1, n);
  const auto work = reader.array<double>(group, where, "work_J_m", 1, n);
  std::vector<core::WallState> walls(name.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    auto& wall = walls[w].wall;
    wall.name = name[w];
    if (kind[w] != "mirror" && kind[w] != "contact") {
      throw Failure("wall '" + name[w] + "' has kind '" + kind[w] + "' (mirror or contact)");
    }
    wall.kind = kind[w] == "mirror" ? domain::WallKind::mirror : domain::WallKind::contact;
    wall.axis = axis[w];
    wall.material_side = material_side[w];
    wall.position = position[w];
    wall.friction_coefficient = friction[w];
    wall.friction_follows_reaction = friction_follows_reaction[w] != 0;
    wall.normal_velocity = normal_velocity[w];
    wall.removal_time = removal_time[w];
    wall.holding_cohesion = holding_cohesion[w];
    wall.holding_tan_friction = holding_tan_friction[w];
    walls[w].node_line = node_line[w];
    walls[w].active = active[w] != 0;
    walls[w].normal_force = normal_force[w];
    walls[w].dissipated = dissipated[w];
    walls[w].work = work[w];
  }
  return walls;
}

std::vector<metrics::Sample> read_samples(const Reader& reader, hid_t file, Checkpoint& checkpoint) {
  const std::string where = "/recorder/samples";
  Handle recorder = reader.open_group(file, "/", "recorder");
  checkpoint.initial_mass = reader.real(recorder, "/recorder", "initial_mass_kg_m");
  checkpoint.initial_volume = reader.real(recorder, "/recorder", "initial_volume_m2");
  checkpoint.source_top = Vec2(reader.real(recorder, "/recorder", "source_top_x_m"),
                               reader.real(recorder, "/recorder", "source_top_z_m"));
  Handle group = reader.open_group(recorder, "/recorder", "samples");
  const auto steps = reader.array<std::int64_t>(group, where, "step", 1);
  std::vector<metrics::Sample> samples(steps.size());
  for (std::size_t k = 0; k < samples.size(); ++k) samples[k].step = steps[k];
  for (const auto& [name, field] : sample_columns) {
    const auto column = reader.array<double>(group, where, name, 1, static_cast<long long>(samples.size()));
    for (std::size_t k = 0; k < samples.size(); ++k) field(samples[k]) = column[k];
  }
  return samples;
}

WrittenOutputs read_outputs(const Reader& reader, hid_t file) {
  const std::string where = "/outputs";
  Handle group = reader.open_group(file, "/", "outputs");
  WrittenOutputs outputs;
  outputs.n_frames = static_cast<int>(reader.integer(group, where, "n_frames"));
  outputs.last_frame_time = reader.real(group, where, "last_frame_time_s");
  Handle frames = reader.open_group(group, where, "frames");
  const auto time = reader.array<double>(frames, where + "/frames", "time_s", 1);
  const long long n = static_cast<long long>(time.size());
  const auto part = reader.array<std::int32_t>(frames, where + "/frames", "part", 1, n);
  const auto name = reader.texts(frames, where + "/frames", "file", n);
  for (std::size_t k = 0; k < time.size(); ++k) outputs.frames.push_back({time[k], name[k], part[k]});
  const auto rows = reader.array<double>(group, where, "profiles", 4);
  for (std::size_t k = 0; k + 4 <= rows.size(); k += 4) outputs.profile_rows.emplace_back(rows.begin() + k, rows.begin() + k + 4);
  return outputs;
}

RunStatus status_from(const std::string& text) {
  for (const RunStatus status : {RunStatus::running, RunStatus::interrupted, RunStatus::failed, RunStatus::finished}) {
    if (to_string(status) == text) return status;
  }
  throw Failure("attribute /run/status is '" + text + "' (running, interrupted, failed or finished)");
}

// A whole file of another format version: read_checkpoint names the file.
struct OtherVersion {
  std::int64_t version;
  std::string written_by;  // "runout 0.1.0 (git 28f1dfd...)", as the file says
};

Checkpoint read_content(const Reader& reader, hid_t file) {
  const std::string format = reader.text(file, "/", "format");
  if (format != format_name) throw Failure("attribute /format is '" + format + "', not '" + format_name + "'");
  const std::int64_t version = reader.integer(file, "/", "format_version");
  if (version != checkpoint_format_version) {
    // Every version so far (1-3) has these two attributes; a future one may not.
    std::string written_by = "an unknown runout";
    try {
      written_by = "runout " + reader.text(file, "/", "runout_version") + " (git " +
                   reader.text(file, "/", "git_revision") + ")";
    } catch (const Failure&) {
    }
    throw OtherVersion{version, written_by};
  }
  Checkpoint checkpoint;
  auto& provenance = checkpoint.provenance;
  provenance.version = reader.text(file, "/", "runout_version");
  provenance.git_revision = reader.text(file, "/", "git_revision");
  provenance.config_hash = reader.text(file, "/", "config_hash");
  provenance.site_file = reader.text(file, "/", "site_file");
  provenance.command_line = reader.text(file, "/", "command_line");
  provenance.date_utc = reader.text(file, "/", "run_started_utc");
  provenance.resumed_from = reader.text(file, "/", "resumed_from");
  checkpoint.written_utc = reader.text(file, "/", "written_utc");
  auto& state = checkpoint.simulation;
  state.time = reader.real(file, "/", "time_s");
  state.n_steps = reader.integer(file, "/", "n_steps");
  state.max_speed = reader.real(file, "/", "max_speed_m_s");
  state.grid_mass_error = reader.real(file, "/", "grid_mass_error");
  state.internal_work = reader.real(file, "/", "internal_work_J_m");
  state.potential_at_release = reader.real(file, "/", "potential_at_release_J_m");
  state.elastic_at_release = reader.real(file, "/", "elastic_at_release_J_m");
  state.kinetic_at_release = reader.real(file, "/", "kinetic_at_release_J_m");
  state.transfer_dissipation = reader.real(file, "/", "transfer_dissipation_J_m");
  state.total_mass = reader.real(file, "/", "total_mass_kg_m");
  state.initial_volume = reader.real(file, "/", "initial_volume_m2");
  state.energy_scale = reader.real(file, "/", "energy_scale_J_m");
  state.points = read_points(reader, file);
  state.walls = read_walls(reader, file);
  checkpoint.samples = read_samples(reader, file, checkpoint);
  checkpoint.outputs = read_outputs(reader, file);

  Handle run = reader.open_group(file, "/", "run");
  checkpoint.status = status_from(reader.text(run, "/run", "status"));
  checkpoint.stop_reason = reader.text(run, "/run", "stop_reason");
  checkpoint.next_sample_time = reader.real(run, "/run", "next_sample_time_s");
  checkpoint.next_frame_time = reader.real(run, "/run", "next_frame_time_s");
  checkpoint.next_checkpoint_time = reader.real(run, "/run", "next_checkpoint_time_s");
  auto& relaxation = checkpoint.relaxation;
  relaxation.n_steps = static_cast<int>(reader.integer(run, "/run", "relaxation_steps"));
  relaxation.out_of_balance = reader.real(run, "/run", "relaxation_out_of_balance");
  relaxation.tolerance = reader.real(run, "/run", "relaxation_tolerance");
  relaxation.converged = reader.integer(run, "/run", "relaxation_converged") != 0;
  checkpoint.cost.wall_s = reader.real(run, "/run", "wall_time_s");
  checkpoint.cost.cpu_s = reader.real(run, "/run", "cpu_time_s");
  checkpoint.cost.sessions = static_cast<int>(reader.integer(run, "/run", "sessions"));
  return checkpoint;
}

}  // namespace

std::string to_string(RunStatus status) {
  switch (status) {
    case RunStatus::running: return "running";
    case RunStatus::interrupted: return "interrupted";
    case RunStatus::failed: return "failed";
    case RunStatus::finished: return "finished";
  }
  return "unknown";
}

CheckpointError::CheckpointError(std::filesystem::path file, const std::string& message)
    : std::runtime_error(file.string() + ": " + message), file_(std::move(file)) {}

CheckpointVersionError::CheckpointVersionError(std::filesystem::path file, std::int64_t version,
                                               const std::string& written_by)
    : CheckpointError(std::move(file), "written in checkpoint format " + std::to_string(version) + " by " +
                                           written_by + "; this runout (" + RUNOUT_VERSION + ") reads format " +
                                           std::to_string(checkpoint_format_version) + " only"),
      version_(version) {}

void write_checkpoint(const std::filesystem::path& file, const Checkpoint& checkpoint) {
  write_checkpoint(file, checkpoint, checkpoint.simulation.points);
}

void write_checkpoint(const std::filesystem::path& file, const Checkpoint& checkpoint, const core::Points& points) {
  write_file_atomically(file, [&](const std::filesystem::path& temporary) {
    const QuietErrors quiet;
    try {
      // The HDF5 1.10 format: checksums on all metadata (superblock, object headers, chunk indexes).
      Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose, "file access properties");
      check(H5Pset_libver_bounds(access, H5F_LIBVER_V110, H5F_LIBVER_V110), "format version bounds");
      Handle out(H5Fcreate(temporary.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access), H5Fclose,
                 "cannot create " + temporary.string());
      write_root(out, checkpoint);
      write_run(out, checkpoint);
      write_points(out, points);
      write_walls(out, checkpoint.simulation.walls);
      write_samples(out, checkpoint);
      write_outputs(out, checkpoint.outputs);
      out.close("cannot close " + temporary.string());
    } catch (const Failure& failure) {
      throw OutputError(file, failure.what());
    }
  });
}

Checkpoint read_checkpoint(const std::filesystem::path& file) {
  std::error_code status;
  if (!std::filesystem::is_regular_file(file, status)) throw CheckpointError(file, "no such file");
  const QuietErrors quiet;
  try {
    if (H5Fis_hdf5(file.c_str()) <= 0) throw Failure("not an HDF5 file");
    Handle in(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "cannot open it as HDF5");
    const Reader reader;
    return read_content(reader, in);
  } catch (const OtherVersion& other) {
    throw CheckpointVersionError(file, other.version, other.written_by);
  } catch (const Failure& failure) {
    throw CheckpointError(file, std::string(failure.what()) + "; not a readable runout checkpoint");
  }
}

}  // namespace runout::io
