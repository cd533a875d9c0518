#ifndef STUDIES_BENCHMARKS_BENCHMARK_COMMON_H_
#define STUDIES_BENCHMARKS_BENCHMARK_COMMON_H_

// What the C++ benchmarks share: their TASK KNOTS REPETITIONS arguments,
// and process CPU time (on a shared machine far less noisy than wall time
// for a single-threaded computation).

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include "workbench/task/solve.h"
#include "workbench/task/task.h"
#include "workbench/transcription/transcription.h"

namespace workbench::benchmarks {

inline double Median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

// Process CPU time, ms.
inline double CpuMilliseconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) +
         1e-6 * static_cast<double>(t.tv_nsec);
}

// Median CPU time (ms) of `repetitions` calls of f.
template <typename F>
double MedianMilliseconds(int repetitions, const F& f) {
  std::vector<double> times;
  for (int r = 0; r < repetitions; ++r) {
    const double start = CpuMilliseconds();
    f();
    times.push_back(CpuMilliseconds() - start);
  }
  return Median(times);
}

// `benchmark [TASK] [KNOTS] [REPETITIONS]`: the transcription of the task
// (default gait) at KNOTS (default: its finest mesh) and its last homotopy
// value, with its first guess packed. Exits with status 2 for KNOTS < 2 or
// REPETITIONS < 1.
struct BenchmarkArguments {
  std::string task_name;
  TaskSpec task;
  TranscriptionOptions options;
  int repetitions = 0;
  std::unique_ptr<const Transcription> transcription;
  Eigen::VectorXd guess;  // the NLP's variables
};

inline BenchmarkArguments ParseBenchmarkArguments(int argc, char** argv,
                                                  int default_repetitions) {
  BenchmarkArguments arguments;
  arguments.task_name = argc > 1 ? argv[1] : "gait";
  arguments.task = LoadTask(arguments.task_name);
  arguments.options = arguments.task.transcription;
  arguments.options.knots =
      argc > 2 ? std::atoi(argv[2]) : arguments.task.knots.back();
  arguments.repetitions = argc > 3 ? std::atoi(argv[3]) : default_repetitions;
  if (arguments.options.knots < 2 || arguments.repetitions < 1) {
    std::fprintf(stderr,
                 "error: expected KNOTS >= 2 and REPETITIONS >= 1, got %d and "
                 "%d\n",
                 arguments.options.knots, arguments.repetitions);
    std::exit(2);
  }
  if (!arguments.task.homotopy.empty()) {
    arguments.options.contact.homotopy_value = arguments.task.homotopy.back();
  }
  arguments.transcription = std::make_unique<const Transcription>(
      arguments.task.model, arguments.options);
  arguments.guess = arguments.transcription->Pack(MakeGuess(arguments.task),
                                                  arguments.options.duration);
  return arguments;
}

}  // namespace workbench::benchmarks

#endif  // STUDIES_BENCHMARKS_BENCHMARK_COMMON_H_
