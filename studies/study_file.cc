// Study files: reading, checking and expanding the grid (the format is
// annotated in studies/tiny.toml).

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <sstream>

#include "workbench/collocation/collocation_scheme.h"
#include "workbench/common/file_output.h"
#include "workbench/common/input_error.h"
#include "workbench/common/toml_reader.h"
#include "workbench/contact/contact_strategy.h"
#include "workbench/studies/study.h"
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
    toml_text << *s;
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
    if (bounds[0] < minimum || bounds[1] < bounds[0]) {
      reader.Fail(LineOf(node), key,
                  "from >= " + std::to_string(minimum) + " and to >= from");
    }
    for (int k = bounds[0]; k <= bounds[1]; k += bounds[2]) {
      values.push_back(k);
    }
    return values;
  }
  reader.Fail(LineOf(node), key,
              "an array of integers or a table {from, to, step}");
}

// The grid's axes as the study file lists them.
struct GridAxes {
  std::vector<std::string> tasks, schemes, strategies, refines;
  std::vector<int> degrees, knots;
  // One axis per override key, its values in file order, and its line.
  std::vector<std::vector<OverrideValue>> overrides;
  std::vector<int> override_lines;
};

void CheckNames(const Reader& reader, const toml::table& root,
                const std::string& key, const std::vector<std::string>& values,
                const std::vector<std::string>& allowed,
                const std::string& expected) {
  for (const std::string& v : values) {
    if (std::find(allowed.begin(), allowed.end(), v) == allowed.end()) {
      reader.Fail(LineOf(*root.get(key)), key, expected + ", got '" + v + "'");
    }
  }
}

// tasks, schemes, degrees, knots, strategies, refine and the figures flag.
GridAxes ReadGridAxes(const Reader& reader, const toml::table& root,
                      StudySpec* spec) {
  GridAxes axes;
  axes.tasks = StringList(reader, root, "tasks", {});
  if (axes.tasks.empty()) {
    reader.Fail(1, "tasks", "an array of task names or files");
  }
  axes.schemes = StringList(reader, root, "schemes", {"task"});
  for (const std::string& s : axes.schemes) {
    if (s != "task" && FindScheme(s) == nullptr) {
      reader.Fail(LineOf(*root.get("schemes")), "schemes",
                  "scheme names (" + Join(SchemeNames()) +
                      ") or \"task\", got '" + s + "'");
    }
  }
  if (const toml::node* d = root.get("degrees")) {
    axes.degrees = IntList(reader, *d, "degrees", 1);
  }
  const toml::node* knots_node = root.get("knots");
  if (knots_node == nullptr) {
    reader.Fail(1, "knots", "an array of knot counts or {from, to, step}");
  }
  axes.knots = IntList(reader, *knots_node, "knots", 2);
  axes.strategies = StringList(reader, root, "strategies", {"task"});
  for (const std::string& s : axes.strategies) {
    if (s != "task" && FindContactStrategy(s) == nullptr) {
      reader.Fail(LineOf(*root.get("strategies")), "strategies",
                  ContactStrategyList() + " or task, got '" + s + "'");
    }
  }
  axes.refines = StringList(reader, root, "refine", {"none"});
  std::vector<std::string> refines = RefinementStrategyNames();
  const std::string expected_refine = "none or " + Join(refines);
  refines.push_back("none");
  CheckNames(reader, root, "refine", axes.refines, refines, expected_refine);
  const toml::node* figures_node = root.get("figures");
  if (figures_node != nullptr && !figures_node->is_array()) {
    spec->figures = reader.Bool(*figures_node, "figures");
  }
  return axes;
}

// [overrides]: each key a dotted task key, each value an array.
void ReadOverrideAxes(const Reader& reader, const toml::table& root,
                      StudySpec* spec, GridAxes* axes) {
  const toml::node* o = root.get("overrides");
  if (o == nullptr) return;
  const toml::table* table = o->as_table();
  if (table == nullptr) reader.Fail(LineOf(*o), "overrides", "a table");
  for (const auto& [key, value] : *table) {
    const std::string name = "overrides." + std::string(key.str());
    const toml::array* array = value.as_array();
    if (array == nullptr || array->empty()) {
      reader.Fail(LineOf(value), name, "a non-empty array of values");
    }
    spec->override_keys.push_back(std::string(key.str()));
    axes->overrides.emplace_back();
    axes->override_lines.push_back(LineOf(value));
    for (const toml::node& item : *array) {
      axes->overrides.back().push_back(
          MakeOverride(std::string(key.str()), item));
    }
  }
}

