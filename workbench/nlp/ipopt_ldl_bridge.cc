#include "workbench/nlp/ipopt_ldl_bridge.h"

#include <HSLLoader.h>
#include <dmumps_c.h>

#include <algorithm>
#include <mutex>

#include "workbench/nlp/pivoting_ldl.h"
#include "workbench/nlp/sparse_ldl.h"

namespace workbench {
namespace {

thread_local LdlSolveScope* current_scope = nullptr;

// MUMPS on one symmetric indefinite system, set up as Ipopt's own MUMPS
// interface does (IpMumpsSolverInterface.cpp: pivot tolerance 1e-6,
// automatic scaling, inertia-safe root, approximate minimum degree).
class MumpsSystem {
 public:
  MumpsSystem(int n, const std::vector<int>& irn, const std::vector<int>& icn)
      : values_(irn.size()) {
    data_.job = -1;
    data_.par = 1;
    data_.sym = 2;
    data_.comm_fortran = -987654;  // USE_COMM_WORLD, sequential MUMPS
    dmumps_c(&data_);
    data_.icntl[0] = data_.icntl[1] = data_.icntl[2] = data_.icntl[3] = 0;
    data_.n = n;
    data_.nz = static_cast<int>(irn.size());
    irn_ = irn;
    icn_ = icn;
    data_.irn = irn_.data();
    data_.jcn = icn_.data();
    data_.a = values_.data();
    data_.icntl[5] = 7;      // permuting and scaling: automatic
    data_.icntl[6] = 0;      // approximate minimum degree
    data_.icntl[7] = 77;     // scaling: automatic
    data_.icntl[9] = 0;      // no iterative refinement (Ipopt refines)
    data_.icntl[12] = 1;     // no ScaLAPACK root: exact inertia
    data_.icntl[13] = 1000;  // % workspace over the estimate
    data_.cntl[0] = 1e-6;    // pivot tolerance
  }
  ~MumpsSystem() {
    data_.job = -2;
    dmumps_c(&data_);
  }
  MumpsSystem(const MumpsSystem&) = delete;
  MumpsSystem& operator=(const MumpsSystem&) = delete;

  // MA27's INFO(1) for the factorization of `values`: 0, 3 (singular) or
  // -1 (failed); negative eigenvalues in `negative`.
  int Factorize(const double* values, int* negative) {
    std::copy(values, values + values_.size(), values_.begin());
    if (!analysed_) {
      // The analysis reads the values too (its weighted matching and
      // scaling), so it waits for the first matrix.
      data_.job = 1;
      dmumps_c(&data_);
      if (data_.info[0] < 0) return -1;
      analysed_ = true;
    }
    data_.job = 2;
    dmumps_c(&data_);
    for (int attempt = 0;
         attempt < 10 && (data_.info[0] == -8 || data_.info[0] == -9);
         ++attempt) {
      data_.icntl[13] *= 2;  // more workspace
      dmumps_c(&data_);
    }
    *negative = data_.infog[11];
    factorized_ = data_.info[0] >= 0;
    if (data_.info[0] == -10) return 3;
    return factorized_ ? 0 : -1;
  }
  bool factorized() const { return factorized_; }
  void Solve(double* rhs) {
    data_.rhs = rhs;
    data_.job = 3;
    dmumps_c(&data_);
  }

