#include "workbench/model/model_file.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <system_error>
#include <utility>

#include "workbench/common/input_error.h"
#include "workbench/common/toml_reader.h"

namespace workbench {

namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

using toml_reader::DisplayName;
using toml_reader::FormatValue;
using toml_reader::Join;
using toml_reader::KeyLine;
using toml_reader::LineOf;
using toml_reader::Path;
using toml_reader::Quantity;
using toml_reader::TypeName;

constexpr Quantity kMeters{"m", true};
constexpr Quantity kRadians{"rad", true};

// Reads a TOML document into ModelSpec, checking every key and value.
class ModelFileParser : public toml_reader::Reader {
 public:
  ModelFileParser(std::string_view text, const std::string& source)
      : Reader(text, source) {}

  ModelSpec Parse() {
    const toml::table root = ParseDocument();
    ModelSpec spec;
    spec.source = source();
    CheckKeys(root, "", 1,
              {"name", "description", "gravity", "friction", "floor", "body",
               "contact", "pose"});
    spec.name = RequireString(root, "name", "", 1, "the model name");
    if (const toml::node* n = root.get("description")) {
      spec.description = String(*n, "description", "a description");
    }
    if (const toml::node* n = root.get("gravity")) {
      spec.gravity = Real(*n, "gravity", {"m/s^2", false, false});
    }
    if (const toml::node* n = root.get("friction")) {
      spec.friction = Real(*n, "friction", {"Coulomb mu", false, false});
      if (spec.friction < 0.0) {
        Fail(LineOf(*n), "friction",
             "expected a non-negative friction coefficient, got " +
                 FormatValue(spec.friction));
      }
    }
    ParseFloor(Section(root, "floor"), &spec.floor);

    const toml::node* bodies = root.get("body");
    if (bodies == nullptr) {
      Fail(1, "body", "expected at least one [[body]] table");
    }
    const toml::array& body_array = ArrayOfTables(*bodies, "body");
    if (body_array.empty()) {
      Fail(LineOf(*bodies), "body", "expected at least one [[body]] table");
    }
    for (size_t i = 0; i < body_array.size(); ++i) {
      spec.bodies.push_back(
          ParseBody(*body_array[i].as_table(), static_cast<int>(i)));
    }
    CheckTree(spec);

    if (const toml::node* contacts = root.get("contact")) {
      const toml::array& array = ArrayOfTables(*contacts, "contact");
      for (size_t i = 0; i < array.size(); ++i) {
        spec.contacts.push_back(
            ParseContact(*array[i].as_table(), static_cast<int>(i)));
      }
    }

    if (const toml::node* poses = root.get("pose")) {
      const toml::table* table = poses->as_table();
      if (table == nullptr) {
        Fail(LineOf(*poses), "pose",
             std::string("expected tables [pose.NAME], got ") +
                 TypeName(*poses));
      }
      for (auto&& [key, node] : *table) {
        spec.poses.push_back(ParsePose(std::string(key.str()), node));
      }
      // toml++ keeps keys sorted; restore the order of the file.
      std::stable_sort(
          spec.poses.begin(), spec.poses.end(),
          [](const PoseSpec& a, const PoseSpec& b) { return a.line < b.line; });
    }
    return spec;
  }

 private:
  void ParseFloor(const toml::table* table, FloorSpec* floor) const {
    if (table == nullptr) return;
    CheckKeys(*table, "floor", LineOf(*table), {"height", "slope"});
    if (const toml::node* n = table->get("height")) {
      floor->height = Real(*n, "floor.height", kMeters);
    }
    if (const toml::node* n = table->get("slope")) {
      floor->slope = Real(*n, "floor.slope", kRadians);
      if (std::abs(floor->slope) >= kPi / 2) {
        Fail(LineOf(*n), "floor.slope",
             "expected a slope in (-pi/2, pi/2) rad, got " +
                 FormatValue(floor->slope));
      }
    }
  }

