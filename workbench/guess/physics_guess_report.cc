#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "workbench/guess/physics_guess.h"

namespace workbench {

std::string PhysicsGuessReport::Format() const {
  char line[512];
  std::string text;
  std::snprintf(line, sizeof(line),
                "physics guess: simulation %s, %.3g s simulated in %ld steps, "
                "%.3g s wall\n",
                simulation_status.c_str(), simulated_duration, simulation_steps,
                simulation_time);
  text += line;
  if (!simulation_message.empty()) text += "  " + simulation_message + "\n";
  for (const Term& term : terms) {
    std::snprintf(line, sizeof(line),
                  "  fit term %-10s 1/2|r|^2 %.3e -> %.3e (%d residuals, "
                  "dimensionless)\n",
                  term.name.c_str(), term.initial_cost, term.final_cost,
                  term.residuals);
    text += line;
  }
  std::snprintf(line, sizeof(line),
                "  fit: %d Ceres iterations, %.3g s wall; defect and dynamics "
                "2-norm %.3e -> %.3e (row units); max defect %.3e (m, rad, "
                "m/s, rad/s), max dynamics %.3e (%s), max contact %.3e\n",
                fit_iterations, fit_time, initial_collocation_norm,
                final_collocation_norm, max_defect, max_dynamics,
                "N, N m or m/s^2, rad/s^2", max_contact);
  text += line;
  text += "  " + fit_termination + "\n";
  return text;
}

std::string PhysicsGuessReport::Json() const {
  nlohmann::json j;
  j["method"] = "physics";
  j["simulation_status"] = simulation_status;
  j["simulation_message"] = simulation_message;
  j["simulated_duration_s"] = simulated_duration;
  j["simulation_steps"] = simulation_steps;
  j["simulation_time_s"] = simulation_time;
  nlohmann::json terms_json = nlohmann::json::object();
  for (const Term& term : terms) {
    terms_json[term.name] = {{"residuals", term.residuals},
                             {"initial_half_squared_norm", term.initial_cost},
                             {"final_half_squared_norm", term.final_cost}};
  }
  j["fit_terms_dimensionless"] = terms_json;
  j["fit_iterations"] = fit_iterations;
  j["fit_termination"] = fit_termination;
  j["fit_time_s"] = fit_time;
  j["max_defect_row_units"] = max_defect;
  j["max_dynamics_row_units"] = max_dynamics;
  j["max_contact_row_units"] = max_contact;
  j["initial_collocation_norm_row_units"] = initial_collocation_norm;
  j["final_collocation_norm_row_units"] = final_collocation_norm;
  return j.dump();
}

}  // namespace workbench
