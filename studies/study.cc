#include "workbench/studies/study.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <thread>
#include <tuple>

#include "workbench/analysis/trajectory_analysis.h"
#include "workbench/common/file_output.h"
#include "workbench/common/input_error.h"
#include "workbench/io/csv_table.h"
#include "workbench/task/result_folder.h"
#include "workbench/task/task.h"

namespace workbench::studies {
namespace {

namespace fs = std::filesystem;

// State units of the coordinate groups reported per case (positions and
// velocities of translational and rotational coordinates).
const std::vector<std::string>& GroupUnits() {
  static const std::vector<std::string> units = {"m", "rad", "m/s", "rad/s"};
  return units;
}

// "m/s" -> "m_per_s": a column-name token for a unit.
std::string UnitToken(const std::string& unit) {
  std::string token;
  for (char c : unit) {
    if (c == '/') {
      token += "_per_";
    } else if (c == ' ' || c == '^') {
      token += '_';
    } else {
      token += c;
    }
  }
  return token;
}

std::string RefineName(const std::string& r) { return r.empty() ? "none" : r; }

}  // namespace

Shard ParseShard(const std::string& source, const std::string& text) {
  Shard shard;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &shard.index, &shard.count, &tail) !=
          2 ||
      shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    ThrowInputError(source, 0, "--shard",
                    "i/n with 1 <= i <= n, got '" + text + "'");
  }
  return shard;
}

std::vector<StudyCase> ShardCases(const std::vector<StudyCase>& cases,
                                  const Shard& shard) {
  std::vector<StudyCase> mine;
  for (const StudyCase& c : cases) {
    if (c.index % shard.count == shard.index - 1) mine.push_back(c);
  }
  return mine;
}

std::vector<std::string> StudyHeader(const StudySpec& spec) {
  std::vector<std::string> header = {"index",  "case",  "task",     "scheme",
                                     "degree", "knots", "strategy", "refine"};
  for (const std::string& key : spec.override_keys) {
    header.push_back("override." + key);
  }
  header.insert(
      header.end(),
      {"status", "converged", "iterations", "solve_time [s]", "case_time [s]",
       "objective [task units]", "complementarity_normal [m N]",
       "complementarity_friction [N m/s]"});
  for (const std::string& u : GroupUnits()) {
    header.push_back("max_eta." + UnitToken(u) + " [" + u + "]");
  }
  for (const std::string& u : GroupUnits()) {
    header.push_back("replay_drift." + UnitToken(u) + " [" + u + "]");
  }
  header.insert(header.end(), {"knots_final", "variables"});
  for (const ReferenceColumn& r : spec.references) header.push_back(r.header);
  return header;
}

