#ifndef WORKBENCH_MODEL_MODEL_FILE_H_
#define WORKBENCH_MODEL_MODEL_FILE_H_

// Model files: a planar rigid-body tree written in TOML.
//
//   name = "hopper"                  # required, string
//   description = "a pogo stick"     # optional, string
//   gravity = 9.81                   # m/s^2 along -y, default 9.81
//   friction = 0.8                   # Coulomb mu, >= 0, default 1
//
//   [floor]                          # optional; the line through (0, height)
//   height = 0.0                     # m, default 0
//   slope = 0.0                      # rad, in (-pi/2, pi/2), default 0
//
//   [[body]]                         # one per body, at least one
//   name = "hip"                     # required, unique, not "world"
//   parent = "world"                 # required: "world" or a body name
//   mass = 10.0                      # kg, >= 0, required
//   inertia = 0.1                    # kg m^2 about the CoM, >= 0, required
//   com = [0.0, 0.0]                 # m, body frame, default [0, 0]
//   [body.joint]                     # required; joint to the parent
//   type = "floating"                # required: floating | revolute |
//                                    #   prismatic | fixed
//   name = "base"                    # default: the body's name; for revolute
//                                    #   and prismatic also the coordinate
//   offset = [0.0, 0.0]              # m, joint origin in the parent frame
//   angle_offset = 0.0               # rad, child frame rotation at q = 0
//   coordinates = ["x", "y", "theta"]  # floating only; this is the default
//   lower = [-inf, -inf, "-pi"]      # position limits (m, m, rad)
//   upper = [inf, inf, "pi"]
//   velocity_limit = [inf, inf, inf] # m/s, m/s, rad/s; > 0
//   effort_limit = [inf, inf, inf]   # N, N, N m; >= 0
//   actuated = [false, false, false]
//
//   [[body]]
//   name = "slider"
//   parent = "hip"
//   mass = 1.0
//   inertia = 0.01
//   [body.joint]
//   type = "prismatic"
//   axis = [0.0, -1.0]               # prismatic only, parent frame, non-zero
//   lower = 0.0                      # m (rad for revolute); scalars for
//   upper = 0.3                      #   revolute and prismatic joints
//   velocity_limit = 2.0             # m/s (rad/s)
//   effort_limit = 200.0             # N (N m)
//   actuated = true                  # default false
//
//   [[contact]]                      # contact points, any number
//   name = "foot"                    # required, unique
//   body = "slider"                  # required, a body name
//   position = [0.0, -0.5]           # m, body frame, required
//
//   [pose.standing]                  # named configurations, any number
//   q = { y = 1.0, theta = "pi/8" }  # rad or m by coordinate, default 0
//   v = { x = 0.5 }                  # rad/s or m/s by coordinate, default 0
//
// Joints: a revolute or prismatic joint has one coordinate named after the
// joint, a floating joint (parent "world" only) three, a fixed joint none.
// Limit keys (lower, upper, velocity_limit, effort_limit, actuated) are
// scalars for revolute and prismatic joints, arrays of 3 for floating ones,
// and not allowed on fixed joints; `axis` is for prismatic joints only,
// `coordinates` for floating ones. Missing limits are unbounded (inf);
// `actuated` defaults to false. A joint may also be written inline:
// `joint = { type = "fixed", offset = [0.0, 0.42] }`.
//
// Values: every value in m, rad, m/s or rad/s (com, offset, angle_offset,
// axis, limits, floor, contact positions, poses) is a TOML number or a
// string with a product or quotient of numbers and `pi` with an optional
// leading sign: "pi", "-pi/4", "0.8*pi", "5/3*pi", "0.25 * pi". TOML inf
// and -inf are accepted for limits only; nan never. Mass, inertia,
// gravity, friction and effort limits are plain numbers.
//
// Names of bodies, joints, coordinates, contact points and poses are
// unique. Unknown keys are errors. Poses keep their order in the file; the
// first one is the reference pose (the mass matrix is checked there).
//
// Every bad input throws InputError with a one-line message
// "FILE:LINE: key 'KEY': expected ...".

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "workbench/common/pi_expression.h"
#include "workbench/model/model_spec.h"
#include "workbench/model/multibody_model.h"

namespace workbench {

// Parses model-file text; `source_name` names it in error messages.
ModelSpec ParseModelSpec(std::string_view text, const std::string& source_name);

// Reads and parses the model file at `path`.
ModelSpec LoadModelSpec(const std::string& path);

// Parses `text` and builds the validated model.
std::shared_ptr<const MultibodyModel> ParseModel(
    std::string_view text, const std::string& source_name);

// Loads a model from a file path, or by the bare name of a shipped model
// (`<data dir>/workbench/models/<name>.toml`).
std::shared_ptr<const MultibodyModel> LoadModel(
    const std::string& name_or_path);

// Names (without extension) of the shipped models, sorted.
std::vector<std::string> ShippedModelNames();

// The directory holding the shipped data (workbench/models/,
// workbench/tasks/): $WORKBENCH_DATA_DIR if set and non-empty, else the
// source tree this was built from while it holds them, else the installed
// copy (<prefix>/share/workbench).
std::string DataDirectory();

// Names (file names without `extension`) of the regular files ending in
// `extension` in `<data dir>/workbench/<subdir>`, sorted.
std::vector<std::string> ShippedFileNames(const std::string& subdir,
                                          const std::string& extension);

// `name_or_path` itself when it names a regular file; otherwise the
// shipped file `<data dir>/workbench/<subdir>/<name><extension>` (the
// extension may already be part of the name), so that a folder named like
// a shipped file (a result folder `gait/`, say) does not hide it; otherwise
// `name_or_path` if it exists at all (its reader then reports what it is).
// Throws InputError listing the shipped names when nothing exists.
std::string ResolveShippedFile(const std::string& subdir,
                               const std::string& name_or_path,
                               const std::string& extension);

}  // namespace workbench

#endif  // WORKBENCH_MODEL_MODEL_FILE_H_
