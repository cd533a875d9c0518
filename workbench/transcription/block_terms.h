#ifndef WORKBENCH_TRANSCRIPTION_BLOCK_TERMS_H_
#define WORKBENCH_TRANSCRIPTION_BLOCK_TERMS_H_

// Pieces the transcription's block files share (internal, not installed):
// linear combinations of variable blocks scaled by powers of the segment
// length h, the segment length itself (fixed, or a fraction of a free
// horizon T), and small index helpers.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "workbench/autodiff/scalar_types.h"
#include "workbench/nlp/nlp_function.h"

namespace workbench {
namespace transcription_internal {

inline constexpr const char* kOptions = "transcription";

// coef * h^hpow * z[var .. var + width) in a linear combination.
struct Term {
  int var;
  int hpow;
  double coef;
};

// Distinct variable blocks of a term list, in first-seen order.
inline std::vector<int> DistinctBlocks(const std::vector<Term>& terms) {
  std::vector<int> blocks;
  for (const Term& t : terms) {
    if (std::find(blocks.begin(), blocks.end(), t.var) == blocks.end()) {
      blocks.push_back(t.var);
    }
  }
  return blocks;
}

// Terms with their block replaced by the block's local offset.
struct LocalTerm {
  int offset;
  int hpow;
  double coef;
};

inline std::vector<LocalTerm> Localize(const std::vector<Term>& terms,
                                       const std::vector<int>& blocks,
                                       int width, int base) {
  std::vector<LocalTerm> local;
  for (const Term& t : terms) {
    const int b = static_cast<int>(
        std::find(blocks.begin(), blocks.end(), t.var) - blocks.begin());
    local.push_back({base + b * width, t.hpow, t.coef});
  }
  return local;
}

template <typename T>
T Power(const T& h, int p) {
  T result = FromDouble<T>(1.0);
  for (int i = 0; i < p; ++i) result *= h;
  return result;
}

// h of a segment: fixed (s), or the free horizon times the segment fraction.
struct SegmentLength {
  double fixed = 0.0;
  double fraction = 0.0;
  int t_local = -1;  // local input of T when free
  template <typename T>
  T Evaluate(const T* z) const {
    return t_local >= 0 ? z[t_local] * FromDouble<T>(fraction)
                        : FromDouble<T>(fixed);
  }
};

template <typename T>
void Accumulate(const std::vector<LocalTerm>& terms, const T* z, const T& h,
                int width, T* out) {
  for (const LocalTerm& t : terms) {
    const T scale = FromDouble<T>(t.coef) * Power(h, t.hpow);
    for (int r = 0; r < width; ++r) out[r] += scale * z[t.offset + r];
  }
}

// A scheme defect (or any linear combination) over blocks of `width` rows.
struct LinearCombinationFunctor {
  std::vector<LocalTerm> terms;
  int width;
  SegmentLength h;
  template <typename T>
  void operator()(const T* z, T* out) const {
    for (int r = 0; r < width; ++r) out[r] = FromDouble<T>(0.0);
    Accumulate(terms, z, h.Evaluate(z), width, out);
  }
};

template <typename Functor>
std::shared_ptr<const NlpFunction> Wrap(const std::string& name, int inputs,
                                        int outputs, Functor f,
                                        std::vector<int> nonlinear = {},
                                        bool linear = false,
                                        bool separable = false,
                                        bool quadratic = false) {
  return MakeNlpFunction(name, inputs, outputs, std::move(f),
                         std::move(nonlinear), linear, separable, quadratic);
}

inline std::vector<int> Range(int first, int count) {
  std::vector<int> r(count);
  for (int i = 0; i < count; ++i) r[i] = first + i;
  return r;
}

inline void Append(std::vector<int>* to, const std::vector<int>& from) {
  to->insert(to->end(), from.begin(), from.end());
}

}  // namespace transcription_internal
}  // namespace workbench

#endif  // WORKBENCH_TRANSCRIPTION_BLOCK_TERMS_H_
