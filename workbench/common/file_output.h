#ifndef WORKBENCH_COMMON_FILE_OUTPUT_H_
#define WORKBENCH_COMMON_FILE_OUTPUT_H_

#include <filesystem>
#include <string>
#include <vector>

namespace workbench {

// "%.17g" of a value, so every double reads back exactly ("nan", "inf",
// "-inf" for the non-finite ones).
std::string FormatCsvNumber(double value);

// One CSV line (RFC 4180 quoting where needed), with a trailing newline.
std::string CsvLine(const std::vector<std::string>& fields);

// Writes `contents` to <path>.tmp and renames it to <path>, so a crash never
// leaves a partial file. Throws InputError (nothing left behind) when the
// temporary file cannot be created, e.g. its directory does not exist, and
// std::runtime_error (the temporary removed) when writing or renaming fails.
void WriteFileAtomically(const std::filesystem::path& path,
                         const std::string& contents);

// The whole text of a file; empty when it cannot be read (callers that
// need the difference check the file first).
std::string ReadFileOrEmpty(const std::filesystem::path& path);

}  // namespace workbench

#endif  // WORKBENCH_COMMON_FILE_OUTPUT_H_
