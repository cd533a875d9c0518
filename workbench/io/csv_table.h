#ifndef WORKBENCH_IO_CSV_TABLE_H_
#define WORKBENCH_IO_CSV_TABLE_H_

// Result tables as the workbench writes them (trajectory.csv, dense.csv,
// errors.csv, replay.csv, refinement.csv): RFC 4180 CSV, one header line
// naming every column as "NAME [UNIT]" (the unit may be absent), then one
// row per sample. Columns are found by name, never by position.

#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace workbench {

// "q.x [m]" -> {"q.x", "m"}; "status" -> {"status", ""}.
struct ColumnName {
  std::string name;
  std::string unit;
};
ColumnName ParseColumnName(std::string_view header_field);

// Splits one CSV record into fields (double quotes around a field, "" for a
// literal quote). Throws InputError naming `source` and `line` when a quote
// is left open.
std::vector<std::string> SplitCsvRecord(std::string_view record,
                                        const std::string& source, int line);

class CsvTable {
 public:
  // Parses `text`; `source` names it in error messages. Throws InputError
  // for an empty text, a duplicate column name or a row whose field count
  // differs from the header's.
  static CsvTable Parse(std::string_view text, const std::string& source);
  // Reads and parses the file; throws InputError when it cannot be read.
  static CsvTable Read(const std::filesystem::path& path);

  const std::string& source() const { return source_; }
  int rows() const { return static_cast<int>(cells_.size()); }
  // The file line (1-based) row `row` stands on, for error messages.
  int line(int row) const { return lines_[row]; }
  // The header line and row `row`'s line as they stand in the file (without
  // the line end), for copying rows from one table into another verbatim.
  const std::string& header_record() const { return header_record_; }
  const std::string& record(int row) const { return records_[row]; }
  // Column names (without units) in file order.
  const std::vector<ColumnName>& columns() const { return columns_; }
  bool Has(const std::string& name) const;
  // Unit of a column ("" when the header gives none). Throws as Numbers.
  const std::string& Unit(const std::string& name) const;
  // Names of the columns starting with `prefix` (e.g. "q."), in file order.
  std::vector<std::string> NamesWithPrefix(const std::string& prefix) const;

  // The column as numbers: "nan", "inf" and "-inf" read as the non-finite
  // values (missing samples in a plot). Throws InputError "SOURCE: key
  // 'NAME': expected a column named NAME in the header" when absent and
  // "SOURCE:LINE: key 'NAME': expected a number, got 'TEXT'" for a cell
  // that is not a number.
  const std::vector<double>& Numbers(const std::string& name) const;
  // Like Numbers, and every value finite (times, knot counts).
  const std::vector<double>& FiniteNumbers(const std::string& name) const;
  // True when every cell of the column reads as a number (see Numbers).
  bool IsNumeric(const std::string& name) const;
  // The column as text (e.g. "point": knot / collocation).
  std::vector<std::string> Text(const std::string& name) const;

 private:
  int IndexOf(const std::string& name) const;  // throws when absent

  std::string source_;
  std::vector<ColumnName> columns_;
  std::vector<std::vector<std::string>> cells_;  // [row][column]
  std::vector<int> lines_;                       // file line of each row
  std::string header_record_;
  std::vector<std::string> records_;  // [row], the row's text
  mutable std::map<std::string, std::vector<double>> numbers_;
};

}  // namespace workbench

#endif  // WORKBENCH_IO_CSV_TABLE_H_