  BodySpec ParseBody(const toml::table& table, int index) {
    BodySpec body;
    body.line = LineOf(table);
    const std::string anonymous = DisplayName(table, "body", index);
    CheckKeys(table, anonymous, body.line,
              {"name", "parent", "mass", "inertia", "com", "joint"});
    body.name =
        RequireString(table, "name", anonymous, body.line, "the body name");
    const toml::node& name_node = *table.get("name");
    if (body.name == "world") {
      Fail(LineOf(name_node), anonymous + ".name",
           "expected a body name other than 'world' (the fixed frame)");
    }
    if (auto [it, inserted] = body_lines_.emplace(body.name, LineOf(name_node));
        !inserted) {
      Fail(LineOf(name_node), anonymous + ".name",
           "duplicate body name '" + body.name + "' (first on line " +
               std::to_string(it->second) + "), expected a unique name");
    }
    const std::string prefix = "body." + body.name;
    body.parent = RequireString(table, "parent", prefix, body.line,
                                "'world' or the name of a body");
    parent_lines_.push_back(LineOf(*table.get("parent")));

    const toml::node& mass =
        Require(table, "mass", prefix, body.line, "a mass in kg");
    body.mass = Real(mass, prefix + ".mass", {"kg", false, false});
    if (body.mass < 0.0) {
      Fail(LineOf(mass), prefix + ".mass",
           "expected a non-negative mass in kg, got " + FormatValue(body.mass));
    }
    const toml::node& inertia = Require(table, "inertia", prefix, body.line,
                                        "an inertia in kg m^2 about the CoM");
    body.inertia = Real(inertia, prefix + ".inertia", {"kg m^2", false, false});
    if (body.inertia < 0.0) {
      Fail(LineOf(inertia), prefix + ".inertia",
           "expected a non-negative inertia in kg m^2, got " +
               FormatValue(body.inertia));
    }
    if (const toml::node* n = table.get("com")) {
      body.com = Vector2(*n, prefix + ".com", kMeters);
    }
    const toml::node& joint = Require(table, "joint", prefix, body.line,
                                      "a [body.joint] table with a type");
    ParseJoint(joint, body, prefix + ".joint");
    return body;
  }

