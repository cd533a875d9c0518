#ifndef WORKBENCH_TESTS_SUPPORT_CVODE_OPTIONS_H_
#define WORKBENCH_TESTS_SUPPORT_CVODE_OPTIONS_H_

#include "workbench/integrators/cvode_integrator.h"

namespace workbench::testing {

// CVODE options with tight tolerances (rtol 1e-10, atol 1e-12) for
// comparisons with reference solutions.
inline integrators::CvodeOptions TightCvodeOptions(
    integrators::CvodeOptions::Method method) {
  integrators::CvodeOptions options;
  options.method = method;
  options.rtol = 1e-10;
  options.atol = 1e-12;
  return options;
}

}  // namespace workbench::testing

#endif  // WORKBENCH_TESTS_SUPPORT_CVODE_OPTIONS_H_
