#ifndef WORKBENCH_COMMON_TIME_WINDOW_H_
#define WORKBENCH_COMMON_TIME_WINDOW_H_

namespace workbench {

// An external push ([[perturbation]] of a task file) acts on the closed
// window start <= t <= end (s, all three): one definition for the
// transcription's dynamics, the error measure, the replay, the rollout and
// the physics-first guess.
inline bool InTimeWindow(double t, double start, double end) {
  return start <= t && t <= end;
}

}  // namespace workbench

#endif  // WORKBENCH_COMMON_TIME_WINDOW_H_