  void ParseJoint(const toml::node& node, BodySpec& body,
                  const std::string& prefix) {
    const toml::table* table = node.as_table();
    if (table == nullptr) {
      Fail(LineOf(node), prefix,
           std::string("expected a table [body.joint], got ") + TypeName(node));
    }
    const int line = LineOf(node);
    JointSpec& joint = body.joint;
    const std::string type =
        RequireString(*table, "type", prefix, line,
                      "the joint type: " + JointTypeNames().Joined());
    const toml::node& type_node = *table->get("type");
    std::vector<std::string> allowed = {"type", "name", "offset",
                                        "angle_offset"};
    const std::vector<std::string> limits = {"lower", "upper", "velocity_limit",
                                             "effort_limit", "actuated"};
    if (type == "floating") {
      joint.type = JointType::kFloating;
      allowed.push_back("coordinates");
      allowed.insert(allowed.end(), limits.begin(), limits.end());
    } else if (type == "revolute") {
      joint.type = JointType::kRevolute;
      allowed.insert(allowed.end(), limits.begin(), limits.end());
    } else if (type == "prismatic") {
      joint.type = JointType::kPrismatic;
      allowed.push_back("axis");
      allowed.insert(allowed.end(), limits.begin(), limits.end());
    } else if (type == "fixed") {
      joint.type = JointType::kFixed;
    } else {
      Fail(LineOf(type_node), prefix + ".type",
           "unknown joint type '" + type +
               "', expected floating, revolute, prismatic or fixed");
    }
    CheckKeys(*table, prefix, line, allowed);
    if (joint.type == JointType::kFloating && body.parent != "world") {
      Fail(LineOf(type_node), prefix + ".type",
           "expected parent 'world' for a floating joint, got parent '" +
               body.parent + "'");
    }

    joint.name = body.name;
    int name_line = line;
    if (const toml::node* n = table->get("name")) {
      joint.name = String(*n, prefix + ".name", "the joint name");
      name_line = LineOf(*n);
      if (joint.name.empty()) {
        Fail(name_line, prefix + ".name", "expected a non-empty joint name");
      }
    }
    if (auto [it, inserted] = joint_lines_.emplace(joint.name, name_line);
        !inserted) {
      Fail(name_line, prefix + ".name",
           "duplicate joint name '" + joint.name + "' (first on line " +
               std::to_string(it->second) + "), expected a unique name");
    }
    if (const toml::node* n = table->get("offset")) {
      joint.offset = Vector2(*n, prefix + ".offset", kMeters);
    }
    if (const toml::node* n = table->get("angle_offset")) {
      joint.angle_offset = Real(*n, prefix + ".angle_offset", kRadians);
    }
    if (const toml::node* n = table->get("axis")) {
      joint.axis = Vector2(*n, prefix + ".axis", {"unit vector", true});
      if (joint.axis.norm() < 1e-12) {
        Fail(LineOf(*n), prefix + ".axis", "expected a non-zero axis");
      }
    }

    // Coordinates: names, units, then limits.
    std::vector<int> coordinate_lines;
    if (joint.type == JointType::kFloating) {
      std::vector<std::string> names = {"x", "y", "theta"};
      int names_line = line;
      if (const toml::node* n = table->get("coordinates")) {
        const toml::array& array = Array(*n, prefix + ".coordinates", 3,
                                         "coordinate names [x, y, theta]");
        names_line = LineOf(*n);
        for (size_t i = 0; i < 3; ++i) {
          names[i] = String(array[i],
                            prefix + ".coordinates[" + std::to_string(i) + "]",
                            "a coordinate name");
          if (names[i].empty()) {
            Fail(names_line, prefix + ".coordinates",
                 "expected non-empty coordinate names");
          }
        }
      }
      for (int i = 0; i < 3; ++i) {
        CoordinateSpec c;
        c.name = names[i];
        c.angular = i == 2;
        joint.coordinates.push_back(c);
        coordinate_lines.push_back(names_line);
      }
    } else if (joint.type != JointType::kFixed) {
      CoordinateSpec c;
      c.name = joint.name;
      c.angular = joint.type == JointType::kRevolute;
      joint.coordinates.push_back(c);
      coordinate_lines.push_back(name_line);
    }
    for (size_t i = 0; i < joint.coordinates.size(); ++i) {
      const std::string& name = joint.coordinates[i].name;
      if (joint.coordinates[i].angular) angular_.insert(name);
      if (auto [it, inserted] =
              coordinate_lines_.emplace(name, coordinate_lines[i]);
          !inserted) {
        Fail(coordinate_lines[i],
             prefix + (joint.type == JointType::kFloating ? ".coordinates"
                                                          : ".name"),
             "duplicate coordinate name '" + name + "' (first on line " +
                 std::to_string(it->second) + "), expected a unique name");
      }
    }
    ParseLimits(*table, prefix, &joint);
  }

  // Applies `set(coordinate, element, key)` to each coordinate: a scalar
  // for one coordinate, an array of 3 for a floating joint.
  template <typename Set>
  void ForEachCoordinate(const toml::table& table, std::string_view key,
                         const std::string& prefix, JointSpec* joint,
                         const std::string& what, Set set) const {
    const toml::node* node = table.get(key);
    if (node == nullptr) return;
    const std::string path = Path(prefix, key);
    if (joint->type == JointType::kFloating) {
      const toml::array& array =
          Array(*node, path, 3, what + " for (x, y, theta)");
      for (size_t i = 0; i < 3; ++i) {
        set(joint->coordinates[i], array[i],
            path + "[" + std::to_string(i) + "]");
      }
    } else {
      if (node->is_array()) {
        Fail(LineOf(*node), path,
             "expected a single value (" + what + "), got an array");
      }
      set(joint->coordinates[0], *node, path);
    }
  }