 private:
  DMUMPS_STRUC_C data_{};
  std::vector<int> irn_, icn_;
  std::vector<double> values_;
  bool analysed_ = false, factorized_ = false;
};

}  // namespace

struct LdlSolveScope::System {
  SparseLdl ldl;
  int n = 0;
  std::vector<int> irn, icn;    // 1-based pattern, for MUMPS
  std::vector<int> rows, cols;  // the same 0-based, for the LDLᵀs
  // After a hand-over (or from the start, LdlHandover::kPivotingOnly):
  // the system's factorization with pivoting.
  std::unique_ptr<MumpsSystem> mumps;
  std::unique_ptr<PivotingLdl> pivoting;
  double first_pivot_tolerance = -1.0;  // MA27's CNTL(1) at the first call
  // The inertia forecast (ipopt_ldl_bridge.h): its decisions, the values
  // last handed to the factorization, and whether the values in Ipopt's
  // A are still to be factorized.
  InertiaForecaster forecaster;
  std::vector<double> last_values;
  bool factorization_pending = false;
};

namespace {

// MA27's calling convention (Ipopt's IpMa27TSolverInterface.cpp): MA27AD
// analyses the pattern (IKEEP persists to the factorization), MA27BD
// factorizes the values in A(1:NZ), MA27CD solves with A and IW. IKEEP(1)
// and IW(1) carry the scope's system index; A and IW need no more room
// than the matrix, since the system keeps its own factor (INFO(5), INFO(6)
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
  const int index = scope->AddSystem(*n, *nz, irn, icn);
  if (index < 0) {
    info[0] = 1;  // an index out of range
    return;
  }
  ikeep[0] = index;
  info[4] = 1;
  info[5] = 1;
}

// Factorizes `a` into the system's factorization as MA27BD would (INFO as
// MA27's); SparseLdl stops at more than m negative pivots when
// `stop_at_wrong_inertia`.
void FactorizeSystem(LdlSolveScope* scope, LdlSolveScope::System* system,
                     const double* a, const double* cntl,
                     bool stop_at_wrong_inertia, ipfint* info) {
  const int n = system->n;
  system->factorization_pending = false;
  // Ipopt raises MA27's pivot tolerance when its iterative refinement of a
  // step fails: a factorization without pivoting gone unstable. This and
  // every later factorization of the system then go to a factorization
  // with threshold pivoting.
  if (system->first_pivot_tolerance < 0.0) {
    system->first_pivot_tolerance = cntl[0];
  }
  const bool handed_over =
      system->mumps != nullptr || system->pivoting != nullptr;
  if (!handed_over && (scope->handover() == LdlHandover::kPivotingOnly ||
                       cntl[0] > system->first_pivot_tolerance)) {
    if (scope->handover() != LdlHandover::kPivotingOnly) scope->CountHandover();
    if (scope->handover() == LdlHandover::kMumps) {
      system->mumps =
          std::make_unique<MumpsSystem>(system->n, system->irn, system->icn);
    } else {
      system->pivoting = std::make_unique<PivotingLdl>();
      if (!system->pivoting->Analyze(
              system->n, static_cast<int>(system->rows.size()),
              system->rows.data(), system->cols.data())) {
        info[0] = -1;
        return;
      }
    }
  }
  if (system->pivoting != nullptr) {
    // MA27's pivot tolerance is the threshold u of its 1×1 and 2×2 tests.
    system->pivoting->set_pivot_threshold(cntl[0]);
    const PivotingLdl::FactorInfo factor = system->pivoting->Factorize(a);
    info[14] = factor.negative_pivots;
    if (factor.zero_pivots > 0) {
      info[0] = 3;  // singular: Ipopt then perturbs the dual block
      info[1] = n - factor.zero_pivots;
    }
    scope->CountFactorization(false);
    return;
  }
  if (system->mumps != nullptr) {
    info[0] = system->mumps->Factorize(a, &info[14]);
    if (info[0] == 3) info[1] = n - 1;
    scope->CountFactorization(false);
    return;
  }
  // Ipopt asks for exactly m negative eigenvalues; past that the inertia
  // is wrong and Ipopt will refactorize with a larger shift.
  const SparseLdl::FactorInfo factor = system->ldl.Factorize(
      a, stop_at_wrong_inertia ? scope->num_dual_rows() : -1);
  scope->CountFactorization(factor.stopped_early);
  info[14] = factor.negative_pivots;
  if (factor.singular_pivots > 0 && !factor.stopped_early) {
    info[0] = 3;  // rank deficient: Ipopt then perturbs the dual block
    info[1] = n - factor.singular_pivots;
  }
}

// Whether `a` is the first matrix of an iteration rather than a shifted
// retry of the last one: its off-diagonal values differ (the inertia
// forecast, ipopt_ldl_bridge.h).
// Keeps `a` for the next call.
bool IsNewIterationMatrix(LdlSolveScope::System* system, const double* a) {
  const int nz = static_cast<int>(system->rows.size());
  bool is_new = system->last_values.empty();
  for (int e = 0; e < nz && !is_new; ++e) {
    is_new =
        system->rows[e] != system->cols[e] && system->last_values[e] != a[e];
  }
  system->last_values.assign(a, a + nz);
  return is_new;
}

void LdlFactorize(ipfint* /*n*/, ipfint* /*nz*/, const ipfint* /*irn*/,
                  const ipfint* /*icn*/, double* a, ipfint* /*la*/, ipfint* iw,
                  ipfint* /*liw*/, ipfint* ikeep, ipfint* /*nsteps*/,
                  ipfint* maxfrt, ipfint* /*iw1*/, ipfint* /*icntl*/,
                  double* cntl, ipfint* info) {
  for (int i = 0; i < 20; ++i) info[i] = 0;
  *maxfrt = 1;
  LdlSolveScope* scope = LdlSolveScope::Current();
  LdlSolveScope::System* system =
      scope != nullptr ? scope->GetSystem(ikeep[0]) : nullptr;
  if (system == nullptr) {
    info[0] = -1;
    return;
  }
  iw[0] = ikeep[0];
  const int m = scope->num_dual_rows();
  const bool first_of_iteration =
      scope->inertia_forecast() && IsNewIterationMatrix(system, a);
  if (first_of_iteration && system->forecaster.AnswerUnfactorized()) {
    info[14] = m + 1;  // more than m negative eigenvalues
    system->factorization_pending = true;
    scope->CountForecast();
    return;
  }
  FactorizeSystem(scope, system, a, cntl, /*stop_at_wrong_inertia=*/true, info);
  system->forecaster.Record(first_of_iteration, info[0] == 0 && info[14] > m);
}

void LdlSolve(ipfint* /*n*/, double* a, ipfint* /*la*/, ipfint* iw,
              ipfint* /*liw*/, double* /*w*/, ipfint* /*maxfrt*/, double* rhs,
              ipfint* /*iw1*/, ipfint* /*nsteps*/, ipfint* /*icntl*/,
              double* cntl) {
  LdlSolveScope* scope = LdlSolveScope::Current();
  LdlSolveScope::System* system =
      scope != nullptr ? scope->GetSystem(iw[0]) : nullptr;
  if (system == nullptr) return;
  if (system->factorization_pending) {
    ipfint info[20] = {};
    FactorizeSystem(scope, system, a, cntl, /*stop_at_wrong_inertia=*/false,
                    info);
  }
  if (system->mumps != nullptr) {
    if (system->mumps->factorized()) system->mumps->Solve(rhs);
    return;
  }
  if (system->pivoting != nullptr) {
    system->pivoting->Solve(rhs);
    return;
  }
  // A factorization stopped at the wrong inertia is only solved with when
  // Ipopt skips its inertia check: complete it first.
  if (!system->ldl.complete()) {
    system->ldl.Factorize(a);
    scope->CountFactorization(false);
  }
  system->ldl.Solve(rhs);
}

void LdlDefaults(ipfint* icntl, double* cntl) {
  for (int i = 0; i < 30; ++i) icntl[i] = 0;
  for (int i = 0; i < 5; ++i) cntl[i] = 0.0;
}

}  // namespace

