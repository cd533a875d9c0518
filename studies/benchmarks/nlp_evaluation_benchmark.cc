// Cost of the NLP callbacks of a task's transcription, per block: the
// median time (over repetitions) of its Jacobian values and of its share of
// the exact Hessian of the Lagrangian, on the task's first guess.
//
//   nlp_evaluation_benchmark [TASK] [KNOTS] [REPETITIONS]
//
// Prints one row per constraint block name (blocks, affine blocks, inputs of
// the first, Jacobian ms, Hessian ms: the blocks' share of the NLP's own
// callbacks), the objective terms' Hessian, and the whole-NLP callback
// times. Timings are medians over REPETITIONS (default 5)
// of the process CPU time, in ms.

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "studies/benchmarks/benchmark_common.h"
#include "workbench/nlp/sparse_nlp.h"

using workbench::benchmarks::MedianMilliseconds;

int main(int argc, char** argv) {
  const workbench::benchmarks::BenchmarkArguments arguments =
      workbench::benchmarks::ParseBenchmarkArguments(argc, argv, 5);
  const std::string& task_name = arguments.task_name;
  const workbench::TranscriptionOptions& options = arguments.options;
  const int repetitions = arguments.repetitions;
  const workbench::SparseNlp& nlp = arguments.transcription->nlp();
  const Eigen::VectorXd& x = arguments.guess;
  const Eigen::VectorXd y = Eigen::VectorXd::Ones(nlp.num_constraints());

  // Blocks by function name; each group's times are those of its blocks'
  // share of the NLP's own JacobianValues / HessianValues loops (affine
  // blocks: their constant Jacobian, no Hessian).
  struct Group {
    int blocks = 0;
    int affine = 0;
    std::vector<int> members;
  };
  std::map<std::string, Group> groups;
  for (size_t b = 0; b < nlp.constraints().size(); ++b) {
    const auto& block = nlp.constraints()[b];
    Group& g = groups[block.function->name()];
    ++g.blocks;
    if (block.function->IsLinear()) ++g.affine;
    g.members.push_back(static_cast<int>(b));
  }
  std::vector<double> jac_values(nlp.jacobian_rows().size());
  std::vector<double> hes_values(nlp.hessian_rows().size());
  std::printf(
      "task %s, %d knots, %d variables, %d constraints, %d repetitions\n",
      task_name.c_str(), options.knots, nlp.num_variables(),
      nlp.num_constraints(), repetitions);
  std::printf("%-28s %7s %7s %8s %12s %12s\n", "block", "count", "affine",
              "inputs", "jacobian_ms", "hessian_ms");
  for (const auto& entry : groups) {
    // Named, not a structured binding: clang 14 cannot capture those.
    const std::string& name = entry.first;
    const auto& group = entry.second;
    const auto& first = nlp.constraints()[group.members.front()];
    const double jac = MedianMilliseconds(repetitions, [&] {
      for (int b : group.members) {
        nlp.AddBlockJacobian(b, x.data(), jac_values.data());
      }
    });
    const double hes = MedianMilliseconds(repetitions, [&] {
      for (int b : group.members) {
        nlp.AddBlockHessian(b, x.data(), y.data(), hes_values.data());
      }
    });
    std::printf("%-28s %7d %7d %8d %12.2f %12.2f\n", name.c_str(), group.blocks,
                group.affine, first.function->input_size(), jac, hes);
  }
  const double objective_hes = MedianMilliseconds(repetitions, [&] {
    for (size_t t = 0; t < nlp.objective_terms().size(); ++t) {
      nlp.AddObjectiveTermHessian(static_cast<int>(t), x.data(), 1.0,
                                  hes_values.data());
    }
  });
  std::printf("%-28s %7zu %7s %8s %12s %12.2f\n", "(objective terms)",
              nlp.objective_terms().size(), "", "", "", objective_hes);
  const double jac_total = MedianMilliseconds(
      repetitions, [&] { nlp.JacobianValues(x.data(), jac_values.data()); });
  const double hes_total = MedianMilliseconds(repetitions, [&] {
    nlp.HessianValues(x.data(), 1.0, y.data(), hes_values.data());
  });
  std::printf(
      "whole NLP: jacobian %.2f ms, hessian %.2f ms (median CPU time)\n",
      jac_total, hes_total);
  return 0;
}
