#ifndef WORKBENCH_TASK_GUESS_SPEC_H_
#define WORKBENCH_TASK_GUESS_SPEC_H_

// How a task's first solve is initialized: plain data, set from a task
// file's [guess] table (workbench/task/task_file.cc) and used by the solve
// (workbench/task/solve.h) and the physics-first fit
// (workbench/guess/physics_guess.h, which implements the options below).

#include <string>

#include "workbench/common/name_table.h"
#include "workbench/integrators/compliant_ground.h"

namespace workbench {

// Options of the physics-first initial guess: the simulation on the
// compliant floor and the weights of the least-squares fit.
struct PhysicsGuessOptions {
  // Joint torques during the simulation.
  enum class Controller {
    kPassive,  // u = 0
    kPd,       // u = clamp(kp (q_target - q) - kd qd) on the actuated joints
  };
  Controller controller = Controller::kPassive;
  double kp = 400.0;  // N m/rad (N/m on prismatic joints), >= 0
  double kd = 40.0;   // N m s/rad (N s/m), >= 0
  // q_target: the task's initial configuration ("initial") or a pose name
  // of the model.
  std::string posture = "initial";
  // Joint stops, made by the actuators (the NLP has no other force that
  // keeps a joint inside its position limits): past limit - margin, the
  // torque gains joint_stop_stiffness (lower - q + margin) - joint_stop_damping
  // qd (and the mirror image at the upper limit); the sum with the
  // controller's torque is clamped to the effort limits.
  double joint_stop_stiffness = 2000.0;  // N m/rad, >= 0
  double joint_stop_damping = 100.0;     // N m s/rad, >= 0
  double joint_stop_margin = 0.0;        // rad, >= 0

  // The floor of the simulation (stiffness, damping, friction; see
  // integrators/compliant_ground.h). Its friction coefficient defaults to
  // the model's.
  integrators::CompliantGroundOptions ground;

  // Fit weights; each residual is dimensionless (weight times a value in
  // the unit stated). The fit minimizes 1/2 the sum of their squares.
  double sample_weight = 1.0;           // per m or rad of q - q_sim
  double velocity_time = 0.1;           // s: v - v_sim weighs
                                        //   sample_weight * velocity_time
  double control_sample_weight = 0.01;  // per N m (N) of u - u_sim
  double force_sample_weight = 0.1;     // per body weight of lambda -
                                        //   lambda_sim, per m/s of gamma
  double defect_weight = 100.0;         // per unit of a defect or dynamics row
  double contact_weight = 10.0;         // per unit of a violated contact row
  double smoothness_weight = 0.1;       // per step of u (100 N m), forces (body
                                        //   weights) and gamma (m/s)
  int max_iterations = 40;              // Ceres iterations, >= 1
};

// How the first solve of a task is initialized (thesis §4.5, §6.2.2.1).
enum class GuessMethod {
  kLinear,   // linear interpolation from the initial to the final state
  kHold,     // the initial state held over the horizon
  kFile,     // a trajectory CSV written by `workbench solve`
  kPhysics,  // simulated on a compliant floor, then fitted to the mesh
             // (workbench/guess/physics_guess.h)
};

struct GuessSpec {
  GuessMethod method = GuessMethod::kLinear;
  // Standard deviation of the white noise added to the guessed controls
  // (N m) and contact forces (units of the model's weight), seeded.
  double noise = 0.0;
  unsigned seed = 1;
  std::string file;             // kFile: path of a trajectory.csv
  PhysicsGuessOptions physics;  // kPhysics
};

// The guess methods and controllers by their task-file names ([guess]
// method, controller).
const NameTable<GuessMethod>& GuessMethodNames();
const NameTable<PhysicsGuessOptions::Controller>& GuessControllerNames();

}  // namespace workbench

#endif  // WORKBENCH_TASK_GUESS_SPEC_H_
