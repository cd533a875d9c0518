// The refinement loop (meshrefine/refine_loop.h) on problems with known
// answers:
//   - Bryson-Denham (workbench/tasks/bryson_denham.toml): J* = 4/(9 l) = 4
//     for l = 1/9 and u(t) = -2/(3 l) (1 - t/(3 l)) on [0, 3 l], 0 on the
//     boundary arc, mirrored after it (Bryson and Ho, Applied Optimal
//     Control, 1975, §3.11). u has kinks at t = 1/3 s and 2/3 s: uniform
//     doubling never puts a knot there, while a split into 3 (h, hp) does.
//   - the block move: u = 6 - 12 t, integral u^2 = 12 (Hermite-Simpson is
//     exact, the trapezoid is not).
// For each, refinement reaches the tolerance and hp does so with fewer NLP
// variables than uniform doubling; the counts below were measured with
// this code (`workbench refine bryson_denham --scheme trapezoidal --tol
// 1e-6 --strategy uniform|hp`, and so on) and are asserted as such.

#include "workbench/meshrefine/refine_loop.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "workbench/common/file_output.h"
#include "workbench/common/input_error.h"
#include "workbench/io/csv_table.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"

namespace workbench::meshrefine {
namespace {

constexpr double kBoundary = 1.0 / 9.0;  // l, m

// Bryson-Denham's optimal control (m/s^2) at t (s), T = 1 s.
double BrysonDenhamControl(double t) {
  const double arc = 3.0 * kBoundary;  // s, length of each unconstrained arc
  if (t < arc) return -2.0 / arc * (1.0 - t / arc);
  if (t > 1.0 - arc) return -2.0 / arc * (1.0 - (1.0 - t) / arc);
  return 0.0;
}

RefineResult Refine(const TaskSpec& task, const std::string& strategy,
                    double tol, int max_passes = 12) {
  RefineOptions options = RefineOptions::FromTask(task);
  options.strategy = strategy;
  options.settings.tol = tol;
  options.max_passes = max_passes;
  options.replay = false;
  return RefineTask(task, options);
}

const RefinePass& Final(const RefineResult& r) {
  return r.passes.at(r.best_pass);
}

std::string History(const RefineResult& r) {
  std::ostringstream text;
  for (const RefinePass& p : r.passes) {
    text << p.pass << ": " << p.mesh.mesh.scheme << " " << p.mesh.knots()
         << " knots, " << p.variables << " variables, eta "
         << p.max_relative_eta << "; ";
  }
  return text.str();
}

TaskSpec BrysonDenham(const std::string& scheme, int degree = 3) {
  TaskSpec task = LoadTask("bryson_denham");
  task.transcription.scheme = scheme;
  task.transcription.degree = degree;
  return task;
}

// |J - 4| <= objective_tol (m^2/s^3) and |u - u*| <= control_tol (m/s^2)
// at the collocated points (a Radau segment leaves u at its first knot
// free). eta bounds the dynamics residual, not the objective: the
// trapezoid's quadrature of u^2 keeps an O(h^2) error in J (12.461 for the
// block move at 11 knots, README) when its eta is already below 1e-6.
void ExpectBrysonDenhamOptimum(const RefineResult& r, double objective_tol,
                               double control_tol) {
  ASSERT_GE(r.best_pass, 0);
  const RefinePass& pass = Final(r);
  // J* = 4 m^2/s^3; the bound is imposed at the points only, so the path
  // may cross it slightly between them and J falls short by that much.
  EXPECT_NEAR(pass.objective, 4.0, objective_tol) << History(r);
  const CollocationTrajectory& trajectory = *r.best.trajectory;
  double worst_u = 0.0;
  for (const TrajectoryPoint& p : trajectory.points()) {
    EXPECT_LE(p.x[0], kBoundary + 1e-9) << "t = " << p.time;
    if (p.collocated) {
      worst_u =
          std::max(worst_u, std::abs(p.u[0] - BrysonDenhamControl(p.time)));
    }
  }
  EXPECT_LE(worst_u, control_tol) << "m/s^2, of |u*| <= 6";
  ::testing::Test::RecordProperty(
      pass.mesh.mesh.scheme + "_objective_error",
      FormatCsvNumber(std::abs(pass.objective - 4.0)));
  ::testing::Test::RecordProperty(pass.mesh.mesh.scheme + "_control_error",
                                  FormatCsvNumber(worst_u));
}

TEST(RefineLoopTest, BrysonDenhamFromTheTrapezoid) {
  const TaskSpec task = BrysonDenham("trapezoidal");
  const RefineResult uniform = Refine(task, "uniform", 1e-6);
  const RefineResult hp = Refine(task, "hp", 1e-6);
  ASSERT_TRUE(uniform.reached_tolerance()) << History(uniform);
  ASSERT_TRUE(hp.reached_tolerance()) << History(hp);
  ExpectBrysonDenhamOptimum(uniform, 5e-3, 0.1);  // trapezoid, 129 knots
  ExpectBrysonDenhamOptimum(hp, 2e-5, 0.05);      // Hermite-Simpson, 21
  // Uniform: 9 -> 17 -> 33 -> 65 -> 129 knots, 4 variables per knot (p, v,
  // u, a). hp: trapezoidal 9 -> Hermite-Simpson 9 -> 21 knots (split by 3:
  // knots at 1/3 and 2/3 s), 8 variables per segment plus 4.
  EXPECT_EQ(Final(uniform).mesh.knots(), 129) << History(uniform);
  EXPECT_EQ(Final(uniform).variables, 516);
  EXPECT_EQ(Final(hp).mesh.mesh.scheme, "hermite_simpson") << History(hp);
  EXPECT_EQ(Final(hp).variables, 164) << History(hp);
  EXPECT_LT(Final(hp).variables, Final(uniform).variables);
  EXPECT_LE(Final(hp).max_relative_eta, 1e-6);
  // Non-uniform: the 6 segments split by 3 are a third as long as the rest.
  const std::vector<double>& f = Final(hp).mesh.mesh.fractions;
  double shortest = 1.0, longest = 0.0;
  for (size_t k = 1; k < f.size(); ++k) {
    shortest = std::min(shortest, f[k] - f[k - 1]);
    longest = std::max(longest, f[k] - f[k - 1]);
  }
  EXPECT_NEAR(longest / shortest, 3.0, 1e-9);
  RecordProperty("uniform_variables", Final(uniform).variables);
  RecordProperty("hp_variables", Final(hp).variables);
}

TEST(RefineLoopTest, BrysonDenhamWithMixedRadauDegrees) {
  const TaskSpec task = BrysonDenham("radau", 3);
  const RefineResult uniform = Refine(task, "uniform", 1e-6);
  const RefineResult hp = Refine(task, "hp", 1e-6);
  ASSERT_TRUE(uniform.reached_tolerance()) << History(uniform);
  ASSERT_TRUE(hp.reached_tolerance()) << History(hp);
  // The kinks stay inside segments of degree 7 and 8: J is off by 2.2e-4.
  ExpectBrysonDenhamOptimum(hp, 3e-4, 0.05);
  // Uniform: 9 -> 17 -> 33 -> 65 knots of degree 3 (eta falls 8-fold per
  // halving). hp: the ph rule raises the two segments around the kinks to
  // degrees 7 and 8 and keeps the others at 3.
  EXPECT_EQ(Final(uniform).mesh.knots(), 65) << History(uniform);
  EXPECT_EQ(Final(uniform).variables, 771);
  EXPECT_EQ(Final(hp).variables, 135) << History(hp);
  EXPECT_EQ(Final(hp).DegreeDistribution(), "3:6 7:1 8:1") << History(hp);
  EXPECT_LT(Final(hp).variables, Final(uniform).variables);
  RecordProperty("uniform_variables", Final(uniform).variables);
  RecordProperty("hp_variables", Final(hp).variables);
}

TEST(RefineLoopTest, BlockMoveFromTheTrapezoid) {
  TaskSpec task = LoadTask("block_move");
  task.transcription.scheme = "trapezoidal";
  const RefineResult uniform = Refine(task, "uniform", 1e-6);
  const RefineResult hp = Refine(task, "hp", 1e-6);
  ASSERT_TRUE(uniform.reached_tolerance()) << History(uniform);
  ASSERT_TRUE(hp.reached_tolerance()) << History(hp);
  // Uniform: 11 -> 21 -> 41 -> 81 knots (the trapezoid's eta falls 8-fold
  // per halving). hp: one order raise, Hermite-Simpson being exact here.
  EXPECT_EQ(Final(uniform).variables, 324) << History(uniform);
  EXPECT_EQ(Final(hp).variables, 84) << History(hp);
  EXPECT_EQ(hp.passes.size(), 2u);
  EXPECT_NEAR(Final(hp).objective, 12.0, 1e-8);
  // The trapezoid's J error falls as h^2: 0.461 at 10 segments (README),
  // 0.461 / 64 = 7.2e-3 at 80.
  EXPECT_NEAR(Final(uniform).objective, 12.0, 8e-3);
}

// With absolute bounds per state unit the loop ends at the first pass
// whose max eta of every state row is within its unit's bound (the block
// move's trapezoid halved uniformly), and each pass's max_error is the
// largest max eta / bound.
TEST(RefineLoopTest, AbsoluteBoundsEndTheLoopWhenEveryRowIsWithin) {
  TaskSpec task = LoadTask("block_move");
  task.transcription.scheme = "trapezoidal";
  RefineOptions options = RefineOptions::FromTask(task);
  options.strategy = "uniform";
  options.replay = false;
  constexpr double kPosition = 2e-5, kVelocity = 1e-3;  // m, m/s
  options.absolute_tolerance = {{"m", kPosition}, {"m/s", kVelocity}};
  const RefineResult r = RefineTask(task, options);
  ASSERT_TRUE(r.reached_tolerance()) << History(r);
  ASSERT_GE(r.passes.size(), 3u) << History(r);
  auto within = [&](const RefinePass& p) {
    return p.max_eta[0] <= kPosition && p.max_eta[1] <= kVelocity;
  };
  for (size_t k = 0; k < r.passes.size(); ++k) {
    const RefinePass& p = r.passes[k];
    EXPECT_EQ(within(p), k + 1 == r.passes.size()) << History(r);
    EXPECT_DOUBLE_EQ(p.max_error, std::max(p.max_eta[0] / kPosition,
                                           p.max_eta[1] / kVelocity));
  }
  EXPECT_EQ(r.best_pass, static_cast<int>(r.passes.size()) - 1);
  EXPECT_NE(r.stop_detail.find("max eta / bound"), std::string::npos)
      << r.stop_detail;
}

TEST(RefineLoopTest, AbsoluteBoundsNameEveryStateUnit) {
  const TaskSpec task = LoadTask("block_move");
  RefineOptions options = RefineOptions::FromTask(task);
  options.replay = false;
  auto message = [&](const std::map<std::string, double>& bounds) {
    options.absolute_tolerance = bounds;
    try {
      RefineTask(task, options);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string missing = message({{"m", 1e-5}});
  EXPECT_NE(missing.find("refine.absolute_tol"), std::string::npos) << missing;
  EXPECT_NE(missing.find("missing 'm/s'"), std::string::npos) << missing;
  const std::string unknown =
      message({{"m", 1e-5}, {"m/s", 1e-4}, {"rad", 1e-3}});
  EXPECT_NE(unknown.find("got 'rad'"), std::string::npos) << unknown;
  const std::string negative = message({{"m", -1.0}, {"m/s", 1e-4}});
  EXPECT_NE(negative.find("positive absolute_tol bound for 'm'"),
            std::string::npos)
      << negative;
}

// The replay goal (meshrefine/replay_goal.h) on the pendulum swing-up at
// 11 knots, whose whole-horizon replay leaves 1 degree at 0.2 s: with the
// relative goal met from pass 0 (tol 1), only R1-R2 ask for knots, and
// only in the segments starting before the goal's 1 s (the later ones are
// unbounded); the loop ends once the measured replay stays within 1 degree
// for 1 s, and refinement.csv records how long each pass's replay held.
TEST(RefineLoopTest, ReplayGoalRefinesBeforeItsHorizonUntilTheReplayHolds) {
  TaskSpec task = LoadTask("pendulum_swing_up");
  task.knots = {11};
  RefineOptions options = RefineOptions::FromTask(task);
  options.strategy = "h";
  options.settings.tol = 1.0;
  options.replay_horizon = 1.0;  // s
  const RefineResult r = RefineTask(task, options);
  ASSERT_TRUE(r.reached_tolerance()) << History(r) << r.stop_detail;
  ASSERT_GE(r.passes.size(), 2u) << History(r);
  const RefinePass& first = r.passes.front();
  EXPECT_LT(first.replay_hold, 1.0);
  EXPECT_LE(first.max_relative_eta, 1.0);
  EXPECT_GT(first.max_error, 1.0);  // R1-R2's bounds only
  for (size_t k = 0; k + 1 < r.passes.size(); ++k) {
    EXPECT_LT(r.passes[k].replay_hold, 1.0) << "pass " << k;
  }
  const RefinePass& last = r.passes.back();
  EXPECT_GE(last.replay_hold, 1.0);
  EXPECT_DOUBLE_EQ(last.max_error, last.max_relative_eta / 1.0);
  // Pass 1 keeps pass 0's knots at and after 1 s and adds none there.
  const std::vector<double>& before = first.mesh.mesh.fractions;
  const std::vector<double>& after = r.passes[1].mesh.mesh.fractions;
  const double goal = 1.0 / task.transcription.duration;  // fraction
  auto from_goal_on = [&](const std::vector<double>& fractions) {
    std::vector<double> kept;
    for (double f : fractions) {
      if (f >= goal - 1e-12) kept.push_back(f);
    }
    return kept;
  };
  EXPECT_GT(after.size(), before.size());
  EXPECT_EQ(from_goal_on(after).size(), from_goal_on(before).size());
  const std::string csv = RefinementCsv(*task.model, r.passes);
  const CsvTable table = CsvTable::Parse(csv, "refinement.csv");
  EXPECT_DOUBLE_EQ(table.Numbers("replay_hold")[0], first.replay_hold);
  EXPECT_DOUBLE_EQ(table.Numbers("replay_hold").back(), last.replay_hold);
  EXPECT_EQ(table.Unit("replay_growth"), "1/s");
  EXPECT_NE(r.stop_detail.find("the replay within 1 cm / 1 deg"),
            std::string::npos)
      << r.stop_detail;
}

// The stop rule on hand-made passes (no solve): each branch of
// EndsAfterPass's contract, the replay goal's kNoProgress included (every
// segment within its replay bound, the replay still leaving early).
TEST(RefineLoopTest, StopRuleAfterAConvergedPass) {
  RefineOptions options;
  options.settings.tol = 1e-3;
  options.max_passes = 10;
  RefinePass record;
  record.pass = 3;
  RefineResult result;
  auto ends = [&](double max_error, double elapsed = 0.0) {
    record.max_error = max_error;
    result = RefineResult{};
    return EndsAfterPass(record, options, elapsed, &result);
  };
  // Relative goal: e_k = relative eta, compared with tol.
  EXPECT_FALSE(ends(2e-3));
  ASSERT_TRUE(ends(9e-4));
  EXPECT_EQ(result.stop, RefineStop::kTolerance);
  EXPECT_EQ(result.stop_detail.rfind("pass 3: max relative eta", 0), 0u)
      << result.stop_detail;
  ASSERT_TRUE(ends(std::nan("")));
  EXPECT_EQ(result.stop, RefineStop::kErrorFailure);
  record.pass = 9;  // the last pass the budget allows
  ASSERT_TRUE(ends(2e-3));
  EXPECT_EQ(result.stop, RefineStop::kMaxPasses);
  record.pass = 3;
  options.max_wall_time = 60.0;  // s
  EXPECT_FALSE(ends(2e-3, 59.0));
  ASSERT_TRUE(ends(2e-3, 61.0));
  EXPECT_EQ(result.stop, RefineStop::kMaxWallTime);
  options.max_wall_time = 0.0;
  // Replay goal: e_k already normalized (tol 1), and the replay must hold.
  options.replay_horizon = 0.17;  // s
  record.replay_hold = 0.05;      // s
  EXPECT_FALSE(ends(1.5));
  ASSERT_TRUE(ends(0.8));
  EXPECT_EQ(result.stop, RefineStop::kNoProgress);
  EXPECT_NE(result.stop_detail.find("every segment within its replay bound"),
            std::string::npos)
      << result.stop_detail;
  EXPECT_NE(result.stop_detail.find("for 0.05 s of 0.17 s"), std::string::npos)
      << result.stop_detail;
  record.replay_hold = 0.2;  // s
  ASSERT_TRUE(ends(0.8));
  EXPECT_EQ(result.stop, RefineStop::kTolerance);
  EXPECT_EQ(result.stop_detail.rfind("pass 3: max e_k", 0), 0u)
      << result.stop_detail;
}

TEST(RefineLoopTest, ReplayGoalNeedsTheReplayAndFitsTheHorizon) {
  const TaskSpec task = LoadTask("pendulum_swing_up");  // 2 s
  RefineOptions options = RefineOptions::FromTask(task);
  options.replay_horizon = 2.5;
  try {
    RefineTask(task, options);
    ADD_FAILURE() << "a replay horizon past the task's was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("refine.replay_horizon"),
              std::string::npos)
        << e.what();
  }
  options.replay_horizon = 1.0;
  options.replay = false;
  std::string why;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_NE(why.find("replay"), std::string::npos) << why;
  options.replay = true;
  options.replay_horizon = -1.0;
  EXPECT_FALSE(options.IsValid(&why));
}

// A pass whose solve fails (here: Ipopt stopped after one iteration) ends
// the loop; the previous pass stays the result, in memory and on disk.
TEST(RefineLoopTest, FailedPassKeepsThePreviousResult) {
  const TaskSpec task = BrysonDenham("trapezoidal");
  RefineOptions options = RefineOptions::FromTask(task);
  options.strategy = "uniform";
  options.settings.tol = 1e-12;  // unreachable: the loop must go on
  options.replay = true;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("refine_loop_test_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  RefineCallbacks callbacks;
  int mesh_solves = 0;
  callbacks.solve_on_mesh = [&](const TaskSpec& t, const TaskMesh& mesh,
                                const MeshWarmStart& w, HomotopyPlan plan) {
    TaskSpec limited = t;
    if (++mesh_solves == 2) limited.ipopt.max_iterations = 1;
    return SolveTaskOnMesh(limited, mesh, w, plan);
  };
  callbacks.on_pass = [&](const RefinePass& pass, const TaskSolution& solution,
                          const std::vector<RefinePass>& passes) {
    WriteRefinePass(task, dir.string(), pass, solution, passes);
  };
  const RefineResult r = RefineTask(task, options, callbacks);
  ASSERT_EQ(r.passes.size(), 3u) << History(r);
  EXPECT_EQ(r.stop, RefineStop::kSolverFailure);
  EXPECT_EQ(r.best_pass, 1);
  EXPECT_FALSE(r.passes[2].converged);
  EXPECT_EQ(r.passes[2].status, "Maximum_Iterations_Exceeded");
  EXPECT_TRUE(std::isnan(r.passes[2].max_relative_eta));
  EXPECT_EQ(r.best.stages.back().knots, 17);
  EXPECT_NE(r.stop_detail.find("the result is pass 1"), std::string::npos)
      << r.stop_detail;
  // On disk: pass 1's result, the failed iterate beside it, three rows.
  std::ifstream summary(dir / "summary.json");
  std::stringstream text;
  text << summary.rdbuf();
  EXPECT_NE(text.str().find("\"converged\": true"), std::string::npos);
  EXPECT_NE(text.str().find("\"knots\": 17"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "failed_pass_2" / "summary.json"));
  std::ifstream csv(dir / "refinement.csv");
  std::vector<std::string> lines;
  for (std::string line; std::getline(csv, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0].rfind("pass,strategy,scheme,knots,segments,variables,"
                           "degrees,refinement,max_relative_eta [-],"
                           "max_error [-],"
                           "max_eta.m [m],max_eta.m_per_s [m/s],"
                           "max_replay_drift.m [m],"
                           "max_replay_drift.m_per_s [m/s],replay_status,",
                           0),
            0u)
      << lines[0];
  EXPECT_NE(lines[3].find("Maximum_Iterations_Exceeded,false"),
            std::string::npos)
      << lines[3];
  EXPECT_NE(lines[2].find(",ok,"), std::string::npos) << lines[2];
  EXPECT_NE(lines[0].find(",converged,objective,cpu_time [s],wall_time [s]"),
            std::string::npos)
      << lines[0];
  // The objective column is the pass's task objective, as summary.json
  // has it; the CPU time is Ipopt's, summed over the pass's stages.
  const CsvTable table = CsvTable::Read(dir / "refinement.csv");
  const nlohmann::json json = nlohmann::json::parse(text.str());
  EXPECT_DOUBLE_EQ(table.Numbers("objective")[1],
                   json.at("task_objective").get<double>());
  EXPECT_NEAR(table.Numbers("cpu_time")[1], json.at("cpu_time_s").get<double>(),
              1e-9);
  // Not > 0: this 17-knot solve can take less than the process clock's
  // tick, and then Ipopt reports 0 s.
  EXPECT_GE(table.Numbers("cpu_time")[1], 0.0);
  std::filesystem::remove_all(dir);
}

// A converged pass less accurate than an earlier one (here: pass 2 solved
// on the task's own 9 knots instead of the 33 asked for, as a refined
// contact problem may find a less accurate motion) does not replace it:
// the result, in memory and in the directory, is the most accurate pass;
// pass 2's is in pass_2/, and the loop goes on from it.
TEST(RefineLoopTest, LessAccuratePassKeepsTheBestResult) {
  const TaskSpec task = BrysonDenham("trapezoidal");
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("refine_loop_best_" + std::to_string(::getpid()));
  std::vector<int> knots_asked;
  auto refine = [&](int max_passes) {
    RefineOptions options = RefineOptions::FromTask(task);
    options.strategy = "uniform";
    options.settings.tol = 1e-12;  // unreachable: the loop must go on
    options.max_passes = max_passes;
    options.replay = false;
    std::filesystem::remove_all(dir);
    knots_asked.clear();
    RefineCallbacks callbacks;
    callbacks.solve_on_mesh = [&](const TaskSpec& t, const TaskMesh& mesh,
                                  const MeshWarmStart& w, HomotopyPlan plan) {
      knots_asked.push_back(static_cast<int>(mesh.fractions.size()));
      if (knots_asked.size() == 2) return SolveTask(t);
      return SolveTaskOnMesh(t, mesh, w, plan);
    };
    callbacks.on_pass = [&](const RefinePass& pass,
                            const TaskSolution& solution,
                            const std::vector<RefinePass>& passes) {
      WriteRefinePass(task, dir.string(), pass, solution, passes);
    };
    return RefineTask(task, options, callbacks);
  };
  auto last_stage_knots = [&](const std::filesystem::path& folder) {
    const nlohmann::json summary =
        nlohmann::json::parse(std::ifstream(folder / "summary.json"));
    return summary.at("stages").back().at("knots").get<int>();
  };

  // Stopped on pass 2: the result is pass 1, and the detail says so.
  RefineResult r = refine(3);
  ASSERT_EQ(r.passes.size(), 3u) << History(r);
  EXPECT_EQ(r.stop, RefineStop::kMaxPasses);
  EXPECT_EQ(r.passes[2].mesh.knots(), 9);
  EXPECT_GT(r.passes[2].max_relative_eta, r.passes[1].max_relative_eta);
  EXPECT_EQ(r.best_pass, 1);
  EXPECT_EQ(r.best.stages.back().knots, 17);
  EXPECT_NE(
      r.stop_detail.find("the result is pass 1, the lowest max relative eta"),
      std::string::npos)
      << r.stop_detail;
  EXPECT_EQ(last_stage_knots(dir), 17);
  EXPECT_EQ(last_stage_knots(dir / "pass_2"), 9);

  // One pass more, from pass 2's 9 knots: 17 again, as accurate as pass 1
  // (a tie goes to the later pass).
  r = refine(4);
  ASSERT_EQ(r.passes.size(), 4u) << History(r);
  for (const RefinePass& p : r.passes) ASSERT_TRUE(p.converged) << p.pass;
  EXPECT_EQ(knots_asked, (std::vector<int>{17, 33, 17}));
  EXPECT_DOUBLE_EQ(r.passes[3].max_relative_eta, r.passes[1].max_relative_eta);
  EXPECT_EQ(BestPass(r.passes), 3);
  EXPECT_EQ(r.best_pass, 3);
  EXPECT_EQ(r.stop_detail.find("the result is pass"), std::string::npos);
  EXPECT_EQ(last_stage_knots(dir), 17);
  std::filesystem::remove_all(dir);
}

TEST(RefineLoopTest, BudgetsEndTheLoop) {
  const TaskSpec task = BrysonDenham("trapezoidal");
  RefineResult r = Refine(task, "uniform", 1e-6, /*max_passes=*/2);
  EXPECT_EQ(r.stop, RefineStop::kMaxPasses);
  EXPECT_EQ(r.passes.size(), 2u);
  EXPECT_EQ(r.best_pass, 1);

  RefineOptions options = RefineOptions::FromTask(task);
  options.strategy = "uniform";
  options.settings.tol = 1e-6;
  options.max_knots = 20;  // 9 -> 17 fits, 33 does not
  options.replay = false;
  r = RefineTask(task, options);
  EXPECT_EQ(r.stop, RefineStop::kMaxKnots);
  EXPECT_EQ(r.passes.size(), 2u);
  EXPECT_NE(r.stop_detail.find("33 knots > 20"), std::string::npos)
      << r.stop_detail;

  options.strategy = "bisect";
  EXPECT_THROW(RefineTask(task, options), InputError);
}

// With max_new_knots, each pass adds at most that many knots (B4 of
// refinement_strategy.h), where the unlimited h pass adds more.
TEST(RefineLoopTest, KnotBudgetBoundsEachPass) {
  const TaskSpec task = BrysonDenham("trapezoidal");
  RefineOptions options = RefineOptions::FromTask(task);
  options.strategy = "h";
  options.settings.tol = 1e-6;
  options.max_passes = 3;
  options.replay = false;
  const RefineResult free = RefineTask(task, options);
  ASSERT_GE(free.passes.size(), 2u) << History(free);
  const int free_added =
      free.passes[1].mesh.knots() - free.passes[0].mesh.knots();
  EXPECT_GT(free_added, 3) << History(free);

  options.settings.max_new_knots = 3;
  const RefineResult budgeted = RefineTask(task, options);
  ASSERT_EQ(budgeted.passes.size(), 3u) << History(budgeted);
  for (size_t p = 1; p < budgeted.passes.size(); ++p) {
    ASSERT_TRUE(budgeted.passes[p].converged) << History(budgeted);
    EXPECT_EQ(budgeted.passes[p].mesh.knots(),
              budgeted.passes[p - 1].mesh.knots() + 3)
        << History(budgeted);
  }
  EXPECT_LT(budgeted.passes[2].max_relative_eta,
            budgeted.passes[0].max_relative_eta);
}

// A refined pass that fails is retried from the last converged pass with
// half the knots it added, and that budget holds for the passes after.
// The solver here fails every mesh that adds more than 2 knots to the
// last converged one (a stand-in for a refined contact problem whose
// re-entry diverges when the mesh moves too far from the solved one).
TEST(RefineLoopTest, FailedPassIsRetriedWithHalfTheNewKnots) {
  const TaskSpec task = BrysonDenham("trapezoidal");
  RefineOptions options = RefineOptions::FromTask(task);
  options.strategy = "h";
  options.settings.tol = 1e-12;  // unreachable: the loop must go on
  options.settings.max_new_knots = 4;
  options.max_passes = 4;
  options.replay = false;
  int converged_knots = 0;          // of the last converged pass
  std::vector<HomotopyPlan> plans;  // of each refined pass's solve
  RefineCallbacks callbacks;
  callbacks.solve_on_mesh = [&](const TaskSpec& t, const TaskMesh& mesh,
                                const MeshWarmStart& w, HomotopyPlan plan) {
    plans.push_back(plan);
    TaskSpec limited = t;
    if (static_cast<int>(mesh.fractions.size()) > converged_knots + 2) {
      limited.ipopt.max_iterations = 1;
    }
    return SolveTaskOnMesh(limited, mesh, w, plan);
  };
  callbacks.on_pass = [&](const RefinePass& pass, const TaskSolution&,
                          const std::vector<RefinePass>&) {
    if (pass.converged) converged_knots = pass.mesh.knots();
  };
  const RefineResult r = RefineTask(task, options, callbacks);
  ASSERT_EQ(r.passes.size(), 4u) << History(r);
  const int knots0 = r.passes[0].mesh.knots();
  EXPECT_FALSE(r.passes[1].converged) << History(r);
  EXPECT_EQ(r.passes[1].mesh.knots(), knots0 + 4);
  ASSERT_TRUE(r.passes[2].converged) << History(r);
  EXPECT_EQ(r.passes[2].mesh.knots(), knots0 + 2);
  EXPECT_NE(r.passes[2].refinement.find(
                "retry of pass 1 from pass 0 with at most 2 new knots"),
            std::string::npos)
      << r.passes[2].refinement;
  ASSERT_TRUE(r.passes[3].converged) << History(r);
  EXPECT_EQ(r.passes[3].mesh.knots(), knots0 + 4);
  EXPECT_EQ(r.stop, RefineStop::kMaxPasses) << r.stop_detail;
  EXPECT_EQ(r.best_pass, 3);
  EXPECT_LT(r.passes[3].max_relative_eta, r.passes[0].max_relative_eta);
  // Passes 1 and 2 could still be retried and solve the last homotopy
  // step only; pass 3, the last of the budget, keeps the fallback.
  ASSERT_EQ(options.homotopy, HomotopyPlan::kLastStepThenAll);
  EXPECT_EQ(plans, (std::vector<HomotopyPlan>{HomotopyPlan::kLastStep,
                                              HomotopyPlan::kLastStep,
                                              HomotopyPlan::kLastStepThenAll}));
  EXPECT_EQ(WithoutFallback(HomotopyPlan::kReentryThenAll),
            HomotopyPlan::kReentry);
  EXPECT_EQ(WithoutFallback(HomotopyPlan::kAllSteps), HomotopyPlan::kAllSteps);

  // Without retries the loop ends at the failed pass, keeping pass 0, and
  // the pass keeps the fallback.
  options.retry_failed_passes = false;
  plans.clear();
  const RefineResult once = RefineTask(task, options, callbacks);
  ASSERT_EQ(once.passes.size(), 2u) << History(once);
  EXPECT_EQ(plans, std::vector<HomotopyPlan>{HomotopyPlan::kLastStepThenAll});
  EXPECT_EQ(once.stop, RefineStop::kSolverFailure);
  EXPECT_EQ(once.best_pass, 0);
}

TEST(RefineLoopTest, PassRecordsMeasureEveryRow) {
  const TaskSpec task = LoadTask("pendulum_swing_up");
  RefineOptions options = RefineOptions::FromTask(task);
  options.settings.tol = 1e-4;
  const RefineResult r = RefineTask(task, options);
  ASSERT_TRUE(r.reached_tolerance()) << History(r);
  for (const RefinePass& p : r.passes) {
    ASSERT_EQ(p.max_eta.size(), 2);
    ASSERT_EQ(p.max_replay_drift.size(), 2);
    EXPECT_EQ(p.replay_status, "ok");
    EXPECT_EQ(static_cast<int>(p.segment_error.size()), p.mesh.segments());
    EXPECT_DOUBLE_EQ(
        p.max_relative_eta,
        *std::max_element(p.segment_error.begin(), p.segment_error.end()));
    EXPECT_GT(p.iterations, 0);
  }
  EXPECT_EQ(r.passes[0].strategy, "initial");
  EXPECT_EQ(r.passes[0].DegreeDistribution(), "1:39");
  const std::string csv = RefinementCsv(*task.model, r.passes);
  EXPECT_NE(csv.find("max_eta.rad [rad],max_eta.rad_per_s [rad/s]"),
            std::string::npos)
      << csv;
}

}  // namespace
}  // namespace workbench::meshrefine
