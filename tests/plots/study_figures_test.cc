// Study figures (plots/study_figures.h) from hand-made study tables: one
// figure per task, series named by every grid value that varies, the
// error-versus-variables figures of refinement studies, and unconverged
// cases left out. References: the tables below, written by hand, so every
// expected name, label and point is read off the table text.

#include "workbench/plots/study_figures.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "workbench/common/input_error.h"
#include "workbench/io/csv_table.h"
#include "workbench/plots/figure.h"

namespace workbench::plots {
namespace {

std::vector<std::string> Names(const std::vector<Figure>& figures) {
  std::vector<std::string> names;
  for (const Figure& f : figures) names.push_back(f.name);
  return names;
}

const Figure& Named(const std::vector<Figure>& figures,
                    const std::string& name) {
  for (const Figure& f : figures) {
    if (f.name == name) return f;
  }
  ADD_FAILURE() << "no figure " << name;
  static const Figure none;
  return none;
}

// The measured series of a panel (reference slopes are dashed).
std::vector<const Series*> Measured(const Panel& panel) {
  std::vector<const Series*> measured;
  for (const Series& s : panel.series) {
    if (s.dash == 1) measured.push_back(&s);
  }
  return measured;
}

TEST(StudyTableFiguresTest, OneFigurePerTaskWhenTheTableHoldsSeveral) {
  const CsvTable table = CsvTable::Parse(
      "index,task,scheme,degree,knots,strategy,refine,converged,"
      "max_eta.m [m],solve_time [s]\n"
      "0,gait,trapezoidal,0,10,task,none,true,1e-2,1\n"
      "1,gait,trapezoidal,0,20,task,none,true,2.5e-3,2\n"
      "2,tasks/falling.toml,trapezoidal,0,10,task,none,true,4e-2,3\n"
      "3,tasks/falling.toml,trapezoidal,0,20,task,none,true,1e-2,4\n",
      "study.csv");
  const std::vector<Figure> figures = StudyTableFigures(table, "cmp");
  EXPECT_EQ(Names(figures),
            (std::vector<std::string>{
                "max_eta.m_vs_knots_gait", "max_eta.m_vs_knots_falling",
                "solve_time_vs_knots_gait", "solve_time_vs_knots_falling"}));
  const Figure& falling = Named(figures, "max_eta.m_vs_knots_falling");
  EXPECT_EQ(falling.title, "cmp: max_eta.m, task tasks/falling.toml");
  const std::vector<const Series*> measured = Measured(falling.panels.at(0));
  ASSERT_EQ(measured.size(), 1u);
  EXPECT_EQ(measured[0]->title, "trapezoidal");  // nothing else varies
  EXPECT_EQ(measured[0]->x, (std::vector<double>{10, 20}));
  EXPECT_EQ(measured[0]->y, (std::vector<double>{4e-2, 1e-2}));  // rows 2, 3
  const Figure& gait_time = Named(figures, "solve_time_vs_knots_gait");
  ASSERT_EQ(gait_time.panels.at(0).series.size(), 1u);
  EXPECT_EQ(gait_time.panels[0].series[0].y, (std::vector<double>{1, 2}));

  // One task: the names carry no task, as for a single-task study.
  const CsvTable one_task = CsvTable::Parse(
      "index,task,scheme,degree,knots,max_eta.m [m]\n"
      "0,gait,radau,3,10,1e-2\n1,gait,radau,3,20,1e-3\n",
      "study.csv");
  const std::vector<Figure> single = StudyTableFigures(one_task, "s");
  EXPECT_EQ(Names(single), (std::vector<std::string>{"max_eta.m_vs_knots"}));
  EXPECT_EQ(single[0].title, "s: max_eta.m");
  EXPECT_EQ(single[0].panels.at(0).series.at(0).title, "radau (degree 3)");
}

TEST(StudyTableFiguresTest, SeriesAreNamedByEveryGridValueThatVaries) {
  // refine and guess.method vary, strategy does not; override.ipopt.tol is
  // numeric but a grid column, not a measure.
  const CsvTable table = CsvTable::Parse(
      "index,task,scheme,degree,knots,strategy,refine,override.guess.method,"
      "override.ipopt.tol,converged,max_eta.rad [rad]\n"
      "0,gait,trapezoidal,0,10,strict,uniform,linear,1e-8,true,1e-1\n"
      "1,gait,trapezoidal,0,10,strict,hp,linear,1e-8,true,2e-2\n"
      "2,gait,trapezoidal,0,20,strict,hp,physics,1e-8,true,3e-3\n"
      "3,gait,radau,3,20,strict,none,physics,1e-8,true,4e-4\n",
      "study.csv");
  const std::vector<KnotStudyRow> rows = KnotStudyRows(table, "max_eta.rad");
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(SeriesLabel(rows[0]), "trapezoidal, uniform, guess.method=linear");
  EXPECT_EQ(SeriesLabel(rows[1]), "trapezoidal, hp, guess.method=linear");
  EXPECT_EQ(SeriesLabel(rows[2]), "trapezoidal, hp, guess.method=physics");
  EXPECT_EQ(SeriesLabel(rows[3]),
            "radau (degree 3), no refinement, guess.method=physics");
  const std::vector<Figure> figures = StudyTableFigures(table, "s");
  const Figure& knots = Named(figures, "max_eta.rad_vs_knots");
  std::vector<std::string> titles;
  for (const Series* s : Measured(knots.panels.at(0))) {
    titles.push_back(s->title);
  }
  EXPECT_EQ(titles,
            (std::vector<std::string>{
                "trapezoidal, uniform, guess.method=linear",
                "trapezoidal, hp, guess.method=linear",
                "trapezoidal, hp, guess.method=physics",
                "radau (degree 3), no refinement, guess.method=physics"}));
  for (const Figure& f : figures) {
    EXPECT_EQ(f.name.find("override"), std::string::npos) << f.name;
  }

  // Only refine varies: "trapezoidal, hp" as the legend shows it.
  const CsvTable refine_only = CsvTable::Parse(
      "scheme,knots,strategy,refine,max_eta.m [m]\n"
      "trapezoidal,10,task,uniform,1e-2\ntrapezoidal,10,task,hp,1e-3\n",
      "study.csv");
  EXPECT_EQ(SeriesLabel(KnotStudyRows(refine_only, "max_eta.m")[1]),
            "trapezoidal, hp");
}

TEST(StudyTableFiguresTest, RefinementStudiesDrawErrorVersusVariables) {
  const CsvTable table = CsvTable::Parse(
      "index,task,scheme,degree,knots,refine,converged,iterations,"
      "solve_time [s],objective [task units],max_eta.m [m],knots_final,"
      "variables\n"
      "0,pend,trapezoidal,0,6,uniform,true,30,1,5,1e-3,41,400\n"
      "1,pend,trapezoidal,0,6,hp,true,25,1,5,2e-4,11,150\n"
      "2,pend,trapezoidal,0,11,uniform,true,30,1,5,5e-4,81,800\n"
      "3,pend,trapezoidal,0,11,hp,true,28,1,5,1e-4,21,300\n"
      "4,cart,trapezoidal,0,6,hp,true,20,1,5,3e-4,11,120\n",
      "study.csv");
  const std::vector<Figure> figures = StudyTableFigures(table, "ref");
  // Every numeric measure against knots, per task; errors (objective and
  // max_eta.m, not iterations, solve_time, knots_final, variables) also
  // against the NLP variables.
  EXPECT_EQ(Names(figures),
            (std::vector<std::string>{
                "iterations_vs_knots_pend", "iterations_vs_knots_cart",
                "solve_time_vs_knots_pend", "solve_time_vs_knots_cart",
                "objective_vs_knots_pend", "objective_vs_knots_cart",
                "objective_vs_variables_pend", "objective_vs_variables_cart",
                "max_eta.m_vs_knots_pend", "max_eta.m_vs_knots_cart",
                "max_eta.m_vs_variables_pend", "max_eta.m_vs_variables_cart",
                "knots_final_vs_knots_pend", "knots_final_vs_knots_cart",
                "variables_vs_knots_pend", "variables_vs_knots_cart"}));
  const Figure& f = Named(figures, "max_eta.m_vs_variables_pend");
  const Panel& panel = f.panels.at(0);
  EXPECT_TRUE(panel.log_x);
  EXPECT_TRUE(panel.log_y);
  EXPECT_EQ(panel.x_label, "NLP variables [1]");
  EXPECT_EQ(panel.y_label, "max_eta.m [m]");
  ASSERT_EQ(panel.series.size(), 2u);  // no reference slopes
  EXPECT_EQ(panel.series[0].title, "trapezoidal, uniform");
  EXPECT_EQ(panel.series[0].x, (std::vector<double>{400, 800}));
  EXPECT_EQ(panel.series[0].y, (std::vector<double>{1e-3, 5e-4}));
  EXPECT_EQ(panel.series[1].title, "trapezoidal, hp");
  EXPECT_EQ(panel.series[1].x, (std::vector<double>{150, 300}));
  EXPECT_EQ(panel.series[1].y, (std::vector<double>{2e-4, 1e-4}));

  // refine = none everywhere: no variables axis.
  const CsvTable plain = CsvTable::Parse(
      "scheme,knots,refine,max_eta.m [m],variables\n"
      "trapezoidal,10,none,1e-2,40\ntrapezoidal,20,none,1e-3,80\n",
      "study.csv");
  for (const Figure& g : StudyTableFigures(plain, "s")) {
    EXPECT_EQ(g.name.find("_vs_variables"), std::string::npos) << g.name;
  }
}

TEST(StudyTableFiguresTest, UnconvergedCasesAreLeftOutOfEveryFigure) {
  // Row 1 did not converge: its error (huge) and its time are not results.
  const CsvTable table = CsvTable::Parse(
      "scheme,knots,refine,converged,solve_time [s],max_eta.m [m],"
      "variables\n"
      "trapezoidal,10,hp,true,1,1e-2,100\n"
      "trapezoidal,20,hp,false,50,7e1,200\n"
      "trapezoidal,40,hp,true,3,6e-4,400\n",
      "study.csv");
  const std::vector<Figure> figures = StudyTableFigures(table, "s");
  for (const char* name : {"solve_time_vs_knots", "max_eta.m_vs_knots",
                           "max_eta.m_vs_variables"}) {
    const Panel& panel = Named(figures, name).panels.at(0);
    ASSERT_FALSE(panel.series.empty()) << name;
    for (const Series& s : panel.series) {
      EXPECT_EQ(s.x.size(), 2u) << name << " " << s.title;
      for (double y : s.y) EXPECT_NE(y, 50.0) << name;
      for (double y : s.y) EXPECT_NE(y, 7e1) << name;
    }
    EXPECT_NE(panel.title.find("1 unconverged case left out"),
              std::string::npos)
        << name << ": " << panel.title;
  }
  // The reference slope runs through the coarsest converged point N = 10.
  const Panel& knots = Named(figures, "max_eta.m_vs_knots").panels.at(0);
  EXPECT_EQ(knots.series.at(0).x, (std::vector<double>{10, 40}));
  EXPECT_EQ(knots.series.at(1).y.front(), 1e-2);

  const CsvTable bad = CsvTable::Parse(
      "scheme,knots,converged,max_eta.m [m]\ntrapezoidal,10,maybe,1\n",
      "study.csv");
  try {
    StudyTableFigures(bad, "s");
    ADD_FAILURE() << "no error for converged = maybe";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "study.csv: key 'converged': expected true or false, got "
              "'maybe'");
  }
}

// Table E.1's comparison: a literature column "thesis_Y [U]" is drawn on
// the figure of the measured column ending in Y with the same unit, one
// point per knot count; thesis_max_eta [m or rad] matches no single-unit
// column and stays on its own figure.
TEST(StudyTableFiguresTest, LiteratureColumnBesideTheMeasuredOne) {
  const CsvTable table = CsvTable::Parse(
      "index,task,scheme,degree,knots,strategy,refine,converged,"
      "max_eta.m [m],solve_time [s],thesis_max_eta [m or rad],"
      "thesis_time [s]\n"
      "0,gait,trapezoidal,0,6,task,none,true,0.2,10,110,110\n"
      "1,gait,trapezoidal,0,8,task,none,true,0.1,10,42,100\n",
      "study.csv");
  const std::vector<Figure> figures = StudyTableFigures(table, "e1");
  const Panel& time = Named(figures, "solve_time_vs_knots").panels.at(0);
  const Series* literature = nullptr;
  for (const Series& s : time.series) {
    if (s.title == "thesis_time (literature)") literature = &s;
  }
  ASSERT_NE(literature, nullptr);
  EXPECT_EQ(literature->x, (std::vector<double>{6, 8}));
  EXPECT_EQ(literature->y, (std::vector<double>{110, 100}));
  for (const Series& s :
       Named(figures, "max_eta.m_vs_knots").panels.at(0).series) {
    EXPECT_EQ(s.title.find("literature"), std::string::npos) << s.title;
  }
}

}  // namespace
}  // namespace workbench::plots