namespace {

// Runs `binary args...` with stdout and stderr appended to `log`; returns
// the exit code (-1 when it did not exit normally). The worker dies with
// the thread that started it (PR_SET_PDEATHSIG), so killing a study leaves
// no orphan writing into its folders.
int RunWorker(const fs::path& binary, const std::vector<std::string>& args,
              const fs::path& log) {
  std::vector<std::string> argv_text = {binary.string()};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log_path = log.string();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the study died before prctl
    const int fd =
        ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Num(double v) { return FormatCsvNumber(v); }

// Measures of one finished case, as study.csv cells in StudyHeader order.
struct CaseRow {
  std::vector<std::string> cells;
  bool failed = false;
};

CaseRow MeasureCase(const StudySpec& spec, const StudyCase& c,
                    const fs::path& dir, int solve_exit, double case_time) {
  CaseRow row;
  row.cells = {std::to_string(c.index),
               c.id,
               c.task,
               c.scheme,
               std::to_string(c.degree),
               std::to_string(c.knots),
               c.strategy.empty() ? "task" : c.strategy,
               RefineName(c.refine)};
  for (const OverrideValue& o : c.overrides) row.cells.push_back(o.display);
  const std::string nan = "nan";
  std::string status = "no_result (exit " + std::to_string(solve_exit) + ")";
  bool converged = false;
  std::string iterations = "0", solve_time = nan, objective = nan, normal = nan,
              friction = nan, knots_final = nan, variables = nan;
  try {
    const nlohmann::json s =
        nlohmann::json::parse(ReadFileOrEmpty(dir / "summary.json"));
    status = s.at("status").get<std::string>();
    converged = s.at("converged").get<bool>();
    iterations = std::to_string(s.at("iterations").get<int>());
    solve_time = Num(s.at("wall_time_s").get<double>());
    objective = Num(s.at("objective").get<double>());
    normal = Num(s.at("complementarity_normal_m_N").get<double>());
    friction = Num(s.at("complementarity_friction_N_m_per_s").get<double>());
    const nlohmann::json& last = s.at("stages").back();
    knots_final = std::to_string(last.at("knots").get<int>());
    variables = std::to_string(last.at("variables").get<int>());
  } catch (const std::exception&) {
    converged = false;
  }
  row.failed = !converged;
  row.cells.insert(row.cells.end(),
                   {status, converged ? "true" : "false", iterations,
                    solve_time, Num(case_time), objective, normal, friction});
  // errors.csv from `workbench analyze`: maxima over segments and over the
  // rows of each unit, never across units.
  std::map<std::string, double> eta, drift;
  if (fs::exists(dir / "errors.csv")) {
    try {
      const CsvTable table = CsvTable::Read(dir / "errors.csv");
      for (const ColumnName& col : table.columns()) {
        std::map<std::string, double>* target =
            col.name.starts_with("eta.")            ? &eta
            : col.name.starts_with("replay_drift.") ? &drift
                                                    : nullptr;
        if (target == nullptr) continue;
        double& m = target->try_emplace(col.unit, 0.0).first->second;
        for (double v : table.Numbers(col.name)) {
          if (!(v <= m)) m = v;  // nan propagates
        }
      }
    } catch (const std::exception&) {
      eta.clear();
      drift.clear();
    }
  }
  for (const auto* measure : {&eta, &drift}) {
    for (const std::string& u : GroupUnits()) {
      const auto found = measure->find(u);
      row.cells.push_back(found == measure->end() ? nan : Num(found->second));
    }
  }
  row.cells.push_back(knots_final);
  row.cells.push_back(variables);
  for (const ReferenceColumn& r : spec.references) {
    const auto found = r.by_knots.find(c.knots);
    row.cells.push_back(found == r.by_knots.end() ? nan : Num(found->second));
  }
  return row;
}

// errors.csv and replay.csv of the result in `dir` (AnalyzeTrajectory as
// `workbench analyze --no-rollout`); what it wrote or why it could not, in
// dir/analyze.log.
void AnalyzeCase(const fs::path& dir) {
  std::string log;
  try {
    const SolveResult result = ReadSolveResult(dir.string());
    AnalysisOptions options;
    options.rollout_enabled = false;
    options.SetPerturbations(result.task.transcription.perturbations);
    const AnalysisReport report =
        AnalyzeTrajectory(*result.task.model, *result.trajectory, options);
    for (const std::string& path :
         WriteAnalysisFiles(*result.task.model, report, dir)) {
      log += "wrote " + path + "\n";
    }
    if (!report.ok()) log += "replay failed: " + report.replay->message + "\n";
  } catch (const std::exception& e) {
    log += std::string("error: ") + e.what() + "\n";
  }
  WriteFileAtomically(dir / "analyze.log", log);
}

// Solves and analyzes one case in `dir` (created here).
CaseRow RunCase(const StudySpec& spec, const StudyCase& c, const fs::path& dir,
                const fs::path& binary) {
  const auto start = std::chrono::steady_clock::now();
  fs::create_directories(dir);
  // The task file itself, or its copy with the overrides applied.
  fs::path task_file = c.task_file;
  if (!c.overrides.empty()) {
    task_file = dir / "task.toml";
    WriteFileAtomically(task_file, TaskText(c));
  }
  std::vector<std::string> args = {c.refine == "none" ? "solve" : "refine",
                                   task_file.string(),
                                   "--scheme",
                                   c.scheme,
                                   "--knots",
                                   std::to_string(c.knots),
                                   "--out",
                                   dir.string()};
  if (c.degree > 0) {
    args.insert(args.end(), {"--degree", std::to_string(c.degree)});
  }
  if (c.refine != "none") {
    args.insert(args.end(), {"--strategy", c.refine});
  } else if (!c.strategy.empty()) {
    args.insert(args.end(), {"--strategy", c.strategy});
  }
  const int solve_exit = RunWorker(binary, args, dir / "solve.log");
  if (fs::exists(dir / "summary.json")) AnalyzeCase(dir);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
  return MeasureCase(spec, c, dir, solve_exit, seconds);
}

std::string FormatDuration(double seconds) {
  char text[32];
  if (seconds < 120) {
    std::snprintf(text, sizeof(text), "%.0f s", seconds);
  } else if (seconds < 7200) {
    std::snprintf(text, sizeof(text), "%.1f min", seconds / 60);
  } else {
    std::snprintf(text, sizeof(text), "%.1f h", seconds / 3600);
  }
  return text;
}

}  // namespace

RunSummary RunStudy(const StudySpec& spec, const RunOptions& options) {
  const std::vector<StudyCase> cases = ShardCases(spec.cases, options.shard);
  const fs::path cases_dir = options.out / "cases";
  if (!options.resume && fs::exists(cases_dir) && !fs::is_empty(cases_dir)) {
    ThrowInputError(options.out.string(), 0, "--out",
                    "an output folder without results, or --resume");
  }
  fs::create_directories(cases_dir);
  // Leftovers of an interrupted run: never trusted, always redone.
  for (const fs::directory_entry& e : fs::directory_iterator(cases_dir)) {
    if (e.path().filename().string().find(".tmp.") != std::string::npos) {
      fs::remove_all(e.path());
    }
  }
  const std::string header = CsvLine(StudyHeader(spec));
  RunSummary summary;
  summary.cases = static_cast<int>(cases.size());
  std::vector<const StudyCase*> todo;
  for (const StudyCase& c : cases) {
    if (options.resume && fs::exists(cases_dir / c.id / "case.csv")) {
      ++summary.skipped;
    } else {
      if (fs::exists(cases_dir / c.id)) fs::remove_all(cases_dir / c.id);
      todo.push_back(&c);
    }
  }
  std::mutex mutex;
  std::atomic<size_t> next{0};
  int done = 0, failed_now = 0;
  const auto start = std::chrono::steady_clock::now();
  auto show = [&]() {
    if (!options.progress) return;
    const int total = static_cast<int>(todo.size());
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
            .count();
    const int width = 30;
    const int filled = total == 0 ? width : width * done / total;
    std::string bar(filled, '#');
    bar += std::string(width - filled, '.');
    std::string eta =
        done == 0 ? "?" : FormatDuration(elapsed / done * (total - done));
    std::fprintf(stderr, "\r[%s] %d/%d cases, %d failed, %d resumed, ETA %s   ",
                 bar.c_str(), done, total, failed_now, summary.skipped,
                 eta.c_str());
    std::fflush(stderr);
  };
  show();
  auto worker = [&]() {
    for (size_t i = next++; i < todo.size(); i = next++) {
      const StudyCase& c = *todo[i];
      const fs::path tmp =
          cases_dir / (c.id + ".tmp." + std::to_string(::getpid()));
      CaseRow row = RunCase(spec, c, tmp, options.workbench_binary);
      WriteFileAtomically(tmp / "case.csv", header + CsvLine(row.cells));
      fs::rename(tmp, cases_dir / c.id);  // the case is finished
      std::lock_guard<std::mutex> lock(mutex);
      ++done;
      if (row.failed) ++failed_now;
      show();
    }
  };
  const int jobs = std::max(1, options.jobs);
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  if (options.progress) std::fprintf(stderr, "\n");

  // study.csv: every finished case of the shard, in grid order.
  std::string table = header;
  for (const StudyCase& c : cases) {
    const fs::path case_file = cases_dir / c.id / "case.csv";
    const std::string text = ReadFileOrEmpty(case_file);
    const std::optional<CsvTable> row =
        text.empty() ? std::nullopt
                     : std::optional(CsvTable::Parse(text, case_file.string()));
    if (!row || row->rows() != 1 || row->header_record() + "\n" != header) {
      throw std::runtime_error(case_file.string() +
                               ": not a row of this study");
    }
    table += row->record(0) + "\n";
    if (row->Text("converged").front() != "true") ++summary.failed;
  }
  WriteFileAtomically(options.out / "study.csv", table);
  return summary;
}

namespace {

// A study table is a refinement study's when a case was refined.
bool HasRefinedCases(const CsvTable& table) {
  if (!table.Has("refine")) return false;
  for (const std::string& r : table.Text("refine")) {
    if (r != "none") return true;
  }
  return false;
}

}  // namespace

fs::path FigureTableDirectory(const StudySpec& spec, const fs::path& out) {
  if (spec.figure_columns.empty()) return out;
  const CsvTable table = CsvTable::Read(out / "study.csv");
  // What the figures group and filter by (plots/study_figures.h): the grid
  // columns that name series and split figures per task, converged, and
  // the NLP size on the x axis of a refinement study's figures.
  std::vector<std::string> wanted = {"scheme", "degree", "knots"};
  for (const char* name : {"task", "strategy", "refine"}) {
    if (table.Has(name)) wanted.push_back(name);
  }
  for (const std::string& name : table.NamesWithPrefix("override.")) {
    wanted.push_back(name);
  }
  if (table.Has("converged")) wanted.push_back("converged");
  if (HasRefinedCases(table) && table.Has("variables")) {
    wanted.push_back("variables");
  }
  for (const std::string& name : spec.figure_columns) {
    if (std::find(wanted.begin(), wanted.end(), name) == wanted.end()) {
      wanted.push_back(name);
    }
  }
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> columns;
  for (const std::string& name : wanted) {
    const std::string& unit = table.Unit(name);
    header.push_back(unit.empty() ? name : name + " [" + unit + "]");
    columns.push_back(table.Text(name));
  }
  std::string text = CsvLine(header);
  for (int r = 0; r < table.rows(); ++r) {
    std::vector<std::string> row;
    for (const std::vector<std::string>& column : columns) {
      row.push_back(column[r]);
    }
    text += CsvLine(row);
  }
  const fs::path directory = out / "selected";
  fs::create_directories(directory);
  WriteFileAtomically(directory / "study.csv", text);
  return directory;
}

namespace {

// Every entry under `root` by relative path: true for a directory, false
// for anything else.
std::map<fs::path, bool> TreeListing(const fs::path& root) {
  std::map<fs::path, bool> listing;
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(root)) {
    listing[fs::relative(e.path(), root)] = e.is_directory();
  }
  return listing;
}

// True when both folders hold the same paths and byte-equal files.
bool SameTree(const fs::path& a, const fs::path& b) {
  const std::map<fs::path, bool> listing = TreeListing(a);
  if (listing != TreeListing(b)) return false;
  for (const auto& [relative, is_directory] : listing) {
    if (is_directory) continue;
    if (fs::file_size(a / relative) != fs::file_size(b / relative) ||
        ReadFileOrEmpty(a / relative) != ReadFileOrEmpty(b / relative)) {
      return false;
    }
  }
  return true;
}

bool SameFolder(const fs::path& a, const fs::path& b) {
  std::error_code error;
  return fs::equivalent(a, b, error) && !error;
}

// Copies `source` to `target` through <target>.tmp.<pid>, renamed when
// complete, so a killed copy never leaves a partial folder under its name.
void CopyFolderAtomically(const fs::path& source, const fs::path& target) {
  const fs::path tmp =
      target.parent_path() /
      (target.filename().string() + ".tmp." + std::to_string(::getpid()));
  try {
    fs::remove_all(tmp);
    fs::copy(source, tmp, fs::copy_options::recursive);
    fs::rename(tmp, target);
  } catch (const fs::filesystem_error& e) {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    throw std::runtime_error(source.string() + ": copying to " +
                             target.string() + " failed (" + e.what() + ")");
  }
}

}  // namespace