// [reference]: knots and one column "NAME [UNIT]" per other key.
void ReadReferences(const Reader& reader, const toml::table& root,
                    StudySpec* spec) {
  const toml::node* r = root.get("reference");
  if (r == nullptr) return;
  const toml::table* table = r->as_table();
  if (table == nullptr) reader.Fail(LineOf(*r), "reference", "a table");
  const toml::node* k = table->get("knots");
  if (k == nullptr) reader.Fail(LineOf(*r), "reference.knots", "an array");
  const std::vector<int> ref_knots = IntList(reader, *k, "reference.knots", 2);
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
      reader.Fail(LineOf(value), name, "a name with its unit, \"NAME [UNIT]\"");
    }
    for (size_t i = 0; i < array->size(); ++i) {
      column.by_knots[ref_knots[i]] = reader.Real(
          *array->get(i), name, toml_reader::Quantity{"", false, false});
    }
    spec->references.push_back(column);
  }
}

// figures = [...]: measure columns of study.csv to draw.
void ReadFigureColumns(const Reader& reader, const toml::table& root,
                       StudySpec* spec) {
  const toml::node* figures_node = root.get("figures");
  if (figures_node == nullptr || !figures_node->is_array()) return;
  spec->figure_columns = StringList(reader, root, "figures", {});
  spec->figures = true;
  std::set<std::string> names;
  for (const std::string& h : StudyHeader(*spec)) {
    names.insert(h.substr(0, h.find(" [")));
  }
  for (const std::string& c : spec->figure_columns) {
    if (!names.count(c) || c == "scheme" || c == "degree" || c == "knots") {
      reader.Fail(LineOf(*figures_node), "figures",
                  "true, false or measure columns of study.csv (e.g. "
                  "max_eta.rad, solve_time), got '" +
                      c + "'");
    }
  }
}

// The task a study names: a shipped name, or a file (relative paths from
// the study file's folder when the file is there).
TaskSpec LoadGridTask(const Reader& reader, int tasks_line,
                      const fs::path& base, const std::string& task_name) {
  std::string file = task_name;
  if (task_name.find('/') != std::string::npos ||
      task_name.ends_with(".toml")) {
    if (fs::path(task_name).is_relative() && fs::exists(base / task_name)) {
      file = (base / task_name).string();
    }
  }
  try {
    return LoadTask(file);
  } catch (const InputError& e) {
    reader.Fail(tasks_line, "tasks",
                "a shipped task name or task file, got '" + task_name + "' (" +
                    e.what() + ")");
  }
}

// The degrees a scheme is solved with: {0} for schemes without one, else
// the study's degrees (checked against the scheme) or the task's.
std::vector<int> CaseDegrees(const Reader& reader, const toml::table& root,
                             const GridAxes& axes, const std::string& scheme,
                             const TaskSpec& task) {
  const auto found = FindScheme(scheme);
  if (found->max_degree() <= 1) return {0};
  const std::vector<int> degrees =
      axes.degrees.empty()
          ? std::vector<int>{std::max(task.transcription.degree, 1)}
          : axes.degrees;
  for (int d : degrees) {
    if (d < found->min_degree() || d > found->max_degree()) {
      reader.Fail(root.get("degrees") ? LineOf(*root.get("degrees")) : 1,
                  "degrees",
                  "degrees of " + scheme + " in " +
                      std::to_string(found->min_degree()) + ".." +
                      std::to_string(found->max_degree()));
    }
  }
  return degrees;
}

