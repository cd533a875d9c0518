// The data behind the figures, without gnuplot: column parsing by name,
// stick-figure coordinates, interpolation, study tables with their reference
// slopes, and the gnuplot script text. References: hand-computed values
// (walker.toml's lengths on its standing pose), PointPosition /
// ContactPositions (multibody_algorithms.h), the definitions stated in the
// headers (thresholds, midpoint spans), and the closed form e(N0) ((N0 - 1) /
// (N - 1))^p of the reference slopes.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "workbench/common/input_error.h"
#include "workbench/io/csv_table.h"
#include "workbench/model/model_file.h"
#include "workbench/model/multibody_algorithms.h"
#include "workbench/plots/figure.h"
#include "workbench/plots/result_data.h"
#include "workbench/plots/result_figures.h"
#include "workbench/plots/stick_figure.h"
#include "workbench/plots/study_figures.h"

namespace workbench::plots {
namespace {

namespace fs = std::filesystem;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The message of the InputError that `f` throws ("" when none).
template <typename F>
std::string InputErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// ---- CSV tables ----------------------------------------------------------

TEST(CsvTableTest, ParsesColumnNamesAndUnits) {
  EXPECT_EQ(ParseColumnName("q.x [m]").name, "q.x");
  EXPECT_EQ(ParseColumnName("q.x [m]").unit, "m");
  EXPECT_EQ(ParseColumnName("u.hip_r [N m]").unit, "N m");
  EXPECT_EQ(ParseColumnName(" status ").name, "status");
  EXPECT_EQ(ParseColumnName("status").unit, "");
}

TEST(CsvTableTest, FindsColumnsByNameWhateverTheirOrder) {
  const CsvTable a =
      CsvTable::Parse("t [s],q.x [m],v.x [m/s]\n0,1,2\n0.5,3,4\n", "a.csv");
  const CsvTable b =
      CsvTable::Parse("v.x [m/s],t [s],q.x [m]\n2,0,1\n4,0.5,3\n", "b.csv");
  for (const char* name : {"t", "q.x", "v.x"}) {
    EXPECT_EQ(a.Numbers(name), b.Numbers(name)) << name;
    EXPECT_EQ(a.Unit(name), b.Unit(name)) << name;
  }
  EXPECT_EQ(a.Numbers("q.x"), (std::vector<double>{1.0, 3.0}));
  EXPECT_EQ(a.NamesWithPrefix("q."), (std::vector<std::string>{"q.x"}));
}

TEST(CsvTableTest, ReadsQuotedFieldsAndNonFiniteNumbers) {
  const CsvTable table = CsvTable::Parse(
      "pass,status,max_eta\n0,\"Solve, then \"\"refine\"\"\",nan\n1,ok,inf\n",
      "r.csv");
  EXPECT_EQ(table.Text("status")[0], "Solve, then \"refine\"");
  EXPECT_TRUE(std::isnan(table.Numbers("max_eta")[0]));
  EXPECT_TRUE(std::isinf(table.Numbers("max_eta")[1]));
  EXPECT_FALSE(table.IsNumeric("status"));
  EXPECT_TRUE(table.IsNumeric("pass"));
  EXPECT_NE(InputErrorOf([&] { table.FiniteNumbers("max_eta"); }), "");
}

TEST(CsvTableTest, MissingColumnNamesFileAndColumn) {
  const CsvTable table = CsvTable::Parse("t [s],q.x [m]\n0,1\n", "dense.csv");
  const std::string message = InputErrorOf([&] { table.Numbers("q.y"); });
  EXPECT_EQ(message,
            "dense.csv: key 'q.y': expected a column named q.y in the header");
}

TEST(CsvTableTest, BadCellsAndRowsNameTheirLine) {
  const CsvTable table =
      CsvTable::Parse("t [s],q.x [m]\n0,1\n0.1,abc\n", "traj.csv");
  EXPECT_EQ(InputErrorOf([&] { table.Numbers("q.x"); }),
            "traj.csv:3: key 'q.x': expected a number, got 'abc'");
  EXPECT_EQ(
      InputErrorOf([] { CsvTable::Parse("t [s],q.x [m]\n0\n", "short.csv"); }),
      "short.csv:2: expected 2 fields as in the header, got 1");
  EXPECT_NE(InputErrorOf([] { CsvTable::Parse("", "empty.csv"); }), "");
  EXPECT_NE(InputErrorOf([] { CsvTable::Parse("a,a\n1,2\n", "dup.csv"); }), "");
  EXPECT_NE(InputErrorOf([] {
              CsvTable::Read("/nonexistent/x.csv");
            }).find("/nonexistent/x.csv"),
            std::string::npos);
}

// ---- stick figures -------------------------------------------------------

bool HasSegment(const std::vector<StickSegment>& segments,
                const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                double tolerance) {
  for (const StickSegment& s : segments) {
    if (((s.from - a).norm() < tolerance && (s.to - b).norm() < tolerance) ||
        ((s.from - b).norm() < tolerance && (s.to - a).norm() < tolerance)) {
      return true;
    }
  }
  return false;
}

TEST(StickFigureTest, WalkerStandingMatchesHandComputedJoints) {
  const auto model = LoadModel("walker");
  const Eigen::VectorXd q = model->FindPose("standing")->q;
  const std::vector<StickSegment> segments = StickFigureSegments(*model, q);
  // walker.toml, standing (theta = 0, hips = pi, knees = ankles = 0): CoM
  // (0, 1.4053) m, hips 0.4615 m below and 0.0398 m ahead of it, thigh
  // 0.42 m, shank 0.433 m, the sole 0.0908 m below the ankle with the heel
  // 0.0583 m behind and the toe 0.1467 m ahead; the head 0.3947 m above the
  // CoM.
  const Eigen::Vector2d com(0.0, 1.4053), hip(0.0398, 0.9438),
      knee(0.0398, 0.5238), ankle(0.0398, 0.0908), heel(-0.0185, 0.0),
      toe(0.1865, 0.0), head(0.0398, 1.8);
  const double tol = 1e-12;
  EXPECT_TRUE(HasSegment(segments, com, hip, tol));
  EXPECT_TRUE(HasSegment(segments, com, head, tol));
  EXPECT_TRUE(HasSegment(segments, hip, knee, tol));
  EXPECT_TRUE(HasSegment(segments, knee, ankle, tol));
  EXPECT_TRUE(HasSegment(segments, ankle, heel, tol));
  EXPECT_TRUE(HasSegment(segments, ankle, toe, tol));
  EXPECT_TRUE(HasSegment(segments, heel, toe, tol));  // the sole
  // Per leg: hip-knee, knee-ankle, ankle-heel, ankle-toe, heel-toe; the
  // upper body: CoM to each hip and to the head. Zero-length lines (hip,
  // knee and ankle contact points at joint origins) are left out.
  EXPECT_EQ(segments.size(), 2u * 5u + 3u);
}

TEST(StickFigureTest, EndpointsAreThePointPositionsOfAnyPose) {
  const auto model = LoadModel("walker");
  Eigen::VectorXd q(model->dof());
  q << 0.3, 1.2, 0.2, 3.5, -0.7, 0.25, 2.8, -0.1, -0.3;
  const std::vector<StickSegment> segments = StickFigureSegments(*model, q);
  // Every contact point (ContactPositions) ends a line of its body.
  const Eigen::Matrix2Xd contacts = ContactPositions<double>(*model, q);
  for (int c = 0; c < model->contact_count(); ++c) {
    const int body = model->contacts()[c].body;
    bool found = false;
    for (const StickSegment& s : segments) {
      found = found ||
              (s.body == body && ((s.to - contacts.col(c)).norm() < 1e-12 ||
                                  (s.from - contacts.col(c)).norm() < 1e-12));
    }
    EXPECT_TRUE(found) << model->contacts()[c].name;
  }
  // Each child's joint (PointPosition of its origin) is joined to its
  // parent's origin.
  for (int b = 0; b < static_cast<int>(model->bodies().size()); ++b) {
    const int parent = model->bodies()[b].parent;
    if (parent < 0) continue;
    const Eigen::Vector2d from =
        PointPosition<double>(*model, q, parent, Eigen::Vector2d::Zero());
    const Eigen::Vector2d to =
        PointPosition<double>(*model, q, b, Eigen::Vector2d::Zero());
    EXPECT_TRUE(HasSegment(segments, from, to, 1e-12))
        << model->bodies()[b].name;
  }
}

TEST(StickFigureTest, BodyWithoutChildrenOrContactsDrawsItsCentreOfMass) {
  // The pendulum rod with its contact point: pivot to tip, 1 m.
  const auto pendulum = LoadModel("pendulum");
  Eigen::VectorXd q(1);
  q << M_PI / 2;  // horizontal: the tip at (1, 0) m
  const std::vector<StickSegment> segments = StickFigureSegments(*pendulum, q);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_NEAR((segments[0].to - Eigen::Vector2d(1.0, 0.0)).norm(), 0.0, 1e-12);
}

TEST(StickFigureTest, EquallySpacedTimesAndInterpolation) {
  const std::vector<double> times = EquallySpacedTimes(0.0, 2.0, 8);
  ASSERT_EQ(times.size(), 8u);
  EXPECT_DOUBLE_EQ(times.front(), 0.0);
  EXPECT_DOUBLE_EQ(times.back(), 2.0);
  EXPECT_NEAR(times[1], 2.0 / 7.0, 1e-15);
  EXPECT_EQ(EquallySpacedTimes(1.0, 2.0, 1), std::vector<double>{1.0});

  const CsvTable table = CsvTable::Parse(
      "q.a [m],t [s],q.b [rad]\n0,0,10\n1,1,20\n3,2,20\n", "dense.csv");
  const Eigen::VectorXd mid = InterpolateColumns(table, {"q.a", "q.b"}, 1.5);
  EXPECT_DOUBLE_EQ(mid[0], 2.0);
  EXPECT_DOUBLE_EQ(mid[1], 20.0);
  EXPECT_DOUBLE_EQ(InterpolateColumns(table, {"q.b"}, 0.25)[0], 12.5);
  // Clamped to the table's span.
  EXPECT_DOUBLE_EQ(InterpolateColumns(table, {"q.a"}, -1.0)[0], 0.0);
  EXPECT_DOUBLE_EQ(InterpolateColumns(table, {"q.a"}, 5.0)[0], 3.0);
  EXPECT_NE(InputErrorOf([&] {
              InterpolateColumns(table, {"q.c"}, 0.0);
            }).find("q.c"),
            std::string::npos);
}

// ---- figure data from a result folder ------------------------------------

// A pendulum result written by hand: theta = t rad over 1 s, the tip
// loaded in its second half.
fs::path WritePendulumResult(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() /
                       ("plot_data_test_" + std::to_string(::getpid()) + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "summary.json")
      << R"({"model": "pendulum", "task": "hand", "task_file": "",
             "scheme": "trapezoidal", "status": "Solve_Succeeded"})";
  const std::string header =
      "t [s],point,segment,q.theta [rad],v.theta [rad/s],u.theta [N m],"
      "lambda_n.tip [N],lambda_t.tip [N],gap.tip [m],slip.tip [m/s]\n";
  std::ofstream trajectory(dir / "trajectory.csv");
  std::ofstream dense(dir / "dense.csv");
  trajectory << header;
  dense << header;
  for (int k = 0; k <= 10; ++k) {
    const double t = 0.1 * k;
    const std::string row =
        std::to_string(t) + ",knot," + std::to_string(std::min(k, 9)) + "," +
        std::to_string(t) + ",1,0.5," + (k >= 5 ? "20" : "0") + ",0," +
        (k >= 5 ? "0" : "0.3") + ",0\n";
    trajectory << row;
    dense << row;
  }
  return dir;
}