  void ParseLimits(const toml::table& table, const std::string& prefix,
                   JointSpec* joint) const {
    auto position = [](const CoordinateSpec& c) {
      return Quantity{c.angular ? "rad" : "m", true, true};
    };
    ForEachCoordinate(
        table, "lower", prefix, joint, "position limits in rad or m",
        [&](CoordinateSpec& c, const toml::node& n, const std::string& key) {
          c.lower = Real(n, key, position(c));
          if (c.lower == kInfinity) {
            Fail(LineOf(n), key, "expected a lower limit below inf");
          }
        });
    ForEachCoordinate(
        table, "upper", prefix, joint, "position limits in rad or m",
        [&](CoordinateSpec& c, const toml::node& n, const std::string& key) {
          c.upper = Real(n, key, position(c));
          if (c.upper == -kInfinity) {
            Fail(LineOf(n), key, "expected an upper limit above -inf");
          }
          if (c.lower > c.upper) {
            Fail(LineOf(n), key,
                 "expected lower <= upper for coordinate '" + c.name +
                     "', got lower " + FormatValue(c.lower) + " > upper " +
                     FormatValue(c.upper) + " " +
                     std::string(position(c).unit));
          }
        });
    ForEachCoordinate(
        table, "velocity_limit", prefix, joint,
        "velocity limits in rad/s or m/s",
        [&](CoordinateSpec& c, const toml::node& n, const std::string& key) {
          const char* unit = c.angular ? "rad/s" : "m/s";
          c.velocity_limit = Real(n, key, {unit, true, true});
          if (!(c.velocity_limit > 0.0)) {
            Fail(LineOf(n), key,
                 std::string("expected a positive velocity limit (") + unit +
                     "), got " + FormatValue(c.velocity_limit));
          }
        });
    ForEachCoordinate(
        table, "effort_limit", prefix, joint, "effort limits in N m or N",
        [&](CoordinateSpec& c, const toml::node& n, const std::string& key) {
          const char* unit = c.angular ? "N m" : "N";
          c.effort_limit = Real(n, key, {unit, false, true});
          if (c.effort_limit < 0.0) {
            Fail(LineOf(n), key,
                 std::string("expected a non-negative effort limit (") + unit +
                     "), got " + FormatValue(c.effort_limit));
          }
        });
    ForEachCoordinate(
        table, "actuated", prefix, joint, "booleans",
        [&](CoordinateSpec& c, const toml::node& n, const std::string& key) {
          c.actuated = Bool(n, key);
        });
  }

  // Parents exist without loops, and every moving joint moves some mass or
  // inertia.
  void CheckTree(const ModelSpec& spec) const {
    const int n = static_cast<int>(spec.bodies.size());
    std::map<std::string, int> index;
    for (int b = 0; b < n; ++b) index.emplace(spec.bodies[b].name, b);
    std::vector<int> parent(n, -1);
    for (int b = 0; b < n; ++b) {
      const BodySpec& body = spec.bodies[b];
      if (body.parent == "world") continue;
      auto it = index.find(body.parent);
      if (it == index.end()) {
        Fail(
            parent_lines_[b], "body." + body.name + ".parent",
            "unknown parent '" + body.parent +
                "', expected 'world' or one of the bodies: " + BodyNames(spec));
      }
      if (it->second == b) {
        Fail(parent_lines_[b], "body." + body.name + ".parent",
             "expected a parent other than the body itself");
      }
      parent[b] = it->second;
    }
    // Mass and inertia carried by each body's subtree; no loops.
    std::vector<double> carried(n, 0.0);
    for (int b = 0; b < n; ++b) {
      const double own = spec.bodies[b].mass + spec.bodies[b].inertia;
      int steps = 0;
      for (int a = b; a >= 0 && steps <= n; a = parent[a], ++steps) {
        carried[a] += own;
      }
      if (steps > n) {
        Fail(parent_lines_[b], "body." + spec.bodies[b].name + ".parent",
             "the parents of body '" + spec.bodies[b].name +
                 "' form a loop, expected a chain of parents ending at "
                 "'world'");
      }
    }
    bool any_moving = false;
    for (int b = 0; b < n; ++b) {
      const BodySpec& body = spec.bodies[b];
      if (body.joint.type == JointType::kFixed) continue;
      any_moving = true;
      if (!(carried[b] > 0.0)) {
        Fail(body.line, "body." + body.name + ".mass",
             "joint '" + body.joint.name +
                 "' moves no mass or inertia, expected a positive mass or "
                 "inertia in body '" +
                 body.name + "' or its descendants");
      }
    }
    if (!any_moving) {
      Fail(spec.bodies.front().line,
           "body." + spec.bodies.front().name + ".joint.type",
           "expected at least one moving joint, got only fixed joints");
    }
  }

