#ifndef PLOTS_STUDY_FIGURES_H_
#define PLOTS_STUDY_FIGURES_H_

// Figures of knot-count studies (thesis Fig. 5.1a, Table E.1): an error
// measure against the knot count N on log-log axes, one series per scheme
// (and per every other grid value that varies), each with its reference
// slope; the solve time against N; and, for mesh-refinement studies, the
// error against the number of NLP variables after refinement (uniform
// versus hp: error versus problem size).
//
// Reference slope: a scheme of order p has a global error O(h^p) with
// h = T / (N - 1), so its reference line is
//   e_ref(N) = e(N_0) ((N_0 - 1) / (N - 1))^p
// through the series' coarsest point N_0, p = CollocationScheme::order
// (workbench/collocation/collocation_scheme.h) unless the caller gives
// another slope (e.g. p + 1 for an error integrated over a segment).
//
// Unconverged cases (study.csv column converged = false) are left out of
// every figure, error and time alike: the error of a solve that did not
// converge is not a measurement of the scheme, and its wall time is that of
// an aborted run. Each panel's title says how many cases were left out.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "workbench/io/csv_table.h"
#include "workbench/plots/figure.h"

namespace workbench::plots {

// One measurement: `value` of a scheme (Radau: with its degree; 0 for
// schemes without one) solved with `knots` knots.
struct KnotStudyRow {
  std::string scheme;
  int degree = 0;
  int knots = 0;
  double value = 0.0;
  // The other grid values that vary in the study, as the legend shows them
  // ("hp", "guess.method=physics", joined by ", "); "" when none vary.
  std::string variant = "";
  std::string task = "";  // the study's task ("" when the table has none)
  int variables = 0;      // NLP variables of the last solve; 0 = unknown
  bool converged = true;
};

// The reference order p of a series; nullopt draws no reference line.
using ReferenceOrder =
    std::function<std::optional<double>(const std::string& scheme, int degree)>;

// p = FindScheme(scheme)->order(max(degree, 1)); nullopt for unknown names.
std::optional<double> SchemeOrder(const std::string& scheme, int degree);

// Label of a series: "radau (degree 3)", "trapezoidal".
std::string SchemeLabel(const std::string& scheme, int degree);

// Label of a row's series: SchemeLabel, then the variant if any:
// "trapezoidal, hp", "radau (degree 3), guess.method=physics".
std::string SeriesLabel(const KnotStudyRow& row);

// `value_label` names the measure with its unit, e.g. "max eta [rad/s]".
// One series per (scheme, degree, variant) in order of first appearance,
// sorted by N. Rows with a non-positive or non-finite value (log axes) and
// unconverged rows are left out.
Figure ErrorVersusKnotsFigure(const std::vector<KnotStudyRow>& rows,
                              const std::string& name, const std::string& title,
                              const std::string& value_label,
                              const ReferenceOrder& reference = SchemeOrder);

// Solve time (`value` in s) against N, linear axes, one series per
// (scheme, degree, variant); unconverged and non-finite rows left out.
Figure SolveTimeVersusKnotsFigure(const std::vector<KnotStudyRow>& rows,
                                  const std::string& name,
                                  const std::string& title);

// The error against the number of NLP variables of the last solve
// (`variables`, after refinement), log-log, x label "NLP variables [1]",
// one series per (scheme, degree, variant) sorted by that number, no
// reference slope. Rows with a non-positive or non-finite value, an unknown
// variable count, or not converged are left out.
Figure ErrorVersusVariablesFigure(const std::vector<KnotStudyRow>& rows,
                                  const std::string& name,
                                  const std::string& title,
                                  const std::string& value_label);

// Rows of a study table: columns "scheme", "knots", optionally "degree",
// "task", "strategy", "refine", "override.*" (the variant: those that take
// more than one value in the table), "variables", "converged" (true or
// false), and the numeric column `value_column`. Throws InputError naming
// the table and the missing column or bad cell.
std::vector<KnotStudyRow> KnotStudyRows(const CsvTable& table,
                                        const std::string& value_column);

// The figures of a study table (DIR/study.csv). For each numeric measure
// column (every numeric column but index, scheme, degree, knots and the
// override.* grid columns), one figure "<column>_vs_knots": solve time for
// columns in s, error with reference slopes otherwise. When the table's
// `task` column holds more than one task, one figure per (column, task)
// instead, "<column>_vs_knots_<task>" (the task's file stem, characters
// other than letters, digits, '_', '-' and '.' replaced by '-'), its title
// naming the task. A refinement study (a `refine` column with a value other
// than "none") also gets, for each error column (not in s, and not
// variables, knots_final, iterations, index, degree or knots), a figure
// "<column>_vs_variables[_<task>]" (ErrorVersusVariablesFigure).
std::vector<Figure> StudyTableFigures(const CsvTable& table,
                                      const std::string& study_name);

}  // namespace workbench::plots

#endif  // PLOTS_STUDY_FIGURES_H_