int MergeStudies(const std::vector<fs::path>& directories,
                 const fs::path& out) {
  struct MergedRow {
    long index = 0;
    std::string line;
    std::string id;
    const fs::path* directory = nullptr;
  };
  std::string header;
  std::vector<MergedRow> rows;
  std::set<std::string> ids;
  for (const fs::path& dir : directories) {
    const fs::path file = dir / "study.csv";
    if (!fs::exists(file)) {
      ThrowInputError(file.string(), 0, "study.csv",
                      "a study folder written by workbench study");
    }
    const CsvTable table = CsvTable::Read(file);
    if (header.empty()) header = table.header_record();
    if (table.header_record() != header) {
      ThrowInputError(
          file.string(), 1, "header",
          "the header of " + (directories.front() / "study.csv").string());
    }
    const std::vector<std::string> case_ids = table.Text("case");
    const std::vector<double>& index = table.FiniteNumbers("index");
    for (size_t r = 0; r < case_ids.size(); ++r) {
      if (!ids.insert(case_ids[r]).second) {
        ThrowInputError(
            file.string(), table.line(static_cast<int>(r)), "case",
            "each case in one folder only, '" + case_ids[r] + "' twice");
      }
      rows.push_back({static_cast<long>(index[r]),
                      table.record(static_cast<int>(r)), case_ids[r], &dir});
    }
  }
  // Every case folder is checked before anything is written: a source that
  // is missing, or a different folder of the same id already in OUT, stops
  // the merge with nothing changed.
  std::vector<const MergedRow*> to_copy;
  for (const MergedRow& row : rows) {
    const fs::path source = *row.directory / "cases" / row.id;
    if (!fs::is_directory(source)) {
      ThrowInputError(source.string(), 0, "",
                      "expected the case folder of row '" + row.id + "' of " +
                          (*row.directory / "study.csv").string());
    }
    if (SameFolder(*row.directory, out)) continue;  // already in OUT
    const fs::path target = out / "cases" / row.id;
    if (fs::exists(target)) {
      if (SameTree(source, target)) continue;  // from an earlier merge
      ThrowInputError(target.string(), 0, "",
                      "expected no case folder there, or one identical to " +
                          source.string());
    }
    to_copy.push_back(&row);
  }
  fs::create_directories(out / "cases");
  // Leftovers of a killed merge of these cases: never trusted, copied anew.
  std::set<std::string> copied_ids;
  for (const MergedRow* row : to_copy) copied_ids.insert(row->id);
  for (const fs::directory_entry& e : fs::directory_iterator(out / "cases")) {
    const std::string name = e.path().filename().string();
    const size_t tmp = name.find(".tmp.");
    if (tmp != std::string::npos && copied_ids.count(name.substr(0, tmp))) {
      fs::remove_all(e.path());
    }
  }
  for (const MergedRow* row : to_copy) {
    CopyFolderAtomically(*row->directory / "cases" / row->id,
                         out / "cases" / row->id);
  }
  std::sort(rows.begin(), rows.end(),
            [](const MergedRow& a, const MergedRow& b) {
              return std::tie(a.index, a.line) < std::tie(b.index, b.line);
            });
  std::string text = header + "\n";
  for (const MergedRow& row : rows) text += row.line + "\n";
  WriteFileAtomically(out / "study.csv", text);
  return static_cast<int>(rows.size());
}

}  // namespace workbench::studies
