#include "porepressure/q1_element.hpp"

#include <array>
#include <stdexcept>
#include <string>

namespace runout::porepressure {
namespace {

// Position of each local node in the 2 x 2 tensor-product lattice: (x index, z index).
constexpr std::array<int, 4> x_index = {0, 1, 1, 0};
constexpr std::array<int, 4> z_index = {0, 0, 1, 1};

using Matrix1d = Eigen::Matrix2d;

Matrix1d linear_stiffness_1d(double size) { return (Matrix1d() << 1.0, -1.0, -1.0, 1.0).finished() / size; }
Matrix1d linear_mass_1d(double size) { return (Matrix1d() << 2.0, 1.0, 1.0, 2.0).finished() * size / 6.0; }

// (A_x kron A_z) in the local node order above.
CellMatrix tensor_product(const Matrix1d& along_x, const Matrix1d& along_z) {
  CellMatrix result;
  for (int a = 0; a < 4; ++a) {
    for (int b = 0; b < 4; ++b) {
      result(a, b) = along_x(x_index[a], x_index[b]) * along_z(z_index[a], z_index[b]);
    }
  }
  return result;
}

void require_positive_sizes(double cell_size_x, double cell_size_z, const char* caller) {
  if (!(cell_size_x > 0.0) || !(cell_size_z > 0.0)) {
    throw std::invalid_argument(std::string(caller) + ": cell sizes must be positive, got " +
                                std::to_string(cell_size_x) + " m x " + std::to_string(cell_size_z) +
                                " m");
  }
}

}  // namespace

CellMatrix q1_diffusion_matrix(double cell_size_x, double cell_size_z, double conductivity_x,
                               double conductivity_z) {
  require_positive_sizes(cell_size_x, cell_size_z, "q1_diffusion_matrix");
  if (conductivity_x < 0.0 || conductivity_z < 0.0) {
    throw std::invalid_argument("q1_diffusion_matrix: conductivities must not be negative, got k_x = " +
                                std::to_string(conductivity_x) + ", k_z = " +
                                std::to_string(conductivity_z) + " m/s");
  }
  // integral of k_x dN_a/dx dN_b/dx = k_x (stiffness in x) (mass in z), and the same with x <-> z.
  return conductivity_x * tensor_product(linear_stiffness_1d(cell_size_x), linear_mass_1d(cell_size_z)) +
         conductivity_z * tensor_product(linear_mass_1d(cell_size_x), linear_stiffness_1d(cell_size_z));
}

CellMatrix q1_capacity_matrix(double cell_size_x, double cell_size_z, double coefficient,
                              CapacityMatrix kind) {
  require_positive_sizes(cell_size_x, cell_size_z, "q1_capacity_matrix");
  const CellMatrix consistent =
      coefficient * tensor_product(linear_mass_1d(cell_size_x), linear_mass_1d(cell_size_z));
  if (kind == CapacityMatrix::consistent) {
    return consistent;
  }
  return consistent.rowwise().sum().asDiagonal();
}

CellVector q1_source_vector(double cell_size_x, double cell_size_z, double source) {
  require_positive_sizes(cell_size_x, cell_size_z, "q1_source_vector");
  return CellVector::Constant(0.25 * source * cell_size_x * cell_size_z);
}

}  // namespace runout::porepressure
