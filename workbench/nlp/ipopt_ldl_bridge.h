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
class LdlSolveScope {
 public:
  // `num_dual_rows`: the NLP's constraint count m, the last m rows of
  // every augmented system Ipopt factorizes (x, s, then c, d multipliers).
  LdlSolveScope(int num_dual_rows, LdlHandover handover);
  ~LdlSolveScope();
  LdlSolveScope(const LdlSolveScope&) = delete;
  LdlSolveScope& operator=(const LdlSolveScope&) = delete;

  // Totals over the scope's factorizations (for the solve summary).
  int factorizations() const { return factorizations_; }
  int early_stops() const { return early_stops_; }
  // Systems handed from SparseLdl to a factorization with pivoting.
  int handovers() const { return handovers_; }
  LdlHandover handover() const { return handover_; }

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

 private:
  int num_dual_rows_;
  LdlHandover handover_;
  std::vector<std::unique_ptr<System>> systems_;
  int factorizations_ = 0, early_stops_ = 0, handovers_ = 0;
  LdlSolveScope* previous_;
};

// Makes Ipopt's "ma27" call the scope's factorizations (once per process;
// idempotent).
void RegisterLdlWithIpopt();

}  // namespace workbench

#endif  // WORKBENCH_NLP_IPOPT_LDL_BRIDGE_H_
