#ifndef WORKBENCH_CLI_COMMANDS_H_
#define WORKBENCH_CLI_COMMANDS_H_

#include <string>
#include <vector>

namespace workbench::cli {

// Each subcommand takes its arguments after the subcommand words and returns
// the process exit code (see workbench/common/input_error.h). `program` is
// the command prefix for usage lines, e.g. "workbench model info".
int RunModelInfo(const std::string& program,
                 const std::vector<std::string>& args);
int RunSimulate(const std::string& program,
                const std::vector<std::string>& args);
int RunSolve(const std::string& program, const std::vector<std::string>& args);
int RunAnalyze(const std::string& program,
               const std::vector<std::string>& args);
int RunPlot(const std::string& program, const std::vector<std::string>& args);
int RunRefine(const std::string& program, const std::vector<std::string>& args);
int RunStudy(const std::string& program, const std::vector<std::string>& args);
int RunStudyMerge(const std::string& program,
                  const std::vector<std::string>& args);

}  // namespace workbench::cli

#endif  // WORKBENCH_CLI_COMMANDS_H_
