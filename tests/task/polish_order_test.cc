// Refinement of a polished contact problem converges at the scheme's order.
//
// The pushed block (tests/support/sliding_block.h) slides under a
// minimum-effort push and sticks at about 0.47 s: its friction force jumps
// from mu m g to 0 there. On a uniform mesh the switch falls inside a
// segment. Polished (task/polish.h), the switch is a knot at the solved
// stop and each phase is smooth: the slide is a double integrator with the
// constant deceleration mu g and a linear u, the stick is at rest. On the
// trapezoid the velocity rows are then exact (vdot and f_v the same line)
// and the position rows carry eta = O(h^3): the slope of eq. 4.5.8's eta
// that convergence_order_test measures on the smooth block move (theory in
// its header, r = 2 -> 3, within +-0.3). The contact-implicit plans on
// uniform meshes converge more slowly: in the segment holding the stop the
// knot forces ramp the friction from mu m g to 0, so the velocity's
// interpolant bends at a rate mu g / h there, and the position rows' eta is
// O(h^2) in that segment (1.73 measured over 9 to 33 knots, the stop's
// place in its segment moving with the mesh). The polished switch itself
// converges to the optimal stop (PushedBlockCost below) at the
// trapezoid's global order, 2.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "tests/support/log_log_slope.h"
#include "tests/support/sliding_block.h"
#include "workbench/common/number_format.h"
#include "workbench/integrators/collocation_error.h"
#include "workbench/meshrefine/refine_loop.h"
#include "workbench/task/polish.h"
#include "workbench/task/solve.h"

