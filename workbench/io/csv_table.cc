#include "workbench/io/csv_table.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "workbench/common/input_error.h"

namespace workbench {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) {
    s.remove_prefix(1);
  }
  while (!s.empty() &&
         (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

// Parses a whole cell as a double ("nan", "inf", "-inf" included).
bool ParseNumber(const std::string& text, double* value) {
  const std::string_view trimmed = Trim(text);
  if (trimmed.empty()) return false;
  const std::string cell(trimmed);
  char* end = nullptr;
  const double parsed = std::strtod(cell.c_str(), &end);
  if (end != cell.c_str() + cell.size()) return false;
  *value = parsed;
  return true;
}

}  // namespace

ColumnName ParseColumnName(std::string_view header_field) {
  const std::string_view field = Trim(header_field);
  ColumnName column;
  const size_t open = field.rfind('[');
  if (open != std::string_view::npos && field.back() == ']') {
    column.name = std::string(Trim(field.substr(0, open)));
    column.unit =
        std::string(Trim(field.substr(open + 1, field.size() - open - 2)));
  } else {
    column.name = std::string(field);
  }
  return column;
}

std::vector<std::string> SplitCsvRecord(std::string_view record,
                                        const std::string& source, int line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (size_t i = 0; i < record.size(); ++i) {
    const char c = record[i];
    if (quoted) {
      if (c == '"' && i + 1 < record.size() && record[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else if (c != '\r') {
      fields.back() += c;
    }
  }
  if (quoted) {
    ThrowInputError(source, line, "", "expected a closing '\"' in this row");
  }
  return fields;
}

CsvTable CsvTable::Parse(std::string_view text, const std::string& source) {
  CsvTable table;
  table.source_ = source;
  int line = 0;
  size_t start = 0;
  bool header_read = false;
  while (start < text.size()) {
    size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view record = text.substr(start, end - start);
    start = end + 1;
    ++line;
    if (Trim(record).empty()) continue;
    std::vector<std::string> fields = SplitCsvRecord(record, source, line);
    if (!header_read) {
      for (const std::string& f : fields) {
        ColumnName column = ParseColumnName(f);
        if (column.name.empty()) {
          ThrowInputError(source, line, "",
                          "expected a name for every header column");
        }
        for (const ColumnName& other : table.columns_) {
          if (other.name == column.name) {
            ThrowInputError(source, line, column.name,
                            "expected each column name once in the header");
          }
        }
        table.columns_.push_back(std::move(column));
      }
      table.header_record_ = std::string(record);
      header_read = true;
      continue;
    }
    if (fields.size() != table.columns_.size()) {
      ThrowInputError(source, line, "",
                      "expected " + std::to_string(table.columns_.size()) +
                          " fields as in the header, got " +
                          std::to_string(fields.size()));
    }
    table.cells_.push_back(std::move(fields));
    table.lines_.push_back(line);
    table.records_.emplace_back(record);
  }
  if (!header_read) {
    ThrowInputError(source, 0, "", "expected a CSV header line, got no text");
  }
  return table;
}

CsvTable CsvTable::Read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ThrowInputError(path.string(), 0, "", "expected a readable CSV file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return Parse(text.str(), path.string());
}

bool CsvTable::Has(const std::string& name) const {
  for (const ColumnName& c : columns_) {
    if (c.name == name) return true;
  }
  return false;
}

int CsvTable::IndexOf(const std::string& name) const {
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i].name == name) return static_cast<int>(i);
  }
  ThrowInputError(source_, 0, name,
                  "expected a column named " + name + " in the header");
}

const std::string& CsvTable::Unit(const std::string& name) const {
  return columns_[IndexOf(name)].unit;
}

std::vector<std::string> CsvTable::NamesWithPrefix(
    const std::string& prefix) const {
  std::vector<std::string> names;
  for (const ColumnName& c : columns_) {
    if (c.name.compare(0, prefix.size(), prefix) == 0) {
      names.push_back(c.name);
    }
  }
  return names;
}

const std::vector<double>& CsvTable::Numbers(const std::string& name) const {
  const auto cached = numbers_.find(name);
  if (cached != numbers_.end()) return cached->second;
  const int column = IndexOf(name);
  std::vector<double> values(cells_.size());
  for (size_t r = 0; r < cells_.size(); ++r) {
    if (!ParseNumber(cells_[r][column], &values[r])) {
      ThrowInputError(source_, lines_[r], name,
                      "expected a number, got '" + cells_[r][column] + "'");
    }
  }
  return numbers_.emplace(name, std::move(values)).first->second;
}

const std::vector<double>& CsvTable::FiniteNumbers(
    const std::string& name) const {
  const std::vector<double>& values = Numbers(name);
  for (size_t r = 0; r < values.size(); ++r) {
    if (!std::isfinite(values[r])) {
      ThrowInputError(
          source_, lines_[r], name,
          "expected a finite number, got '" + cells_[r][IndexOf(name)] + "'");
    }
  }
  return values;
}

bool CsvTable::IsNumeric(const std::string& name) const {
  const int column = IndexOf(name);
  double value = 0.0;
  for (const std::vector<std::string>& row : cells_) {
    if (!ParseNumber(row[column], &value)) return false;
  }
  return true;
}

std::vector<std::string> CsvTable::Text(const std::string& name) const {
  const int column = IndexOf(name);
  std::vector<std::string> values;
  values.reserve(cells_.size());
  for (const std::vector<std::string>& row : cells_) {
    values.emplace_back(Trim(row[column]));
  }
  return values;
}

}  // namespace workbench
