// Transcription::TransferMultipliers: Ipopt's multipliers of a solve carried
// to another mesh of the same problem. References: the identity on the same
// mesh (a block sliding on the floor with relaxed complementarity, so every
// row kind carries multipliers), and the multipliers Ipopt itself converges
// to on the target mesh (an independent solve) for the block move, whose
// costates are smooth (lambda_p constant, lambda_v linear in t). The
// sliding block's multipliers do not converge with the mesh (its motion is
// fixed by physics and the force cost only picks among force splits), so it
// is not a reference for the scaling.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "tests/support/sliding_block.h"
#include "workbench/common/input_error.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/nlp/ipopt_solver.h"
#include "workbench/task/result_folder.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"
#include "workbench/transcription/transcription.h"

namespace workbench {
namespace {

Transcription::Multipliers MultipliersOf(const TaskSolution& solution) {
  const IpoptResult& r = solution.stages.back().result;
  return {r.z_lower, r.z_upper, r.multipliers};
}

// Relative 2-norm distance of the rows of `group` between two multiplier
// vectors of one NLP.
double GroupDistance(const SparseNlp& nlp, const std::string& group,
                     const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double diff = 0.0, norm = 0.0;
  for (const SparseNlp::Block& block : nlp.constraints()) {
    if (block.group != group) continue;
    const int rows = block.function->output_size();
    for (int r = 0; r < rows; ++r) {
      const int row = block.first_row + r;
      diff += std::pow(a[row] - b[row], 2);
      norm += std::pow(b[row], 2);
    }
  }
  return std::sqrt(diff / norm);
}

// The pendulum swing-up with `scheme` (Radau of degree 3).
TaskSpec PendulumTask(const std::string& scheme) {
  TaskSpec task = LoadTask("pendulum_swing_up");
  task.transcription.scheme = scheme;
  task.transcription.degree = 3;
  return task;
}

// A uniform mesh of `knots` knots, every segment of degree `degree`.
TaskMesh UniformMesh(int knots, int degree) {
  TaskMesh mesh;
  for (int k = 0; k < knots; ++k) {
    mesh.fractions.push_back(static_cast<double>(k) / (knots - 1));
  }
  mesh.degrees.assign(knots - 1, degree);
  return mesh;
}

class MultiplierTransferTest : public ::testing::TestWithParam<const char*> {};

TEST_P(MultiplierTransferTest, SameMeshReturnsTheMultipliers) {
  const TaskSolution solution =
      SolveTask(testing::SlidingBlockTask(GetParam(), 9));
  ASSERT_TRUE(solution.converged);
  const Transcription::Multipliers duals = MultipliersOf(solution);
  const Transcription::Multipliers back =
      solution.transcription->TransferMultipliers(*solution.transcription,
                                                  duals);
  // Exact up to the rounding of dividing by a weight and multiplying back.
  auto expect_same = [](const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    ASSERT_EQ(a.size(), b.size());
    EXPECT_LE((a - b).lpNorm<Eigen::Infinity>(),
              1e-14 * std::max(1.0, b.lpNorm<Eigen::Infinity>()));
  };
  expect_same(back.z_lower, duals.z_lower);
  expect_same(back.z_upper, duals.z_upper);
  expect_same(back.constraints, duals.constraints);
}

// The elastic strategy's shared slack s sits on its lower bound at the
// end of the homotopy, where its bound multiplier carries the weight rho
// the products' rows do not: the same-mesh transfer returns it (a restart
// without it starts dual-infeasible by about rho). Reference: Ipopt's own
// multipliers of the solve.
TEST(MultiplierTransferSlackTest, SameMeshReturnsTheSlacksBoundMultiplier) {
  const TaskSolution solution = SolveTask(testing::SlidingBlockTask(
      "trapezoidal", 9, DynamicsForm::kImplicit, "elastic"));
  ASSERT_TRUE(solution.converged);
  const Transcription& transcription = *solution.transcription;
  const int slack = transcription.strategy_variables().slack;
  ASSERT_GE(slack, 0);
  const Transcription::Multipliers duals = MultipliersOf(solution);
  ASSERT_GT(std::abs(duals.z_lower[slack]), 1.0);
  const Transcription::Multipliers back =
      transcription.TransferMultipliers(transcription, duals);
  EXPECT_DOUBLE_EQ(back.z_lower[slack], duals.z_lower[slack]);
  EXPECT_DOUBLE_EQ(back.z_upper[slack], duals.z_upper[slack]);
}

// From 11 knots to 21 (every segment halved): the carried defect and
// dynamics multipliers are close to the ones Ipopt converges to on 21
// knots. Not scaling the point-wise rows by the new quadrature weights
// (half the old) would put them off by 100 %, and scaling the costate rows
// of integral-form defects would put those off by 50 %.
TEST_P(MultiplierTransferTest, RefinedMeshGetsTheFineSolvesMultipliers) {
  const std::string scheme = GetParam();
  TaskSpec task = LoadTask("block_move");
  task.transcription.scheme = scheme;
  task.transcription.degree = 3;
  const TaskSolution coarse = SolveTask(task);
  task.knots = {21};
  const TaskSolution fine = SolveTask(task);
  ASSERT_TRUE(coarse.converged);
  ASSERT_TRUE(fine.converged);
  const Transcription& target = *fine.transcription;
  const Transcription::Multipliers carried =
      target.TransferMultipliers(*coarse.transcription, MultipliersOf(coarse));
  const Eigen::VectorXd& reference = fine.stages.back().result.multipliers;
  const double defect =
      GroupDistance(target.nlp(), "defect", carried.constraints, reference);
  const double dynamics =
      GroupDistance(target.nlp(), "dynamics", carried.constraints, reference);
  RecordProperty("defect_relative_distance", std::to_string(defect));
  RecordProperty("dynamics_relative_distance", std::to_string(dynamics));
  EXPECT_LT(defect, 0.25) << scheme;
  EXPECT_LT(dynamics, 0.25) << scheme;
}

// The refined solve of the pendulum swing-up (nonlinear) started
// primal-dual takes fewer Ipopt iterations than the one started from the
// primal point alone.
TEST_P(MultiplierTransferTest, PrimalDualStartSavesIterations) {
  const TaskSpec task = PendulumTask(GetParam());
  const TaskSolution coarse = SolveTask(task);
  ASSERT_TRUE(coarse.converged);
  const TaskMesh mesh = UniformMesh(2 * task.knots.back() - 1,
                                    coarse.transcription->degrees().front());
  const TaskSolution primal = SolveTaskOnMesh(
      task, mesh, MeshWarmStart(coarse.trajectory), HomotopyPlan::kLastStep);
  const TaskSolution primal_dual = SolveTaskOnMesh(
      task, mesh, MeshWarmStart::FromSolution(coarse), HomotopyPlan::kLastStep);
  ASSERT_TRUE(primal.converged);
  ASSERT_TRUE(primal_dual.converged);
  const int primal_iterations = primal.stages.back().result.iterations;
  const int dual_iterations = primal_dual.stages.back().result.iterations;
  RecordProperty("primal_iterations", primal_iterations);
  RecordProperty("primal_dual_iterations", dual_iterations);
  EXPECT_LT(dual_iterations, primal_iterations) << GetParam();
}

// multipliers.csv: the tracks read back exactly (%.17g), and a solve
// warm-started from a result folder takes the same Ipopt iterations as the
// one warm-started from the solution in memory.
TEST_P(MultiplierTransferTest, ResultFolderRestartsPrimalDual) {
  const TaskSpec task = PendulumTask(GetParam());
  const TaskSolution coarse = SolveTask(task);
  ASSERT_TRUE(coarse.converged);
  ASSERT_NE(coarse.converged_multipliers, nullptr);
  const std::string dir =
      ::testing::TempDir() + "/multiplier_restart_" + std::string(GetParam());
  std::filesystem::remove_all(dir);
  WriteSolution(task, coarse, dir);
  const SolveResult read = ReadSolveResult(dir);
  ASSERT_NE(read.multipliers, nullptr);
  const MultiplierTracks& written = *coarse.converged_multipliers;
  EXPECT_EQ(read.multipliers->homotopy, written.homotopy);
  ASSERT_EQ(read.multipliers->tracks.size(), written.tracks.size());
  for (const auto& [key, entries] : written.tracks) {
    const auto it = read.multipliers->tracks.find(key);
    ASSERT_NE(it, read.multipliers->tracks.end()) << key;
    ASSERT_EQ(it->second.size(), entries.size()) << key;
    for (size_t e = 0; e < entries.size(); ++e) {
      EXPECT_EQ(it->second[e].fraction, entries[e].fraction) << key;
      EXPECT_EQ(it->second[e].values, entries[e].values) << key;
    }
  }
  const TaskMesh mesh =
      UniformMesh(15, coarse.transcription->degrees().front());
  MeshWarmStart from_files(read.trajectory);
  from_files.multipliers = read.multipliers;
  const TaskSolution a = SolveTaskOnMesh(task, mesh, from_files);
  const TaskSolution b =
      SolveTaskOnMesh(task, mesh, MeshWarmStart::FromSolution(coarse));
  ASSERT_TRUE(a.converged);
  EXPECT_EQ(a.stages.back().result.iterations,
            b.stages.back().result.iterations);
  EXPECT_NEAR(a.stages.back().result.objective,
              b.stages.back().result.objective,
              1e-9 * std::abs(b.stages.back().result.objective));
}

INSTANTIATE_TEST_SUITE_P(Schemes, MultiplierTransferTest,
                         ::testing::Values("trapezoidal", "backward_euler",
                                           "hermite_simpson",
                                           "hermite_simpson_compressed",
                                           "radau"));

TEST(MultiplierTracksCsvTest, RejectsMalformedFiles) {
  const std::string header = "key,fraction [t/T],component,value [NLP units]\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"key,t,component,value\n", "m.csv:1: key 'header'"},
      {header + "u,0.5,0,nan\n", "m.csv:2: key 'value'"},
      {header + "u,1.5,0,1\n", "m.csv:2: key 'fraction'"},
      {header + "u,0.5,1,1\n", "m.csv:2: key 'component'"},
      {header + "u,0.5,0,1\nu,0.5,0,2\nu,0.5,1,3\n", "m.csv:4: key 'u'"},
      {header + "u,0.5,0\n", "m.csv:2: expected 4 fields"},
      {header + ",0.5,0,1\n", "m.csv:2: key 'key'"},
  };
  for (const auto& [text, expected] : cases) {
    try {
      ParseMultiplierTracksCsv(text, "m.csv");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(expected, 0), 0u)
          << e.what() << " for " << text;
    }
  }
  const MultiplierTracks ok =
      ParseMultiplierTracksCsv(header + "u,0.5,0,1\nu,0.5,1,2\n", "m.csv");
  EXPECT_EQ(ok.At("u", 0.5, 2), Eigen::Vector2d(1.0, 2.0));
}

}  // namespace
}  // namespace workbench
