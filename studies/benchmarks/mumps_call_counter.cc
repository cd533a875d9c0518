// Counts and times MUMPS's phases in any process that links MUMPS, for
// the benchmarks: preloaded (LD_PRELOAD=libmumps_call_counter.so) in front
// of libdmumps, it wraps dmumps_c and, at exit, writes one line to the file
// named by $WORKBENCH_MUMPS_COUNTS (stderr when unset):
//
//   analyses N cpu_s S factorizations N cpu_s S solves N cpu_s S
//   factor_entries_mean E delayed_pivots_max D front_max F mflops_mean M
//
// with process CPU seconds per phase (JOB = 1, 2, 3 of the MUMPS 5 user
// guide), the mean number of entries in the factors (INFOG(9)), the largest
// number of delayed pivots (INFOG(13)) and frontal matrix order (INFOG(11))
// over the factorizations, and the mean elimination flops (RINFOG(3)).
#include <dlfcn.h>
#include <dmumps_c.h>

#include <cstdio>
#include <cstdlib>
#include <ctime>

namespace {

long phase_calls[4];
double phase_seconds[4];
double factor_entries_sum, flops_sum;
int delayed_pivots_max, front_max;

double ProcessCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

void WriteCounts() {
  const char* path = std::getenv("WORKBENCH_MUMPS_COUNTS");
  std::FILE* out = path != nullptr ? std::fopen(path, "w") : stderr;
  if (out == nullptr) return;
  const long factorizations = phase_calls[2];
  const double per =
      factorizations > 0 ? 1.0 / static_cast<double>(factorizations) : 0.0;
  std::fprintf(
      out,
      "analyses %ld cpu_s %.6f factorizations %ld cpu_s %.6f solves %ld "
      "cpu_s %.6f factor_entries_mean %.0f delayed_pivots_max %d "
      "front_max %d mflops_mean %.3f\n",
      phase_calls[1], phase_seconds[1], phase_calls[2], phase_seconds[2],
      phase_calls[3], phase_seconds[3], factor_entries_sum * per,
      delayed_pivots_max, front_max, flops_sum * per / 1e6);
  if (out != stderr) std::fclose(out);
}

}  // namespace

// The wrapper: same symbol and C linkage as dmumps_c.h declares.
void dmumps_c(DMUMPS_STRUC_C* id) {
  using DmumpsC = void (*)(DMUMPS_STRUC_C*);
  static DmumpsC next_dmumps_c = nullptr;
  if (next_dmumps_c == nullptr) {
    next_dmumps_c = reinterpret_cast<DmumpsC>(dlsym(RTLD_NEXT, "dmumps_c"));
    if (next_dmumps_c == nullptr) std::abort();
    std::atexit(WriteCounts);
  }
  const int job = id->job;
  const double start = ProcessCpuSeconds();
  next_dmumps_c(id);
  if (job < 1 || job > 3) return;
  ++phase_calls[job];
  phase_seconds[job] += ProcessCpuSeconds() - start;
  if (job != 2) return;
  // INFOG(9) < 0 counts millions of entries.
  const double entries = id->infog[8] >= 0
                             ? static_cast<double>(id->infog[8])
                             : -1e6 * static_cast<double>(id->infog[8]);
  factor_entries_sum += entries;
  flops_sum += id->rinfog[2];
  if (id->infog[12] > delayed_pivots_max) delayed_pivots_max = id->infog[12];
  if (id->infog[10] > front_max) front_max = id->infog[10];
}
