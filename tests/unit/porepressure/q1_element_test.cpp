// Q1 element matrices against their closed forms, derived by hand from the 1-D linear stiffness
// (1/h)[1 -1; -1 1] and mass (h/6)[2 1; 1 2] in the local node order 0 (0,0), 1 (a,0), 2 (a,b), 3 (0,b).
#include <gtest/gtest.h>

#include <stdexcept>

#include "porepressure/q1_element.hpp"

namespace runout::porepressure {
namespace {

// Entries are sums of a few products of exactly representable numbers: rounding only.
constexpr double rounding = 1e-14;

TEST(Q1Element, DiffusionMatrixMatchesClosedForm) {
  const double a = 2.0, b = 0.5, k_x = 3.0, k_z = 5.0;
  // x part: k_x b/(6a) times this pattern; z part: k_z a/(6b) times the next.
  CellMatrix along_x;
  along_x << 2, -2, -1, 1,  //
      -2, 2, 1, -1,         //
      -1, 1, 2, -2,         //
      1, -1, -2, 2;
  CellMatrix along_z;
  along_z << 2, 1, -1, -2,  //
      1, 2, -2, -1,         //
      -1, -2, 2, 1,         //
      -2, -1, 1, 2;
  const CellMatrix expected = k_x * b / (6.0 * a) * along_x + k_z * a / (6.0 * b) * along_z;
  const CellMatrix computed = q1_diffusion_matrix(a, b, k_x, k_z);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(computed(r, c), expected(r, c), rounding * 10.0) << "entry " << r << ", " << c;
    }
  }
}

TEST(Q1Element, DiffusionOfLinearHeadGivesBoundaryFluxes) {
  // h = x on the cell: K h = integral of grad N_a . k grad h = k_x integral of dN_a/dx, which is
  // -k_x b/2 at the left nodes (0, 3) and +k_x b/2 at the right nodes (1, 2); no z part.
  const double a = 0.7, b = 1.3, k_x = 2.0, k_z = 9.0;
  const CellVector head_linear_in_x(0.0, a, a, 0.0);
  const CellVector flux = q1_diffusion_matrix(a, b, k_x, k_z) * head_linear_in_x;
  EXPECT_NEAR(flux(0), -k_x * b / 2.0, rounding * 10.0);
  EXPECT_NEAR(flux(1), k_x * b / 2.0, rounding * 10.0);
  EXPECT_NEAR(flux(2), k_x * b / 2.0, rounding * 10.0);
  EXPECT_NEAR(flux(3), -k_x * b / 2.0, rounding * 10.0);
}

TEST(Q1Element, ConsistentCapacityMatchesClosedForm) {
  // (a/6)[2 1; 1 2] kron (b/6)[2 1; 1 2] = C a b / 36 * pattern.
  const double a = 2.0, b = 0.5, capacity = 4.0;
  CellMatrix pattern;
  pattern << 4, 2, 1, 2,  //
      2, 4, 2, 1,         //
      1, 2, 4, 2,         //
      2, 1, 2, 4;
  const CellMatrix expected = capacity * a * b / 36.0 * pattern;
  const CellMatrix computed = q1_capacity_matrix(a, b, capacity, CapacityMatrix::consistent);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(computed(r, c), expected(r, c), rounding) << "entry " << r << ", " << c;
    }
  }
  // Sum of all entries = C * area (integral of the partition of unity).
  EXPECT_NEAR(computed.sum(), capacity * a * b, rounding * 10.0);
}

TEST(Q1Element, LumpedCapacityIsQuarterOfCellOnDiagonal) {
  const double a = 2.0, b = 0.5, capacity = 4.0;
  const CellMatrix computed = q1_capacity_matrix(a, b, capacity, CapacityMatrix::lumped);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(computed(r, c), r == c ? capacity * a * b / 4.0 : 0.0, rounding);
    }
  }
}

TEST(Q1Element, UniformSourceGivesQuarterOfCellToEachNode) {
  const CellVector load = q1_source_vector(2.0, 0.5, -3.0);
  for (int a = 0; a < 4; ++a) {
    EXPECT_DOUBLE_EQ(load(a), -3.0 * 2.0 * 0.5 / 4.0);
  }
}

TEST(Q1Element, RejectsNonPositiveSizesAndNegativeConductivity) {
  EXPECT_THROW(q1_diffusion_matrix(0.0, 1.0, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(q1_diffusion_matrix(1.0, 1.0, -1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(q1_capacity_matrix(1.0, -1.0, 1.0, CapacityMatrix::lumped), std::invalid_argument);
  EXPECT_THROW(q1_source_vector(1.0, 0.0, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace runout::porepressure
