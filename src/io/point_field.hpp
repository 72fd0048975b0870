#pragma once
// Plain arrays the VTK writers take: io knows nothing of the solver's types. A field holds one
// tuple of values a point (or grid node), tuples stored one after another.
//
// Sections live in the x-z plane and are written as 3-D data with y = 0, so that ParaView shows
// them upright (x to the right, z up) with y, the out-of-plane direction of plane strain, as
// VTK's y. Vectors and stresses are mapped accordingly (see FieldKind), because ParaView only
// treats 3-component arrays as vectors (glyphs, magnitude) and 6-component arrays as symmetric
// tensors (eigenvalues, tensor glyphs).
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace runout::io {

enum class FieldKind {
  // One value a point, written as it is.
  scalar,
  // (v_x, v_z) a point, written as the 3-vector (v_x, 0, v_z).
  vector_xz,
  // A plane-strain symmetric tensor as runout stores it (material/tensor.hpp, Sym3):
  // (xx, zz, xz, yy) a point, written as VTK's 6-component symmetric tensor, whose order is
  // (XX, YY, ZZ, XY, YZ, XZ): (xx, yy, zz, 0, 0, xz). VTK's y is our out-of-plane direction, so
  // the in-plane shear is XZ and the two out-of-plane shears are zero.
  plane_strain_tensor,
  // n_components values a point, written as they are (e.g. a deformation gradient, F_xx, F_xz,
  // F_zx, F_zz, which is neither a vector nor symmetric).
  components,
};

struct PointField {
  std::string name;
  FieldKind kind = FieldKind::scalar;
  int n_components = 1;        // values a point as given: 1, 2, 4, or any for `components`
  std::vector<double> values;  // n_points * n_components
};

inline PointField scalar_field(std::string name, std::vector<double> values) {
  return {std::move(name), FieldKind::scalar, 1, std::move(values)};
}
inline PointField vector_xz_field(std::string name, std::vector<double> values_xz) {
  return {std::move(name), FieldKind::vector_xz, 2, std::move(values_xz)};
}
inline PointField plane_strain_tensor_field(std::string name, std::vector<double> values_xx_zz_xz_yy) {
  return {std::move(name), FieldKind::plane_strain_tensor, 4, std::move(values_xx_zz_xz_yy)};
}
inline PointField components_field(std::string name, int n_components, std::vector<double> values) {
  return {std::move(name), FieldKind::components, n_components, std::move(values)};
}

// One integer a point (material id, zone id, flags), written as a 32-bit integer array so that
// ParaView can threshold and colour by category.
struct IntegerField {
  std::string name;
  std::vector<std::int32_t> values;  // n_points
};

// What made a file (STYLE.md habit 11: git revision, config hash, runout version, date), as
// key/value strings; written as VTK field data (one string array a key).
using Provenance = std::vector<std::pair<std::string, std::string>>;

}  // namespace runout::io