TEST(ResultFiguresTest, FiguresOfAHandWrittenResult) {
  const fs::path dir = WritePendulumResult("figures");
  const ResultData result = LoadResult(dir);
  ASSERT_NE(result.multibody, nullptr);
  std::vector<std::string> notes;
  const std::vector<Figure> figures =
      ResultFigures(result, ResultFigureOptions(), &notes);
  std::vector<std::string> names;
  for (const Figure& f : figures) names.push_back(f.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"stick_frames", "motion", "contact_modes",
                                      "contact_forces", "positions",
                                      "velocities", "controls"}));
  EXPECT_EQ(notes.size(), 3u);  // no errors.csv, replay.csv, refinement.csv

  // Stick frames: 8 frames after floor and start line (no x coordinate,
  // so no goal line); the last frame at theta = 1 rad puts the tip at
  // (sin 1, -cos 1) m (pendulum.toml: pivot at the origin, 1 m rod).
  const Panel& frames = figures[0].panels.at(0);
  ASSERT_EQ(frames.series.size(), 2u + 8u);
  EXPECT_EQ(frames.series[2].title, "t = 0.000 s");
  EXPECT_EQ(frames.series[9].title, "t = 1.000 s");
  EXPECT_NEAR(frames.series[9].x[1], std::sin(1.0), 1e-6);
  EXPECT_NEAR(frames.series[9].y[1], -std::cos(1.0), 1e-6);
  EXPECT_EQ(frames.series[2].color, "#0047ab");
  EXPECT_EQ(frames.series[9].color, "#e30b5c");
  EXPECT_EQ(frames.x_label, "x [m]");

  // Animation: 25 frames per second of motion time, 1 s -> 26 frames of
  // 4 hundredths of a second.
  EXPECT_TRUE(figures[1].animation);
  EXPECT_EQ(figures[1].panels.size(), 26u);
  EXPECT_EQ(figures[1].frame_delay_cs, 4);

  // Contact modes of the tip: in flight until the midpoint of 0.4 s and
  // 0.5 s, then loaded and sticking; its schedule switches at the knot of
  // 0.4 s (the segment from 0.4 s to 0.5 s carries the force of its end
  // knot: in contact, workbench/contact/mode_schedule.h), drawn as one
  // vertical line over the panel's height.
  const Panel& modes = figures[2].panels.at(0);
  ASSERT_EQ(modes.series.size(), 4u);
  const Series& boundary = modes.series[3];
  EXPECT_EQ(boundary.title, "phase boundary (knot)");
  ASSERT_EQ(boundary.x.size(), 3u);
  EXPECT_NEAR(boundary.x[0], 0.4, 1e-12);
  EXPECT_NEAR(boundary.x[1], 0.4, 1e-12);
  EXPECT_TRUE(std::isnan(boundary.x[2]));
  EXPECT_DOUBLE_EQ(boundary.y[0], -0.6);
  EXPECT_DOUBLE_EQ(boundary.y[1], 0.6);
  EXPECT_EQ(modes.series[0].title, "in contact (sticking)");
  ASSERT_EQ(modes.series[0].x.size(), 1u);
  EXPECT_NEAR(modes.series[0].x[0], 0.45, 1e-12);
  EXPECT_NEAR(modes.series[0].x2[0], 1.0, 1e-12);
  ASSERT_EQ(modes.series[2].x.size(), 1u);
  EXPECT_NEAR(modes.series[2].x2[0], 0.45, 1e-12);

  // Time series: one panel per unit, each label carrying its unit.
  for (const Figure& f : figures) {
    for (const Panel& p : f.panels) {
      EXPECT_NE(p.x_label.find('['), std::string::npos) << f.name;
      if (f.name != "contact_modes") {
        EXPECT_NE(p.y_label.find('['), std::string::npos) << f.name;
      }
    }
  }
  EXPECT_EQ(figures[4].panels.at(0).y_label, "angle [rad]");
  EXPECT_EQ(figures[5].panels.at(0).y_label, "angular velocity [rad/s]");
  EXPECT_EQ(figures[6].panels.at(0).y_label, "torque [N m]");
  fs::remove_all(dir);
}