bool InertiaForecaster::AnswerUnfactorized() {
  forecast_uncertified_ = unshifted_inertia_wrong_;
  unshifted_inertia_wrong_ = false;
  return forecast_uncertified_;
}

void InertiaForecaster::Record(bool first_of_iteration, bool wrong_inertia) {
  if (first_of_iteration) {
    unshifted_inertia_wrong_ = wrong_inertia;
  } else if (forecast_uncertified_) {
    // The first shifted attempt after a forecast: a wrong inertia at
    // δ_w > 0 implies one at δ_w = 0 (eigenvalues grow with the shift).
    unshifted_inertia_wrong_ = wrong_inertia;
  }
  forecast_uncertified_ = false;
}

LdlSolveScope::LdlSolveScope(int num_dual_rows, LdlHandover handover,
                             bool inertia_forecast)
    : num_dual_rows_(num_dual_rows),
      handover_(handover),
      inertia_forecast_(inertia_forecast),
      previous_(current_scope) {
  current_scope = this;
}

LdlSolveScope::~LdlSolveScope() { current_scope = previous_; }

LdlSolveScope* LdlSolveScope::Current() { return current_scope; }

int LdlSolveScope::AddSystem(int n, int nz, const int* irn, const int* icn) {
  auto system = std::make_unique<System>();
  system->n = n;
  system->irn.assign(irn, irn + nz);
  system->icn.assign(icn, icn + nz);
  system->rows.resize(nz);
  system->cols.resize(nz);
  for (int e = 0; e < nz; ++e) {
    system->rows[e] = irn[e] - 1;
    system->cols[e] = icn[e] - 1;
  }
  if (!system->ldl.Analyze(n, n - num_dual_rows_, nz, system->rows.data(),
                           system->cols.data())) {
    return -1;
  }
  systems_.push_back(std::move(system));
  return static_cast<int>(systems_.size()) - 1;
}

LdlSolveScope::System* LdlSolveScope::GetSystem(int index) {
  if (index < 0 || index >= static_cast<int>(systems_.size())) return nullptr;
  return systems_[index].get();
}

void LdlSolveScope::CountFactorization(bool stopped_early) {
  ++factorizations_;
  if (stopped_early) ++early_stops_;
}

void RegisterLdlWithIpopt() {
  static std::once_flag once;
  std::call_once(once, [] {
    LSL_setMA27(&LdlAnalyse, &LdlFactorize, &LdlSolve, &LdlDefaults);
  });
}

}  // namespace workbench
