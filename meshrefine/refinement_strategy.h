#ifndef MESHREFINE_REFINEMENT_STRATEGY_H_
#define MESHREFINE_REFINEMENT_STRATEGY_H_

// Mesh refinement strategies: from a solved mesh and its error per segment
// to the next mesh. The error of segment k is
//   e_k = max_i relative_eta_k,i = max_i eta_k,i / (1 + w_i)
// (integrators/collocation_error.h: eta of thesis eq. 4.5.8 in Betts'
// relative form), dimensionless, and the goal is max_k e_k <= tol.
//
// Error model (Betts, "Practical Methods for Optimal Control and Estimation
// Using Nonlinear Programming", 2nd ed., SIAM 2010, §4.7.4): on a segment of
// length h, e_k ~ C_k h^(p - r + 1) with p the discretization's order and r
// its order reduction. Splitting the segment into n equal pieces (n - 1
// points added) leaves each piece with
//   e_k,n = e_k n^-q,   q = p - r + 1.                                  (B1)
// The nominal q used here (SegmentErrorExponent) is that of eta itself:
// eps (eq. 4.5.7) vanishes at the segment's c collocated points, so it is
// O(h^c) inside the segment and eta = integral |eps| dt is O(h^(c + 1)):
// q = c + 1, i.e. backward Euler 2, trapezoid 3, Hermite-Simpson 4 (all
// forms), Radau of degree d d + 1. These are the slopes that
// tests/integrators/convergence_order_test.cc measures (README); for
// Hermite-Simpson and Radau they lie below p + 1 (order 4 and 2d - 1 hold
// at the knots only), which is Betts' r.
// Betts estimates r from two passes: a segment split into n pieces whose
// error went from e_parent to e_child shows the exponent
//   q_obs = log(e_parent / e_child) / log n,                            (B2)
// kept in [1, q]; a kink of the solution inside the segment
// (a contact event, a constraint arc's junction) lowers it. The h strategy
// then splits into the fewest pieces that bring (B1) under safety * tol:
//   n = ceil((e_k / (safety tol))^(1/q)), 2 <= n <= max_pieces.         (B3)
// (Betts adds the points one at a time to the segment of largest predicted
// error, at most 5 per segment and pass; the closed form B3 with the same cap
// is the per-segment equivalent.)
// With a budget of M new knots per pass (max_new_knots) smaller than B3's
// total, the points go one at a time, as Betts adds them, to the segment
// whose predicted error (B1 at its current pieces n_k) is largest,
//   k* = argmax e_k n_k^-q_k  over segments with n_k below B3's count,  (B4)
// ties to the earliest segment, until M are placed. On a contact problem
// a refined mesh is a new complementarity problem; a small budget keeps
// each pass's re-entry close to the solve it starts from.
//
// ph method (Patterson, Hager and Rao, "A ph mesh refinement method for
// optimal control", Optimal Control Appl. Methods 36(4), 2015): a Radau
// segment with N collocation points (degree N) whose error e_k exceeds tol
// needs
//   P = ceil(log(e_k / tol) / log N)                                    (P1)
// more points (the error assumed to fall by a factor N per added point);
// if N + P <= N_max its degree becomes N + P, else it is divided into
//   B = max(ceil((N + P) / N_min), 2)                                   (P2)
// segments of degree N_min. N = 1 takes log 2 in P1 (log 1 = 0).
// Where the error is not smooth (a kink inside the segment) raising the
// degree gains little, so a segment whose degree was raised on the previous
// pass from N_0 to N and whose error fell by less than half the decades P1
// predicted,
//   log(e_parent / e_k) < (N - N_0) log(max(N_0, 2)) / 2,               (P3)
// takes the split branch P2 at once instead of being raised again (our
// addition, in the spirit of the smoothness tests of later hp methods).
//
// Strategies (FindRefinementStrategy):
//   uniform  every segment halved, whatever its error: the baseline of
//            uniform doubling (h halves, degrees kept).
//   h        segments above tol split by B3 (order reduction from B2 where
//            the segment was split on the previous pass; B4 under a knot
//            budget), degrees and scheme kept.
//   hp       the order raised where the scheme allows, points added where
//            the error is far above tol (the thesis §6.2.2.3; Kelly, "An
//            introduction to trajectory optimization", SIAM Review 59(4),
//            2017, on mesh refinement): Radau segments by the ph rule
//            P1-P2; a fixed
//            scheme with a higher-order successor (backward_euler ->
//            trapezoidal, trapezoidal -> hermite_simpson, trapezoidal_2nd ->
//            hermite_simpson_2nd) is replaced by it on the whole mesh (one
//            scheme per transcription) as soon as a segment is above tol,
//            and the segments with e_k > far_ratio tol are also split by B3
//            with the successor's exponent; schemes without a successor are
//            refined as by h.
// h and hp optionally merge two neighbouring segments of equal degree that
// are both far below tol (e <= merge_ratio tol) when the merged segment's
// predicted error, 2^(q-1) (e_a + e_b) by the same model, stays below
// safety tol.

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/task/solve.h"

