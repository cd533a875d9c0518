#ifndef WORKBENCH_TRANSCRIPTION_TRANSCRIPTION_H_
#define WORKBENCH_TRANSCRIPTION_TRANSCRIPTION_H_

#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/contact/contact_strategy.h"
#include "workbench/model/dynamics_model.h"
#include "workbench/nlp/sparse_nlp.h"
#include "workbench/transcription/multiplier_tracks.h"
#include "workbench/transcription/trajectory.h"
#include "workbench/transcription/transcription_options.h"

namespace workbench {

// Direct collocation with implicit contacts: the NLP of thesis eqs.
// 4.3.1a-k (Appendix C) for any scheme of the registry, on a non-uniform
// mesh, with the dynamics imposed at every collocation point through
// acceleration variables (see DynamicsForm).
//
// Variables, in time order of the points (knots and interior points):
//   x (state, where the point has one), u, contact variables of the enabled
//   contact points [lambda_perp, lambda_par+, lambda_par-, gamma] (slip) or
//   [lambda_perp, lambda_par] (no slip), all forces in units of
//   force_scale, and a (accelerations) where the point is collocated; then
//   the horizon T when it is free.
//
// Constraints: the scheme's defects (linear in x and a, bilinear with a free
// T), the dynamics at each collocated point, the gap phi(q) >= 0 at every
// point with a state, and the contact complementarity of each point
// carrying forces (see contact/contact_constraints.h).
class Transcription {
 public:
  struct PointLayout {
    double fraction = 0.0;  // t / T
    bool is_knot = false;
    bool collocated = false;
    int x = -1;  // first state variable; -1 for a derived (compressed) state
    int u = -1;
    int contact = -1;  // first contact variable; -1 when forces are derived
    int a = -1;        // first acceleration variable, -1 if not collocated
    double quadrature = 0.0;  // weight in integral objectives (times T)
    // Under a contact schedule a phase boundary knot is two points with one
    // state (contact_schedule.h): the end of the earlier phase (kBefore)
    // and the start of the later one (kAfter).
    BoundarySide side = BoundarySide::kJoined;
  };

  // Builds the NLP. Throws InputError for options the model or scheme
  // cannot take (unknown scheme, bad mesh, wrong box sizes, a second-order
  // scheme on a first-order model, an unknown disabled contact).
  Transcription(std::shared_ptr<const DynamicsModel> model,
                const TranscriptionOptions& options);

  const SparseNlp& nlp() const { return nlp_; }
  SparseNlp& mutable_nlp() { return nlp_; }
  const TranscriptionOptions& options() const { return options_; }
  const DynamicsModel& model() const { return *model_; }
  const CollocationScheme& scheme() const { return *scheme_; }
  const std::vector<PointLayout>& points() const { return points_; }
  const std::vector<std::vector<int>>& segment_points() const {
    return segment_points_;
  }
  const std::vector<double>& mesh() const { return mesh_; }
  const std::vector<int>& degrees() const { return degrees_; }
  // Enabled contact points (model contact indices).
  const std::vector<int>& enabled_contacts() const { return enabled_; }
  int contact_variables_per_point() const { return contact_width_; }
  double force_scale() const { return force_scale_; }
  int duration_variable() const { return duration_var_; }
  // The phase durations T_p (s) of a schedule with free durations
  // (ContactSchedule::free_durations), one per phase; empty otherwise.
  const std::vector<int>& phase_duration_variables() const {
    return phase_vars_;
  }
  // The plastic impacts of a schedule (ContactSchedule::plastic_impacts):
  // per impact knot, its later copy (a point index), the model contact
  // indices in contact after it (touching down or already on the floor)
  // and the first of their impulse variables [Lambda_perp, Lambda_par] per
  // contact, in force_scale() times seconds.
  struct Impact {
    int point = -1;
    std::vector<int> contacts;
    int impulses = -1;
  };
  const std::vector<Impact>& impacts() const { return impacts_; }
  // Time (s) of the mesh point at fraction f of the mesh at `z`: f T, or
  // with phase durations sum_{q<p} T_q + T_p (f - b_p) / (b_{p+1} - b_p).
  double TimeAt(const Eigen::VectorXd& z, double fraction) const;
  // The complementarity strategy and the variables it shares.
  const ContactStrategy& contact_strategy() const { return *strategy_; }
  const StrategyVariables& strategy_variables() const {
    return strategy_variables_;
  }

