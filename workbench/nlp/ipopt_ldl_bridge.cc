#include "workbench/nlp/ipopt_ldl_bridge.h"

#include <HSLLoader.h>

#include <mutex>

namespace workbench {
namespace {

thread_local LdlSolveScope* current_scope = nullptr;

// MA27's calling convention (Ipopt's IpMa27TSolverInterface.cpp): MA27AD
// analyses the pattern (IKEEP persists to the factorization), MA27BD
// factorizes the values in A(1:NZ), MA27CD solves with A and IW. IKEEP(1)
// and IW(1) carry the scope's solver index; A and IW need no more room
// than the matrix, since SparseLdl keeps its own factor (INFO(5), INFO(6)
// ask for one entry).
void LdlAnalyse(ipfint* n, ipfint* nz, const ipfint* irn, const ipfint* icn,
                ipfint* /*iw*/, ipfint* /*liw*/, ipfint* ikeep, ipfint* /*iw1*/,
                ipfint* nsteps, ipfint* /*iflag*/, ipfint* /*icntl*/,
                double* /*cntl*/, ipfint* info, double* ops) {
  for (int i = 0; i < 20; ++i) info[i] = 0;
  *nsteps = 1;
  *ops = 0.0;
  LdlSolveScope* scope = LdlSolveScope::Current();
  if (scope == nullptr || *n < scope->num_dual_rows()) {
    info[0] = -1;
    return;
  }
  const int index = scope->AddSolver();
  std::vector<int> rows(irn, irn + *nz), cols(icn, icn + *nz);
  for (int e = 0; e < *nz; ++e) {
    --rows[e];
    --cols[e];
  }
  if (!scope->Solver(index)->Analyze(*n, *n - scope->num_dual_rows(), *nz,
                                     rows.data(), cols.data())) {
    info[0] = 1;  // an index out of range
    return;
  }
  ikeep[0] = index;
  info[4] = 1;
  info[5] = 1;
}

void LdlFactorize(ipfint* n, ipfint* /*nz*/, const ipfint* /*irn*/,
                  const ipfint* /*icn*/, double* a, ipfint* /*la*/, ipfint* iw,
                  ipfint* /*liw*/, ipfint* ikeep, ipfint* /*nsteps*/,
                  ipfint* maxfrt, ipfint* /*iw1*/, ipfint* /*icntl*/,
                  double* /*cntl*/, ipfint* info) {
  for (int i = 0; i < 20; ++i) info[i] = 0;
  *maxfrt = 1;
  LdlSolveScope* scope = LdlSolveScope::Current();
  SparseLdl* solver = scope != nullptr ? scope->Solver(ikeep[0]) : nullptr;
  if (solver == nullptr) {
    info[0] = -1;
    return;
  }
  // Ipopt asks for exactly m negative eigenvalues; past that the inertia
  // is wrong and Ipopt will refactorize with a larger shift.
  const SparseLdl::FactorInfo factor =
      solver->Factorize(a, scope->num_dual_rows());
  scope->Count(factor);
  iw[0] = ikeep[0];
  info[14] = factor.negative_pivots;
  if (factor.singular_pivots > 0 && !factor.stopped_early) {
    info[0] = 3;  // rank deficient: Ipopt then perturbs the dual block
    info[1] = *n - factor.singular_pivots;
  }
}

void LdlSolve(ipfint* /*n*/, double* a, ipfint* /*la*/, ipfint* iw,
              ipfint* /*liw*/, double* /*w*/, ipfint* /*maxfrt*/, double* rhs,
              ipfint* /*iw1*/, ipfint* /*nsteps*/, ipfint* /*icntl*/,
              double* /*cntl*/) {
  LdlSolveScope* scope = LdlSolveScope::Current();
  SparseLdl* solver = scope != nullptr ? scope->Solver(iw[0]) : nullptr;
  if (solver == nullptr) return;
  // A factorization stopped at the wrong inertia is only solved with when
  // Ipopt skips its inertia check: complete it first.
  if (!solver->complete()) scope->Count(solver->Factorize(a));
  solver->Solve(rhs);
}

void LdlDefaults(ipfint* icntl, double* cntl) {
  for (int i = 0; i < 30; ++i) icntl[i] = 0;
  for (int i = 0; i < 5; ++i) cntl[i] = 0.0;
}

}  // namespace

LdlSolveScope::LdlSolveScope(int num_dual_rows)
    : num_dual_rows_(num_dual_rows), previous_(current_scope) {
  current_scope = this;
}

LdlSolveScope::~LdlSolveScope() { current_scope = previous_; }

LdlSolveScope* LdlSolveScope::Current() { return current_scope; }

int LdlSolveScope::AddSolver() {
  solvers_.push_back(std::make_unique<SparseLdl>());
  return static_cast<int>(solvers_.size()) - 1;
}

SparseLdl* LdlSolveScope::Solver(int index) {
  if (index < 0 || index >= static_cast<int>(solvers_.size())) return nullptr;
  return solvers_[index].get();
}

void LdlSolveScope::Count(const SparseLdl::FactorInfo& info) {
  ++factorizations_;
  if (info.stopped_early) ++early_stops_;
  perturbed_pivots_ += info.perturbed_pivots;
}

void RegisterLdlWithIpopt() {
  static std::once_flag once;
  std::call_once(once, [] {
    LSL_setMA27(&LdlAnalyse, &LdlFactorize, &LdlSolve, &LdlDefaults);
  });
}

}  // namespace workbench
