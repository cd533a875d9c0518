// workbench study FILE: runs a scripted study (studies/study.h) and writes
// one result folder per case and DIR/study.csv; workbench study merge joins
// the study.csv of shards.

#include <boost/program_options.hpp>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "workbench/cli/cli_options.h"
#include "workbench/cli/commands.h"
#include "workbench/common/input_error.h"
#include "workbench/studies/study.h"

namespace workbench::cli {
namespace {

namespace po = boost::program_options;
namespace fs = std::filesystem;

}  // namespace

int RunStudy(const std::string& program, const std::vector<std::string>& args) {
  po::options_description options("options");
  std::string out, shard_text = "1/1";
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  int jobs = static_cast<int>(cores);
  options.add_options()("help,h", "show this help")(
      "jobs,j", po::value(&jobs),
      "worker processes at a time (default: the number of cores)")(
      "resume", "keep the finished cases of DIR, run the others")(
      "shard", po::value(&shard_text),
      "i/n: run the cases with index % n == i - 1 (default 1/1)")(
      "no-progress", "no progress bar on stderr")("out", po::value(&out),
                                                  "study directory (required)");
  std::string file;
  const po::variables_map vm =
      ParseCommandLine(program, args, options, "study", po::value(&file), "");
  if (vm.count("help")) {
    std::string usage = "usage: ";
    usage += program;
    usage += " FILE [-j N] [--resume] [--shard i/n] --out DIR\n       ";
    usage += program;
    usage +=
        " merge DIR... --out DIR\n"
        "Runs every case of a study file (format: studies/tiny.toml) and "
        "writes DIR/cases/<case>/ and DIR/study.csv; merge joins the "
        "study.csv and case folders of shards into DIR.\n";
    PrintHelp(usage, options);
    return kExitOk;
  }
  if (file.empty()) ThrowInputError(program, 0, "FILE", "a study file");
  if (out.empty()) ThrowInputError(program, 0, "--out", "a study directory");
  if (jobs < 1) {
    ThrowInputError(program, 0, "--jobs",
                    "a worker count >= 1, got " + std::to_string(jobs));
  }
  studies::RunOptions run;
  run.shard = studies::ParseShard(program, shard_text);
  const studies::StudySpec spec = studies::LoadStudy(file);
  run.out = out;
  run.jobs = jobs;
  run.resume = vm.count("resume") > 0;
  run.progress = vm.count("no-progress") == 0;
  // This very executable, even if its file is replaced while the study runs.
  run.workbench_binary = "/proc/self/exe";
  const studies::RunSummary summary = studies::RunStudy(spec, run);
  std::printf(
      "%s: %d cases (shard %d/%d), %d resumed, %d failed; table in %s\n",
      spec.name.c_str(), summary.cases, run.shard.index, run.shard.count,
      summary.skipped, summary.failed, (fs::path(out) / "study.csv").c_str());
  if (spec.figures) {
    std::fflush(stdout);
    try {
      const std::string directory =
          studies::FigureTableDirectory(spec, out).string();
      if (RunPlot("workbench plot", {directory, "--no-animation"}) != kExitOk) {
        std::printf("figures not drawn (workbench plot failed)\n");
      }
    } catch (const InputError& e) {
      std::printf("figures not drawn: %s\n", e.what());
    }
  }
  return summary.failed > 0 ? kExitSolverFailure : kExitOk;
}

int RunStudyMerge(const std::string& program,
                  const std::vector<std::string>& args) {
  std::vector<fs::path> directories;
  std::string out;
  for (size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      std::printf(
          "usage: %s DIR... --out DIR\nJoins the study.csv of study "
          "folders (shards of one study) into DIR/study.csv.\n",
          program.c_str());
      return kExitOk;
    }
    if (args[i] == "--out") {
      if (i + 1 == args.size()) {
        ThrowInputError(program, 0, "--out", "a directory after --out");
      }
      out = args[++i];
    } else if (args[i].starts_with("--")) {
      ThrowInputError(program, 0, args[i], "only --out and study folders");
    } else {
      directories.emplace_back(args[i]);
    }
  }
  if (directories.empty()) {
    ThrowInputError(program, 0, "DIR", "at least one study folder");
  }
  if (out.empty()) ThrowInputError(program, 0, "--out", "a directory");
  const int rows = studies::MergeStudies(directories, out);
  std::printf("%d cases from %zu folders; table in %s\n", rows,
              directories.size(), (fs::path(out) / "study.csv").c_str());
  return kExitOk;
}

}  // namespace workbench::cli
