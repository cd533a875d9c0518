#include "workbench/transcription/multiplier_tracks.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "workbench/common/file_output.h"
#include "workbench/common/input_error.h"

namespace workbench {

namespace {

constexpr const char* kHeader =
    "key,fraction [t/T],component,value [NLP units]";

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  std::string field;
  while (std::getline(ss, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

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
  std::istringstream in(text);
  std::string line;
  int line_number = 1;
  if (!std::getline(in, line) || line != kHeader) {
    ThrowInputError(source, 1, "header",
                    std::string("expected '") + kHeader + "'");
  }
  MultiplierTracks result;
  std::vector<double> values;
  std::string key;
  double fraction = 0.0;
  auto flush = [&]() {
    if (values.empty()) return;
    const Eigen::VectorXd v =
        Eigen::Map<const Eigen::VectorXd>(values.data(), values.size());
    const auto it = result.tracks.find(key);
    if (it != result.tracks.end() && !it->second.empty() &&
        it->second.front().values.size() != v.size()) {
      ThrowInputError(source, line_number, key,
                      "expected " +
                          std::to_string(it->second.front().values.size()) +
                          " components per entry, as the key's first");
    }
    result.Add(key, fraction, v);
    values.clear();
  };
  auto number = [&](const std::string& field, const char* what) {
    size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(field, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != field.size() || !std::isfinite(value)) {
      ThrowInputError(source, line_number, what,
                      "expected a finite number, got '" + field + "'");
    }
    return value;
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string> fields = SplitFields(line);
    if (fields.size() != 4 || fields[0].empty()) {
      ThrowInputError(source, line_number, "row",
                      "expected 4 fields: key, fraction, component, value");
    }
    const double f = number(fields[1], "fraction [t/T]");
    if (f < 0.0 || f > 1.0) {
      ThrowInputError(source, line_number, "fraction [t/T]",
                      "expected a value in [0, 1], got " + fields[1]);
    }
    const double component = number(fields[2], "component");
    const double value = number(fields[3], "value [NLP units]");
    if (component == 0.0) {
      flush();
      key = fields[0];
      fraction = f;
    } else if (fields[0] != key || f != fraction ||
               component != static_cast<double>(values.size())) {
      ThrowInputError(source, line_number, "component",
                      "expected component " + std::to_string(values.size()) +
                          " of key '" + key + "' at the same fraction");
    }
    values.push_back(value);
  }
  flush();
  result.Sort();
  return result;
}

}  // namespace workbench
