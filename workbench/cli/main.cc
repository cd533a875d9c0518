// The workbench command: one executable, subcommands chosen by the first
// words of the command line.

#include <exception>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "workbench/cli/commands.h"
#include "workbench/common/input_error.h"

#ifdef WORKBENCH_WITH_JEMALLOC
// jemalloc's options, read when it starts (its documented global; the
// environment's MALLOC_CONF comes after and overrides them): freed pages
// stay with the process instead of going back to the kernel after a
// decay time. MUMPS allocates its factorization's workspace at every
// factorization; returned pages come back as page faults, which cost the
// `mumps` and `ldl_mumps` solvers about a third of their CPU time
// (docs/results.md, "The allocator"). The process keeps its peak memory.
extern "C" const char* malloc_conf;
const char* malloc_conf = "dirty_decay_ms:-1,muzzy_decay_ms:-1";
#endif

namespace {

struct Subcommand {
  std::vector<std::string> words;  // e.g. {"model", "info"}
  std::string summary;
  std::function<int(const std::string&, const std::vector<std::string>&)> run;
};

const std::vector<Subcommand>& Subcommands() {
  static const std::vector<Subcommand> subcommands = {
      {{"model", "info"},
       "print a model's coordinates, bodies, masses, contacts and limits",
       workbench::cli::RunModelInfo},
      {{"simulate"},
       "integrate a passive model with CVODE and write its states as CSV",
       workbench::cli::RunSimulate},
      {{"solve"},
       "solve a task (trajectory optimization through contact) with Ipopt",
       workbench::cli::RunSolve},
      {{"analyze"},
       "measure a solved plan's dynamics error and its CVODE replay drift",
       workbench::cli::RunAnalyze},
      {{"plot"},
       "draw the figures of a result or study folder with gnuplot",
       workbench::cli::RunPlot},
      {{"refine"},
       "refine a task's mesh until its collocation error meets a tolerance",
       workbench::cli::RunRefine},
      // Before "study": the first entry whose words match wins.
      {{"study", "merge"},
       "join the study.csv tables of study shards",
       workbench::cli::RunStudyMerge},
      {{"study"},
       "run a study file's grid of solves and tabulate their errors",
       workbench::cli::RunStudy},
  };
  return subcommands;
}

void PrintUsage(std::ostream& out) {
  out << "usage: workbench <command> [options]   (workbench <command> --help)\n"
         "\ncommands:\n";
  for (const Subcommand& s : Subcommands()) {
    std::string name;
    for (const std::string& w : s.words) name += (name.empty() ? "" : " ") + w;
    out << "  " << name
        << std::string(name.size() < 14 ? 14 - name.size() : 1, ' ')
        << s.summary << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" ||
      args[0] == "help") {
    PrintUsage(args.empty() ? std::cerr : std::cout);
    return args.empty() ? workbench::kExitInputError : workbench::kExitOk;
  }
  for (const Subcommand& s : Subcommands()) {
    if (args.size() < s.words.size()) continue;
    if (!std::equal(s.words.begin(), s.words.end(), args.begin())) continue;
    std::string program = "workbench";
    for (const std::string& w : s.words) program += " " + w;
    const std::vector<std::string> rest(args.begin() + s.words.size(),
                                        args.end());
    try {
      return s.run(program, rest);
    } catch (const workbench::InputError& e) {
      std::cerr << "error: " << e.what() << "\n";
      return workbench::kExitInputError;
    } catch (const std::exception& e) {
      std::cerr << "internal error: " << e.what() << "\n";
      return workbench::kExitRuntimeFailure;
    }
  }
  std::string names;
  for (const Subcommand& s : Subcommands()) {
    std::string name;
    for (const std::string& w : s.words) name += (name.empty() ? "" : " ") + w;
    names += (names.empty() ? "" : ", ") + name;
  }
  std::cerr << "error: unknown command '" << args[0]
            << "', expected one of: " << names << "\n";
  return workbench::kExitInputError;
}