TEST(ResultFiguresTest, MissingFilesAndColumnsAreInputErrors) {
  const fs::path dir = WritePendulumResult("errors");
  // A dense.csv without the model's position column.
  std::ofstream(dir / "dense.csv") << "t [s],v.theta [rad/s]\n0,1\n";
  std::string message = InputErrorOf([&] { LoadResult(dir); });
  EXPECT_NE(message.find("dense.csv"), std::string::npos) << message;
  EXPECT_NE(message.find("q.theta"), std::string::npos) << message;
  fs::remove(dir / "dense.csv");
  message = InputErrorOf([&] { LoadResult(dir); });
  EXPECT_NE(message.find("dense.csv"), std::string::npos) << message;
  std::ofstream(dir / "summary.json") << "{\"task\": \"x\"}";
  message = InputErrorOf([&] { LoadResult(dir); });
  EXPECT_NE(message.find("summary.json"), std::string::npos) << message;
  EXPECT_NE(message.find("'model'"), std::string::npos) << message;
  fs::remove_all(dir);
}

// ---- studies -------------------------------------------------------------

TEST(StudyFiguresTest, ErrorVersusKnotsDrawsReferenceSlopes) {
  // Synthetic measurements: trapezoidal (order 2 by CollocationScheme) at
  // three knot counts, one non-positive value that a log axis cannot show,
  // and an unknown scheme without a reference line.
  const std::vector<KnotStudyRow> rows = {
      {"trapezoidal", 0, 21, 4e-3}, {"trapezoidal", 0, 11, 1.6e-2},
      {"trapezoidal", 0, 41, 1e-3}, {"trapezoidal", 0, 81, 0.0},
      {"mystery", 0, 11, 1.0},      {"mystery", 0, 21, 0.5}};
  const Figure figure =
      ErrorVersusKnotsFigure(rows, "eta_vs_knots", "study", "max eta [m/s]");
  const Panel& panel = figure.panels.at(0);
  EXPECT_TRUE(panel.log_x);
  EXPECT_TRUE(panel.log_y);
  EXPECT_EQ(panel.y_label, "max eta [m/s]");
  ASSERT_EQ(panel.series.size(), 3u);  // measured, its slope, mystery
  const Series& measured = panel.series[0];
  EXPECT_EQ(measured.title, "trapezoidal");
  EXPECT_EQ(measured.x, (std::vector<double>{11, 21, 41}));  // sorted by N
  const Series& slope = panel.series[1];
  EXPECT_EQ(slope.title, "slope -2 (order 2)");
  ASSERT_EQ(slope.x.size(), 3u);
  for (size_t i = 0; i < slope.x.size(); ++i) {
    // e(N0) ((N0 - 1) / (N - 1))^2 through the coarsest point N0 = 11.
    EXPECT_NEAR(slope.y[i], 1.6e-2 * std::pow(10.0 / (slope.x[i] - 1), 2),
                1e-15);
  }
  EXPECT_EQ(panel.series[2].title, "mystery");
  EXPECT_EQ(SchemeOrder("radau", 3), 5.0);  // 2 s - 1 (Radau IIA)
  EXPECT_EQ(SchemeOrder("hermite_simpson", 0), 4.0);
  EXPECT_FALSE(SchemeOrder("mystery", 0).has_value());
  EXPECT_EQ(SchemeLabel("radau", 3), "radau (degree 3)");
}