namespace workbench {
namespace {

using testing::kBlockFriction;
using testing::kBlockGravity;
using testing::kBlockInitialSpeed;
using testing::kBlockMass;
using testing::kPushedBlockDuration;
using testing::kPushedBlockTarget;
using testing::LogLogSlope;
using testing::PushedBlockTask;

// The pushed block's cost if it slides for tau [s] and sticks after, by a
// path independent of the transcription. Sliding, xddot = w - mu g with
// w = u / m; the minimum of the integral of w^2 reaching x(tau) = X,
// v(tau) = 0 from v0 has w = c1 + c2 t (the adjoint of a double integrator
// is linear), c1, c2 from the two end conditions
//   c1 tau + c2 tau^2 / 2 = -v0 + mu g tau,
//   c1 tau^2 / 2 + c2 tau^3 / 6 = X - v0 tau + mu g tau^2 / 2.
// Cost: m^2 (c1^2 tau + c1 c2 tau^2 + c2^2 tau^3 / 3) plus the force cost
// 1e-3 (mu m g)^2 tau of the sliding friction (sticking with u = 0 needs
// none; the normal force m g costs the same for every tau).
double PushedBlockCost(double tau) {
  const double mu_g = kBlockFriction * kBlockGravity;
  const double a = tau, b = tau * tau / 2, d = tau * tau * tau / 6;
  const double r1 = -kBlockInitialSpeed + mu_g * tau;
  const double r2 =
      kPushedBlockTarget - kBlockInitialSpeed * tau + mu_g * tau * tau / 2;
  const double det = a * d - b * b;
  const double c1 = (r1 * d - b * r2) / det;
  const double c2 = (a * r2 - b * r1) / det;
  const double friction = kBlockFriction * kBlockMass * kBlockGravity;  // N
  return kBlockMass * kBlockMass *
             (c1 * c1 * tau + c1 * c2 * tau * tau +
              c2 * c2 * tau * tau * tau / 3) +
         1e-3 * friction * friction * tau;
}

// The optimal stop: PushedBlockCost's minimum over [0.42, 0.6] s by golden
// section (0.474163 s; the free stop is at 0.408 s).
double OptimalStop() {
  const double g = (std::sqrt(5.0) - 1.0) / 2.0;
  double lo = 0.42, hi = 0.6;
  for (int i = 0; i < 80; ++i) {
    const double t1 = hi - g * (hi - lo), t2 = lo + g * (hi - lo);
    if (PushedBlockCost(t1) < PushedBlockCost(t2)) {
      hi = t2;
    } else {
      lo = t1;
    }
  }
  return (lo + hi) / 2;
}

// The last stage's Ipopt status, for failure messages.
std::string LastStatus(const TaskSolution& solution) {
  return solution.stages.empty() ? "no stage"
                                 : solution.stages.back().result.status;
}

// Max eta over every row and segment (eq. 4.5.8), and the longest segment
// [s] of the trajectory.
struct MeshError {
  double max_eta = 0.0;
  double max_segment = 0.0;
};
MeshError ErrorOf(const DynamicsModel& model,
                  const CollocationTrajectory& trajectory) {
  MeshError error;
  for (const integrators::SegmentError& e :
       integrators::ComputeCollocationErrors(model, trajectory)) {
    EXPECT_TRUE(e.quadrature_converged) << "segment " << e.segment;
    error.max_eta = std::max(error.max_eta, e.eta.maxCoeff());
  }
  const std::vector<double> fractions = MeshOfTrajectory(trajectory).fractions;
  for (size_t k = 0; k + 1 < fractions.size(); ++k) {
    error.max_segment =
        std::max(error.max_segment,
                 (fractions[k + 1] - fractions[k]) * trajectory.end_time());
  }
  return error;
}

// `segments` equal segments on [0, b] and on [b, 1] (fractions).
TaskMesh TwoPhaseMesh(double b, int segments) {
  TaskMesh mesh;
  mesh.scheme = "trapezoidal";
  for (int k = 0; k <= segments; ++k) {
    mesh.fractions.push_back(b * k / segments);
  }
  for (int k = 1; k <= segments; ++k) {
    mesh.fractions.push_back(b + (1.0 - b) * k / segments);
  }
  mesh.degrees.assign(mesh.fractions.size() - 1, 1);
  return mesh;
}

TEST(PolishOrderTest, PolishedSwitchMeshConvergesAtTheTrapezoidsOrder) {
  // The contact-implicit plan the polish starts from: 17 knots, h = 0.05 s,
  // the stop inside segment 9.
  const TaskSpec task = PushedBlockTask("trapezoidal", 17);
  const TaskSolution solved = SolveTask(task);
  ASSERT_TRUE(solved.converged) << LastStatus(solved);

  const Polish polished =
      PolishTrajectory(task, *solved.trajectory, PolishModeOptions());
  ASSERT_TRUE(polished.solution.converged) << LastStatus(polished.solution);
  ASSERT_EQ(polished.schedule.phases(), 2);
  EXPECT_EQ(polished.schedule.modes[0][0], ScheduledMode::kSlidingForward);
  EXPECT_EQ(polished.schedule.modes[1][0], ScheduledMode::kSticking);

  // The solved switch: the boundary knot's solved time.
  const std::vector<double>& nominal = polished.solution.transcription->mesh();
  const std::vector<double> solved_fractions =
      MeshOfTrajectory(*polished.solution.trajectory).fractions;
  const auto at_boundary =
      std::find_if(nominal.begin(), nominal.end(), [&](double f) {
        return std::abs(f - polished.schedule.boundaries[1]) <=
               kScheduleBoundaryTolerance;
      });
  ASSERT_NE(at_boundary, nominal.end());
  const double b = solved_fractions[at_boundary - nominal.begin()];
  const double kStop = OptimalStop();
  EXPECT_NEAR(b * kPushedBlockDuration, kStop, 2e-3);

  // The exact scheduled problem with that switch, on 4 to 16 segments per
  // phase, warm-started from the polished plan.
  ContactSchedule schedule = polished.schedule;
  schedule.boundaries = {0.0, b, 1.0};
  const TaskSpec scheduled = ScheduledTask(task, schedule, "scheduled");
  std::vector<double> h, eta, switch_error;
  for (int segments : {4, 6, 8, 12, 16}) {
    const TaskSolution on_mesh =
        SolveTaskOnMesh(scheduled, TwoPhaseMesh(b, segments),
                        MeshWarmStart(polished.solution.trajectory));
    ASSERT_TRUE(on_mesh.converged) << segments << ": " << LastStatus(on_mesh);
    // The switch moves to where the discrete dynamics put it (free
    // durations), the trapezoid's O(h^2) from the optimal stop.
    const std::vector<double> fractions =
        MeshOfTrajectory(*on_mesh.trajectory).fractions;
    switch_error.push_back(
        std::abs(fractions[segments] * kPushedBlockDuration - kStop));
    const MeshError error = ErrorOf(*task.model, *on_mesh.trajectory);
    h.push_back(error.max_segment);
    eta.push_back(error.max_eta);
  }
  const double polished_slope = LogLogSlope(h, eta);
  EXPECT_NEAR(polished_slope, 3.0, 0.3);
  const double switch_slope = LogLogSlope(h, switch_error);
  EXPECT_NEAR(switch_slope, 2.0, 0.3);
  EXPECT_LE(switch_error.back(), 5e-4);  // s

  // The contact-implicit plans on uniform meshes of about the same sizes.
  std::vector<double> h_implicit, eta_implicit;
  for (int knots : {9, 13, 17, 25, 33}) {
    const TaskSolution uniform =
        SolveTask(PushedBlockTask("trapezoidal", knots));
    ASSERT_TRUE(uniform.converged) << knots << ": " << LastStatus(uniform);
    const MeshError error = ErrorOf(*task.model, *uniform.trajectory);
    h_implicit.push_back(error.max_segment);
    eta_implicit.push_back(error.max_eta);
  }
  const double implicit_slope = LogLogSlope(h_implicit, eta_implicit);
  EXPECT_LE(implicit_slope, 2.3);  // O(h^2) in the stop's segment
  EXPECT_GT(eta_implicit.back(), 10 * eta.back());
  RecordProperty("optimal_stop_s", FormatScientific(kStop, 6));
  RecordProperty("switch_error_finest_s",
                 FormatScientific(switch_error.back(), 3));
  RecordProperty("switch_slope", FormatScientific(switch_slope, 3));
  RecordProperty("polished_eta_slope", FormatScientific(polished_slope, 3));
  RecordProperty("contact_implicit_eta_slope",
                 FormatScientific(implicit_slope, 3));
  RecordProperty("polished_max_eta_finest", FormatScientific(eta.back(), 3));
  RecordProperty("contact_implicit_max_eta_finest",
                 FormatScientific(eta_implicit.back(), 3));
}

// The refinement loop on the pushed block to max relative eta 1e-6: with
// --polish, pass 1 polishes the 17-knot contact-implicit plan and later
// passes split segments inside the phases (Betts' h rule, which assumes
// the scheme's order), the stop staying a knot; without, every pass is a
// new contact-implicit problem whose stop falls inside a segment, where
// eta falls as h^2 instead of h^3 (test above).
TEST(PolishOrderTest, RefineAfterPolishReachesTheTolerance) {
  meshrefine::RefineOptions options;
  options.strategy = "h";
  options.max_passes = 8;
  options.polish = true;
  options.replay = false;
  options.settings.tol = 1e-6;
  const meshrefine::RefineResult polished =
      meshrefine::RefineTask(PushedBlockTask("trapezoidal", 17), options);
  options.polish = false;
  const meshrefine::RefineResult implicit =
      meshrefine::RefineTask(PushedBlockTask("trapezoidal", 17), options);
  ASSERT_EQ(polished.stop, meshrefine::RefineStop::kTolerance)
      << polished.stop_detail;
  ASSERT_EQ(implicit.stop, meshrefine::RefineStop::kTolerance)
      << implicit.stop_detail;
  ASSERT_GE(polished.passes.size(), 2u);
  EXPECT_EQ(polished.passes[1].strategy, "polish");
  // The polish alone takes eta down by more than 10x on the same 17 knots
  // (3.4e-4 -> 8.8e-6 when recorded); the contact-implicit loop needs far
  // more knots for the same tolerance (37 against 342 when recorded).
  EXPECT_LT(polished.passes[1].max_relative_eta,
            0.1 * polished.passes[0].max_relative_eta);
  const int polished_knots = polished.passes.back().mesh.knots();
  const int implicit_knots = implicit.passes.back().mesh.knots();
  EXPECT_LT(4 * polished_knots, implicit_knots);
  RecordProperty("polished_knots", polished_knots);
  RecordProperty("contact_implicit_knots", implicit_knots);
}

}  // namespace
}  // namespace workbench
