#ifndef WORKBENCH_NLP_IPOPT_LDL_BRIDGE_H_
#define WORKBENCH_NLP_IPOPT_LDL_BRIDGE_H_

#include <memory>
#include <vector>

namespace workbench {

// Ipopt's linear solver "ldl": SparseLdl (sparse_ldl.h) behind the MA27
// calling convention, handed to Ipopt through its linear-solver loader
// (LSL_setMA27, Ipopt 3.11's HSLLoader.h), so Ipopt's own MA27 interface
// drives it (inertia from INFO(15), rank deficiency from INFO(1) = 3). No
// HSL code is involved. When Ipopt asks for better solutions (its
// iterative refinement of a step failed, and its MA27 interface raises
// the pivot tolerance), the linear system goes to a factorization with
// threshold pivoting for the rest of the Ipopt solve: PivotingLdl
// (pivoting_ldl.h, with MA27's pivot tolerance as its threshold) or MUMPS.
// The factorizations live in a scope around one Ipopt solve on the
// calling thread; outside one, the entry points report an error to Ipopt.
enum class LdlHandover {
  kPivoting,      // SparseLdl, then PivotingLdl
  kMumps,         // SparseLdl, then MUMPS (Ipopt's MUMPS settings)
  kPivotingOnly,  // PivotingLdl from the first factorization
};
// Inertia forecast. At each iteration Ipopt 3.11 first factorizes the
// unshifted system (δ_w = 0), unless its test over the first iterations
// (degen_iters_max = 3) classed the Hessian as structurally degenerate,
// and shifts the Hessian block only when that factorization has more than
// m negative eigenvalues (Wächter and Biegler, Math. Program. 106, 2006,
// §3.1; IpPDPerturbationHandler.cpp). On the walker the unshifted attempt
// fails at 80 % of the iterations, in runs, each failure a nearly complete
// factorization. With the forecast on, the first matrix of an iteration
// (one whose off-diagonal values differ from the last factorized: a
// shifted retry changes only diagonals) is answered "more than m negative
// eigenvalues" without a factorization when the last iteration's
// unshifted matrix is known to have had that inertia: factorized, or
// certified by a forecast whose first shifted attempt had it too (K's
// eigenvalues do not decrease as the shift δ_w grows, so a wrong inertia
// at δ_w > 0 implies one at 0). A forecast whose first shifted attempt
// has the right inertia is not certified, and the next iteration
// factorizes its unshifted matrix again. Ipopt takes its shifted attempt
// at once, with the shift it would have taken; a wrong forecast costs one
// iteration a shift it did not need. Should Ipopt solve with a forecast
// matrix (it does not when it checks the inertia), the matrix is
// factorized first. A system whose off-diagonal values never change (a
// diagonal Hessian and no constraints) never looks new and is never
// forecast.
//
// The forecast's decisions for one linear system:
class InertiaForecaster {
 public:
  // For the first matrix of an iteration: whether to answer it "more than
  // m negative eigenvalues" without a factorization.
  bool AnswerUnfactorized();
  // After each factorization: whether it was of an iteration's first
  // matrix, and whether it had more than m negative eigenvalues (false
  // for a singular or failed one).
  void Record(bool first_of_iteration, bool wrong_inertia);

 private:
  bool unshifted_inertia_wrong_ = false;  // known of the last iteration
  bool forecast_uncertified_ = false;     // awaiting the first shifted one
};
class LdlSolveScope {
 public:
  // `num_dual_rows`: the NLP's constraint count m, the last m rows of
  // every augmented system Ipopt factorizes (x, s, then c, d multipliers).
  // `inertia_forecast`: each system's InertiaForecaster decides (above).
  LdlSolveScope(int num_dual_rows, LdlHandover handover,
                bool inertia_forecast = false);
  ~LdlSolveScope();
  LdlSolveScope(const LdlSolveScope&) = delete;
  LdlSolveScope& operator=(const LdlSolveScope&) = delete;

  // Totals over the scope's factorizations (for the solve summary).
  int factorizations() const { return factorizations_; }
  int early_stops() const { return early_stops_; }
  // First matrices of an iteration answered by the inertia forecast,
  // without a factorization.
  int forecasts() const { return forecasts_; }
  // Systems handed from SparseLdl to a factorization with pivoting.
  int handovers() const { return handovers_; }
  LdlHandover handover() const { return handover_; }
  bool inertia_forecast() const { return inertia_forecast_; }

  // The entry points' view of the scope (nullptr outside one).
  static LdlSolveScope* Current();
  int num_dual_rows() const { return num_dual_rows_; }
  struct System;  // one linear system Ipopt analysed (ipopt_ldl_bridge.cc)
  // A new system of the pattern (1-based, as Ipopt gives it); its index
  // is what the MA27 work arrays carry between calls. -1 for a bad index.
  int AddSystem(int n, int nz, const int* irn, const int* icn);
  System* GetSystem(int index);
  void CountFactorization(bool stopped_early);
  void CountHandover() { ++handovers_; }
  void CountForecast() { ++forecasts_; }

 private:
  int num_dual_rows_;
  LdlHandover handover_;
  bool inertia_forecast_;
  std::vector<std::unique_ptr<System>> systems_;
  int factorizations_ = 0, early_stops_ = 0, handovers_ = 0, forecasts_ = 0;
  LdlSolveScope* previous_;
};

// Makes Ipopt's "ma27" call the scope's factorizations (once per process;
// idempotent).
void RegisterLdlWithIpopt();

}  // namespace workbench

#endif  // WORKBENCH_NLP_IPOPT_LDL_BRIDGE_H_
