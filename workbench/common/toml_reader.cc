#include "workbench/common/toml_reader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <system_error>
#include <utility>

#include "workbench/common/input_error.h"
#include "workbench/common/name_table.h"
#include "workbench/common/pi_expression.h"

namespace workbench::toml_reader {

const char* TypeName(const toml::node& node) {
  using toml::node_type;
  static const NameTable<node_type> names(
      {{node_type::table, "a table"},
       {node_type::array, "an array"},
       {node_type::string, "a string"},
       {node_type::integer, "an integer"},
       {node_type::floating_point, "a float"},
       {node_type::boolean, "a boolean"},
       {node_type::date, "a date"},
       {node_type::time, "a time"},
       {node_type::date_time, "a date-time"}});
  return names.Name(node.type(), "nothing");
}

int LineOf(const toml::node& node) {
  return static_cast<int>(node.source().begin.line);
}

int KeyLine(const toml::key& key, const toml::node& value) {
  const int line = static_cast<int>(key.source().begin.line);
  return line > 0 ? line : LineOf(value);
}

std::string Join(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) out += (out.empty() ? "" : ", ") + w;
  return out;
}

std::string JoinOrNone(const std::vector<std::string>& words) {
  return words.empty() ? "(none)" : Join(words);
}

std::string FormatValue(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

std::string KeyOnLine(std::string_view text, int line) {
  size_t begin = 0;
  for (int l = 1; l < line && begin != std::string_view::npos; ++l) {
    begin = text.find('\n', begin);
    if (begin != std::string_view::npos) ++begin;
  }
  if (begin == std::string_view::npos || begin >= text.size()) return "";
  std::string_view row = text.substr(begin, text.find('\n', begin) - begin);
  auto trim = [](std::string_view s) {
    const size_t a = s.find_first_not_of(" \t\r");
    if (a == std::string_view::npos) return std::string_view();
    const size_t b = s.find_last_not_of(" \t\r");
    return s.substr(a, b - a + 1);
  };
  row = trim(row);
  std::string_view key;
  if (!row.empty() && row.front() == '[') {
    const size_t close = row.find(']');
    key =
        row.substr(0, close == std::string_view::npos ? row.size() : close + 1);
    if (key.size() > 1 && key[1] == '[' && close != std::string_view::npos &&
        close + 1 < row.size() && row[close + 1] == ']') {
      key = row.substr(0, close + 2);
    }
  } else {
    const size_t eq = row.find('=');
    if (eq == std::string_view::npos) return "";
    key = trim(row.substr(0, eq));
  }
  std::string out;
  for (char c : key) {
    if (static_cast<unsigned char>(c) >= 0x20 && c != '\'') out += c;
  }
  return out.size() > 60 ? out.substr(0, 60) : out;
}

std::string Path(const std::string& prefix, std::string_view key) {
  return prefix.empty() ? std::string(key) : prefix + "." + std::string(key);
}

std::string DisplayName(const toml::table& table, const std::string& kind,
                        int index) {
  const auto* name = table.get_as<std::string>("name");
  if (name != nullptr && !name->get().empty()) {
    return kind + "." + name->get();
  }
  return kind + "[" + std::to_string(index) + "]";
}

std::string ReadDocumentFile(const std::string& path, const std::string& kind) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    ThrowInputError(path, 0, "", "not a regular file, expected a " + kind);
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in || in.bad()) {
    ThrowInputError(path, 0, "",
                    "cannot read the file, expected a readable " + kind);
  }
  return text.str();
}

Reader::Reader(std::string_view text, std::string source)
    : text_(text), source_(std::move(source)) {}

toml::table Reader::ParseDocument() const {
  try {
    return toml::parse(text_, std::string_view(source_));
  } catch (const toml::parse_error& e) {
    const int line = static_cast<int>(e.source().begin.line);
    Fail(line, KeyOnLine(text_, line),
         "expected valid TOML (" + std::string(e.description()) + ")");
  }
}

void Reader::Fail(int line, const std::string& key,
                  const std::string& expected) const {
  ThrowInputError(source_, line, key, expected);
}

void Reader::CheckKeys(const toml::table& table, const std::string& prefix,
                       int fallback_line,
                       const std::vector<std::string>& allowed) const {
  const toml::key* bad = nullptr;
  for (auto&& [key, node] : table) {
    if (std::find(allowed.begin(), allowed.end(), key.str()) != allowed.end()) {
      continue;
    }
    if (bad == nullptr || key.source().begin.line < bad->source().begin.line) {
      bad = &key;
    }
  }
  if (bad != nullptr) {
    int line = static_cast<int>(bad->source().begin.line);
    if (line <= 0) line = fallback_line;
    Fail(line, Path(prefix, bad->str()),
         "unknown key, expected one of: " + Join(allowed));
  }
}

