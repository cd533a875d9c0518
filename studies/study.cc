#include "studies/study.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <toml++/toml.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include "plots/csv_table.h"
#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/file_output.h"
#include "workbench/common/input_error.h"
#include "workbench/common/toml_reader.h"
#include "workbench/task/nlp_size_estimate.h"
#include "workbench/task/task.h"

namespace workbench::studies {
namespace {

namespace fs = std::filesystem;
using toml_reader::Join;
using toml_reader::LineOf;
using toml_reader::Reader;

// Largest knot count or range bound a study grid may list, and most cases a
// study may expand to.
constexpr int kMaxGridValue = 100000;
constexpr double kMaxCases = 10000;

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

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// TOML text of `node` on one line: tables inline, every key quoted, floats
// with 17 significant digits (they read back exactly). toml++'s own
// formatter is not used for arrays and tables: in toml++ 3.3 it measures a
// float in (-1, 1) by casting a negative log10 to size_t (undefined
// behaviour, caught by UBSan).
void WriteToml(std::ostream& out, const toml::node& node) {
  auto write_string = [&](std::string_view text) {
    out << '"';
    for (const char c : text) {
      const auto byte = static_cast<unsigned char>(c);
      if (c == '"' || c == '\\') {
        out << '\\' << c;
      } else if (byte < 0x20 || byte == 0x7f) {
        char escaped[8];
        std::snprintf(escaped, sizeof(escaped), "\\u%04x", byte);
        out << escaped;
      } else {
        out << c;
      }
    }
    out << '"';
  };
  if (const toml::table* table = node.as_table()) {
    out << "{";
    bool first = true;
    for (const auto& [key, value] : *table) {
      out << (first ? " " : ", ");
      write_string(key.str());
      out << " = ";
      WriteToml(out, value);
      first = false;
    }
    out << (first ? "}" : " }");
  } else if (const toml::array* array = node.as_array()) {
    out << "[";
    for (size_t i = 0; i < array->size(); ++i) {
      out << (i == 0 ? " " : ", ");
      WriteToml(out, *array->get(i));
    }
    out << (array->empty() ? "]" : " ]");
  } else if (const auto* s = node.as_string()) {
    write_string(s->get());
  } else if (const auto* f = node.as_floating_point()) {
    const double v = f->get();
    if (std::isnan(v)) {
      out << "nan";
    } else if (std::isinf(v)) {
      out << (v > 0 ? "inf" : "-inf");
    } else {
      char text[32];
      std::snprintf(text, sizeof(text), "%.17g", v);
      const std::string number = text;
      out << number
          << (number.find_first_of(".e") == std::string::npos ? ".0" : "");
    }
  } else {
    // Integers, booleans, dates and times (no arrays inside).
    node.visit([&](const auto& v) { out << v; });
  }
}

// The TOML text of a value and how a table cell shows it.
OverrideValue MakeOverride(const std::string& key, const toml::node& value) {
  OverrideValue o;
  o.key = key;
  std::ostringstream toml_text;
  if (const auto* s = value.as_string()) {
    toml_text << toml::value<std::string>(s->get());
    o.display = s->get();
  } else if (value.is_array() || value.is_table()) {
    WriteToml(toml_text, value);
  } else {
    value.visit([&](const auto& v) { toml_text << v; });
  }
  o.toml = toml_text.str();
  if (o.display.empty()) o.display = o.toml;
  return o;
}

// Sets a dotted key ("ipopt.max_iter") of `root` to the parsed TOML value.
void SetDottedKey(toml::table& root, const std::string& key,
                  const std::string& toml_value) {
  toml::table* table = &root;
  std::string rest = key;
  for (size_t dot = rest.find('.'); dot != std::string::npos;
       dot = rest.find('.')) {
    const std::string part = rest.substr(0, dot);
    rest = rest.substr(dot + 1);
    toml::node* child = table->get(part);
    if (child == nullptr || !child->is_table()) {
      table->insert_or_assign(part, toml::table{});
      child = table->get(part);
    }
    table = child->as_table();
  }
  const toml::table parsed = toml::parse("v = " + toml_value);
  table->insert_or_assign(rest, *parsed.get("v"));
}

// The task file text with the case's overrides applied.
std::string TaskText(const StudyCase& c) {
  const std::string original = ReadText(c.task_file);
  if (c.overrides.empty()) return original;
  toml::table root = toml::parse(original);
  for (const OverrideValue& o : c.overrides) SetDottedKey(root, o.key, o.toml);
  // One "key" = value line per top-level key (tables inline).
  std::ostringstream text;
  for (const auto& [key, value] : root) {
    WriteToml(text, toml::value<std::string>(std::string(key.str())));
    text << " = ";
    WriteToml(text, value);
    text << "\n";
  }
  return text.str();
}

std::vector<std::string> StringList(const Reader& reader,
                                    const toml::table& root,
                                    const std::string& key,
                                    const std::vector<std::string>& fallback) {
  const toml::node* node = root.get(key);
  if (node == nullptr) return fallback;
  const toml::array* array = node->as_array();
  if (array == nullptr || array->empty()) {
    reader.Fail(LineOf(*node), key, "a non-empty array of strings");
  }
  std::vector<std::string> values;
  for (const toml::node& item : *array) {
    if (!item.is_string() || item.as_string()->get().empty()) {
      reader.Fail(LineOf(item), key, "a non-empty array of strings");
    }
    values.push_back(item.as_string()->get());
  }
  return values;
}

std::vector<int> IntList(const Reader& reader, const toml::node& node,
                         const std::string& key, int minimum) {
  std::vector<int> values;
  auto take = [&](const toml::node& item) {
    const auto* i = item.as_integer();
    if (i == nullptr || i->get() < minimum || i->get() > kMaxGridValue) {
      reader.Fail(LineOf(item), key, "integers >= " + std::to_string(minimum));
    }
    values.push_back(static_cast<int>(i->get()));
  };
  if (const toml::array* array = node.as_array()) {
    if (array->empty()) reader.Fail(LineOf(node), key, "a non-empty array");
    for (const toml::node& item : *array) take(item);
    return values;
  }
  if (const toml::table* range = node.as_table()) {
    reader.CheckKeys(*range, key, LineOf(node), {"from", "to", "step"});
    std::vector<int> bounds;
    for (const char* part : {"from", "to", "step"}) {
      const toml::node* p = range->get(part);
      if (p == nullptr) {
        reader.Fail(LineOf(node), key + "." + part, "an integer");
      }
      const auto* i = p->as_integer();
      if (i == nullptr || i->get() < 1 || i->get() > kMaxGridValue) {
        reader.Fail(LineOf(*p), key + "." + part,
                    "an integer in 1.." + std::to_string(kMaxGridValue));
      }
      bounds.push_back(static_cast<int>(i->get()));
    }
    if (bounds[0] < minimum || bounds[1] < bounds[0] ||
        bounds[1] > kMaxGridValue) {
      reader.Fail(
          LineOf(node), key,
          "from >= " + std::to_string(minimum) +
              ", to >= from and to <= " + std::to_string(kMaxGridValue));
    }
    for (int k = bounds[0]; k <= bounds[1]; k += bounds[2]) {
      values.push_back(k);
    }
    return values;
  }
  reader.Fail(LineOf(node), key,
              "an array of integers or a table {from, to, step}");
}

std::string RefineName(const std::string& r) { return r.empty() ? "none" : r; }

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

}  // namespace

std::string CaseId(const StudyCase& c) {
  std::string canonical = "task=" + c.task + ";scheme=" + c.scheme +
                          ";degree=" + std::to_string(c.degree) +
                          ";knots=" + std::to_string(c.knots) +
                          ";strategy=" + c.strategy + ";refine=" + c.refine;
  for (const OverrideValue& o : c.overrides) {
    canonical += ";" + o.key + "=" + o.toml;
  }
  uint32_t hash = 2166136261u;  // FNV-1a, 32 bit
  for (unsigned char ch : canonical) {
    hash = (hash ^ ch) * 16777619u;
  }
  char hex[16];
  std::snprintf(hex, sizeof(hex), "%08x", hash);
  std::string stem = fs::path(c.task).stem().string();
  std::string id = stem + "_" + c.scheme +
                   (c.degree > 0 ? "_d" + std::to_string(c.degree) : "") +
                   "_n" + std::to_string(c.knots) + "_" +
                   (c.strategy.empty() ? "task" : c.strategy) + "_" + c.refine +
                   "_" + hex;
  for (char& ch : id) {
    if (!std::isalnum(static_cast<unsigned char>(ch)) && ch != '_' &&
        ch != '-') {
      ch = '-';
    }
  }
  return id;
}

StudySpec LoadStudy(const std::string& path) {
  return ParseStudy(toml_reader::ReadDocumentFile(path, "study file"), path);
}

StudySpec ParseStudy(const std::string& text, const std::string& path) {
  const Reader reader(text, path);
  const toml::table root = reader.ParseDocument();
  reader.CheckKeys(
      root, "", 1,
      {"name", "description", "tasks", "schemes", "degrees", "knots",
       "strategies", "refine", "figures", "overrides", "reference"});
  StudySpec spec;
  spec.source = path;
  spec.name = reader.RequireString(root, "name", "", 1, "a study name");
  const std::vector<std::string> tasks = StringList(reader, root, "tasks", {});
  if (tasks.empty()) reader.Fail(1, "tasks", "an array of task names or files");
  const std::vector<std::string> schemes =
      StringList(reader, root, "schemes", {"task"});
  for (const std::string& s : schemes) {
    if (s != "task" && FindScheme(s) == nullptr) {
      reader.Fail(LineOf(*root.get("schemes")), "schemes",
                  "scheme names (" + Join(SchemeNames()) +
                      ") or \"task\", got '" + s + "'");
    }
  }
  std::vector<int> degrees;
  if (const toml::node* d = root.get("degrees")) {
    degrees = IntList(reader, *d, "degrees", 1);
  }
  const toml::node* knots_node = root.get("knots");
  if (knots_node == nullptr) {
    reader.Fail(1, "knots", "an array of knot counts or {from, to, step}");
  }
  const std::vector<int> knots = IntList(reader, *knots_node, "knots", 2);
  const std::vector<std::string> strategies =
      StringList(reader, root, "strategies", {"task"});
  for (const std::string& s : strategies) {
    if (s != "task" && s != "strict" && s != "relaxed" && s != "penalty") {
      reader.Fail(LineOf(*root.get("strategies")), "strategies",
                  "strict, relaxed, penalty or task, got '" + s + "'");
    }
  }
  const std::vector<std::string> refines =
      StringList(reader, root, "refine", {"none"});
  std::vector<std::string> refine_names = RefineStrategyNames();
  for (const std::string& r : refines) {
    if (r != "none" && std::find(refine_names.begin(), refine_names.end(), r) ==
                           refine_names.end()) {
      reader.Fail(LineOf(*root.get("refine")), "refine",
                  "none or " + Join(refine_names) + ", got '" + r + "'");
    }
  }
  const toml::node* figures_node = root.get("figures");
  if (figures_node != nullptr && !figures_node->is_array()) {
    spec.figures = reader.Bool(*figures_node, "figures");
  }
  // Override axes: each key a dotted task key, each value an array.
  std::vector<std::vector<OverrideValue>> axes;
  std::vector<int> axis_lines;
  if (const toml::node* o = root.get("overrides")) {
    const toml::table* table = o->as_table();
    if (table == nullptr) reader.Fail(LineOf(*o), "overrides", "a table");
    for (const auto& [key, value] : *table) {
      const std::string name = "overrides." + std::string(key.str());
      const toml::array* array = value.as_array();
      if (array == nullptr || array->empty()) {
        reader.Fail(LineOf(value), name, "a non-empty array of values");
      }
      spec.override_keys.push_back(std::string(key.str()));
      axes.emplace_back();
      axis_lines.push_back(LineOf(value));
      for (const toml::node& item : *array) {
        axes.back().push_back(MakeOverride(std::string(key.str()), item));
      }
    }
  }
  if (const toml::node* r = root.get("reference")) {
    const toml::table* table = r->as_table();
    if (table == nullptr) reader.Fail(LineOf(*r), "reference", "a table");
    const toml::node* k = table->get("knots");
    if (k == nullptr) reader.Fail(LineOf(*r), "reference.knots", "an array");
    const std::vector<int> ref_knots =
        IntList(reader, *k, "reference.knots", 2);
    for (const auto& [key, value] : *table) {
      if (key.str() == "knots") continue;
      const std::string name = "reference." + std::string(key.str());
      const toml::array* array = value.as_array();
      if (array == nullptr || array->size() != ref_knots.size()) {
        reader.Fail(LineOf(value), name,
                    "an array of " + std::to_string(ref_knots.size()) +
                        " numbers, one per reference.knots");
      }
      ReferenceColumn column;
      column.header = std::string(key.str());
      if (column.header.find('[') == std::string::npos) {
        reader.Fail(LineOf(value), name,
                    "a name with its unit, \"NAME [UNIT]\"");
      }
      for (size_t i = 0; i < array->size(); ++i) {
        column.by_knots[ref_knots[i]] = reader.Real(
            *array->get(i), name, toml_reader::Quantity{"", false, false});
      }
      spec.references.push_back(column);
    }
  }

  if (figures_node != nullptr && figures_node->is_array()) {
    spec.figure_columns = StringList(reader, root, "figures", {});
    spec.figures = true;
    std::set<std::string> names;
    for (const std::string& h : StudyHeader(spec)) {
      names.insert(h.substr(0, h.find(" [")));
    }
    for (const std::string& c : spec.figure_columns) {
      if (!names.count(c) || c == "scheme" || c == "degree" || c == "knots") {
        reader.Fail(LineOf(*figures_node), "figures",
                    "true, false or measure columns of study.csv (e.g. "
                    "max_eta.rad, solve_time), got '" +
                        c + "'");
      }
    }
  }

  // The grid's size before expanding it (degrees counted for every scheme,
  // an upper bound).
  double grid_size = static_cast<double>(tasks.size()) * schemes.size() *
                     std::max<size_t>(degrees.size(), 1) * knots.size() *
                     strategies.size() * refines.size();
  for (const std::vector<OverrideValue>& axis : axes) grid_size *= axis.size();
  if (grid_size > kMaxCases) {
    reader.Fail(1, "knots",
                "a grid of at most " + toml_reader::FormatValue(kMaxCases) +
                    " cases, got " + toml_reader::FormatValue(grid_size));
  }
  // Expand the grid in a fixed order: tasks, schemes, degrees, knots,
  // strategies, refine, then the override axes sorted by key.
  const int tasks_line = LineOf(*root.get("tasks"));
  const fs::path base = fs::path(path).parent_path();
  for (const std::string& task_name : tasks) {
    std::string file = task_name;
    if (task_name.find('/') != std::string::npos ||
        task_name.ends_with(".toml")) {
      if (fs::path(task_name).is_relative() && fs::exists(base / task_name)) {
        file = (base / task_name).string();
      }
    }
    TaskSpec task;
    try {
      task = LoadTask(file);
    } catch (const InputError& e) {
      reader.Fail(tasks_line, "tasks",
                  "a shipped task name or task file, got '" + task_name +
                      "' (" + e.what() + ")");
    }
    for (const std::string& scheme_name : schemes) {
      const std::string scheme =
          scheme_name == "task" ? task.transcription.scheme : scheme_name;
      const auto found = FindScheme(scheme);
      std::vector<int> case_degrees = {0};
      if (found->max_degree() > 1) {
        case_degrees =
            degrees.empty()
                ? std::vector<int>{std::max(task.transcription.degree, 1)}
                : degrees;
        for (int d : case_degrees) {
          if (d < found->min_degree() || d > found->max_degree()) {
            reader.Fail(root.get("degrees") ? LineOf(*root.get("degrees")) : 1,
                        "degrees",
                        "degrees of " + scheme + " in " +
                            std::to_string(found->min_degree()) + ".." +
                            std::to_string(found->max_degree()));
          }
        }
      }
      for (int degree : case_degrees) {
        for (int k : knots) {
          CheckNlpFitsInMemory(*task.model, scheme, degree, k,
                               EnabledContactCount(task), path,
                               LineOf(*knots_node), "knots");
          for (const std::string& strategy : strategies) {
            for (const std::string& refine : refines) {
              // The override axes' cartesian product.
              std::vector<size_t> pick(axes.size(), 0);
              while (true) {
                StudyCase c;
                c.task = task_name;
                c.task_file = task.source;
                c.scheme = scheme;
                c.degree = degree;
                c.knots = k;
                c.strategy = strategy == "task" ? "" : strategy;
                c.refine = refine;
                for (size_t a = 0; a < axes.size(); ++a) {
                  c.overrides.push_back(axes[a][pick[a]]);
                }
                c.index = static_cast<int>(spec.cases.size());
                c.id = CaseId(c);
                spec.cases.push_back(c);
                size_t a = 0;
                while (a < axes.size() && ++pick[a] == axes[a].size()) {
                  pick[a++] = 0;
                }
                if (a == axes.size()) break;
              }
            }
          }
        }
      }
    }
  }
  // Every override value must be one the task file accepts: check each
  // task once per value, so a bad key fails before any solve.
  std::set<std::string> checked;
  for (const StudyCase& c : spec.cases) {
    for (size_t a = 0; a < c.overrides.size(); ++a) {
      const std::string token =
          c.task_file + "|" + c.overrides[a].key + "=" + c.overrides[a].toml;
      if (!checked.insert(token).second) continue;
      StudyCase one = c;
      one.overrides = {c.overrides[a]};
      try {
        ParseTask(TaskText(one), c.task_file);
      } catch (const std::exception& e) {
        reader.Fail(axis_lines[a], "overrides." + c.overrides[a].key,
                    "a value task " + c.task + " accepts (" + e.what() + ")");
      }
    }
  }
  std::set<std::string> ids;
  for (const StudyCase& c : spec.cases) {
    if (!ids.insert(c.id).second) {
      reader.Fail(1, "tasks", "distinct grid values, case " + c.id + " twice");
    }
  }
  return spec;
}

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
        nlohmann::json::parse(ReadText(dir / "summary.json"));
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
      const plots::CsvTable table = plots::CsvTable::Read(dir / "errors.csv");
      for (const plots::ColumnName& col : table.columns()) {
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
  if (fs::exists(dir / "summary.json")) {
    RunWorker(binary, {"analyze", dir.string(), "--no-rollout"},
              dir / "analyze.log");
  }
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
  const std::vector<std::string> columns = StudyHeader(spec);
  const size_t converged_column =
      std::find(columns.begin(), columns.end(), "converged") - columns.begin();
  for (const StudyCase& c : cases) {
    const std::vector<std::string> lines =
        SplitLines(ReadText(cases_dir / c.id / "case.csv"));
    if (lines.size() != 2 || lines[0] + "\n" != header) {
      throw std::runtime_error((cases_dir / c.id / "case.csv").string() +
                               ": not a row of this study");
    }
    table += lines[1] + "\n";
    const std::vector<std::string> cells = plots::SplitCsvRecord(
        lines[1], (cases_dir / c.id / "case.csv").string(), 2);
    if (cells.at(converged_column) != "true") ++summary.failed;
  }
  WriteFileAtomically(options.out / "study.csv", table);
  return summary;
}

namespace {

// A study table is a refinement study's when a case was refined.
bool HasRefinedCases(const plots::CsvTable& table) {
  if (!table.Has("refine")) return false;
  for (const std::string& r : table.Text("refine")) {
    if (r != "none") return true;
  }
  return false;
}

}  // namespace

fs::path FigureTableDirectory(const StudySpec& spec, const fs::path& out) {
  if (spec.figure_columns.empty()) return out;
  const plots::CsvTable table = plots::CsvTable::Read(out / "study.csv");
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
        ReadText(a / relative) != ReadText(b / relative)) {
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
    const plots::CsvTable table = plots::CsvTable::Read(file);
    const std::vector<std::string> lines = SplitLines(ReadText(file));
    if (header.empty()) header = lines[0];
    if (lines[0] != header) {
      ThrowInputError(
          file.string(), 1, "header",
          "the header of " + (directories.front() / "study.csv").string());
    }
    const std::vector<std::string> case_ids = table.Text("case");
    const std::vector<double>& index = table.FiniteNumbers("index");
    for (size_t r = 0; r < case_ids.size(); ++r) {
      if (!ids.insert(case_ids[r]).second) {
        ThrowInputError(
            file.string(), static_cast<int>(r) + 2, "case",
            "each case in one folder only, '" + case_ids[r] + "' twice");
      }
      rows.push_back(
          {static_cast<long>(index[r]), lines[r + 1], case_ids[r], &dir});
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