namespace workbench::meshrefine {

// How a segment came about on the pass that made it (B2 needs it).
struct SegmentOrigin {
  // Error of the segment it was split from; NaN when not split (or when the
  // scheme or degree changed, which voids B2).
  double parent_error = std::numeric_limits<double>::quiet_NaN();
  int pieces = 1;  // number of pieces the parent was split into
  // Degree before a raise on the previous pass (P3), 0 when not raised;
  // parent_error is then the error before the raise.
  int raised_from = 0;
};

// A mesh and the history of its segments (origins empty = none known).
struct RefinableMesh {
  TaskMesh mesh;
  std::vector<SegmentOrigin> origins;  // one per segment, or empty

  int knots() const { return static_cast<int>(mesh.fractions.size()); }
  int segments() const { return knots() - 1; }
};

struct StrategySettings {
  double tol = 1e-3;       // on e_k, > 0
  double safety = 0.5;     // B3 aims at safety * tol, in (0, 1]
  int max_pieces = 6;      // per segment and pass (Betts: <= 5 points added)
  int min_degree = 3;      // ph N_min (the task's Radau degree)
  int max_degree = 9;      // ph N_max, <= the scheme's own maximum
  double far_ratio = 1e4;  // hp on fixed schemes: e_k / tol to split too
  bool merge = false;
  double merge_ratio = 1e-3;  // e_k / tol below which segments may merge
  // Knots the B3 splits of one pass may add in all (0: no limit). Over
  // the limit, B4 chooses where they go.
  int max_new_knots = 0;

  // False with the reason for the first invalid setting.
  bool IsValid(std::string* why) const;
};

// What a strategy did to the mesh.
struct RefinementPlan {
  RefinableMesh next;
  int segments_split = 0;     // segments divided
  int segments_added = 0;     // segments the divisions created, net
  int segments_raised = 0;    // segments whose degree or scheme went up
  int segments_merged = 0;    // pairs merged into one
  std::string scheme_change;  // "trapezoidal -> hermite_simpson" or empty
  // "split 3 into 11, raised 2, merged 0" (one line for logs and CSVs).
  std::string Describe() const;
};

class RefinementStrategy {
 public:
  virtual ~RefinementStrategy() = default;
  virtual std::string name() const = 0;
  // The next mesh; `segment_error` holds e_k per segment of `mesh`.
  virtual RefinementPlan Refine(const RefinableMesh& mesh,
                                const std::vector<double>& segment_error,
                                const StrategySettings& settings) const = 0;
};

// The strategies by name, one per RefinementStrategyNames() (task.h);
// nullptr when unknown.
std::shared_ptr<const RefinementStrategy> FindRefinementStrategy(
    const std::string& name);

// q = c + 1 of B1 for a segment of `degree`, c its collocated points.
int SegmentErrorExponent(const CollocationScheme& scheme, int degree);
// B2 clamped to [1, nominal]; `nominal` when it cannot be measured
// (pieces < 2, non-positive or non-finite errors).
double ObservedErrorExponent(double parent_error, double child_error,
                             int pieces, double nominal);
// B3: 1 when error <= tol, else n in [2, max_pieces].
int BettsPieces(double error, double tol, double exponent, double safety,
                int max_pieces);
// P1-P2 for one Radau segment: the new degree (pieces = 1) or the number of
// pieces of degree min_degree. Unchanged (degree, 1) when error <= tol.
struct PhDecision {
  int degree = 0;
  int pieces = 1;
};
PhDecision PhRefineSegment(double error, double tol, int degree, int min_degree,
                           int max_degree);
// P3: true when a raise from `raised_from` to `degree` that took the error
// from `parent_error` to `error` gained less than half the predicted decades.
bool RaiseDidNotPay(double parent_error, double error, int raised_from,
                    int degree);
// The next scheme up in order for hp, or "" when there is none.
std::string HigherOrderScheme(const std::string& scheme);

}  // namespace workbench::meshrefine

#endif  // MESHREFINE_REFINEMENT_STRATEGY_H_
