// Regression tests on the integral dynamics error eta (eq. 4.5.8, thesis
// §4.5; integrators/collocation_error.h): small shipped tasks are solved
// with SolveTask and their max eta per coordinate group (state rows of one
// unit) must stay below the thresholds of tests/regression/
// error_thresholds.toml, and the observed convergence order of max eta per
// scheme must stay above its threshold. Each threshold is the value
// measured when it was set, widened by the margin stated next to it, so a
// change that makes the workbench less accurate fails here.

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "workbench/integrators/collocation_error.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"

namespace workbench {
namespace {

const char kThresholdsFile[] =
    WORKBENCH_TEST_SOURCE_DIR "/tests/regression/error_thresholds.toml";

const toml::table& Thresholds() {
  static const toml::table table = toml::parse_file(kThresholdsFile);
  return table;
}

// Max eta per unit of `task` solved with `scheme`, `degree` (0: the
// scheme has none) and `knots`; empty when the solve fails.
std::map<std::string, double> MaxEtaPerUnit(const std::string& task_name,
                                            const std::string& scheme,
                                            int degree, int knots) {
  TaskSpec task = LoadTask(task_name);
  task.transcription.scheme = scheme;
  if (degree > 0) task.transcription.degree = degree;
  task.knots = {knots};
  const TaskSolution solution = SolveTask(task);
  if (!solution.converged || !solution.trajectory) return {};
  const std::vector<integrators::SegmentError> errors =
      integrators::ComputeCollocationErrors(*task.model, *solution.trajectory);
  const std::vector<std::string> units = integrators::EtaUnits(*task.model);
  std::map<std::string, double> maxima;
  for (const integrators::SegmentError& e : errors) {
    for (int i = 0; i < e.eta.size(); ++i) {
      double& m = maxima.try_emplace(units[i], 0.0).first->second;
      m = std::max(m, e.eta[i]);
    }
  }
  return maxima;
}

std::string Describe(const toml::table& entry) {
  std::string text = entry["task"].value_or(std::string("?")) + " / " +
                     entry["scheme"].value_or(std::string("?"));
  const int degree = entry["degree"].value_or(0);
  if (degree > 0) text += " degree " + std::to_string(degree);
  return text + " [" + entry["unit"].value_or(std::string("?")) + "]";
}

TEST(ErrorThresholdTest, MaxEtaPerCoordinateGroupBelowThreshold) {
  const toml::array* entries = Thresholds()["max_eta"].as_array();
  ASSERT_NE(entries, nullptr) << kThresholdsFile << ": no [[max_eta]]";
  for (const toml::node& node : *entries) {
    const toml::table& entry = *node.as_table();
    const std::string unit = entry["unit"].value_or(std::string());
    const int knots = entry["knots"].value_or(0);
    const double measured = entry["measured"].value_or(0.0);
    const double margin = entry["margin"].value_or(0.0);
    ASSERT_GE(margin, 1.0) << Describe(entry) << ": margin is a factor >= 1";
    const std::map<std::string, double> eta =
        MaxEtaPerUnit(entry["task"].value_or(std::string()),
                      entry["scheme"].value_or(std::string()),
                      entry["degree"].value_or(0), knots);
    ASSERT_TRUE(eta.count(unit))
        << Describe(entry) << ", " << knots << " knots: no converged solve";
    std::printf("%s, %d knots: max eta %.3e (measured when set %.3e)\n",
                Describe(entry).c_str(), knots, eta.at(unit), measured);
    EXPECT_LE(eta.at(unit), measured * margin)
        << Describe(entry) << ", " << knots << " knots";
  }
}

// Observed order log(eta(N1) / eta(N2)) / log(h1 / h2), h = T / (N - 1).
TEST(ErrorThresholdTest, ConvergenceOrderPerSchemeAboveThreshold) {
  const toml::array* entries = Thresholds()["order"].as_array();
  ASSERT_NE(entries, nullptr) << kThresholdsFile << ": no [[order]]";
  for (const toml::node& node : *entries) {
    const toml::table& entry = *node.as_table();
    const std::string unit = entry["unit"].value_or(std::string());
    const toml::array* knots = entry["knots"].as_array();
    ASSERT_TRUE(knots != nullptr && knots->size() == 2) << Describe(entry);
    const int n1 = knots->get(0)->value_or(0);
    const int n2 = knots->get(1)->value_or(0);
    const double measured = entry["measured"].value_or(0.0);
    const double margin = entry["margin"].value_or(0.0);
    std::vector<double> eta;
    for (int n : {n1, n2}) {
      const std::map<std::string, double> maxima =
          MaxEtaPerUnit(entry["task"].value_or(std::string()),
                        entry["scheme"].value_or(std::string()),
                        entry["degree"].value_or(0), n);
      ASSERT_TRUE(maxima.count(unit))
          << Describe(entry) << ", " << n << " knots: no converged solve";
      eta.push_back(maxima.at(unit));
    }
    const double order = std::log(eta[0] / eta[1]) /
                         std::log(static_cast<double>(n2 - 1) / (n1 - 1));
    std::printf("%s, %d -> %d knots: order %.3f (measured when set %.3f)\n",
                Describe(entry).c_str(), n1, n2, order, measured);
    EXPECT_GE(order, measured - margin) << Describe(entry);
  }
}

}  // namespace
}  // namespace workbench
