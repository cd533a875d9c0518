// A block sliding on the floor with Coulomb friction: the contact-implicit
// transcription must find the closed-form motion
//   x(t) = v0 t - mu g t^2 / 2 until t_stop = v0 / (mu g), then rest,
// with the friction force opposing the slip (lambda_par = -mu lambda_perp
// while sliding) and the normal force m g. This checks the slip pairing of
// contact/contact_constraints.h: the printed thesis eqs. 4.3.1j-k would let
// friction push along the slip.

#include "tests/support/sliding_block.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/io/csv_table.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/nlp/ipopt_solver.h"
#include "workbench/task/result_folder.h"
#include "workbench/task/solve.h"
#include "workbench/transcription/transcription.h"

namespace workbench {
namespace {

using testing::kBlockFriction;
using testing::kBlockGravity;
using testing::kBlockInitialSpeed;
using testing::kBlockMass;
constexpr double kMass = kBlockMass;        // kg
constexpr double kMu = kBlockFriction;      // friction coefficient
constexpr double kGravity = kBlockGravity;  // m/s^2
constexpr double kV0 = kBlockInitialSpeed;  // m/s

double ClosedFormX(double t) {
  const double stop = kV0 / (kMu * kGravity);
  const double s = std::min(t, stop);
  return kV0 * s - 0.5 * kMu * kGravity * s * s;
}

struct Case {
  const char* scheme;
  DynamicsForm form;
  std::string strategy;
};
void PrintTo(const Case& c, std::ostream* out) {
  *out << c.scheme
       << (c.form == DynamicsForm::kImplicit ? " implicit " : " explicit ")
       << c.strategy;
}

class SlidingBlockTest : public ::testing::TestWithParam<Case> {};

// The block sliding from v0 for 0.6 s on 31 knots, at rest on the floor.
TaskSpec SlidingBlockTask(const Case& c) {
  return testing::SlidingBlockTask(c.scheme, 31, c.form, c.strategy);
}

TEST_P(SlidingBlockTest, DeceleratesAtMuG) {
  const TaskSpec task = SlidingBlockTask(GetParam());
  const TaskSolution solution = SolveTask(task);
  ASSERT_TRUE(solution.converged)
      << solution.stages.back().result.status << " after "
      << solution.stages.back().result.iterations << " iterations";
  const Transcription& transcription = *solution.transcription;
  const Eigen::VectorXd& z = solution.z;
  const CollocationTrajectory trajectory = transcription.Unpack(z);
  double worst_x = 0.0;
  for (const TrajectoryPoint& p : trajectory.points()) {
    if (!p.is_knot) continue;
    worst_x = std::max(worst_x, std::abs(p.x[0] - ClosedFormX(p.time)));
    EXPECT_NEAR(p.x[1], 0.0, 1e-6);  // stays on the floor
  }
  // Per segment, the scheme's quadrature of the forces (its impulse / h)
  // is what the dynamics see: m g upwards, and -mu m g while sliding.
  // Point values may oscillate in the scheme's null space (the
  // trapezoid's alternating mode after the stop).
  for (int seg = 0; seg < trajectory.segment_count(); ++seg) {
    const std::vector<int>& ids = trajectory.segment_points()[seg];
    double normal = 0.0, tangential = 0.0;
    const std::vector<double> weights =
        trajectory.scheme().QuadratureWeights(trajectory.degrees()[seg]);
    for (size_t i = 0; i < ids.size(); ++i) {
      normal += weights[i] * trajectory.points()[ids[i]].lambda[0];
      tangential += weights[i] * trajectory.points()[ids[i]].lambda[1];
    }
    // Away from the stop event (which the schemes resolve differently).
    const double v_start = trajectory.points()[ids.front()].x[3];
    const double v_end = trajectory.points()[ids.back()].x[3];
    if (v_start > 0.1 && v_end > 0.1) {
      EXPECT_NEAR(normal, kMass * kGravity, 1e-3 * kMass * kGravity)
          << "segment " << seg;
      EXPECT_NEAR(tangential, -kMu * kMass * kGravity, 1e-3 * kMass * kGravity)
          << "segment " << seg;
    }
  }
  // Discretization error over h = 0.02 s: first order for backward Euler
  // (about v0 h / 2), and the stop event limits the others.
  const bool first_order = std::string(GetParam().scheme) == "backward_euler";
  EXPECT_LE(worst_x, first_order ? 3e-2 : 5e-3);
  EXPECT_LE(transcription.Complementarity(z).max_scaled, 1e-6);
  RecordProperty("max_position_error_m", std::to_string(worst_x));
}

// A homotopy step that cannot be met (products <= -1e-3 with nonnegative
// factors) fails after two converged steps: the result folder keeps the
// last converged step as trajectory.csv and the failed iterate beside it.
TEST(SlidingBlockResultTest, FailedHomotopyStepKeepsTheLastConvergedStep) {
  TaskSpec task =
      SlidingBlockTask({"trapezoidal", DynamicsForm::kImplicit, "relaxed"});
  task.homotopy = {1e-1, 1e-2, -1e-3};
  task.ipopt.max_iterations = 200;
  const TaskSolution solution = SolveTask(task);
  ASSERT_EQ(solution.stages.size(), 3u);
  EXPECT_TRUE(solution.stages[1].result.converged);
  EXPECT_FALSE(solution.stages[2].result.converged);
  EXPECT_FALSE(solution.converged);
  ASSERT_EQ(solution.converged_stage, 1);
  ASSERT_TRUE(solution.converged_trajectory.has_value());
  const std::string dir = ::testing::TempDir() + "/sliding_block_failed_step";
  std::filesystem::remove_all(dir);
  WriteSolution(task, solution, dir);
  EXPECT_TRUE(std::filesystem::exists(dir + "/last_iterate/trajectory.csv"));
  std::ifstream summary_file(dir + "/summary.json");
  std::stringstream summary;
  summary << summary_file.rdbuf();
  EXPECT_NE(summary.str().find("\"result_stage\": 1"), std::string::npos);
  // trajectory.csv is the converged step's: its last row's v.x is the
  // converged trajectory's final velocity, not the failed iterate's.
  const CsvTable points = CsvTable::Read(dir + "/trajectory.csv");
  ASSERT_EQ(points.Unit("v.x"), "m/s");
  const double written = points.Numbers("v.x").back();
  const double converged = solution.converged_trajectory->points().back().x[3];
  const double failed = solution.trajectory->points().back().x[3];
  EXPECT_NEAR(written, converged, 1e-12);
  EXPECT_GT(std::abs(converged - failed), 1e-9);
}

INSTANTIATE_TEST_SUITE_P(
    Schemes, SlidingBlockTest,
    ::testing::Values(
        Case{"trapezoidal", DynamicsForm::kExplicit, "relaxed"},
        Case{"trapezoidal", DynamicsForm::kImplicit, "relaxed"},
        Case{"trapezoidal", DynamicsForm::kImplicit, "penalty"},
        Case{"trapezoidal", DynamicsForm::kImplicit, "elastic"},
        Case{"backward_euler", DynamicsForm::kImplicit, "relaxed"},
        Case{"hermite_simpson", DynamicsForm::kImplicit, "relaxed"},
        Case{"hermite_simpson_2nd", DynamicsForm::kImplicit, "relaxed"},
        Case{"radau", DynamicsForm::kImplicit, "relaxed"}));

}  // namespace
}  // namespace workbench

