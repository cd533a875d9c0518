#ifndef WORKBENCH_COMMON_PRECOMPILED_H_
#define WORKBENCH_COMMON_PRECOMPILED_H_

// Third-party and standard headers most library objects include, compiled
// once per library (workbench/CMakeLists.txt, WORKBENCH_PRECOMPILED_HEADERS).
// Eigen is most of the parsing time. No workbench header belongs here: each
// source still includes what it uses, and a build with the option OFF shows
// one that does not.

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#endif  // WORKBENCH_COMMON_PRECOMPILED_H_
