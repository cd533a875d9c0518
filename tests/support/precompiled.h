#ifndef WORKBENCH_TESTS_SUPPORT_PRECOMPILED_H_
#define WORKBENCH_TESTS_SUPPORT_PRECOMPILED_H_

// The headers most tests include, compiled once for all of them
// (workbench_add_test in tests/CMakeLists.txt). Each test still includes
// what it uses; this list only decides what is parsed ahead.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "workbench/common/input_error.h"
#include "workbench/model/model_file.h"
#include "workbench/model/multibody_algorithms.h"
#include "workbench/task/solve.h"
#include "workbench/task/task.h"
#include "workbench/transcription/transcription.h"

#endif  // WORKBENCH_TESTS_SUPPORT_PRECOMPILED_H_