const toml::table* Reader::Section(const toml::table& root,
                                   std::string_view key) const {
  const toml::node* node = root.get(key);
  if (node == nullptr) return nullptr;
  const toml::table* table = node->as_table();
  if (table == nullptr) {
    Fail(LineOf(*node), std::string(key),
         "expected a table [" + std::string(key) + "], got " + TypeName(*node));
  }
  return table;
}

const toml::array& Reader::ArrayOfTables(const toml::node& node,
                                         const std::string& key) const {
  const toml::array* array = node.as_array();
  if (array == nullptr || !array->is_array_of_tables()) {
    Fail(LineOf(node), key,
         "expected an array of tables [[" + key + "]], got " + TypeName(node));
  }
  return *array;
}

const toml::node& Reader::Require(const toml::table& table,
                                  std::string_view key,
                                  const std::string& prefix, int table_line,
                                  const std::string& what) const {
  const toml::node* node = table.get(key);
  if (node == nullptr) {
    Fail(table_line, Path(prefix, key),
         "missing required key, expected " + what);
  }
  return *node;
}

std::string Reader::String(const toml::node& node, const std::string& key,
                           const std::string& what) const {
  const auto* s = node.as_string();
  if (s == nullptr) {
    Fail(LineOf(node), key,
         "expected a string (" + what + "), got " + TypeName(node));
  }
  return s->get();
}

std::string Reader::RequireString(const toml::table& table,
                                  std::string_view key,
                                  const std::string& prefix, int table_line,
                                  const std::string& what) const {
  const toml::node& node =
      Require(table, key, prefix, table_line, "a string (" + what + ")");
  std::string value = String(node, Path(prefix, key), what);
  if (value.empty()) {
    Fail(LineOf(node), Path(prefix, key),
         "expected a non-empty string (" + what + ")");
  }
  return value;
}

bool Reader::Bool(const toml::node& node, const std::string& key) const {
  const auto* b = node.as_boolean();
  if (b == nullptr) {
    Fail(LineOf(node), key,
         std::string("expected true or false, got ") + TypeName(node));
  }
  return b->get();
}

double Reader::Real(const toml::node& node, const std::string& key,
                    const Quantity& quantity) const {
  const std::string unit(quantity.unit);
  double value = 0.0;
  if (const auto* i = node.as_integer()) {
    value = static_cast<double>(i->get());
  } else if (const auto* f = node.as_floating_point()) {
    value = f->get();
  } else if (const auto* s = node.as_string(); s && quantity.expression) {
    const std::optional<double> parsed = ParsePiExpression(s->get());
    if (!parsed) {
      Fail(LineOf(node), key,
           "expected a number or a pi expression such as \"-pi/4\" or "
           "\"0.8*pi\" (" +
               unit + "), got \"" + s->get() + "\"");
    }
    value = *parsed;
  } else {
    Fail(LineOf(node), key,
         std::string("expected a number") +
             (quantity.expression ? " or a pi expression" : "") + " (" + unit +
             "), got " + TypeName(node) +
             (node.is_string() ? " \"" + *node.value<std::string>() + "\""
                               : ""));
  }
  if (std::isnan(value)) {
    Fail(LineOf(node), key, "expected a number (" + unit + "), got nan");
  }
  if (std::isinf(value) && !quantity.infinite) {
    Fail(LineOf(node), key,
         "expected a finite number (" + unit + "), got " + FormatValue(value));
  }
  return value;
}

const toml::array& Reader::Array(const toml::node& node, const std::string& key,
                                 size_t count, const std::string& what) const {
  const toml::array* array = node.as_array();
  if (array == nullptr) {
    Fail(LineOf(node), key,
         "expected an array of " + std::to_string(count) + " " + what +
             ", got " + TypeName(node));
  }
  if (array->size() != count) {
    Fail(LineOf(node), key,
         "expected an array of " + std::to_string(count) + " " + what +
             ", got " + std::to_string(array->size()) + " element(s)");
  }
  return *array;
}

Eigen::Vector2d Reader::Vector2(const toml::node& node, const std::string& key,
                                const Quantity& quantity) const {
  const toml::array& array = Array(
      node, key, 2, "numbers [x, y] (" + std::string(quantity.unit) + ")");
  return {Real(array[0], key + "[0]", quantity),
          Real(array[1], key + "[1]", quantity)};
}

}  // namespace workbench::toml_reader
