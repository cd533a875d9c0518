#include "workbench/collocation/collocation_scheme.h"

#include <functional>
#include <utility>

namespace workbench {

// One factory per scheme file.
std::shared_ptr<const CollocationScheme> MakeBackwardEulerScheme();
std::shared_ptr<const CollocationScheme> MakeTrapezoidalScheme();
std::shared_ptr<const CollocationScheme> MakeTrapezoidalSecondOrderScheme();
std::shared_ptr<const CollocationScheme> MakeHermiteSimpsonScheme();
std::shared_ptr<const CollocationScheme> MakeHermiteSimpsonCompressedScheme();
std::shared_ptr<const CollocationScheme> MakeHermiteSimpsonSecondOrderScheme();
std::shared_ptr<const CollocationScheme> MakeRadauScheme();

namespace {

using Factory = std::shared_ptr<const CollocationScheme> (*)();

const std::vector<std::pair<std::string, Factory>>& Registry() {
  static const std::vector<std::pair<std::string, Factory>> registry = {
      {"backward_euler", MakeBackwardEulerScheme},
      {"trapezoidal", MakeTrapezoidalScheme},
      {"trapezoidal_2nd", MakeTrapezoidalSecondOrderScheme},
      {"hermite_simpson", MakeHermiteSimpsonScheme},
      {"hermite_simpson_compressed", MakeHermiteSimpsonCompressedScheme},
      {"hermite_simpson_2nd", MakeHermiteSimpsonSecondOrderScheme},
      {"radau", MakeRadauScheme},
  };
  return registry;
}

}  // namespace

std::shared_ptr<const CollocationScheme> FindScheme(const std::string& name) {
  for (const auto& [scheme_name, factory] : Registry()) {
    if (scheme_name == name) return factory();
  }
  return nullptr;
}

std::vector<std::string> SchemeNames() {
  std::vector<std::string> names;
  for (const auto& entry : Registry()) names.push_back(entry.first);
  return names;
}

PointCombination CollocationScheme::DerivedState(int, int) const { return {}; }

std::vector<double> LagrangeBasis(const std::vector<double>& nodes, double t) {
  const size_t n = nodes.size();
  std::vector<double> basis(n, 1.0);
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      if (j != i) basis[i] *= (t - nodes[j]) / (nodes[i] - nodes[j]);
    }
  }
  return basis;
}

std::vector<double> LagrangeBasisDerivative(const std::vector<double>& nodes,
                                            double t) {
  const size_t n = nodes.size();
  std::vector<double> derivative(n, 0.0);
  for (size_t i = 0; i < n; ++i) {
    // d/dt prod_{j != i} (t - t_j) / (t_i - t_j), by the product rule.
    for (size_t k = 0; k < n; ++k) {
      if (k == i) continue;
      double term = 1.0 / (nodes[i] - nodes[k]);
      for (size_t j = 0; j < n; ++j) {
        if (j != i && j != k) term *= (t - nodes[j]) / (nodes[i] - nodes[j]);
      }
      derivative[i] += term;
    }
  }
  return derivative;
}

}  // namespace workbench
