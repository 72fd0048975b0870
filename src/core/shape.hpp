#pragma once
// Shape functions of the background grid, evaluated for one point as a tensor-product stencil:
// weights w_a(x) w_b(z) and their gradients on the N x N nodes starting at (base_i, base_j).
// Chosen once at set-up (STYLE.md habit 4): the transfer kernels are templates on the shape.
#include <cmath>

#include "core/grid.hpp"

namespace runout::core {

template <int N>
struct Stencil {
  static constexpr int size = N;
  int base_i = 0;
  int base_j = 0;
  double wx[N];
  double wz[N];
  double dwx[N];  // d w / dx, 1/m
  double dwz[N];
};

// Linear (tent) functions: two nodes a direction, C0 gradients (cell-crossing noise).
struct LinearShape {
  static constexpr int n = 2;
  static constexpr bool is_linear = true;
  static Stencil<2> at(const Vec2& x, const GridGeometry& grid) {
    Stencil<2> s;
    const double inv_h = 1.0 / grid.cell_size;
    const Vec2 local = (x - grid.origin) * inv_h;
    s.base_i = static_cast<int>(std::floor(local.x()));
    s.base_j = static_cast<int>(std::floor(local.y()));
    const double fx = local.x() - s.base_i;
    const double fz = local.y() - s.base_j;
    s.wx[0] = 1.0 - fx;
    s.wx[1] = fx;
    s.wz[0] = 1.0 - fz;
    s.wz[1] = fz;
    s.dwx[0] = -inv_h;
    s.dwx[1] = inv_h;
    s.dwz[0] = -inv_h;
    s.dwz[1] = inv_h;
    return s;
  }
  // APIC: for multilinear weights B D^-1 equals the velocity gradient (Jiang et al. 2015, sec. 5.3).
  static constexpr double inertia_inverse(double) { return 0.0; }
  // APIC inertia tensor D_p = sum_i w_ip (x_i - x_p)(x_i - x_p)^T, diagonal for tensor-product
  // weights: h^2 f (1 - f) in each direction, f the point's place in its cell.
  static Vec2 inertia_diagonal(const Vec2& x, const GridGeometry& grid) {
    const Vec2 local = (x - grid.origin) / grid.cell_size;
    const double fx = local.x() - std::floor(local.x());
    const double fz = local.y() - std::floor(local.y());
    const double h2 = grid.cell_size * grid.cell_size;
    return Vec2(h2 * fx * (1.0 - fx), h2 * fz * (1.0 - fz));
  }
};

// Quadratic B-splines: three nodes a direction, C1 gradients (Steffen et al. 2008).
struct QuadraticBSplineShape {
  static constexpr int n = 3;
  static constexpr bool is_linear = false;
  static Stencil<3> at(const Vec2& x, const GridGeometry& grid) {
    Stencil<3> s;
    const double inv_h = 1.0 / grid.cell_size;
    const Vec2 local = (x - grid.origin) * inv_h;
    s.base_i = static_cast<int>(std::floor(local.x() - 0.5));
    s.base_j = static_cast<int>(std::floor(local.y() - 0.5));
    fill(local.x() - s.base_i, inv_h, s.wx, s.dwx);
    fill(local.y() - s.base_j, inv_h, s.wz, s.dwz);
    return s;
  }
  // APIC inertia tensor D = h^2/4 I for quadratic B-splines (Jiang et al. 2015, eq. 23).
  static double inertia_inverse(double cell_size) { return 4.0 / (cell_size * cell_size); }
  static Vec2 inertia_diagonal(const Vec2&, const GridGeometry& grid) {
    const double quarter_h2 = 0.25 * grid.cell_size * grid.cell_size;
    return Vec2(quarter_h2, quarter_h2);
  }

 private:
  // f in [0.5, 1.5): the distance from the first node, in cells.
  static void fill(double f, double inv_h, double* w, double* dw) {
    const double a = 1.5 - f;
    const double b = f - 1.0;
    const double c = f - 0.5;
    w[0] = 0.5 * a * a;
    w[1] = 0.75 - b * b;
    w[2] = 0.5 * c * c;
    dw[0] = -a * inv_h;
    dw[1] = -2.0 * b * inv_h;
    dw[2] = c * inv_h;
  }
};

}  // namespace runout::core
