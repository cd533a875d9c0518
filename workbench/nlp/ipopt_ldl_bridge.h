#ifndef WORKBENCH_NLP_IPOPT_LDL_BRIDGE_H_
#define WORKBENCH_NLP_IPOPT_LDL_BRIDGE_H_

#include <memory>
#include <vector>

#include "workbench/nlp/sparse_ldl.h"

namespace workbench {

// Ipopt's linear solver "ldl": SparseLdl behind the MA27 calling
// convention, handed to Ipopt through its linear-solver loader
// (LSL_setMA27, Ipopt 3.11's HSLLoader.h), so Ipopt's own MA27 interface
// drives it (inertia from INFO(15), the pivot-tolerance quality steps).
// No HSL code is involved. The factorizations live in a scope around
// one Ipopt solve on the calling thread; outside one, the entry points
// report an error to Ipopt.
class LdlSolveScope {
 public:
  // `num_dual_rows`: the NLP's constraint count m, the last m rows of
  // every augmented system Ipopt factorizes (x, s, then c, d multipliers).
  explicit LdlSolveScope(int num_dual_rows);
  ~LdlSolveScope();
  LdlSolveScope(const LdlSolveScope&) = delete;
  LdlSolveScope& operator=(const LdlSolveScope&) = delete;

  // Totals over the scope's factorizations (for the solve summary).
  int factorizations() const { return factorizations_; }
  int early_stops() const { return early_stops_; }
  long perturbed_pivots() const { return perturbed_pivots_; }

  // Entry points' view of the scope (nullptr outside one).
  static LdlSolveScope* Current();
  int num_dual_rows() const { return num_dual_rows_; }
  // A new factorization slot; its index is what the MA27 work arrays
  // carry between calls.
  int AddSolver();
  SparseLdl* Solver(int index);
  void Count(const SparseLdl::FactorInfo& info);

 private:
  int num_dual_rows_;
  std::vector<std::unique_ptr<SparseLdl>> solvers_;
  int factorizations_ = 0, early_stops_ = 0;
  long perturbed_pivots_ = 0;
  LdlSolveScope* previous_;
};

// Makes Ipopt's "ma27" call SparseLdl (once per process; idempotent).
void RegisterLdlWithIpopt();

}  // namespace workbench

#endif  // WORKBENCH_NLP_IPOPT_LDL_BRIDGE_H_
