#ifndef WORKBENCH_COMMON_NAME_TABLE_H_
#define WORKBENCH_COMMON_NAME_TABLE_H_

// One table per enum of its values' names, for printing them, for parsing
// a name from a file or a flag, and for listing the accepted names in an
// error message; it replaces a hand-written switch and a string list that
// must stay in the enum's order.
//
//   const NameTable<JointType>& JointTypeNames() {
//     static const NameTable<JointType> table({{JointType::kFloating,
//                                               "floating"}, ...});
//     return table;
//   }

#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace workbench {

template <typename Enum>
class NameTable {
 public:
  NameTable(std::initializer_list<std::pair<Enum, const char*>> entries)
      : entries_(entries) {}

  // The name of `value`; `fallback` for a value the table does not list.
  const char* Name(Enum value, const char* fallback = "unknown") const {
    for (const auto& [v, name] : entries_) {
      if (v == value) return name;
    }
    return fallback;
  }
  // The value named `name`, nullopt when none is.
  std::optional<Enum> Find(std::string_view name) const {
    for (const auto& [v, n] : entries_) {
      if (name == n) return v;
    }
    return std::nullopt;
  }
  // The names in table order.
  std::vector<std::string> Names() const {
    std::vector<std::string> names;
    for (const auto& entry : entries_) names.emplace_back(entry.second);
    return names;
  }
  // The names joined by `separator` ("bdf, adams"; " | " for help texts).
  std::string Joined(const std::string& separator = ", ") const {
    std::string text;
    for (const auto& entry : entries_) {
      text += (text.empty() ? "" : separator) + std::string(entry.second);
    }
    return text;
  }

 private:
  std::vector<std::pair<Enum, const char*>> entries_;
};

}  // namespace workbench

#endif  // WORKBENCH_COMMON_NAME_TABLE_H_
