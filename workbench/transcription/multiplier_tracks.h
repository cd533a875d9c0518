#ifndef WORKBENCH_TRANSCRIPTION_MULTIPLIER_TRACKS_H_
#define WORKBENCH_TRANSCRIPTION_MULTIPLIER_TRACKS_H_

#include <Eigen/Core>
#include <map>
#include <string>
#include <vector>

namespace workbench {

// Ipopt's multipliers of a transcription as functions of t / T, free of its
// mesh (Transcription::ExportMultipliers / ImportMultipliers): per key (what
// a row or variable is, e.g. "row.dynamics", "row.normal.3", "u"), entries
// in time order of t / T and the multipliers divided by their weight (a
// density for point-wise rows, the costate for integral-form defects; see
// Transcription::TransferMultipliers), in NLP units. `homotopy` is the
// complementarity setting (epsilon or rho) they belong to.
struct MultiplierTracks {
  struct Entry {
    double fraction;
    Eigen::VectorXd values;
  };
  std::map<std::string, std::vector<Entry>> tracks;
  double homotopy = 0.0;

  void Add(const std::string& key, double fraction,
           const Eigen::VectorXd& values);
  // Puts every track in time order (stable: equal times keep their order).
  void Sort();
  // Linear in t / T between the neighbouring entries of `key` (the nearest
  // outside them); zero when the key is absent or of another width.
  Eigen::VectorXd At(const std::string& key, double fraction, int count) const;
};

// multipliers.csv: "key,fraction [t/T],component,value [NLP units]", one
// row per component, tracks in key order.
std::string MultiplierTracksCsv(const MultiplierTracks& tracks);

// Parses MultiplierTracksCsv text (homotopy left 0) through CsvTable
// (workbench/io/csv_table.h). Throws InputError naming `source` and the line
// for a wrong header, a row of another field count, an empty key, a
// non-numeric or non-finite field, a fraction outside [0, 1], components out
// of order or an entry of another width than its key's first.
MultiplierTracks ParseMultiplierTracksCsv(const std::string& text,
                                          const std::string& source);

}  // namespace workbench

#endif  // WORKBENCH_TRANSCRIPTION_MULTIPLIER_TRACKS_H_
