// Step 1 of the physics-first guess (physics_guess.h): the task simulated
// on the compliant floor, passive or under the PD posture hold, with its
// pushes and the actuators' joint stops.

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "workbench/common/input_error.h"
#include "workbench/common/time_window.h"
#include "workbench/guess/physics_guess.h"
#include "workbench/integrators/compliant_ground.h"
#include "workbench/integrators/cvode_integrator.h"
#include "workbench/integrators/multibody_ode.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

const MultibodyModel& RequireMultibody(const TaskSpec& task) {
  const MultibodyModel* mb =
      task.model == nullptr ? nullptr : task.model->multibody();
  if (mb == nullptr) {
    ThrowInputError(task.source, 0, "guess.method",
                    "expected a multibody model for method = \"physics\" "
                    "(it simulates contacts), got model '" +
                        task.model_name + "'");
  }
  return *mb;
}

// q_target of the PD posture hold (workbench/task/guess_spec.h).
Eigen::VectorXd PostureTarget(const TaskSpec& task,
                              const MultibodyModel& model) {
  const std::string& posture = task.guess.physics.posture;
  if (posture == "initial") {
    return task.initial.nominal.head(model.dof());
  }
  const MultibodyModel::Pose* pose = model.FindPose(posture);
  if (pose == nullptr) {
    std::string names;
    for (const auto& p : model.poses()) names += ", " + p.name;
    ThrowInputError(task.source, 0, "guess.posture",
                    "expected \"initial\" or a pose of model '" + model.name() +
                        "' (" + names.substr(2) + "), got '" + posture + "'");
  }
  return pose->q;
}

// A push of the task: J_p^T F while start <= t <= end (N, N m).
struct Push {
  int body;
  Eigen::Vector2d point, force;
  double start, end;
};

// xdot = (qd, M^-1 (B u + J^T lambda_compliant - C qd - g + sum J_p^T F)).
template <typename T>
void SimulationRhs(const MultibodyModel& model,
                   const integrators::CompliantGroundOptions& ground,
                   const std::vector<Push>& pushes, double t,
                   const Eigen::VectorXd& u, const VectorX<T>& x,
                   VectorX<T>* xdot) {
  const int n = model.dof();
  const VectorX<T> q = x.head(n);
  const VectorX<T> qd = x.tail(n);
  const VectorX<T> lambda =
      integrators::CompliantContactForces<T>(model, q, qd, ground);
  const VectorX<T> u_t = u.cast<T>();
  VectorX<T> forces = GeneralizedForces<T>(model, q, qd, u_t, lambda);
  for (const Push& push : pushes) {
    if (!InTimeWindow(t, push.start, push.end)) continue;
    forces += PointJacobian<T>(model, q, push.body, push.point).transpose() *
              Vector2<T>(FromDouble<T>(push.force.x()),
                         FromDouble<T>(push.force.y()));
  }
  xdot->head(n) = qd;
  xdot->tail(n) = MassMatrix<T>(model, q).llt().solve(forces);
}

// Everything the simulation needs, shared by its right-hand sides.
struct Simulation {
  std::shared_ptr<const MultibodyModel> model;
  integrators::CompliantGroundOptions ground;
  std::vector<Push> pushes;
  bool pd = false;
  double kp = 0.0, kd = 0.0;
  Eigen::VectorXd target, u_lower, u_upper;

  double stop_stiffness = 0.0, stop_damping = 0.0, stop_margin = 0.0;
  Eigen::VectorXd q_lower, q_upper;

  // PD posture hold (or zero) plus the joint stops, clamped to the limits.
  Eigen::VectorXd Control(const Eigen::VectorXd& x) const {
    const int nu = model->actuated_count();
    Eigen::VectorXd u = Eigen::VectorXd::Zero(nu);
    const int n = model->dof();
    const std::vector<int>& actuated = model->actuated_coordinates();
    for (int j = 0; j < nu; ++j) {
      const int i = actuated[j];
      double torque = pd ? kp * (target[i] - x[i]) - kd * x[n + i] : 0.0;
      const double low = q_lower[i] + stop_margin;
      const double high = q_upper[i] - stop_margin;
      if (x[i] < low) {
        torque += stop_stiffness * (low - x[i]) - stop_damping * x[n + i];
      } else if (x[i] > high) {
        torque += stop_stiffness * (high - x[i]) - stop_damping * x[n + i];
      }
      u[j] = std::clamp(torque, u_lower[j], u_upper[j]);
    }
    return u;
  }
};

