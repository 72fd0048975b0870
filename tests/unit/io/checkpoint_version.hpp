#pragma once
// Makes a whole checkpoint look written by another format version: the file is left as it is but
// for its root attribute format_version (what a checkpoint of an older or newer runout is).
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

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

// Rewrites one of the checkpoint's text attributes on its root (git_revision, config_hash, ...), as a
// checkpoint written by another runout or for another site would hold it.
inline void set_root_text(const std::filesystem::path& file, const char* name, const std::string& value) {
  const hid_t handle = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  if (handle < 0) throw std::runtime_error("cannot open " + file.string());
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const hid_t space = H5Screate(H5S_SCALAR);
  const bool deleted = H5Adelete(handle, name) >= 0;
  const hid_t attribute = deleted ? H5Acreate2(handle, name, type, space, H5P_DEFAULT, H5P_DEFAULT) : -1;
  const char* text = value.c_str();
  const herr_t written = attribute < 0 ? -1 : H5Awrite(attribute, type, &text);
  if (attribute >= 0) H5Aclose(attribute);
  H5Sclose(space);
  H5Tclose(type);
  H5Fclose(handle);
  if (written < 0) throw std::runtime_error(std::string("cannot set ") + name + " in " + file.string());
}

}  // namespace runout::io::testing
