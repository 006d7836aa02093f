// Independent references for the tests: a fixed-step RK4 integration of the continuous SSE (15)
// in absolute coordinates, with a_m and y_q held over the interval.
#pragma once
#include <array>

namespace rkse::test {

struct SseContinuous {
  double ky, l1, l2, b;
  // d/dt [y; v] = [ky v + l1 (y_q - y); b u + l2 (y_q - y)]
  std::array<double, 2> f(const std::array<double, 2>& x, double u, double yq) const {
    return {ky * x[1] + l1 * (yq - x[0]), b * u + l2 * (yq - x[0])};
  }
  std::array<double, 2> rk4(std::array<double, 2> x, double u, double yq, double h, int substeps) const {
    const double dt = h / substeps;
    for (int i = 0; i < substeps; ++i) {
      auto k1 = f(x, u, yq);
      auto k2 = f({x[0] + 0.5 * dt * k1[0], x[1] + 0.5 * dt * k1[1]}, u, yq);
      auto k3 = f({x[0] + 0.5 * dt * k2[0], x[1] + 0.5 * dt * k2[1]}, u, yq);
      auto k4 = f({x[0] + dt * k3[0], x[1] + dt * k3[1]}, u, yq);
      x[0] += dt / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0]);
      x[1] += dt / 6 * (k1[1] + 2 * k2[1] + 2 * k3[1] + k4[1]);
    }
    return x;
  }
};

}  // namespace rkse::test
