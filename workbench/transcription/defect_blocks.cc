#include <functional>
#include <string>

#include "workbench/transcription/block_terms.h"
#include "workbench/transcription/transcription.h"

namespace workbench {
using transcription_internal::Append;
using transcription_internal::DistinctBlocks;
using transcription_internal::LinearCombinationFunctor;
using transcription_internal::Localize;
using transcription_internal::Range;
using transcription_internal::Term;
using transcription_internal::Wrap;

void Transcription::AddDefects() {
  for (size_t s = 0; s < segment_points_.size(); ++s) {
    const std::vector<int>& ids = segment_points_[s];
    const double fraction = mesh_[s + 1] - mesh_[s];
    // Expands point p's q (kind 0), v (1), x (2) or a (3) into terms,
    // substituting derived states.
    std::function<void(int, int, double, int, std::vector<Term>*)> expand =
        [&](int j, int kind, double coef, int hpow, std::vector<Term>* out) {
          const PointLayout& p = points_[ids[j]];
          if (kind == 3) {
            out->push_back({p.a, hpow, coef});
            return;
          }
          if (p.x >= 0) {
            const int offset = kind == 1 ? nq_ : 0;
            out->push_back({p.x + offset, hpow, coef});
            return;
          }
          const PointCombination c = scheme_->DerivedState(j, degrees_[s]);
          for (size_t i = 0; i < ids.size(); ++i) {
            const double val = i < c.value.size() ? c.value[i] : 0.0;
            const double der = i < c.derivative.size() ? c.derivative[i] : 0.0;
            if (val != 0.0) expand(i, kind, coef * val, hpow, out);
            if (der != 0.0) {
              // d/dt of q is v, of v (or x) is a.
              expand(i, kind == 0 ? 1 : 3, coef * der, hpow + 1, out);
            }
          }
        };
    const std::vector<DefectEquation> defects = scheme_->Defects(degrees_[s]);
    for (size_t eq = 0; eq < defects.size(); ++eq) {
      const DefectEquation& d = defects[eq];
      // Multiplier tracking: integral-form rows by equation, point-wise rows
      // at their point (any degree).
      std::string key = "defect.";
      double fraction_at = 0.5 * (mesh_[s] + mesh_[s + 1]), scale = 1.0;
      if (d.multiplier_scale == MultiplierScale::kCostate) {
        key += "span" + std::to_string(eq);
      } else {
        const int i = d.multiplier_point;
        const double w = scheme_->QuadratureWeights(degrees_[s])[i];
        key += "point";
        fraction_at = points_[ids[i]].fraction;
        scale = d.multiplier_scale == MultiplierScale::kPointWeight
                    ? w
                    : w * fraction;
      }
      // Rows: q rows and v rows for kState on a mechanical model.
      std::vector<std::pair<int, int>> row_kinds;  // (value kind, rate kind)
      if (nq_ == 0) {
        row_kinds = {{2, 3}};
      } else if (d.rows == DefectRows::kState) {
        row_kinds = {{0, 1}, {1, 3}};
      } else if (d.rows == DefectRows::kPosition) {
        row_kinds = {{0, 1}};
      } else {
        row_kinds = {{1, 3}};
      }
      for (const auto& [value_kind, rate_kind] : row_kinds) {
        std::vector<Term> terms;
        const PointCombination& c = d.combination;
        for (size_t i = 0; i < ids.size(); ++i) {
          if (i < c.value.size() && c.value[i] != 0.0) {
            expand(i, value_kind, c.value[i], 0, &terms);
          }
          if (i < c.derivative.size() && c.derivative[i] != 0.0) {
            expand(i, rate_kind, c.derivative[i], 1, &terms);
          }
          if (i < c.second.size() && c.second[i] != 0.0) {
            expand(i, 3, c.second[i], 2, &terms);
          }
        }
        const int width = nq_ > 0 ? nq_ : nx_;
        const std::vector<int> blocks = DistinctBlocks(terms);
        std::vector<int> vars;
        for (int b : blocks) Append(&vars, Range(b, width));
        LinearCombinationFunctor f;
        f.terms = Localize(terms, blocks, width, 0);
        f.width = width;
        const TimeScale length = TimeScaleOf(mesh_[s], mesh_[s + 1]);
        f.h.fixed = length.fixed;
        f.h.fraction = length.fraction;
        std::vector<int> nonlinear;
        bool linear = true;
        if (length.var >= 0) {
          f.h.t_local = static_cast<int>(vars.size());
          nonlinear.push_back(f.h.t_local);
          vars.push_back(length.var);
          linear = false;
        }
        const int inputs = static_cast<int>(vars.size());
        const int row = nlp_.AddConstraint(
            Wrap("defect", inputs, width, std::move(f), nonlinear, linear),
            vars, Eigen::VectorXd::Zero(width), Eigen::VectorXd::Zero(width),
            "defect");
        TagRows(row, width, key + "." + std::to_string(value_kind), fraction_at,
                scale);
      }
    }
  }
}

}  // namespace workbench
