#ifndef PLOTS_STUDY_FIGURES_H_
#define PLOTS_STUDY_FIGURES_H_

// Figures of knot-count studies (thesis Fig. 5.1a, Table E.1): an error
// measure against the knot count N on log-log axes, one series per scheme,
// each with its reference slope; and the solve time against N.
//
// Reference slope: a scheme of order p has a global error O(h^p) with
// h = T / (N - 1), so its reference line is
//   e_ref(N) = e(N_0) ((N_0 - 1) / (N - 1))^p
// through the series' coarsest point N_0, p = CollocationScheme::order
// (workbench/collocation/collocation_scheme.h) unless the caller gives
// another slope (e.g. p + 1 for an error integrated over a segment).

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "plots/csv_table.h"
#include "plots/figure.h"

namespace workbench::plots {

// One measurement: `value` of a scheme (Radau: with its degree; 0 for
// schemes without one) solved with `knots` knots.
struct KnotStudyRow {
  std::string scheme;
  int degree = 0;
  int knots = 0;
  double value = 0.0;
};

// The reference order p of a series; nullopt draws no reference line.
using ReferenceOrder =
    std::function<std::optional<double>(const std::string& scheme, int degree)>;

// p = FindScheme(scheme)->order(max(degree, 1)); nullopt for unknown names.
std::optional<double> SchemeOrder(const std::string& scheme, int degree);

// Label of a series: "radau (degree 3)", "trapezoidal".
std::string SchemeLabel(const std::string& scheme, int degree);

// `value_label` names the measure with its unit, e.g. "max eta [rad/s]".
// Rows with a non-positive or non-finite value are left out (log axes).
// Series in order of first appearance.
Figure ErrorVersusKnotsFigure(const std::vector<KnotStudyRow>& rows,
                              const std::string& name, const std::string& title,
                              const std::string& value_label,
                              const ReferenceOrder& reference = SchemeOrder);

// Solve time (`value` in s) against N, linear axes, one series per scheme.
Figure SolveTimeVersusKnotsFigure(const std::vector<KnotStudyRow>& rows,
                                  const std::string& name,
                                  const std::string& title);

// Rows of a study table: columns "scheme", "knots", optionally "degree",
// and the numeric column `value_column`. Throws InputError naming the
// table and the missing column or bad cell.
std::vector<KnotStudyRow> KnotStudyRows(const CsvTable& table,
                                        const std::string& value_column);

// The figures of a study table (DIR/study.csv): for each numeric column
// other than scheme, degree and knots, one figure "<column>_vs_knots":
// solve time for columns in s, error with reference slopes otherwise.
std::vector<Figure> StudyTableFigures(const CsvTable& table,
                                      const std::string& study_name);

}  // namespace workbench::plots

#endif  // PLOTS_STUDY_FIGURES_H_