  // The NLP vector of a trajectory given on any mesh: every point's
  // variables from the trajectory's interpolant at the point's time
  // (contact forces converted to variables, gamma = |slip velocity|).
  // With `keep_slip_slack`, for a trajectory on this very mesh, gamma is
  // the trajectory's own where it is larger: in flight gamma is free above
  // |v_t| and a solve leaves it far above, so only then does Pack return
  // the NLP vector the trajectory came from. Carried onto another mesh,
  // the large values cost the falling task's first two refined passes
  // 1815 to 2556 iterations against 1437, and 1146 to 2507 against 946
  // (docs/results.md; plausibly through Ipopt's row scaling, which their
  // gradients set at the start).
  Eigen::VectorXd Pack(const CollocationTrajectory& trajectory,
                       bool keep_slip_slack = false) const;
  // The same from any sampler of fraction f = t / T in [0, 1]; `duration`
  // initializes a free horizon. A sample's gamma, where it has one, is
  // taken where it is above |v_t|.
  using Sampler = std::function<TrajectorySample(double fraction)>;
  Eigen::VectorXd Pack(const Sampler& sampler, double duration) const;
  // Makes the contact variables of every point agree with that point's own
  // kinematics in z (relaxed strategy with slip; other settings are left
  // alone), as a warm start interpolated onto a new mesh needs: a new point
  // between a touching and a lifted knot gets an open gap with half the
  // force, or a slip speed with a sticking friction force, whose products
  // exceed a small epsilon by orders of magnitude. Per contact, with phi at
  // the gap point and v_t at the point, and only where a product or the
  // cone exceeds its bound by more than `tolerance` (NLP units; points of
  // a converged solve keep theirs): gamma >= |v_t|; lambda_perp = eps / (2
  // phi) where phi > 0; lambda_par+ = eps / (2 (gamma + v_t)), lambda_par-
  // = eps / (2 (gamma - v_t)); lambda_par+ + lambda_par- scaled down to mu
  // lambda_perp; while slipping, the force against the slip raised to mu
  // lambda_perp - eps / (2 gamma) (Coulomb). The dynamics rows then carry
  // the change until SettleAccelerations moves it into the defect rows.
  void ProjectContacts(Eigen::VectorXd* z, double tolerance) const;
  // Sets every collocated point's acceleration variables to what its own
  // dynamics rows give at its state, controls and contact forces: one
  // Newton step on those rows, exact because they are linear in a (M(q) a
  // in the implicit form, eq. 3.3.2; a itself in the explicit form). A
  // warm start interpolated onto a new mesh, or repaired by
  // ProjectContacts, then leaves its mismatch in the defect rows, where it
  // is O(h) times the change in a, instead of in the force balance.
  void SettleAccelerations(Eigen::VectorXd* z) const;
  // The trajectory of an NLP vector.
  CollocationTrajectory Unpack(const Eigen::VectorXd& z) const;
  // Horizon of an NLP vector (s).
  double Duration(const Eigen::VectorXd& z) const;

  // Largest complementarity products |a b| over the pairs imposed, by kind
  // and unit, and in the NLP's own units (gap in m, forces in force_scale,
  // slip speeds in m/s) for convergence tests.
  struct ComplementarityReport {
    double normal = 0.0;      // max |phi lambda_perp|, m N
    double friction = 0.0;    // max of the cone and slip products, N m/s
    double max_scaled = 0.0;  // max over every product, NLP units
    // The elastic strategy's product bound s (NLP units); -1 without one.
    double slack = -1.0;
    // The strategy's own objective terms at z (penalty products, elastic
    // slack; objective units): the task's objective is the rest.
    double objective_term = 0.0;
  };
  ComplementarityReport Complementarity(const Eigen::VectorXd& z) const;

  // The row of the NLP farthest outside its bounds at `z`, by the tag its
  // block was recorded under: key ("dynamics", "defect.0", "gap",
  // "impact", ...; "untagged" for boundary and duration rows), the row's
  // offset inside its tagged block, its time [s] (TimeAt of the tag's
  // fraction) and the amount (the row's NLP units). amount 0 and row -1
  // when every row is within its bounds.
  struct RowViolation {
    double amount = 0.0;
    int row = -1;
    std::string key;
    int offset = 0;
    double time = 0.0;  // s
  };
  RowViolation LargestRowViolation(const Eigen::VectorXd& z) const;
  // Row `row`'s tag, offset and time at `z` (amount 0); throws
  // std::invalid_argument for a row outside the NLP.
  RowViolation DescribeRow(const Eigen::VectorXd& z, int row) const;

  // The rows that hold the strategy's slack s up at a KKT point (z, the
  // constraint multipliers y): stationarity in s reads rho = -sum_j y_j
  // dc_j/ds while s is above its bound, so row j carries the share
  // -y_j dc_j/ds / (-sum_j y_j dc_j/ds) of the slack's weight (amount, a
  // fraction; rows pushing s down have negative shares and are left out). The
  // `count` largest shares, largest first, ties by row; none without a slack.
  // Where the slack stops above its target these name the mode rows that
  // contradict the motion, unlike the rows at the slack's bound (every
  // relaxed row the objective profits from sits there too). Throws
  // std::invalid_argument for vectors of another NLP.
  std::vector<RowViolation> SlackHoldingRows(const Eigen::VectorXd& z,
                                             const Eigen::VectorXd& y,
                                             int count) const;

