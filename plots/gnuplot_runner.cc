#include "workbench/plots/gnuplot_runner.h"

#include <gnuplot-iostream.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <system_error>

namespace workbench::plots {
namespace {

namespace fs = std::filesystem;

std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) {
    if (c == '\'') {
      quoted += "'\\''";
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

bool IsExecutableFile(const fs::path& path) {
  std::error_code error;
  return fs::is_regular_file(path, error) && ::access(path.c_str(), X_OK) == 0;
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The first line of gnuplot's messages that reports an error, else the
// first non-empty line.
std::string FirstErrorLine(const std::string& log) {
  std::istringstream lines(log);
  std::string line, first;
  while (std::getline(lines, line)) {
    const size_t start = line.find_first_not_of(" \t");
    if (start == std::string::npos) continue;
    line = line.substr(start);
    if (first.empty()) first = line;
    if (line.find("rror") != std::string::npos || line.find("line ") == 0) {
      return line;
    }
  }
  return first;
}

// Ignores SIGPIPE while alive: a gnuplot that exits early must turn our
// writes into failed writes, not end the process.
class ScopedIgnoreSigpipe {
 public:
  ScopedIgnoreSigpipe() { previous_ = std::signal(SIGPIPE, SIG_IGN); }
  ~ScopedIgnoreSigpipe() { std::signal(SIGPIPE, previous_); }
  ScopedIgnoreSigpipe(const ScopedIgnoreSigpipe&) = delete;
  ScopedIgnoreSigpipe& operator=(const ScopedIgnoreSigpipe&) = delete;

 private:
  void (*previous_)(int) = SIG_DFL;
};

}  // namespace

std::optional<std::string> FindGnuplot() {
  const char* configured = std::getenv("WORKBENCH_GNUPLOT");
  if (configured != nullptr && configured[0] != '\0') {
    if (IsExecutableFile(configured)) return std::string(configured);
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::istringstream directories(path);
  std::string directory;
  while (std::getline(directories, directory, ':')) {
    if (directory.empty()) continue;
    const fs::path candidate = fs::path(directory) / "gnuplot";
    if (IsExecutableFile(candidate)) return candidate.string();
  }
  return std::nullopt;
}

std::string GnuplotMissingMessage() {
  const char* configured = std::getenv("WORKBENCH_GNUPLOT");
  if (configured != nullptr && configured[0] != '\0') {
    return std::string("WORKBENCH_GNUPLOT='") + configured +
           "': expected the path of an executable gnuplot";
  }
  return "gnuplot not found on PATH: expected gnuplot 5 with the pngcairo, "
         "pdfcairo, svg and gif terminals (Debian: apt-get install "
         "gnuplot-nox), or WORKBENCH_GNUPLOT naming it";
}

RenderStatus RenderFigure(const Figure& figure, OutputFormat format,
                          const fs::path& directory,
                          const std::string& gnuplot) {
  RenderStatus status;
  const fs::path target =
      directory / (figure.name + "." + FormatExtension(format));
  fs::path temporary = target;
  temporary += ".tmp";
  const fs::path log = directory / ("." + figure.name + ".gnuplot.log");
  const fs::path exit_file = directory / ("." + figure.name + ".gnuplot.exit");
  std::error_code ignored;
  fs::remove(temporary, ignored);
  {
    // The shell reports gnuplot's exit status in a file: gnuplot-iostream
    // closes its pipe without returning it.
    const std::string command = ShellQuote(gnuplot) + " 2>" +
                                ShellQuote(log.string()) + "; echo $? >" +
                                ShellQuote(exit_file.string());
    ScopedIgnoreSigpipe ignore_sigpipe;
    try {
      Gnuplot gp(command);
      gp << GnuplotScript(figure, format, temporary.string()) << "exit\n";
    } catch (const std::exception& e) {
      status.message = std::string("cannot run gnuplot: ") + e.what();
    }
  }  // ~Gnuplot waits for gnuplot to exit
  const std::string messages = ReadText(log);
  const std::string exit_text = ReadText(exit_file);
  fs::remove(log, ignored);
  fs::remove(exit_file, ignored);
  const int exit_code = exit_text.empty() ? -1 : std::atoi(exit_text.c_str());
  const bool written = fs::is_regular_file(temporary, ignored) &&
                       fs::file_size(temporary, ignored) > 0;
  if (status.message.empty() && (exit_code != 0 || !written)) {
    status.message = "gnuplot exit status " + std::to_string(exit_code) +
                     (written ? "" : ", no output") +
                     (messages.empty() ? "" : ": " + FirstErrorLine(messages));
  }
  if (!status.message.empty()) {
    fs::remove(temporary, ignored);
    return status;
  }
  std::error_code error;
  fs::rename(temporary, target, error);
  if (error) {
    fs::remove(temporary, ignored);
    status.message =
        "cannot rename " + temporary.string() + ": " + error.message();
    return status;
  }
  status.ok = true;
  status.file = target;
  return status;
}

}  // namespace workbench::plots