  static std::string BodyNames(const ModelSpec& spec) {
    std::vector<std::string> names;
    for (const BodySpec& b : spec.bodies) names.push_back(b.name);
    return Join(names);
  }

  ContactPointSpec ParseContact(const toml::table& table, int index) {
    ContactPointSpec contact;
    contact.line = LineOf(table);
    const std::string anonymous = DisplayName(table, "contact", index);
    CheckKeys(table, anonymous, contact.line, {"name", "body", "position"});
    contact.name = RequireString(table, "name", anonymous, contact.line,
                                 "the contact point name");
    const int name_line = LineOf(*table.get("name"));
    if (auto [it, inserted] = contact_lines_.emplace(contact.name, name_line);
        !inserted) {
      Fail(name_line, anonymous + ".name",
           "duplicate contact name '" + contact.name + "' (first on line " +
               std::to_string(it->second) + "), expected a unique name");
    }
    const std::string prefix = "contact." + contact.name;
    contact.body = RequireString(table, "body", prefix, contact.line,
                                 "the name of a body");
    if (body_lines_.count(contact.body) == 0) {
      Fail(LineOf(*table.get("body")), prefix + ".body",
           "unknown body '" + contact.body + "', expected a body name");
    }
    contact.position =
        Vector2(Require(table, "position", prefix, contact.line,
                        "a position [x, y] in m in the body frame"),
                prefix + ".position", kMeters);
    return contact;
  }

  PoseSpec ParsePose(const std::string& name, const toml::node& node) const {
    PoseSpec pose;
    pose.name = name;
    pose.line = LineOf(node);
    const std::string prefix = "pose." + name;
    const toml::table* table = node.as_table();
    if (table == nullptr) {
      Fail(pose.line, prefix,
           std::string("expected a table [pose.NAME], got ") + TypeName(node));
    }
    CheckKeys(*table, prefix, pose.line, {"q", "v"});
    auto read = [&](std::string_view key, const char* what,
                    std::vector<std::pair<std::string, double>>* out) {
      const toml::node* values = table->get(key);
      if (values == nullptr) return;
      const std::string path = Path(prefix, key);
      const toml::table* entries = values->as_table();
      if (entries == nullptr) {
        Fail(LineOf(*values), path,
             std::string("expected an inline table { coordinate = ") + what +
                 ", ... }, got " + TypeName(*values));
      }
      for (auto&& [coordinate, value] : *entries) {
        const std::string c(coordinate.str());
        const std::string entry = path + "." + c;
        auto it = coordinate_lines_.find(c);
        if (it == coordinate_lines_.end()) {
          std::vector<std::string> names;
          for (const auto& [known, line] : coordinate_lines_) {
            names.push_back(known);
          }
          Fail(KeyLine(coordinate, value), entry,
               "unknown coordinate '" + c +
                   "', expected one of: " + Join(names));
        }
        // Units follow the coordinate: rad for angles, m for lengths.
        const bool angular = IsAngular(c);
        const Quantity quantity{
            key == "q" ? (angular ? "rad" : "m") : (angular ? "rad/s" : "m/s"),
            true};
        out->emplace_back(c, Real(value, entry, quantity));
      }
    };
    read("q", "position", &pose.positions);
    read("v", "velocity", &pose.velocities);
    return pose;
  }

  bool IsAngular(const std::string& coordinate) const {
    return angular_.count(coordinate) > 0;
  }