Simulation MakeSimulation(const TaskSpec& task) {
  const MultibodyModel& mb = RequireMultibody(task);
  const PhysicsGuessOptions& options = task.guess.physics;
  Simulation sim;
  // The model lives as long as the task's DynamicsModel: share its owner.
  sim.model = std::shared_ptr<const MultibodyModel>(task.model, &mb);
  sim.ground = options.ground;
  std::string why;
  if (!sim.ground.IsValid(&why)) {
    ThrowInputError(task.source, 0, "guess.ground", "expected " + why);
  }
  for (const Perturbation& p : task.transcription.perturbations) {
    const int body = mb.FindBody(p.body);
    if (body < 0) {
      ThrowInputError(task.source, 0, "perturbation.body",
                      "unknown body '" + p.body + "'");
    }
    sim.pushes.push_back({body, p.point, p.force, p.start, p.end});
  }
  const TranscriptionOptions& tr = task.transcription;
  sim.pd = options.controller == PhysicsGuessOptions::Controller::kPd;
  sim.kp = options.kp;
  sim.kd = options.kd;
  sim.target = PostureTarget(task, mb);
  sim.stop_stiffness = options.joint_stop_stiffness;
  sim.stop_damping = options.joint_stop_damping;
  sim.stop_margin = options.joint_stop_margin;
  const int n = mb.dof();
  const Eigen::VectorXd x_lower = tr.state_lower.size() == 2 * n
                                      ? tr.state_lower
                                      : task.model->StateLower();
  const Eigen::VectorXd x_upper = tr.state_upper.size() == 2 * n
                                      ? tr.state_upper
                                      : task.model->StateUpper();
  sim.q_lower = x_lower.head(n);
  sim.q_upper = x_upper.head(n);
  const int nu = mb.actuated_count();
  sim.u_lower = tr.control_lower.size() == nu ? tr.control_lower
                                              : task.model->ControlLower();
  sim.u_upper = tr.control_upper.size() == nu ? tr.control_upper
                                              : task.model->ControlUpper();
  return sim;
}

integrators::OdeSystem MakeSimulationOde(
    std::shared_ptr<const Simulation> sim) {
  using integrators::OdeJet;
  return integrators::MakeAutodiffOde(
      sim->model->state_size(),
      [sim](double t, const Eigen::VectorXd& x, Eigen::VectorXd* xdot) {
        SimulationRhs<double>(*sim->model, sim->ground, sim->pushes, t,
                              sim->Control(x), x, xdot);
      },
      [sim](double t, const VectorX<OdeJet>& x, VectorX<OdeJet>* xdot) {
        // The control law is held constant in the Newton matrix.
        Eigen::VectorXd values(x.size());
        for (int i = 0; i < x.size(); ++i) values[i] = x[i].a;
        SimulationRhs<OdeJet>(*sim->model, sim->ground, sim->pushes, t,
                              sim->Control(values), x, xdot);
      });
}

}  // namespace

std::vector<TrajectorySample> SimulatePhysics(const TaskSpec& task,
                                              const std::vector<double>& times,
                                              PhysicsGuessReport* report) {
  const auto start = Clock::now();
  auto sim = std::make_shared<const Simulation>(MakeSimulation(task));
  const MultibodyModel& model = *sim->model;
  const int nx = model.state_size();
  const integrators::OdeSystem ode = MakeSimulationOde(sim);
  Eigen::VectorXd x0 = task.initial.nominal.size() == nx
                           ? task.initial.nominal
                           : Eigen::VectorXd::Zero(nx);
  integrators::CvodeOptions cvode;
  cvode.rtol = 1e-6;
  cvode.atol = 1e-8;
  cvode.max_steps = 200000;
  const integrators::IntegrationResult result =
      integrators::Integrate(ode, x0, times, cvode);
  PhysicsGuessReport local;
  PhysicsGuessReport* out = report != nullptr ? report : &local;
  out->simulation_status = integrators::StatusName(result.status);
  out->simulation_message = result.message;
  out->simulated_duration = result.reached_time;
  out->simulation_steps = result.steps;
  std::vector<TrajectorySample> samples;
  const int n = model.dof();
  for (size_t k = 0; k < times.size(); ++k) {
    TrajectorySample s;
    if (k < result.states.size()) {
      s.x = result.states[k];
    } else {
      s.x = samples.empty() ? x0 : samples.back().x;  // held after a failure
    }
    s.u = sim->Control(s.x);
    const Eigen::VectorXd q = s.x.head(n), qd = s.x.tail(n);
    s.lambda =
        integrators::CompliantContactForces<double>(model, q, qd, sim->ground);
    s.xdot.resize(nx);
    try {
      ode.rhs(times[k], s.x, &s.xdot);
    } catch (const std::exception&) {
      s.xdot.setZero();
    }
    if (!s.xdot.allFinite()) s.xdot.setZero();
    samples.push_back(std::move(s));
  }
  out->simulation_time = SecondsSince(start);
  return samples;
}

}  // namespace workbench
