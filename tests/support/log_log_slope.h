#ifndef WORKBENCH_TESTS_SUPPORT_LOG_LOG_SLOPE_H_
#define WORKBENCH_TESTS_SUPPORT_LOG_LOG_SLOPE_H_

// The least-squares slope of log y against log x: a convergence order
// measured over a sequence of meshes (y = error, x = h).

#include <cmath>
#include <vector>

namespace workbench::testing {

inline double LogLogSlope(const std::vector<double>& x,
                          const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace workbench::testing

#endif  // WORKBENCH_TESTS_SUPPORT_LOG_LOG_SLOPE_H_