  // Ipopt's multipliers of this NLP: bound multipliers of the variables
  // (size n each) and constraint multipliers (size m).
  struct Multipliers {
    Eigen::VectorXd z_lower, z_upper, constraints;
  };
  // `from`'s multipliers (a solve on another mesh of the same model,
  // options and contacts) carried to this NLP's variables and rows, so a
  // refined mesh starts primal-dual: ImportMultipliers(from.
  // ExportMultipliers(duals)). Each row and variable is tracked in time by a
  // key (what it is: dynamics, a defect equation, the normal or friction
  // pair of one contact, a variable's component, the first and last points
  // apart). A point-wise multiplier is the point's quadrature weight times
  // a density (its part of the Lagrangian approximates an integral), so the
  // density is interpolated linearly in t / T between `from`'s entries of
  // the same key and scaled by the new weight; defect rows scale as their
  // scheme declares (DefectEquation::multiplier_scale: integral-form rows
  // carry the costate unscaled). The free horizon, an elastic slack and a
  // schedule's phase durations carry their bound multipliers as they are
  // (a schedule with another phase count gets zero). Rows and variables
  // without a counterpart get zero. On the same mesh it returns `duals`
  // (up to rounding).
  Multipliers TransferMultipliers(const Transcription& from,
                                  const Multipliers& duals) const;
  // The mesh-free form of this NLP's multipliers, and back (homotopy left
  // 0). Export throws std::invalid_argument for sizes not this NLP's.
  MultiplierTracks ExportMultipliers(const Multipliers& duals) const;
  Multipliers ImportMultipliers(const MultiplierTracks& tracks) const;

 private:
  void BuildPoints();
  void AddDynamics();
  // Implicit dynamics of point ids[i] as a sum of terms (multibody only).
  void AddImplicitDynamics(const std::vector<int>& ids, int i, double tau);
  void AddDefects();
  void AddContacts();
  void AddObjective();
  void ApplyBoundsAndBoxes();
  // Records rows [first_row, first_row + count) under `key` at t / T =
  // `fraction` with multiplier scale `scale` (TransferMultipliers).
  void TagRows(int first_row, int count, std::string key, double fraction,
               double scale);
  // max(lower - c(z), c(z) - upper) per row; throws std::invalid_argument
  // naming `caller` for a vector of another NLP.
  Eigen::VectorXd RowExcess(const Eigen::VectorXd& z, const char* caller) const;
  // The largest excess of the contact pair blocks' rows (0 when none is
  // violated): what a scheduled strategy's elastic slack must start above.
  double ContactRowViolation(const Eigen::VectorXd& z) const;
  // The weight a point's multipliers scale with: its quadrature weight, or
  // the objective's stand-in for a point outside the quadrature.
  double PointScale(const PointLayout& point) const;
  // The length of the interval [f0, f1] of one segment: z[var] * fraction
  // when a variable scales it (the free horizon T, or the phase duration
  // T_p of its phase), else `fixed` (s).
  struct TimeScale {
    int var = -1;
    double fraction = 0.0;
    double fixed = 0.0;
  };
  TimeScale TimeScaleOf(double f0, double f1) const;
  // Phase durations and sum_p T_p = T (AddContacts' schedule), and the
  // rows joining the two copies of each boundary knot: one state, or one
  // configuration and the plastic impact map at a touchdown.
  void AddPhaseDurations();
  void AddBoundaryKnotRows(int after);
  // Schedule column of each enabled contact (-1 without a schedule).
  std::vector<int> ScheduleColumns() const;
  std::vector<std::pair<std::string, std::pair<int, int>>> VariableBlocks(
      size_t index) const;
  // Variables outside the points, by multiplier track: the free horizon
  // ("duration"), the strategy's shared slack ("slack") and the phase
  // durations of a schedule ("phases").
  std::vector<std::pair<std::string, std::vector<int>>> SingleVariables() const;

  std::shared_ptr<const DynamicsModel> model_;
  TranscriptionOptions options_;
  std::shared_ptr<const CollocationScheme> scheme_;
  const ContactStrategy* strategy_ = nullptr;
  StrategyVariables strategy_variables_;
  SparseNlp nlp_;
  std::vector<double> mesh_;  // knot fractions
  std::vector<int> degrees_;
  std::vector<PointLayout> points_;
  std::vector<std::vector<int>> segment_points_;  // indices into points_
  std::vector<int> knot_points_;                  // point index of each knot
  std::vector<int> enabled_;
  int contact_width_ = 0;
  double force_scale_ = 1.0;
  int duration_var_ = -1;
  std::vector<int> phase_vars_;
  std::vector<Impact> impacts_;
  int nx_ = 0, nq_ = 0, nu_ = 0, na_ = 0;
  struct ContactBlock {
    std::vector<int> vars;
    int contact;
    bool normal;  // the normal pair, else the friction pairs
  };
  std::vector<ContactBlock> contact_blocks_;
  struct RowTag {
    int first_row, count;
    std::string key;
    double fraction, scale;
  };
  std::vector<RowTag> row_tags_;
  struct DynamicsRows {
    int first_row;  // na_ rows
    int a;          // the point's first acceleration variable
  };
  std::vector<DynamicsRows> dynamics_rows_;
};

}  // namespace workbench

#endif  // WORKBENCH_TRANSCRIPTION_TRANSCRIPTION_H_
