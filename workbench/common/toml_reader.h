#ifndef WORKBENCH_COMMON_TOML_READER_H_
#define WORKBENCH_COMMON_TOML_READER_H_

// Checked reading of TOML documents (model and task files): every bad value
// throws InputError with a one-line message "FILE:LINE: key 'KEY': expected
// ..." (see workbench/common/input_error.h).

#include <toml++/toml.h>

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace workbench::toml_reader {

// "a table", "an integer", ... for messages.
const char* TypeName(const toml::node& node);

// The 1-based line where `node` starts.
int LineOf(const toml::node& node);

// The line of a key, or of its value when toml++ gives the key none.
int KeyLine(const toml::key& key, const toml::node& value);

// The words separated by ", "; empty for no words.
std::string Join(const std::vector<std::string>& words);

// As Join, but "(none)" for no words.
std::string JoinOrNone(const std::vector<std::string>& words);

// A number as std::ostream writes it.
std::string FormatValue(double value);

// The key written at the start of line `line` (1-based) of `text`, for
// syntax errors: the text before '=' or inside a [header].
std::string KeyOnLine(std::string_view text, int line);

// "prefix.key", or "key" for an empty prefix.
std::string Path(const std::string& prefix, std::string_view key);

// "kind.NAME" when the table has a non-empty string name, else
// "kind[INDEX]".
std::string DisplayName(const toml::table& table, const std::string& kind,
                        int index);

// The text of the regular file at `path`; `kind` (e.g. "model file") names
// what was expected in the messages.
std::string ReadDocumentFile(const std::string& path, const std::string& kind);

// How a real value may be written and what it means.
struct Quantity {
  std::string_view unit;    // for messages, e.g. "m" or "kg"
  bool expression = false;  // a pi expression string is accepted
  bool infinite = false;    // inf and -inf are accepted (limits)
};

// Reads the values of one document, failing with messages that name the
// document's source.
class Reader {
 public:
  Reader(std::string_view text, std::string source);

  const std::string& source() const { return source_; }

  // The whole document; a syntax error fails at its line and key.
  toml::table ParseDocument() const;

  [[noreturn]] void Fail(int line, const std::string& key,
                         const std::string& expected) const;

  // Rejects keys of `table` outside `allowed`, naming the first by line.
  void CheckKeys(const toml::table& table, const std::string& prefix,
                 int fallback_line,
                 const std::vector<std::string>& allowed) const;

  // The table [key] of `root`, or nullptr when absent.
  const toml::table* Section(const toml::table& root,
                             std::string_view key) const;

  // The array of tables [[key]] at `node`.
  const toml::array& ArrayOfTables(const toml::node& node,
                                   const std::string& key) const;

  // The node at `key` of `table`; `what` describes the expected value.
  const toml::node& Require(const toml::table& table, std::string_view key,
                            const std::string& prefix, int table_line,
                            const std::string& what) const;

  std::string String(const toml::node& node, const std::string& key,
                     const std::string& what) const;

  // The non-empty string at `key` of `table`.
  std::string RequireString(const toml::table& table, std::string_view key,
                            const std::string& prefix, int table_line,
                            const std::string& what) const;

  bool Bool(const toml::node& node, const std::string& key) const;

  // A number (or, where the quantity allows, a pi expression); never nan,
  // infinite only where the quantity allows.
  double Real(const toml::node& node, const std::string& key,
              const Quantity& quantity) const;

  // The array at `node`, which must have exactly `count` elements.
  const toml::array& Array(const toml::node& node, const std::string& key,
                           size_t count, const std::string& what) const;

  // An array [x, y] of two reals.
  Eigen::Vector2d Vector2(const toml::node& node, const std::string& key,
                          const Quantity& quantity) const;

 private:
  std::string_view text_;
  std::string source_;
};

}  // namespace workbench::toml_reader

#endif  // WORKBENCH_COMMON_TOML_READER_H_
