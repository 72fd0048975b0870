#pragma once
// Makes a whole checkpoint look written by another format version: the file is left as it is but
// for its root attribute format_version (what a checkpoint of an older or newer runout is).
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>

namespace runout::io::testing {

inline void set_format_version(const std::filesystem::path& file, std::int64_t version) {
  const hid_t handle = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (handle < 0) throw std::runtime_error("cannot open " + file.string());
  const hid_t attribute = H5Aopen(handle, "format_version", H5P_DEFAULT);
  const herr_t written = attribute < 0 ? -1 : H5Awrite(attribute, H5T_NATIVE_INT64, &version);
  if (attribute >= 0) H5Aclose(attribute);
  H5Fclose(handle);
  if (written < 0) throw std::runtime_error("cannot set format_version in " + file.string());
}

}  // namespace runout::io::testing
