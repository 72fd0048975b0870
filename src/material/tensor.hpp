#pragma once
// Small fixed-size algebra shared by the constitutive models and the solver.
//
// Coordinates: x horizontal (along the section), z vertical (up), y out of plane.
// Plane strain: the in-plane tensors are 2x2; a stress also carries its out-of-plane normal
// component yy, which is often the minor principal stress and takes part in the yield check.
// Sign convention: tension positive (docs/theory.md).
#include <Eigen/Core>

namespace runout {

using Vec2 = Eigen::Vector2d;  // (x, z)
using Mat2 = Eigen::Matrix2d;  // rows/columns (x, z)

// A symmetric plane-strain tensor: the in-plane components xx, zz, xz and the out-of-plane normal
// component yy (xy = yz = 0). Shear is the tensor component (eps_xz, not gamma_xz = 2 eps_xz).
struct Sym3 {
  double xx = 0.0;
  double zz = 0.0;
  double xz = 0.0;
  double yy = 0.0;

  friend Sym3 operator+(const Sym3& a, const Sym3& b) {
    return {a.xx + b.xx, a.zz + b.zz, a.xz + b.xz, a.yy + b.yy};
  }
  friend Sym3 operator-(const Sym3& a, const Sym3& b) {
    return {a.xx - b.xx, a.zz - b.zz, a.xz - b.xz, a.yy - b.yy};
  }
  friend Sym3 operator*(double s, const Sym3& a) { return {s * a.xx, s * a.zz, s * a.xz, s * a.yy}; }
  Sym3& operator+=(const Sym3& b) { return *this = *this + b; }

  double trace() const { return xx + zz + yy; }
  Mat2 in_plane() const { return (Mat2() << xx, xz, xz, zz).finished(); }
  static Sym3 from_in_plane(const Mat2& m, double yy_component) {
    return {m(0, 0), m(1, 1), 0.5 * (m(0, 1) + m(1, 0)), yy_component};
  }
};

// Double contraction a : b (the xz component counts twice).
inline double contract(const Sym3& a, const Sym3& b) {
  return a.xx * b.xx + a.zz * b.zz + a.yy * b.yy + 2.0 * a.xz * b.xz;
}

}  // namespace runout