  std::map<std::string, int> body_lines_;        // name -> line
  std::map<std::string, int> joint_lines_;       // name -> line
  std::map<std::string, int> coordinate_lines_;  // name -> line
  std::map<std::string, int> contact_lines_;     // name -> line
  std::vector<int> parent_lines_;                // by body index
  std::set<std::string> angular_;
};

std::shared_ptr<const MultibodyModel> BuildModel(const ModelSpec& spec) {
  try {
    return std::make_shared<const MultibodyModel>(spec);
  } catch (const InputError& e) {
    // The few checks the model cannot place on a line (e.g. a singular mass
    // matrix) are reported at the first body.
    const std::string prefix = FormatInputError(spec.source, 0, "", "");
    const std::string message = e.what();
    if (!spec.bodies.empty() && message.rfind(prefix, 0) == 0) {
      throw InputError(FormatInputError(spec.source, spec.bodies.front().line,
                                        "", message.substr(prefix.size())));
    }
    throw;
  }
}

}  // namespace

ModelSpec ParseModelSpec(std::string_view text,
                         const std::string& source_name) {
  ModelFileParser parser(text, source_name);
  return parser.Parse();
}

ModelSpec LoadModelSpec(const std::string& path) {
  std::error_code error;
  if (!fs::exists(path, error)) {
    ThrowInputError(path, 0, "", "no such file, expected a model file");
  }
  return ParseModelSpec(toml_reader::ReadDocumentFile(path, "model file"),
                        path);
}

std::shared_ptr<const MultibodyModel> ParseModel(
    std::string_view text, const std::string& source_name) {
  return BuildModel(ParseModelSpec(text, source_name));
}

std::shared_ptr<const MultibodyModel> LoadModel(
    const std::string& name_or_path) {
  return BuildModel(
      LoadModelSpec(ResolveShippedFile("models", name_or_path, ".toml")));
}

std::string DataDirectory() {
  const char* env = std::getenv("WORKBENCH_DATA_DIR");
  if (env != nullptr && *env != '\0') return env;
  std::error_code error;
  if (fs::is_directory(
          fs::path(WORKBENCH_SOURCE_DATA_DIR) / "workbench" / "models",
          error)) {
    return WORKBENCH_SOURCE_DATA_DIR;
  }
  return WORKBENCH_INSTALL_DATA_DIR;
}

std::vector<std::string> ShippedFileNames(const std::string& subdir,
                                          const std::string& extension) {
  std::vector<std::string> names;
  const fs::path dir = fs::path(DataDirectory()) / "workbench" / subdir;
  std::error_code error;
  for (fs::directory_iterator it(dir, error), end; !error && it != end;
       it.increment(error)) {
    const std::string file = it->path().filename().string();
    if (!it->is_regular_file(error) || file.size() <= extension.size() ||
        file.compare(file.size() - extension.size(), extension.size(),
                     extension) != 0) {
      continue;
    }
    names.push_back(file.substr(0, file.size() - extension.size()));
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> ShippedModelNames() {
  return ShippedFileNames("models", ".toml");
}

std::string ResolveShippedFile(const std::string& subdir,
                               const std::string& name_or_path,
                               const std::string& extension) {
  std::error_code error;
  if (name_or_path.empty()) {
    ThrowInputError("", 0, "", "expected a file path or a shipped name");
  }
  if (fs::is_regular_file(name_or_path, error)) return name_or_path;
  const bool bare = name_or_path.find('/') == std::string::npos;
  if (bare) {
    const fs::path dir = fs::path(DataDirectory()) / "workbench" / subdir;
    const bool has_extension =
        name_or_path.size() > extension.size() &&
        name_or_path.compare(name_or_path.size() - extension.size(),
                             extension.size(), extension) == 0;
    const fs::path candidate =
        dir / (has_extension ? name_or_path : name_or_path + extension);
    if (fs::is_regular_file(candidate, error)) return candidate.string();
  }
  // Not a file, but there (a folder, say): its reader says what it is.
  if (fs::exists(name_or_path, error)) return name_or_path;
  const std::vector<std::string> names = ShippedFileNames(subdir, extension);
  ThrowInputError(
      name_or_path, 0, "",
      "no such file, expected a path to an existing file or a "
      "shipped name (" +
          (names.empty() ? std::string("none found") : Join(names)) + " in " +
          (fs::path(DataDirectory()) / "workbench" / subdir).string() + ")");
}

}  // namespace workbench
