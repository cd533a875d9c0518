#ifndef STUDIES_STUDY_H_
#define STUDIES_STUDY_H_

// Scripted studies: a grid of solves (tasks x schemes x degrees x knot
// counts x contact strategies x refinement strategies x task-key
// overrides), each case solved and analyzed by worker processes of the
// workbench binary, one result folder per case, one table row per case.
// The study file format is documented in studies/tiny.toml.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace workbench::studies {

// One value of a task key the grid overrides, e.g. {"guess.method",
// "\"hold\""} (the value as TOML text) shown as `display` ("hold").
struct OverrideValue {
  std::string key;
  std::string toml;
  std::string display;
};

// One cell of the grid, in grid order (index 0, 1, ...).
struct StudyCase {
  int index = 0;
  std::string id;         // deterministic from the grid values (CaseId)
  std::string task;       // as the study file names it
  std::string task_file;  // resolved path of the task file
  std::string scheme;
  int degree = 0;  // 0 for schemes without a degree
  int knots = 0;
  std::string strategy;  // contact strategy; "" = the task's own
  std::string refine;    // "none" | uniform | h | hp
  std::vector<OverrideValue> overrides;
};

// A reference column from the literature, matched to cases by knot count.
struct ReferenceColumn {
  std::string header;  // "NAME [UNIT]"
  std::map<int, double> by_knots;
};

struct StudySpec {
  std::string name;
  std::string source;  // the study file
  std::vector<StudyCase> cases;
  std::vector<std::string> override_keys;  // sorted by key
  std::vector<ReferenceColumn> references;
  bool figures = false;  // draw `workbench plot` figures at the end
  // The study.csv columns (names without units) to draw; empty = all.
  std::vector<std::string> figure_columns;
};

// Reads and expands a study file. Throws InputError "FILE:LINE: key 'K':
// expected ..." for a malformed file, an unknown key, task, scheme,
// strategy or a task override the task file rejects.
StudySpec LoadStudy(const std::string& path);

// As LoadStudy for the text of a study file at `path` (which names it in
// messages; relative task files are found beside it).
StudySpec ParseStudy(const std::string& text, const std::string& path);

// The text of the case's task file with its overrides applied (the file as
// it is when there are none).
std::string TaskText(const StudyCase& c);

// "<task>_<scheme>[_d<degree>]_n<knots>_<strategy>_<refine>_<hash>", the
// hash (FNV-1a, 32 bit, hex) over every grid value including overrides.
std::string CaseId(const StudyCase& c);

// `--shard i/n`: 1 <= i <= n. Throws InputError naming `source` otherwise.
struct Shard {
  int index = 1;
  int count = 1;
};
Shard ParseShard(const std::string& source, const std::string& text);
// The cases with index % n == i - 1.
std::vector<StudyCase> ShardCases(const std::vector<StudyCase>& cases,
                                  const Shard& shard);

// The header of study.csv for a spec (the same for every shard).
std::vector<std::string> StudyHeader(const StudySpec& spec);

// The folder `workbench plot` should draw: OUT itself when every column is
// wanted, else OUT/selected with a study.csv (written atomically) of the
// columns scheme, degree, knots, the columns the figures group and filter
// by (task, strategy, refine, override.*, converged; variables when a case
// was refined, the x axis of the error-versus-variables figures) and
// spec.figure_columns.
std::filesystem::path FigureTableDirectory(const StudySpec& spec,
                                           const std::filesystem::path& out);

struct RunOptions {
  std::filesystem::path out;
  std::filesystem::path workbench_binary;  // the worker executable
  int jobs = 1;
  bool resume = false;
  Shard shard;
  bool progress = true;  // progress bar on stderr
};

struct RunSummary {
  int cases = 0;    // in this shard
  int skipped = 0;  // finished before (--resume)
  int failed = 0;   // not converged, or a worker that failed
};

// Runs every case of the shard not finished yet: each case in
// OUT/cases/<id>.tmp.<pid>, renamed to OUT/cases/<id> once its row
// (case.csv) is written; then writes OUT/study.csv (the shard's finished
// cases in grid order) atomically. Throws InputError when OUT holds
// results and `resume` is false.
RunSummary RunStudy(const StudySpec& spec, const RunOptions& options);

// Joins the study.csv of several folders (same header, no case twice)
// into OUT/study.csv, rows in grid order, and copies each row's case folder
// DIR/cases/<id> to OUT/cases/<id> (through <id>.tmp.<pid>, renamed when
// complete). A folder OUT already holds is kept when OUT is that row's
// input or the folder is identical (an earlier merge); otherwise, or when
// a row's case folder is missing, throws InputError naming the folder,
// before anything is written. Returns the row count.
int MergeStudies(const std::vector<std::filesystem::path>& directories,
                 const std::filesystem::path& out);

}  // namespace workbench::studies

#endif  // STUDIES_STUDY_H_
