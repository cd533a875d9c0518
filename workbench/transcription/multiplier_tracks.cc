#include "workbench/transcription/multiplier_tracks.h"

#include <algorithm>

#include "workbench/common/file_output.h"
#include "workbench/common/input_error.h"
#include "workbench/io/csv_table.h"

namespace workbench {

namespace {

constexpr const char* kHeader =
    "key,fraction [t/T],component,value [NLP units]";

}  // namespace

void MultiplierTracks::Add(const std::string& key, double fraction,
                           const Eigen::VectorXd& values) {
  tracks[key].push_back({fraction, values});
}

void MultiplierTracks::Sort() {
  for (auto& [key, entries] : tracks) {
    std::stable_sort(
        entries.begin(), entries.end(),
        [](const Entry& a, const Entry& b) { return a.fraction < b.fraction; });
  }
}

Eigen::VectorXd MultiplierTracks::At(const std::string& key, double fraction,
                                     int count) const {
  const auto it = tracks.find(key);
  if (it == tracks.end() || it->second.empty() ||
      it->second.front().values.size() != count) {
    return Eigen::VectorXd::Zero(count);
  }
  const std::vector<Entry>& entries = it->second;
  const auto next =
      std::lower_bound(entries.begin(), entries.end(), fraction,
                       [](const Entry& e, double f) { return e.fraction < f; });
  if (next == entries.begin()) return next->values;
  if (next == entries.end()) return entries.back().values;
  const Entry& before = *(next - 1);
  if (next->fraction == fraction) return next->values;
  const double w =
      (fraction - before.fraction) / (next->fraction - before.fraction);
  return (1.0 - w) * before.values + w * next->values;
}

std::string MultiplierTracksCsv(const MultiplierTracks& tracks) {
  std::string out = std::string(kHeader) + "\n";
  for (const auto& [key, entries] : tracks.tracks) {
    for (const MultiplierTracks::Entry& e : entries) {
      for (int i = 0; i < e.values.size(); ++i) {
        out += CsvLine({key, FormatCsvNumber(e.fraction), std::to_string(i),
                        FormatCsvNumber(e.values[i])});
      }
    }
  }
  return out;
}

MultiplierTracks ParseMultiplierTracksCsv(const std::string& text,
                                          const std::string& source) {
  const CsvTable table = CsvTable::Parse(text, source);
  const std::vector<ColumnName> expected = {{"key", ""},
                                            {"fraction", "t/T"},
                                            {"component", ""},
                                            {"value", "NLP units"}};
  const std::vector<ColumnName>& columns = table.columns();
  const bool header_ok =
      std::equal(columns.begin(), columns.end(), expected.begin(),
                 expected.end(), [](const ColumnName& a, const ColumnName& b) {
                   return a.name == b.name && a.unit == b.unit;
                 });
  if (!header_ok) {
    ThrowInputError(source, 1, "header",
                    std::string("expected '") + kHeader + "'");
  }
  const std::vector<std::string> keys = table.Text("key");
  const std::vector<double>& fractions = table.FiniteNumbers("fraction");
  const std::vector<double>& components = table.FiniteNumbers("component");
  const std::vector<double>& values_column = table.FiniteNumbers("value");
  MultiplierTracks result;
  std::vector<double> values;
  std::string key;
  double fraction = 0.0;
  int line = 0;
  auto flush = [&]() {
    if (values.empty()) return;
    const Eigen::VectorXd v =
        Eigen::Map<const Eigen::VectorXd>(values.data(), values.size());
    const auto it = result.tracks.find(key);
    if (it != result.tracks.end() && !it->second.empty() &&
        it->second.front().values.size() != v.size()) {
      ThrowInputError(source, line, key,
                      "expected " +
                          std::to_string(it->second.front().values.size()) +
                          " components per entry, as the key's first");
    }
    result.Add(key, fraction, v);
    values.clear();
  };
  for (int r = 0; r < table.rows(); ++r) {
    line = table.line(r);
    if (keys[r].empty()) {
      ThrowInputError(source, line, "key", "expected a non-empty key");
    }
    const double f = fractions[r];
    if (f < 0.0 || f > 1.0) {
      ThrowInputError(
          source, line, "fraction",
          "expected a value in [0, 1] t/T, got " + FormatCsvNumber(f));
    }
    if (components[r] == 0.0) {
      flush();
      key = keys[r];
      fraction = f;
    } else if (keys[r] != key || f != fraction ||
               components[r] != static_cast<double>(values.size())) {
      ThrowInputError(source, line, "component",
                      "expected component " + std::to_string(values.size()) +
                          " of key '" + key + "' at the same fraction");
    }
    values.push_back(values_column[r]);
  }
  flush();
  result.Sort();
  return result;
}

}  // namespace workbench