// Appends `base` once per combination of the override axes (the first axis
// varying fastest).
void AppendOverrideProduct(const StudyCase& base, const GridAxes& axes,
                           StudySpec* spec) {
  std::vector<size_t> pick(axes.overrides.size(), 0);
  while (true) {
    StudyCase c = base;
    for (size_t a = 0; a < axes.overrides.size(); ++a) {
      c.overrides.push_back(axes.overrides[a][pick[a]]);
    }
    c.index = static_cast<int>(spec->cases.size());
    c.id = CaseId(c);
    spec->cases.push_back(c);
    size_t a = 0;
    while (a < axes.overrides.size() && ++pick[a] == axes.overrides[a].size()) {
      pick[a++] = 0;
    }
    if (a == axes.overrides.size()) break;
  }
}

// The grid's size must stay below kMaxCases; checked before expanding it
// (degrees counted for every scheme, an upper bound).
void CheckGridSize(const Reader& reader, const GridAxes& axes) {
  double cases = static_cast<double>(axes.tasks.size()) * axes.schemes.size() *
                 std::max<size_t>(axes.degrees.size(), 1) * axes.knots.size() *
                 axes.strategies.size() * axes.refines.size();
  for (const std::vector<OverrideValue>& axis : axes.overrides) {
    cases *= static_cast<double>(axis.size());
  }
  if (cases > kMaxCases) {
    reader.Fail(1, "knots",
                "a grid of at most " + toml_reader::FormatValue(kMaxCases) +
                    " cases, got " + toml_reader::FormatValue(cases));
  }
}

// The grid in a fixed order: tasks, schemes, degrees, knots, strategies,
// refine, then the override axes sorted by key.
void ExpandGrid(const Reader& reader, const toml::table& root,
                const GridAxes& axes, const std::string& path,
                StudySpec* spec) {
  const int tasks_line = LineOf(*root.get("tasks"));
  const int knots_line = LineOf(*root.get("knots"));
  const fs::path base = fs::path(path).parent_path();
  for (const std::string& task_name : axes.tasks) {
    const TaskSpec task = LoadGridTask(reader, tasks_line, base, task_name);
    for (const std::string& scheme_name : axes.schemes) {
      const std::string scheme =
          scheme_name == "task" ? task.transcription.scheme : scheme_name;
      for (int degree : CaseDegrees(reader, root, axes, scheme, task)) {
        for (int k : axes.knots) {
          CheckNlpFitsInMemory(*task.model, scheme, degree, k,
                               EnabledContactCount(task), path, knots_line,
                               "knots");
          for (const std::string& strategy : axes.strategies) {
            for (const std::string& refine : axes.refines) {
              StudyCase c;
              c.task = task_name;
              c.task_file = task.source;
              c.scheme = scheme;
              c.degree = degree;
              c.knots = k;
              c.strategy = strategy == "task" ? "" : strategy;
              c.refine = refine;
              AppendOverrideProduct(c, axes, spec);
            }
          }
        }
      }
    }
  }
}

// Every override value must be one the task file accepts: each task is
// checked once per value, so a bad key fails before any solve.
void CheckOverrideValues(const Reader& reader, const GridAxes& axes,
                         const StudySpec& spec) {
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
        reader.Fail(axes.override_lines[a], "overrides." + c.overrides[a].key,
                    "a value task " + c.task + " accepts (" + e.what() + ")");
      }
    }
  }
}

}  // namespace

// The task file text with the case's overrides applied.
std::string TaskText(const StudyCase& c) {
  const std::string original = ReadFileOrEmpty(c.task_file);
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
  GridAxes axes = ReadGridAxes(reader, root, &spec);
  ReadOverrideAxes(reader, root, &spec, &axes);
  ReadReferences(reader, root, &spec);
  ReadFigureColumns(reader, root, &spec);
  CheckGridSize(reader, axes);
  ExpandGrid(reader, root, axes, path, &spec);
  CheckOverrideValues(reader, axes, spec);
  std::set<std::string> ids;
  for (const StudyCase& c : spec.cases) {
    if (!ids.insert(c.id).second) {
      reader.Fail(1, "tasks", "distinct grid values, case " + c.id + " twice");
    }
  }
  return spec;
}

}  // namespace workbench::studies