TEST(StudyFiguresTest, StudyTableGivesErrorAndTimeFigures) {
  const CsvTable table = CsvTable::Parse(
      "scheme,knots,max_eta [rad/s],wall_time [s],status\n"
      "trapezoidal,11,1e-2,0.5,ok\ntrapezoidal,21,2.5e-3,1.1,ok\n",
      "study.csv");
  const std::vector<Figure> figures = StudyTableFigures(table, "s");
  ASSERT_EQ(figures.size(), 2u);
  EXPECT_EQ(figures[0].name, "max_eta_vs_knots");
  EXPECT_EQ(figures[0].panels[0].y_label, "max_eta [rad/s]");
  EXPECT_EQ(figures[1].name, "wall_time_vs_knots");
  EXPECT_EQ(figures[1].panels[0].y_label, "solve time [s]");
  EXPECT_FALSE(figures[1].panels[0].log_y);
  const CsvTable no_knots =
      CsvTable::Parse("scheme,max_eta\ntrapezoidal,1\n", "study.csv");
  EXPECT_EQ(InputErrorOf([&] { StudyTableFigures(no_knots, "s"); }),
            "study.csv: key 'knots': expected the columns scheme and knots "
            "in the header");
}

// ---- the gnuplot script ---------------------------------------------------

TEST(FigureScriptTest, ScriptCarriesTitlesLabelsAndData) {
  Figure figure;
  figure.name = "demo";
  figure.title = "demo figure";
  Panel panel;
  panel.title = "the panel";
  panel.x_label = "t [s]";
  panel.y_label = "angle [rad]";
  panel.log_y = true;
  Series s;
  s.title = "it's q";
  s.x = {0.0, 1.0, kNaN, 2.0};
  s.y = {1.0, -1.0, kNaN, 3.0};  // -1 cannot be shown on a log axis
  panel.series.push_back(s);
  figure.panels.push_back(panel);
  const std::string script =
      GnuplotScript(figure, OutputFormat::kPng, "/tmp/demo.png.tmp");
  EXPECT_EQ(script, GnuplotScript(figure, OutputFormat::kPng,
                                  "/tmp/demo.png.tmp"));  // deterministic
  for (const char* expected :
       {"set terminal pngcairo", "set output '/tmp/demo.png.tmp'",
        "set multiplot title 'demo figure'", "set title 'the panel'",
        "set xlabel 't [s]'", "set ylabel 'angle [rad]'", "set logscale y",
        "title 'it''s q'", "$d0_0 << EOD\n0 1\n1 NaN\n\n2 3\nEOD",
        "unset output"}) {
    EXPECT_NE(script.find(expected), std::string::npos) << expected;
  }
  EXPECT_NE(GnuplotScript(figure, OutputFormat::kSvg, "x.svg")
                .find("set terminal svg"),
            std::string::npos);
  EXPECT_NE(GnuplotScript(figure, OutputFormat::kPdf, "x.pdf")
                .find("set terminal pdfcairo"),
            std::string::npos);
  EXPECT_EQ(TimeGradientColor(0.0), "#0047ab");
  EXPECT_EQ(TimeGradientColor(1.0), "#e30b5c");
  EXPECT_EQ(TimeGradientColor(0.5), "#722984");  // rounded channel means
  EXPECT_EQ(DisplayUnit("m/s^2"), "m/s\u00b2");
}

}  // namespace
}  // namespace workbench::plots
