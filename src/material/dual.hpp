#pragma once
// Forward-mode automatic differentiation with dual numbers, for the constitutive kernels only.
//
// The Mohr-Coulomb return is written once, as a template on its scalar type. Instantiated with
// double it is the stress update; instantiated with Dual<N> it also carries the exact partial
// derivatives of every intermediate with respect to N seeded inputs (the trial principal stresses
// and the plastic strain), from which the consistent tangent and the Newton slope of the softening
// iteration are assembled. The derivative is therefore that of the algorithm as coded, which is
// what "consistent tangent" means (Simo and Taylor 1985), with no second hand-derived formula to
// drift out of step with the first. Internal header: not included by material.hpp.
#include <array>
#include <cmath>

namespace runout::detail {

template <int N>
struct Dual {
  double value = 0.0;
  std::array<double, N> grad{};  // partial derivatives with respect to the seeded inputs

  Dual() = default;
  Dual(double constant) : value(constant) {}  // NOLINT: constants mix freely with duals
  static Dual seeded(double v, int index) {
    Dual d(v);
    d.grad[index] = 1.0;
    return d;
  }

  Dual& operator+=(const Dual& b) { return *this = *this + b; }
  Dual& operator-=(const Dual& b) { return *this = *this - b; }

  friend Dual operator+(const Dual& a, const Dual& b) {
    Dual r(a.value + b.value);
    for (int i = 0; i < N; ++i) r.grad[i] = a.grad[i] + b.grad[i];
    return r;
  }
  friend Dual operator-(const Dual& a, const Dual& b) {
    Dual r(a.value - b.value);
    for (int i = 0; i < N; ++i) r.grad[i] = a.grad[i] - b.grad[i];
    return r;
  }
  friend Dual operator-(const Dual& a) {
    Dual r(-a.value);
    for (int i = 0; i < N; ++i) r.grad[i] = -a.grad[i];
    return r;
  }
  friend Dual operator*(const Dual& a, const Dual& b) {
    Dual r(a.value * b.value);
    for (int i = 0; i < N; ++i) r.grad[i] = a.grad[i] * b.value + a.value * b.grad[i];
    return r;
  }
  friend Dual operator/(const Dual& a, const Dual& b) {
    // The value is a.value / b.value, exactly as in double arithmetic, so that a dual evaluation
    // takes the same branches as the double one at the same inputs.
    const double inverse = 1.0 / b.value;
    Dual r(a.value / b.value);
    for (int i = 0; i < N; ++i) r.grad[i] = (a.grad[i] - r.value * b.grad[i]) * inverse;
    return r;
  }
  friend Dual sqrt(const Dual& a) {
    Dual r(std::sqrt(a.value));
    const double half_inverse = r.value > 0.0 ? 0.5 / r.value : 0.0;  // sqrt(0): no direction
    for (int i = 0; i < N; ++i) r.grad[i] = a.grad[i] * half_inverse;
    return r;
  }
  friend Dual sin(const Dual& a) {
    Dual r(std::sin(a.value));
    const double slope = std::cos(a.value);
    for (int i = 0; i < N; ++i) r.grad[i] = a.grad[i] * slope;
    return r;
  }
  // Both at once: two library calls instead of the four of sin() and cos() apart.
  friend void sine_and_cosine(const Dual& a, Dual& sine, Dual& cosine) {
    const double s = std::sin(a.value);
    const double c = std::cos(a.value);
    sine = Dual(s);
    cosine = Dual(c);
    for (int i = 0; i < N; ++i) {
      sine.grad[i] = a.grad[i] * c;
      cosine.grad[i] = -a.grad[i] * s;
    }
  }
  friend Dual cos(const Dual& a) {
    Dual r(std::cos(a.value));
    const double slope = -std::sin(a.value);
    for (int i = 0; i < N; ++i) r.grad[i] = a.grad[i] * slope;
    return r;
  }
};

inline void sine_and_cosine(double a, double& sine, double& cosine) {
  sine = std::sin(a);
  cosine = std::cos(a);
}

inline double value_of(double x) { return x; }
template <int N>
double value_of(const Dual<N>& x) {
  return x.value;
}

// min and max that keep the derivative of the branch taken.
template <class Scalar>
Scalar smaller_of(const Scalar& a, const Scalar& b) {
  return value_of(b) < value_of(a) ? b : a;
}
template <class Scalar>
Scalar larger_of(const Scalar& a, const Scalar& b) {
  return value_of(b) > value_of(a) ? b : a;
}

}  // namespace runout::detail
