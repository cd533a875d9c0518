// Studies (studies/study.h, `workbench study`): grid expansion, case ids,
// shards, bad input, and the study command's resume and merge, each
// compared with an independent path: a full uninterrupted run of the same
// study (wall times excluded), and the closed form of block_move.

#include "workbench/studies/study.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "tests/support/command_runner.h"
#include "workbench/common/input_error.h"
#include "workbench/io/csv_table.h"

namespace workbench::studies {
namespace {

namespace fs = std::filesystem;
using testing::ReadTextFile;

const std::string kTiny = WORKBENCH_TEST_SOURCE_DIR "/studies/tiny.toml";

// study.csv without the columns in s (wall times differ between runs).
std::vector<std::vector<std::string>> TableWithoutTimes(const fs::path& file) {
  const CsvTable table = CsvTable::Read(file);
  std::vector<std::vector<std::string>> columns;
  for (const ColumnName& c : table.columns()) {
    if (c.unit == "s") continue;
    std::vector<std::string> column = {c.name};
    for (const std::string& cell : table.Text(c.name)) column.push_back(cell);
    columns.push_back(column);
  }
  return columns;
}

// The names in DIR/cases (every entry, temporary ones included).
std::set<std::string> CaseFolders(const fs::path& study) {
  std::set<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(study / "cases")) {
    names.insert(e.path().filename().string());
  }
  return names;
}

// The file names of a folder, recursively, relative to it.
std::set<std::string> FileNames(const fs::path& folder) {
  std::set<std::string> names;
  for (const fs::directory_entry& e :
       fs::recursive_directory_iterator(folder)) {
    names.insert(fs::relative(e.path(), folder).string());
  }
  return names;
}

TEST(StudySpecTest, TinyStudyExpandsTheGridInOrder) {
  const StudySpec spec = LoadStudy(kTiny);
  // 2 tasks x 2 schemes x 2 knot counts x 1 x 1 x 1 override value.
  ASSERT_EQ(spec.cases.size(), 8u);
  EXPECT_EQ(spec.cases[0].task, "block_move");
  EXPECT_EQ(spec.cases[0].scheme, "trapezoidal");
  EXPECT_EQ(spec.cases[0].knots, 5);
  EXPECT_EQ(spec.cases[1].knots, 9);
  EXPECT_EQ(spec.cases[2].scheme, "hermite_simpson");
  EXPECT_EQ(spec.cases[4].task, "bryson_denham");
  std::set<std::string> ids;
  for (size_t i = 0; i < spec.cases.size(); ++i) {
    EXPECT_EQ(spec.cases[i].index, static_cast<int>(i));
    EXPECT_EQ(spec.cases[i].id, CaseId(spec.cases[i]));
    ids.insert(spec.cases[i].id);
  }
  EXPECT_EQ(ids.size(), 8u);
  // Deterministic: the same file gives the same ids.
  EXPECT_EQ(LoadStudy(kTiny).cases[5].id, spec.cases[5].id);
  ASSERT_EQ(spec.override_keys.size(), 1u);
  EXPECT_EQ(spec.cases[0].overrides[0].display, "linear");
}

TEST(StudySpecTest, ShippedStudiesLoad) {
  const StudySpec e1 =
      LoadStudy(WORKBENCH_TEST_SOURCE_DIR "/studies/table_e1.toml");
  EXPECT_EQ(e1.cases.size(), 29u);  // N = 4, 6, ..., 60 (Table E.1 rows)
  ASSERT_EQ(e1.references.size(), 3u);
  // Table E.1, N = 48: max eta 1.4, t = 2.6e3 s.
  for (const ReferenceColumn& r : e1.references) {
    if (r.header == "thesis_max_eta [m or rad]") {
      EXPECT_DOUBLE_EQ(r.by_knots.at(48), 1.4);
    }
    if (r.header == "thesis_time [s]") {
      EXPECT_DOUBLE_EQ(r.by_knots.at(48), 2600);
    }
  }
  EXPECT_EQ(
      LoadStudy(WORKBENCH_TEST_SOURCE_DIR "/studies/scheme_comparison.toml")
          .cases.size(),
      4u * 7u * 3u);
  EXPECT_EQ(LoadStudy(WORKBENCH_TEST_SOURCE_DIR "/studies/refinement.toml")
                .cases.size(),
            2u * 3u * 3u * 3u);  // tasks x schemes x knots x strategies
  EXPECT_EQ(
      LoadStudy(WORKBENCH_TEST_SOURCE_DIR "/studies/guess_comparison.toml")
          .cases.size(),
      2u * 3u * 5u);  // tasks x guess methods x seeds
  EXPECT_EQ(LoadStudy(WORKBENCH_TEST_SOURCE_DIR "/studies/thesis_accuracy.toml")
                .cases.size(),
            3u * 7u);  // tasks x schemes, 60 knots
  const StudySpec gait =
      LoadStudy(WORKBENCH_TEST_SOURCE_DIR "/studies/thesis_accuracy_gait.toml");
  ASSERT_EQ(gait.cases.size(), 7u);
  EXPECT_EQ(gait.cases[0].knots, 49);  // Table 4.2
  EXPECT_EQ(
      LoadStudy(WORKBENCH_TEST_SOURCE_DIR "/studies/getting_up_torque.toml")
          .cases.size(),
      5u);  // torque scales
}

TEST(StudySpecTest, ShardsPartitionTheCases) {
  const StudySpec spec = LoadStudy(kTiny);
  std::vector<int> seen(spec.cases.size(), 0);
  for (int i = 1; i <= 3; ++i) {
    for (const StudyCase& c : ShardCases(spec.cases, Shard{i, 3})) {
      EXPECT_EQ(c.index % 3, i - 1);
      ++seen[c.index];
    }
  }
  for (int count : seen) EXPECT_EQ(count, 1);
  EXPECT_EQ(ParseShard("x", "2/5").index, 2);
  for (const char* bad : {"0/2", "3/2", "1/0", "a/b", "1/2x", "1"}) {
    EXPECT_THROW(ParseShard("x", bad), InputError) << bad;
  }
}

class StudyFileErrorTest : public testing::WorkbenchCommandTest {
 protected:
  // Writes a study file and returns the error of loading it.
  std::string LoadError(const std::string& text) {
    const fs::path file = dir_ / "bad.toml";
    std::ofstream(file) << text;
    try {
      LoadStudy(file.string());
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(StudyFileErrorTest, BadInputNamesFileLineAndKey) {
  const std::string head = "name = \"s\"\ntasks = [\"block_move\"]\n";
  std::string e = LoadError(head + "knots = [5]\ncolour = 1\n");
  EXPECT_NE(e.find("bad.toml:4"), std::string::npos) << e;
  EXPECT_NE(e.find("colour"), std::string::npos) << e;
  e = LoadError(head + "knots = [5]\nschemes = [\"simpson\"]\n");
  EXPECT_NE(e.find("bad.toml:4: key 'schemes'"), std::string::npos) << e;
  e = LoadError("name = \"s\"\ntasks = [\"no_such_task\"]\nknots = [5]\n");
  EXPECT_NE(e.find("bad.toml:2: key 'tasks'"), std::string::npos) << e;
  e = LoadError(head + "knots = [1]\n");
  EXPECT_NE(e.find("bad.toml:3: key 'knots'"), std::string::npos) << e;
  e = LoadError(head + "knots = [5]\n[overrides]\n\"ipopt.colour\" = [1]\n");
  EXPECT_NE(e.find("bad.toml:5: key 'overrides.ipopt.colour'"),
            std::string::npos)
      << e;
  e = LoadError(head);
  EXPECT_NE(e.find("key 'knots'"), std::string::npos) << e;
  e = LoadError(head + "knots = [5]\nfigures = [\"max_eta.furlong\"]\n");
  EXPECT_NE(e.find("bad.toml:4: key 'figures'"), std::string::npos) << e;
}

using StudyFigureTableTest = testing::WorkbenchCommandTest;

TEST_F(StudyFigureTableTest, RefinementTablesKeepTheVariablesAxis) {
  // A hand-written refinement table (refine = hp): the selected table
  // keeps variables, the x axis of the error-versus-variables figures,
  // once, whether or not the study file lists it.
  fs::create_directories(dir_ / "ref");
  std::ofstream(dir_ / "ref" / "study.csv")
      << "index,case,task,scheme,degree,knots,strategy,refine,status,"
         "converged,max_eta.m [m],variables\n"
         "0,a,pend,trapezoidal,0,6,task,hp,ok,true,1e-3,150\n"
         "1,b,pend,trapezoidal,0,6,task,uniform,ok,false,nan,nan\n";
  StudySpec spec;
  for (const std::vector<std::string>& figures :
       {std::vector<std::string>{"max_eta.m"},
        std::vector<std::string>{"max_eta.m", "variables"}}) {
    spec.figure_columns = figures;
    const CsvTable table =
        CsvTable::Read(FigureTableDirectory(spec, dir_ / "ref") / "study.csv");
    std::vector<std::string> names;
    for (const ColumnName& c : table.columns()) names.push_back(c.name);
    EXPECT_EQ(names, (std::vector<std::string>{
                         "scheme", "degree", "knots", "task", "strategy",
                         "refine", "converged", "variables", "max_eta.m"}));
    EXPECT_EQ(table.Text("converged"),
              (std::vector<std::string>{"true", "false"}));
    EXPECT_EQ(table.Text("variables"),
              (std::vector<std::string>{"150", "nan"}));
  }
}

class StudyCommandTest : public testing::WorkbenchCommandTest {
 protected:
  testing::RunResult Study(const std::vector<std::string>& extra) {
    std::vector<std::string> args = {"study", kTiny, "--no-progress"};
    args.insert(args.end(), extra.begin(), extra.end());
    return Workbench(args);
  }
};

TEST_F(StudyCommandTest, BadCommandLinesExitTwoWithNothingWritten) {
  testing::RunResult r = Study({"--shard", "3/2", "--out", (dir_ / "a")});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
  r = Workbench({"study", (dir_ / "missing.toml").string(), "--out",
                 (dir_ / "b").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.toml"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "a"));
  EXPECT_FALSE(fs::exists(dir_ / "b"));
  r = Workbench({"study", "merge", (dir_ / "nothing").string(), "--out",
                 (dir_ / "c").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("study.csv"), std::string::npos) << r.err;
}

TEST_F(StudyCommandTest, FullRunShardsMergeAndResumeAgree) {
  const fs::path full = dir_ / "full";
  testing::RunResult r = Study({"-j", "2", "--out", full.string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const CsvTable table = CsvTable::Read(full / "study.csv");
  ASSERT_EQ(table.rows(), 8);
  for (const std::string& c : table.Text("converged")) EXPECT_EQ(c, "true");
  // block_move with Hermite-Simpson represents the optimum exactly (task
  // file): J = integral u^2 dt = 12 m^2/s^3 and eta ~ 0 at any mesh.
  const std::vector<std::string> scheme = table.Text("scheme");
  const std::vector<std::string> task = table.Text("task");
  const std::vector<double>& objective = table.Numbers("objective");
  const std::vector<double>& eta_m = table.Numbers("max_eta.m");
  const std::vector<double>& eta_v = table.Numbers("max_eta.m_per_s");
  for (int i = 0; i < table.rows(); ++i) {
    if (task[i] == "block_move" && scheme[i] == "hermite_simpson") {
      EXPECT_NEAR(objective[i], 12.0, 1e-6);
      EXPECT_LT(eta_m[i], 1e-8);
      EXPECT_LT(eta_v[i], 1e-8);
    } else {
      EXPECT_GT(eta_m[i] + eta_v[i], 0.0);  // measured, not left out
    }
    EXPECT_TRUE(std::isnan(table.Numbers("max_eta.rad")[i]));  // no rad rows
  }

  // The figure table keeps scheme, degree, knots, the columns the figures
  // group and filter by (no refinement here: no variables) and the chosen
  // columns.
  StudySpec spec = LoadStudy(kTiny);
  spec.figure_columns = {"max_eta.m", "solve_time"};
  const fs::path selected = FigureTableDirectory(spec, full);
  EXPECT_EQ(selected, full / "selected");
  const CsvTable figure_table = CsvTable::Read(selected / "study.csv");
  std::vector<std::string> names;
  for (const ColumnName& c : figure_table.columns()) {
    names.push_back(c.name);
  }
  EXPECT_EQ(names, (std::vector<std::string>{
                       "scheme", "degree", "knots", "task", "strategy",
                       "refine", "override.guess.method", "converged",
                       "max_eta.m", "solve_time"}));
  EXPECT_EQ(figure_table.Unit("max_eta.m"), "m");
  EXPECT_EQ(figure_table.Numbers("max_eta.m"), eta_m);
  EXPECT_EQ(figure_table.Text("task"), task);
  spec.figure_columns.clear();
  EXPECT_EQ(FigureTableDirectory(spec, full), full);

  // Two shards merged equal the full run.
  ASSERT_EQ(
      Study({"--shard", "1/2", "--out", (dir_ / "s1").string()}).exit_code, 0);
  ASSERT_EQ(
      Study({"--shard", "2/2", "--out", (dir_ / "s2").string()}).exit_code, 0);
  EXPECT_EQ(CsvTable::Read(dir_ / "s1" / "study.csv").rows(), 4);
  r = Workbench({"study", "merge", (dir_ / "s2").string(),
                 (dir_ / "s1").string(), "--out", (dir_ / "m").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(TableWithoutTimes(dir_ / "m" / "study.csv"),
            TableWithoutTimes(full / "study.csv"));
  // The case folders arrive: the full run's ids, the same files, each
  // shard's case.csv byte for byte, and the plans of the full run (the
  // solves are deterministic).
  const std::vector<std::string> ids = table.Text("case");
  EXPECT_EQ(CaseFolders(dir_ / "m"),
            (std::set<std::string>(ids.begin(), ids.end())));
  EXPECT_EQ(CaseFolders(dir_ / "m"), CaseFolders(full));
  for (const std::string& id : ids) {
    const fs::path merged = dir_ / "m" / "cases" / id;
    EXPECT_EQ(FileNames(merged), FileNames(full / "cases" / id)) << id;
    const fs::path shard = fs::exists(dir_ / "s1" / "cases" / id)
                               ? dir_ / "s1" / "cases" / id
                               : dir_ / "s2" / "cases" / id;
    EXPECT_EQ(ReadTextFile(merged / "case.csv"),
              ReadTextFile(shard / "case.csv"))
        << id;
    EXPECT_EQ(ReadTextFile(merged / "trajectory.csv"),
              ReadTextFile(full / "cases" / id / "trajectory.csv"))
        << id;
  }
  // Merging again into the same folder keeps the identical folders; a
  // folder that differs stops the merge, named, with nothing written.
  r = Workbench({"study", "merge", (dir_ / "s1").string(),
                 (dir_ / "s2").string(), "--out", (dir_ / "m").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string changed = dir_ / "m" / "cases" / ids[3];
  std::ofstream(changed + "/case.csv", std::ios::app) << "edited\n";
  fs::remove(dir_ / "m" / "study.csv");
  r = Workbench({"study", "merge", (dir_ / "s1").string(),
                 (dir_ / "s2").string(), "--out", (dir_ / "m").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(changed + ": expected no case folder there"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "m" / "study.csv"));
  // A study.csv without its case folders is refused, nothing written.
  fs::create_directories(dir_ / "table_only");
  fs::copy_file(dir_ / "s2" / "study.csv", dir_ / "table_only" / "study.csv");
  r = Workbench({"study", "merge", (dir_ / "s1").string(),
                 (dir_ / "table_only").string(), "--out",
                 (dir_ / "m3").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find((dir_ / "table_only" / "cases").string()),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "m3"));
  // Merging a shard twice is rejected.
  r = Workbench({"study", "merge", (dir_ / "s1").string(),
                 (dir_ / "s1").string(), "--out", (dir_ / "m2").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("twice"), std::string::npos) << r.err;
  // Merging into one of the shards completes it like the full run.
  r = Workbench({"study", "merge", (dir_ / "s1").string(),
                 (dir_ / "s2").string(), "--out", (dir_ / "s1").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(TableWithoutTimes(dir_ / "s1" / "study.csv"),
            TableWithoutTimes(full / "study.csv"));
  EXPECT_EQ(CaseFolders(dir_ / "s1"), CaseFolders(full));

  // Without --resume a folder with results is refused.
  r = Study({"--out", full.string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--resume"), std::string::npos) << r.err;

  // A study killed after its first finished case resumes with the same
  // table as the full run.
  const fs::path killed = dir_ / "killed";
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execl(WORKBENCH_BINARY, WORKBENCH_BINARY, "study", kTiny.c_str(), "-j",
            "1", "--no-progress", "--out", killed.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  auto finished_cases = [&]() {
    int count = 0;
    if (!fs::exists(killed / "cases")) return 0;
    for (const auto& e : fs::directory_iterator(killed / "cases")) {
      if (e.path().filename().string().find(".tmp.") == std::string::npos) {
        ++count;
      }
    }
    return count;
  };
  for (int wait = 0; wait < 3000 && finished_cases() == 0; ++wait) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const int before = finished_cases();
  ASSERT_GE(before, 1);
  if (before == 8) GTEST_SKIP() << "the study finished before the kill";
  EXPECT_FALSE(fs::exists(killed / "study.csv"));
  r = Study({"--resume", "--out", killed.string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find(std::to_string(before) + " resumed"), std::string::npos)
      << r.out;
  EXPECT_EQ(TableWithoutTimes(killed / "study.csv"),
            TableWithoutTimes(full / "study.csv"));
  for (const auto& e : fs::directory_iterator(killed / "cases")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos);
  }
}

}  // namespace
}  // namespace workbench::studies