namespace workbench {
namespace {

// Transcription::ProjectContacts: a converged solve stays as it is, and a
// point given an open gap with full weight on it and a friction force along
// its slip (what interpolation onto a new mesh produces between a touching
// and a lifted knot) gets contact variables within epsilon of its own
// kinematics. Reference: the complementarity products of the transcription
// itself (Transcription::Complementarity).
TEST(SlidingBlockProjectionTest, RepairsContactsAgainstTheirKinematics) {
  const TaskSpec task = testing::SlidingBlockTask("trapezoidal", 16);
  const TaskSolution solution = SolveTask(task);
  ASSERT_TRUE(solution.converged);
  const Transcription& transcription = *solution.transcription;
  const double tolerance = 1e-2;
  Eigen::VectorXd z = solution.z;
  transcription.ProjectContacts(&z, tolerance);
  EXPECT_LE((z - solution.z).lpNorm<Eigen::Infinity>(), 1e-6)
      << "a converged solve moved";
  // Knot 3 (t = 0.12 s, sliding forward at about 1.4 m/s): its gap point
  // is knot 4 (gap shift), lifted 5 cm; its forward friction force set to
  // 0.3 body weights.
  const auto& points = transcription.points();
  const Transcription::PointLayout& knot = points[3];
  const Transcription::PointLayout& next = points[4];
  Eigen::VectorXd broken = solution.z;
  broken[next.x + 1] += 0.05;      // m
  broken[knot.contact + 1] = 0.3;  // lambda_par+, body weights
  const double eps = *transcription.options().contact.homotopy_value;
  ASSERT_GT(transcription.Complementarity(broken).max_scaled, 0.04);
  transcription.ProjectContacts(&broken, tolerance);
  EXPECT_LE(transcription.Complementarity(broken).max_scaled, eps + tolerance);
  EXPECT_LT(broken[knot.contact], 1e-5) << "normal force over an open gap";
  EXPECT_LT(broken[knot.contact + 1], 1e-5) << "friction along the slip";
}

// Transcription::Pack of the solved trajectory with keep_slip_slack
// returns the NLP vector it came from, slip-speed slack gamma included:
// gamma may sit anywhere above |v_t| where no force acts on it (in
// flight), and a solve leaves it far above there. Without it, as onto
// another mesh, gamma is |v_t|. Reference: the solve's own NLP vector, and
// the slip speeds (gamma = |v_t| while sliding, eq. 4.3.1i and the slip
// pairs of contact_constraints.h).
TEST(SlidingBlockProjectionTest, PackKeepsTheTrajectorysSlipSlackOnItsMesh) {
  const TaskSpec task = testing::SlidingBlockTask("trapezoidal", 16);
  const TaskSolution solution = SolveTask(task);
  ASSERT_TRUE(solution.converged);
  const Transcription& transcription = *solution.transcription;
  const auto& points = transcription.points();
  ASSERT_EQ(transcription.contact_variables_per_point(), 4);
  auto gamma_of = [&](const Eigen::VectorXd& z, int point) {
    return z[points[point].contact + 3];
  };
  // Knot 14 (t = 0.56 s, at rest) made a point in flight (its forces
  // zero) with gamma 0.7 m/s.
  Eigen::VectorXd z = solution.z;
  const int rest = points[14].contact;
  z.segment(rest, 3).setZero();
  z[rest + 3] = 0.7;
  const double slip = gamma_of(solution.z, 3);
  ASSERT_GT(slip, 1.0);  // m/s, sliding
  const CollocationTrajectory trajectory = transcription.Unpack(z);
  const Eigen::VectorXd kept = transcription.Pack(trajectory, true);
  EXPECT_DOUBLE_EQ(gamma_of(kept, 14), 0.7);
  for (size_t p = 0; p < points.size(); ++p) {
    if (p == 14 || points[p].contact < 0) continue;
    // A gamma under |v_t| by the solve's tolerance is raised to it.
    EXPECT_NEAR(gamma_of(kept, static_cast<int>(p)),
                gamma_of(solution.z, static_cast<int>(p)), 1e-7)
        << "point " << p;
  }
  const Eigen::VectorXd moved = transcription.Pack(trajectory);
  EXPECT_LT(gamma_of(moved, 14), 1e-3);
  EXPECT_NEAR(gamma_of(moved, 3), slip, 1e-6);
}

// Transcription::LargestRowViolation: a converged solve has no row
// outside its bounds beyond Ipopt's tolerance, and an acceleration of knot
// 5 (t = 0.2 s) pushed by 3 m/s^2 makes one of that knot's dynamics rows
// the farthest out, by the amount an independent scan of every row's
// bounds finds.
TEST(SlidingBlockViolationTest, NamesTheRowFarthestOutsideItsBounds) {
  const TaskSpec task = testing::SlidingBlockTask("trapezoidal", 16);
  const TaskSolution solution = SolveTask(task);
  ASSERT_TRUE(solution.converged);
  const Transcription& transcription = *solution.transcription;
  EXPECT_LT(transcription.LargestRowViolation(solution.z).amount, 1e-6);
  Eigen::VectorXd z = solution.z;
  const Transcription::PointLayout& knot = transcription.points()[5];
  ASSERT_GE(knot.a, 0);
  z[knot.a] += 3.0;  // m/s^2 on x''
  const Transcription::RowViolation worst =
      transcription.LargestRowViolation(z);
  EXPECT_EQ(worst.key, "dynamics");
  EXPECT_NEAR(worst.time, 5 * 0.6 / 15, 1e-12);  // s
  const SparseNlp& nlp = transcription.nlp();
  Eigen::VectorXd g(nlp.num_constraints());
  nlp.Constraints(z.data(), g.data());
  double largest = 0.0;
  int row = -1;
  for (int j = 0; j < g.size(); ++j) {
    const double out = std::max(nlp.constraint_lower()[j] - g[j],
                                g[j] - nlp.constraint_upper()[j]);
    if (out > largest) largest = out, row = j;
  }
  EXPECT_EQ(worst.row, row);
  EXPECT_DOUBLE_EQ(worst.amount, largest);
  EXPECT_GT(worst.amount, 0.05);
  EXPECT_THROW(transcription.LargestRowViolation(Eigen::VectorXd(3)),
               std::invalid_argument);
}

// The elastic strategy with a weight far below the exact-penalty
// threshold (rho = 1e-8 objective units per NLP unit, raised by its
// minimum growth 10 four times to 1e-4): every NLP converges, but the
// slack ends above its bound, so the solve is a failure whose last stage
// says so, and the rows holding the slack up are named.
TEST(SlidingBlockResultTest, ElasticSlackAboveItsTargetIsAFailure) {
  TaskSpec task = testing::SlidingBlockTask("trapezoidal", 16,
                                            DynamicsForm::kImplicit, "elastic");
  task.homotopy = {1e-8};
  const TaskSolution solution = SolveTask(task);
  ASSERT_EQ(solution.stages.size(), 5u);  // 1e-8 and four extensions
  for (const SolveStage& stage : solution.stages) {
    EXPECT_TRUE(stage.result.converged) << stage.result.status;
  }
  EXPECT_DOUBLE_EQ(solution.stages.back().homotopy, 1e-4);
  EXPECT_TRUE(solution.stages.back().target_missed);
  EXPECT_FALSE(solution.stages.front().target_missed);  // more weight to come
  EXPECT_FALSE(solution.converged);
  EXPECT_GT(solution.stages.back().complementarity.slack,
            1.01 * task.transcription.contact.complementarity_tolerance);
  ASSERT_FALSE(solution.stages.back().slack_rows.empty());
  EXPECT_EQ(solution.stages.back().worst_row.row, -1);  // converged
  // The shipped schedule reaches the target on the same block.
  task.homotopy = {1e6, 1e8, 1e10};
  const TaskSolution reached = SolveTask(task);
  EXPECT_TRUE(reached.converged);
  EXPECT_FALSE(reached.stages.back().target_missed);
}

// A solve that goes straight to the end of the homotopy on a new mesh
// (HomotopyPlan::kLastStepThenAll, what refinement passes use) re-enters an
// elastic homotopy at the weight the warm start's solve ended at: from
// rho = 1 the block's 16-knot solve extends its schedule to 1e4 (measured:
// the slack is 0.10, 0.020, 2.8e-4, 2.7e-6 at 1, 10, 100, 1000), and the
// 24-knot solve starts at 1e4 with the multipliers that fit it, one stage
// at its target, where re-entering at rho = 1 would redo the extensions.
TEST(SlidingBlockResultTest, RefinedSolveReentersAtTheExtendedWeight) {
  TaskSpec task = testing::SlidingBlockTask("trapezoidal", 16,
                                            DynamicsForm::kImplicit, "elastic");
  task.homotopy = {1.0};
  const TaskSolution coarse = SolveTask(task);
  ASSERT_TRUE(coarse.converged);
  ASSERT_EQ(coarse.stages.size(), 5u);
  EXPECT_DOUBLE_EQ(coarse.stages.back().homotopy, 1e4);
  ASSERT_NE(coarse.converged_multipliers, nullptr);
  EXPECT_DOUBLE_EQ(coarse.converged_multipliers->homotopy, 1e4);
  TaskMesh mesh;
  mesh.degrees.assign(23, 1);
  for (int k = 0; k < 24; ++k) mesh.fractions.push_back(k / 23.0);
  const TaskSolution fine =
      SolveTaskOnMesh(task, mesh, MeshWarmStart::FromSolution(coarse),
                      HomotopyPlan::kLastStepThenAll);
  ASSERT_TRUE(fine.converged);
  ASSERT_EQ(fine.stages.size(), 1u);
  EXPECT_DOUBLE_EQ(fine.stages.front().homotopy, 1e4);
  EXPECT_LE(fine.stages.front().complementarity.slack,
            1.01 * task.transcription.contact.complementarity_tolerance);
}

// Transcription::SlackHoldingRows at the converged point of the block whose
// slack stays above its bound: stationarity in s (the KKT condition Ipopt
// met) says the rows' pulls -y_j dc_j/ds sum to d objective / ds = rho.
// Reference: dc/ds and d objective / ds by central differences in s, an
// independent code path from the Jacobian the shares are computed with.
TEST(SlidingBlockResultTest, SlackHoldingRowsCarryTheSlacksWeight) {
  TaskSpec task = testing::SlidingBlockTask("trapezoidal", 16,
                                            DynamicsForm::kImplicit, "elastic");
  task.homotopy = {1e-8};
  const TaskSolution solution = SolveTask(task);
  ASSERT_TRUE(solution.stages.back().result.converged);
  const Transcription& transcription = *solution.transcription;
  const SparseNlp& nlp = transcription.nlp();
  const Eigen::VectorXd& z = solution.z;
  const Eigen::VectorXd& y = solution.stages.back().result.multipliers;
  const int slack = transcription.strategy_variables().slack;
  ASSERT_GE(slack, 0);
  const double h = 1e-6;
  Eigen::VectorXd up = z, down = z;
  up[slack] += h;
  down[slack] -= h;
  Eigen::VectorXd c_up(nlp.num_constraints()), c_down(nlp.num_constraints());
  nlp.Constraints(up.data(), c_up.data());
  nlp.Constraints(down.data(), c_down.data());
  const Eigen::VectorXd pulls = -y.cwiseProduct(c_up - c_down) / (2.0 * h);
  const double weight =
      (nlp.Objective(up.data()) - nlp.Objective(down.data())) / (2.0 * h);
  // Stationarity in s holds to the dual infeasibility Ipopt stopped at.
  const double dual_infeasibility =
      solution.stages.back().result.dual_infeasibility;
  EXPECT_LT(dual_infeasibility, 1e-6);
  EXPECT_NEAR(pulls.sum(), weight, 1e-6 * weight + dual_infeasibility);
  int strongest = 0;
  pulls.maxCoeff(&strongest);
  const std::vector<Transcription::RowViolation> rows =
      transcription.SlackHoldingRows(z, y, nlp.num_constraints());
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.front().row, strongest);
  EXPECT_NEAR(rows.front().amount, pulls[strongest] / pulls.sum(), 1e-6);
  double shares = 0.0;
  for (size_t i = 0; i < rows.size(); ++i) {
    shares += rows[i].amount;
    if (i > 0) {
      EXPECT_LE(rows[i].amount, rows[i - 1].amount);
    }
  }
  EXPECT_LE(shares, 1.0 + 1e-12);
  EXPECT_GT(shares, 0.99);  // every elastic row pulls the same way
  EXPECT_EQ(rows.front().key.rfind("normal.", 0) == 0 ||
                rows.front().key.rfind("friction.", 0) == 0,
            true)
      << rows.front().key;
  EXPECT_EQ(transcription.SlackHoldingRows(z, y, 2).size(), 2u);
  EXPECT_THROW(transcription.SlackHoldingRows(z, Eigen::VectorXd(3), 1),
               std::invalid_argument);
  EXPECT_EQ(transcription.DescribeRow(z, rows.front().row).key,
            rows.front().key);
  EXPECT_THROW(transcription.DescribeRow(z, nlp.num_constraints()),
               std::invalid_argument);
}

// Transcription::SettleAccelerations: a knot whose gap point is lifted 5 cm
// loses its normal and friction forces to ProjectContacts, so its
// accelerations must become free flight's, (x, y, theta)'' = (0, -g, 0)
// (closed form), while a converged solve keeps its own. Both dynamics
// forms.
class SlidingBlockSettleTest : public ::testing::TestWithParam<DynamicsForm> {};

TEST_P(SlidingBlockSettleTest, AccelerationsFollowTheRepairedForces) {
  const TaskSpec task =
      testing::SlidingBlockTask("trapezoidal", 16, GetParam());
  const TaskSolution solution = SolveTask(task);
  ASSERT_TRUE(solution.converged);
  const Transcription& transcription = *solution.transcription;
  Eigen::VectorXd z = solution.z;
  transcription.SettleAccelerations(&z);
  EXPECT_LE((z - solution.z).lpNorm<Eigen::Infinity>(), 1e-6)
      << "a converged solve moved";
  const auto& points = transcription.points();
  const Transcription::PointLayout& knot = points[3];
  ASSERT_GE(knot.a, 0);
  // On the floor the knot's forces hold and brake it (its y'' is not 0
  // exactly: the trapezoid's alternating force split, thesis 6.2.3).
  EXPECT_LT(z[knot.a], -0.5 * testing::kBlockGravity * testing::kBlockFriction);
  EXPECT_LT(std::abs(z[knot.a + 1]), 0.1 * testing::kBlockGravity);
  Eigen::VectorXd broken = solution.z;
  broken[points[4].x + 1] += 0.05;  // m, the gap point of knot 3 lifted
  transcription.ProjectContacts(&broken, 1e-2);
  ASSERT_LT(broken[knot.contact], 1e-5);
  transcription.SettleAccelerations(&broken);
  EXPECT_NEAR(broken[knot.a], 0.0, 1e-4);                          // m/s^2
  EXPECT_NEAR(broken[knot.a + 1], -testing::kBlockGravity, 1e-4);  // m/s^2
  EXPECT_NEAR(broken[knot.a + 2], 0.0, 1e-9);                      // rad/s^2
  // The other points keep theirs.
  for (size_t p = 0; p < points.size(); ++p) {
    if (p == 3 || points[p].a < 0) continue;
    EXPECT_LE(
        (broken.segment(points[p].a, 3) - solution.z.segment(points[p].a, 3))
            .lpNorm<Eigen::Infinity>(),
        1e-6)
        << "point " << p;
  }
}

INSTANTIATE_TEST_SUITE_P(Forms, SlidingBlockSettleTest,
                         ::testing::Values(DynamicsForm::kExplicit,
                                           DynamicsForm::kImplicit));

}  // namespace
}  // namespace workbench
