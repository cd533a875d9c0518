#include "workbench/model/model_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "workbench/common/input_error.h"
#include "workbench/model/multibody_algorithms.h"

namespace workbench {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Every field of the format, with line numbers noted on the right.
constexpr const char* kFullExample = R"(name = "full"
description = "every key"
gravity = 9.5
friction = 0.7
[floor]
height = -0.25
slope = "pi/36"

[[body]]
name = "base"
parent = "world"
mass = 5
inertia = 0.5
com = [0.1, -0.2]
[body.joint]
type = "floating"
name = "free"
offset = [0.0, 1.0]
angle_offset = "pi/2"
coordinates = ["bx", "by", "bth"]
lower = [-1, -inf, "-pi"]
upper = [1.5, inf, "pi"]
velocity_limit = [3, 4, "2*pi"]
effort_limit = [10, 20, 30]
actuated = [true, false, true]

[[body]]
name = "arm"
parent = "base"
mass = 1.5
inertia = 0.125
com = [0, "-0.5"]
[body.joint]
type = "revolute"
name = "shoulder"
offset = [0.25, 0]
angle_offset = "-pi/4"
lower = "-0.8*pi"
upper = "5/3*pi"
velocity_limit = 12
effort_limit = 40
actuated = true

[[body]]
name = "slide"
parent = "arm"
mass = 0.5
inertia = 0.01
joint = { type = "prismatic", axis = [0, -2], lower = 0, upper = 0.4, velocity_limit = 1.5, effort_limit = 100 }

[[body]]
name = "tool"
parent = "slide"
mass = 0.2
inertia = 0.001
[body.joint]
type = "fixed"
offset = [0, -0.1]

[[contact]]
name = "tip"
body = "tool"
position = [0, -0.05]

[[contact]]
name = "elbow"
body = "arm"
position = ["0.5 * pi", -1]

[pose.zeta]
q = { by = 1.25, shoulder = "pi/3", slide = 0.1 }
v = { bx = 0.5, bth = -1 }

[pose.alpha]
q = { by = 2 }
)";

TEST(ModelFileTest, ParsesEveryFieldOfAFullExample) {
  const ModelSpec spec = ParseModelSpec(kFullExample, "full.toml");
  EXPECT_EQ(spec.name, "full");
  EXPECT_EQ(spec.description, "every key");
  EXPECT_EQ(spec.source, "full.toml");
  EXPECT_DOUBLE_EQ(spec.gravity, 9.5);
  EXPECT_DOUBLE_EQ(spec.friction, 0.7);
  EXPECT_DOUBLE_EQ(spec.floor.height, -0.25);
  EXPECT_DOUBLE_EQ(spec.floor.slope, kPi / 36);

  ASSERT_EQ(spec.bodies.size(), 4u);
  const BodySpec& base = spec.bodies[0];
  EXPECT_EQ(base.name, "base");
  EXPECT_EQ(base.parent, "world");
  EXPECT_DOUBLE_EQ(base.mass, 5.0);
  EXPECT_DOUBLE_EQ(base.inertia, 0.5);
  EXPECT_DOUBLE_EQ(base.com.x(), 0.1);
  EXPECT_DOUBLE_EQ(base.com.y(), -0.2);
  EXPECT_EQ(base.line, 9);
  EXPECT_EQ(base.joint.type, JointType::kFloating);
  EXPECT_EQ(base.joint.name, "free");
  EXPECT_DOUBLE_EQ(base.joint.offset.x(), 0.0);
  EXPECT_DOUBLE_EQ(base.joint.offset.y(), 1.0);
  EXPECT_DOUBLE_EQ(base.joint.angle_offset, kPi / 2);
  ASSERT_EQ(base.joint.coordinates.size(), 3u);
  const std::vector<CoordinateSpec>& bc = base.joint.coordinates;
  EXPECT_EQ(bc[0].name, "bx");
  EXPECT_EQ(bc[1].name, "by");
  EXPECT_EQ(bc[2].name, "bth");
  EXPECT_FALSE(bc[0].angular);
  EXPECT_FALSE(bc[1].angular);
  EXPECT_TRUE(bc[2].angular);
  EXPECT_DOUBLE_EQ(bc[0].lower, -1.0);
  EXPECT_EQ(bc[1].lower, -kInfinity);
  EXPECT_DOUBLE_EQ(bc[2].lower, -kPi);
  EXPECT_DOUBLE_EQ(bc[0].upper, 1.5);
  EXPECT_EQ(bc[1].upper, kInfinity);
  EXPECT_DOUBLE_EQ(bc[2].upper, kPi);
  EXPECT_DOUBLE_EQ(bc[0].velocity_limit, 3.0);
  EXPECT_DOUBLE_EQ(bc[1].velocity_limit, 4.0);
  EXPECT_DOUBLE_EQ(bc[2].velocity_limit, 2 * kPi);
  EXPECT_DOUBLE_EQ(bc[0].effort_limit, 10.0);
  EXPECT_DOUBLE_EQ(bc[1].effort_limit, 20.0);
  EXPECT_DOUBLE_EQ(bc[2].effort_limit, 30.0);
  EXPECT_TRUE(bc[0].actuated);
  EXPECT_FALSE(bc[1].actuated);
  EXPECT_TRUE(bc[2].actuated);

  const BodySpec& arm = spec.bodies[1];
  EXPECT_EQ(arm.name, "arm");
  EXPECT_EQ(arm.parent, "base");
  EXPECT_DOUBLE_EQ(arm.mass, 1.5);
  EXPECT_DOUBLE_EQ(arm.inertia, 0.125);
  EXPECT_DOUBLE_EQ(arm.com.y(), -0.5);
  EXPECT_EQ(arm.line, 27);
  EXPECT_EQ(arm.joint.type, JointType::kRevolute);
  EXPECT_EQ(arm.joint.name, "shoulder");
  EXPECT_DOUBLE_EQ(arm.joint.offset.x(), 0.25);
  EXPECT_DOUBLE_EQ(arm.joint.angle_offset, -kPi / 4);
  ASSERT_EQ(arm.joint.coordinates.size(), 1u);
  const CoordinateSpec& shoulder = arm.joint.coordinates[0];
  EXPECT_EQ(shoulder.name, "shoulder");
  EXPECT_TRUE(shoulder.angular);
  EXPECT_DOUBLE_EQ(shoulder.lower, -0.8 * kPi);
  EXPECT_DOUBLE_EQ(shoulder.upper, 5.0 / 3.0 * kPi);
  EXPECT_DOUBLE_EQ(shoulder.velocity_limit, 12.0);
  EXPECT_DOUBLE_EQ(shoulder.effort_limit, 40.0);
  EXPECT_TRUE(shoulder.actuated);

  const BodySpec& slide = spec.bodies[2];
  EXPECT_EQ(slide.line, 44);
  EXPECT_EQ(slide.joint.type, JointType::kPrismatic);
  EXPECT_EQ(slide.joint.name, "slide");  // defaults to the body name
  EXPECT_DOUBLE_EQ(slide.joint.axis.x(), 0.0);
  EXPECT_DOUBLE_EQ(slide.joint.axis.y(), -2.0);
  ASSERT_EQ(slide.joint.coordinates.size(), 1u);
  EXPECT_EQ(slide.joint.coordinates[0].name, "slide");
  EXPECT_FALSE(slide.joint.coordinates[0].angular);
  EXPECT_DOUBLE_EQ(slide.joint.coordinates[0].upper, 0.4);
  EXPECT_DOUBLE_EQ(slide.joint.coordinates[0].effort_limit, 100.0);
  EXPECT_FALSE(slide.joint.coordinates[0].actuated);
  EXPECT_DOUBLE_EQ(slide.com.x(), 0.0);  // default [0, 0]
  EXPECT_DOUBLE_EQ(slide.com.y(), 0.0);

  const BodySpec& tool = spec.bodies[3];
  EXPECT_EQ(tool.joint.type, JointType::kFixed);
  EXPECT_TRUE(tool.joint.coordinates.empty());
  EXPECT_DOUBLE_EQ(tool.joint.offset.y(), -0.1);

  ASSERT_EQ(spec.contacts.size(), 2u);
  EXPECT_EQ(spec.contacts[0].name, "tip");
  EXPECT_EQ(spec.contacts[0].body, "tool");
  EXPECT_DOUBLE_EQ(spec.contacts[0].position.y(), -0.05);
  EXPECT_EQ(spec.contacts[0].line, 60);
  EXPECT_EQ(spec.contacts[1].name, "elbow");
  EXPECT_DOUBLE_EQ(spec.contacts[1].position.x(), 0.5 * kPi);
  EXPECT_DOUBLE_EQ(spec.contacts[1].position.y(), -1.0);
  EXPECT_EQ(spec.contacts[1].line, 65);

  // Poses keep the order of the file, not the alphabetical one.
  ASSERT_EQ(spec.poses.size(), 2u);
  const PoseSpec& zeta = spec.poses[0];
  EXPECT_EQ(zeta.name, "zeta");
  EXPECT_EQ(zeta.line, 70);
  EXPECT_EQ(spec.poses[1].name, "alpha");
  EXPECT_EQ(spec.poses[1].line, 74);
  auto value = [](const std::vector<std::pair<std::string, double>>& values,
                  const std::string& name) {
    for (const auto& [n, v] : values) {
      if (n == name) return v;
    }
    return std::nan("");
  };
  EXPECT_EQ(zeta.positions.size(), 3u);
  EXPECT_DOUBLE_EQ(value(zeta.positions, "by"), 1.25);
  EXPECT_DOUBLE_EQ(value(zeta.positions, "shoulder"), kPi / 3);
  EXPECT_DOUBLE_EQ(value(zeta.positions, "slide"), 0.1);
  EXPECT_EQ(zeta.velocities.size(), 2u);
  EXPECT_DOUBLE_EQ(value(zeta.velocities, "bx"), 0.5);
  EXPECT_DOUBLE_EQ(value(zeta.velocities, "bth"), -1.0);

  // The spec builds a model whose first pose is "zeta".
  const auto model = ParseModel(kFullExample, "full.toml");
  EXPECT_EQ(model->dof(), 5);
  EXPECT_EQ(model->actuated_count(), 3);
  EXPECT_EQ(model->poses().front().name, "zeta");
  EXPECT_DOUBLE_EQ(model->poses().front().q[model->FindCoordinate("by")], 1.25);
}

TEST(ModelFileTest, AppliesDefaults) {
  const ModelSpec spec = ParseModelSpec(R"(name = "minimal"
[[body]]
name = "b"
parent = "world"
mass = 1
inertia = 1
joint = { type = "floating" }
)",
                                        "minimal.toml");
  EXPECT_EQ(spec.description, "");
  EXPECT_DOUBLE_EQ(spec.gravity, 9.81);
  EXPECT_DOUBLE_EQ(spec.friction, 1.0);
  EXPECT_DOUBLE_EQ(spec.floor.height, 0.0);
  EXPECT_DOUBLE_EQ(spec.floor.slope, 0.0);
  ASSERT_EQ(spec.bodies.size(), 1u);
  const JointSpec& joint = spec.bodies[0].joint;
  EXPECT_EQ(joint.name, "b");
  EXPECT_TRUE(joint.offset.isZero());
  EXPECT_DOUBLE_EQ(joint.angle_offset, 0.0);
  ASSERT_EQ(joint.coordinates.size(), 3u);
  const char* names[] = {"x", "y", "theta"};
  for (int i = 0; i < 3; ++i) {
    const CoordinateSpec& c = joint.coordinates[i];
    EXPECT_EQ(c.name, names[i]);
    EXPECT_EQ(c.lower, -kInfinity);
    EXPECT_EQ(c.upper, kInfinity);
    EXPECT_EQ(c.velocity_limit, kInfinity);
    EXPECT_EQ(c.effort_limit, kInfinity);
    EXPECT_FALSE(c.actuated);
  }
  EXPECT_TRUE(spec.contacts.empty());
  EXPECT_TRUE(spec.poses.empty());
}

// The annotated example at the top of model_file.h is a valid model file.
TEST(ModelFileTest, HeaderExampleIsAValidModel) {
  std::ifstream in(std::string(WORKBENCH_TEST_SOURCE_DIR) +
                   "/workbench/model/model_file.h");
  ASSERT_TRUE(in.good());
  std::string line;
  std::string example;
  bool inside = false;
  while (std::getline(in, line)) {
    if (line.rfind("//   name = ", 0) == 0) inside = true;
    if (!inside) continue;
    if (line.rfind("//", 0) != 0 || line.rfind("// Joints:", 0) == 0) break;
    size_t strip = 2;
    while (strip < line.size() && strip < 5 && line[strip] == ' ') ++strip;
    example += line.substr(strip) + "\n";
  }
  ASSERT_FALSE(example.empty());
  const auto model = ParseModel(example, "model_file.h");
  EXPECT_EQ(model->name(), "hopper");
  EXPECT_EQ(model->dof(), 4);
  EXPECT_EQ(model->actuated_count(), 1);
  EXPECT_EQ(model->contact_count(), 1);
  ASSERT_EQ(model->poses().size(), 1u);
  EXPECT_DOUBLE_EQ(model->poses()[0].q[2], kPi / 8);
}

TEST(ModelFileTest, PiExpressionsEvaluate) {
  struct Case {
    const char* text;
    double value;
  };
  const Case cases[] = {
      {"pi", kPi},
      {"-pi/4", -kPi / 4},
      {"0.8*pi", 0.8 * kPi},
      {"5/3*pi", 5.0 / 3.0 * kPi},
      {"0.25 * pi", 0.25 * kPi},
      {"  pi  ", kPi},
      {"+pi/2", kPi / 2},
      {"2", 2.0},
      {"-1.5e-1", -0.15},
      {"pi*pi", kPi * kPi},
      {"1/4/2", 0.125},
      {"3.", 3.0},
      {".5*pi", 0.5 * kPi},
      {"2E2", 200.0},
  };
  for (const Case& c : cases) {
    const std::optional<double> value = ParsePiExpression(c.text);
    ASSERT_TRUE(value.has_value()) << c.text;
    EXPECT_NEAR(*value, c.value, 1e-15 * std::max(1.0, std::abs(c.value)))
        << c.text;
  }
}

TEST(ModelFileTest, PiExpressionsRejectOtherText) {
  const char* bad[] = {"",      " ",   "heavy", "pi/",   "*pi",  "--pi",
                       "pi pi", "2pi", "pie",   "pi-1",  "(pi)", "pi^2",
                       "inf",   "nan", "-inf",  "0x10",  "1/0",  "1e400",
                       ".",     "1e",  "-",     "pi/-4", "2 * ", "1,5"};
  for (const char* text : bad) {
    EXPECT_FALSE(ParsePiExpression(text).has_value()) << "'" << text << "'";
  }
}

// One bad model file: the message must name the file, the line and the key.
struct BadInput {
  const char* label;
  const char* text;
  int line;          // expected line, 0 for none
  const char* key;   // expected key (substring), "" for none
  const char* what;  // a word of the explanation
};

constexpr const char* kBody = R"(name = "m"
[[body]]
name = "b"
parent = "world"
mass = 1
inertia = 0.1
com = [0, -0.5]
[body.joint]
type = "revolute"
)";

std::string WithBody(const std::string& extra) { return kBody + extra; }

const BadInput kBadInputs[] = {
    {"MalformedToml", "name = \"m\"\n[[body]]\nmass = 1.0.0\n", 3, "mass",
     "TOML"},
    {"UnterminatedString", "name = \"m\n", 1, "name", "TOML"},
    {"UnclosedHeader", "name = \"m\"\n\n[[body]\n", 3, "[[body]", "TOML"},
    {"DuplicateTomlKey", "name = \"m\"\nname = \"n\"\n", 2, "name", "TOML"},
    {"UnknownTopLevelKey", "name = \"m\"\ngravty = 9.81\n", 2, "gravty",
     "unknown key"},
    {"UnknownBodyKey",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 1\nmas = 1\n[body.joint]\ntype = \"revolute\"\n",
     7, "body.b.mas", "expected one of"},
    {"MissingModelName", "[[body]]\n", 1, "name", "missing"},
    {"NoBody", "name = \"m\"\n", 1, "body", "[[body]]"},
    {"BodyNotArray", "name = \"m\"\n[body]\nname = \"b\"\n", 2, "body",
     "array of tables"},
    {"MissingBodyName",
     "name = \"m\"\n[[body]]\nparent = \"world\"\nmass = 1\ninertia = 1\n", 2,
     "body[0].name", "missing"},
    {"MissingParent",
     "name = \"m\"\n[[body]]\nname = \"b\"\nmass = 1\ninertia = 1\n", 2,
     "body.b.parent", "missing"},
    {"MissingMass",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\n"
     "inertia = 1\n",
     2, "body.b.mass", "missing"},
    {"MissingInertia",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 1\n", 2,
     "body.b.inertia", "missing"},
    {"MissingJoint",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 1\n",
     2, "body.b.joint", "missing"},
    {"MissingJointType",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 1\n[body.joint]\nname = \"j\"\n",
     7, "body.b.joint.type", "missing"},
    {"NegativeMass",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = -2\n"
     "inertia = 1\n[body.joint]\ntype = \"revolute\"\n",
     5, "body.b.mass", "non-negative"},
    {"NegativeInertia",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 2\n"
     "inertia = -1\n[body.joint]\ntype = \"revolute\"\n",
     6, "body.b.inertia", "non-negative"},
    {"ParentDoesNotExist",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"ghost\"\nmass = 1\n"
     "inertia = 1\n[body.joint]\ntype = \"revolute\"\n",
     4, "body.b.parent", "ghost"},
    {"ParentCycle",
     "name = \"m\"\n[[body]]\nname = \"a\"\nparent = \"b\"\nmass = 1\n"
     "inertia = 1\njoint = { type = \"revolute\" }\n[[body]]\nname = \"b\"\n"
     "parent = \"a\"\nmass = 1\ninertia = 1\n"
     "joint = { type = \"revolute\", name = \"jb\" }\n",
     4, "body.a.parent", "loop"},
    {"NanMass",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = nan\n"
     "inertia = 1\n[body.joint]\ntype = \"revolute\"\n",
     5, "body.b.mass", "nan"},
    {"NanInArray",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 1\ncom = [0, nan]\n[body.joint]\ntype = \"revolute\"\n",
     7, "body.b.com[1]", "nan"},
    {"InfiniteOffset", "", 10, "body.b.joint.offset[0]", "finite"},
    {"LowerAboveUpper", "", 11, "body.b.joint.upper", "lower <= upper"},
    {"LowerIsInfinity", "", 10, "body.b.joint.lower", "below inf"},
    {"WrongTypeMass",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\n"
     "mass = \"heavy\"\ninertia = 1\n[body.joint]\ntype = \"revolute\"\n",
     5, "body.b.mass", "number"},
    {"WrongTypeName", "name = 5\n", 1, "name", "string"},
    {"WrongTypeActuated", "", 10, "body.b.joint.actuated", "true or false"},
    {"WrongTypeCom",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 1\ncom = 0.5\n[body.joint]\ntype = \"revolute\"\n",
     7, "body.b.com", "array of 2"},
    {"WrongArrayLength",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 1\ncom = [0, 1, 2]\n[body.joint]\ntype = \"revolute\"\n",
     7, "body.b.com", "3 element"},
    {"WrongFloatingArrayLength",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 1\n[body.joint]\ntype = \"floating\"\nlower = [0, 1]\n",
     9, "body.b.joint.lower", "array of 3"},
    {"ScalarLimitOnFloating",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 1\n[body.joint]\ntype = \"floating\"\nactuated = true\n",
     9, "body.b.joint.actuated", "array of 3"},
    {"ArrayLimitOnRevolute", "", 10, "body.b.joint.upper", "single value"},
    {"UnknownJointType",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 1\n[body.joint]\ntype = \"ball\"\n",
     8, "body.b.joint.type", "floating, revolute, prismatic or fixed"},
    {"AxisOnRevolute", "", 10, "body.b.joint.axis", "unknown key"},
    {"LimitOnFixed",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 1\njoint = { type = \"revolute\" }\n[[body]]\nname = \"c\"\n"
     "parent = \"b\"\nmass = 1\ninertia = 1\n[body.joint]\ntype = \"fixed\"\n"
     "upper = 1\n",
     15, "body.c.joint.upper", "unknown key"},
    {"BadPiExpression", "", 10, "body.b.joint.angle_offset", "pi/"},
    {"BadPiExpressionInLimit", "", 10, "body.b.joint.lower", "2 pie"},
    {"PoseUnknownCoordinate", "", 11, "pose.up.q.elbow", "unknown coordinate"},
    {"PoseNotInlineTable", "", 11, "pose.up.q", "inline table"},
    {"PoseUnknownKey", "", 11, "pose.up.qd", "unknown key"},
    {"DuplicateBody",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 1\njoint = { type = \"revolute\" }\n[[body]]\nname = \"b\"\n"
     "parent = \"world\"\nmass = 1\ninertia = 1\n"
     "joint = { type = \"revolute\", name = \"j2\" }\n",
     9, "body.b.name", "duplicate"},
    {"DuplicateCoordinate",
     "name = \"m\"\n[[body]]\nname = \"a\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 1\njoint = { type = \"floating\" }\n[[body]]\nname = \"b\"\n"
     "parent = \"world\"\nmass = 1\ninertia = 1\n"
     "joint = { type = \"floating\" }\n",
     13, "body.b.joint.coordinates", "duplicate coordinate name 'x'"},
    {"DuplicateContact", "", 20, "contact.tip.name", "duplicate"},
    {"ContactOnMissingBody", "", 12, "contact.tip.body", "unknown body"},
    {"ContactWithoutBody", "", 10, "contact.tip.body", "missing"},
    {"FloatingUnderBody",
     "name = \"m\"\n[[body]]\nname = \"a\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 1\njoint = { type = \"revolute\" }\n[[body]]\nname = \"b\"\n"
     "parent = \"a\"\nmass = 1\ninertia = 1\n"
     "joint = { type = \"floating\" }\n",
     13, "body.b.joint.type", "parent 'world'"},
    {"NegativeFriction", "name = \"m\"\nfriction = -0.5\n", 2, "friction",
     "non-negative"},
    {"SteepFloor", "name = \"m\"\n[floor]\nslope = \"pi/2\"\n", 3,
     "floor.slope", "(-pi/2, pi/2)"},
    {"UnknownFloorKey", "name = \"m\"\n[floor]\nheigth = 1\n", 3,
     "floor.heigth", "height, slope"},
    {"OnlyFixedJoints",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 1\njoint = { type = \"fixed\" }\n",
     2, "body.b.joint.type", "moving joint"},
    {"MasslessJoint",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 0\n"
     "inertia = 0\njoint = { type = \"revolute\" }\n",
     2, "body.b.mass", "moves no mass"},
    {"SingularMassMatrix",
     "name = \"m\"\n[[body]]\nname = \"b\"\nparent = \"world\"\nmass = 1\n"
     "inertia = 0\njoint = { type = \"revolute\" }\n",
     2, "body", "singular"},
    {"ZeroVelocityLimit", "", 10, "body.b.joint.velocity_limit", "positive"},
    {"NegativeEffortLimit", "", 10, "body.b.joint.effort_limit",
     "non-negative"},
    {"InvalidUtf8", "name = \"\xff\"\n", 1, "name", "TOML"},
    {"EmptyFile", "", 1, "name", "missing"},
};

// Cases built on kBody (lines 1-9 are the body, extra text starts at 10).
std::string TextOf(const BadInput& c) {
  const std::string label = c.label;
  if (label == "InfiniteOffset") return WithBody("offset = [inf, 0]\n");
  if (label == "LowerAboveUpper") return WithBody("lower = 1\nupper = -1\n");
  if (label == "LowerIsInfinity") return WithBody("lower = inf\n");
  if (label == "WrongTypeActuated") return WithBody("actuated = \"yes\"\n");
  if (label == "ArrayLimitOnRevolute") return WithBody("upper = [1]\n");
  if (label == "AxisOnRevolute") return WithBody("axis = [1, 0]\n");
  if (label == "BadPiExpression") return WithBody("angle_offset = \"pi/\"\n");
  if (label == "BadPiExpressionInLimit") {
    return WithBody("lower = \"2 pie\"\n");
  }
  if (label == "PoseUnknownCoordinate") {
    return WithBody("[pose.up]\nq = { b = 1, elbow = 2 }\n");
  }
  if (label == "PoseNotInlineTable") return WithBody("[pose.up]\nq = 3\n");
  if (label == "PoseUnknownKey") return WithBody("[pose.up]\nqd = {}\n");
  if (label == "DuplicateContact") {
    return WithBody(
        "[[contact]]\nname = \"tip\"\nbody = \"b\"\nposition = [0, 1]\n\n"
        "[[contact]]\nname = \"foot\"\nbody = \"b\"\nposition = [0, 1]\n"
        "[[contact]]\nname = \"tip\"\nbody = \"b\"\nposition = [0, 1]\n");
  }
  if (label == "ContactOnMissingBody") {
    return WithBody("[[contact]]\nname = \"tip\"\nbody = \"c\"\n");
  }
  if (label == "ContactWithoutBody") {
    return WithBody("[[contact]]\nname = \"tip\"\nposition = [0, 1]\n");
  }
  if (label == "ZeroVelocityLimit") return WithBody("velocity_limit = 0\n");
  if (label == "NegativeEffortLimit") return WithBody("effort_limit = -1\n");
  return c.text;
}

void PrintTo(const BadInput& c, std::ostream* os) { *os << c.label; }

class ModelFileBadInputTest : public ::testing::TestWithParam<BadInput> {};

TEST_P(ModelFileBadInputTest, ThrowsOneLineNamingFileLineAndKey) {
  const BadInput& c = GetParam();
  const std::string text = TextOf(c);
  try {
    ParseModel(text, "bad_model.toml");
    FAIL() << c.label << ": no InputError for\n" << text;
  } catch (const InputError& e) {
    const std::string message = e.what();
    SCOPED_TRACE(message);
    RecordProperty("message", message);
    EXPECT_EQ(message.find('\n'), std::string::npos);
    EXPECT_EQ(message.find('\r'), std::string::npos);
    const std::string location =
        "bad_model.toml:" + std::to_string(c.line) + ": ";
    EXPECT_EQ(message.rfind(location, 0), 0u) << "expected " << location;
    EXPECT_NE(message.find(std::string("key '") + c.key), std::string::npos)
        << "expected key " << c.key;
    EXPECT_NE(message.find(c.what), std::string::npos)
        << "expected '" << c.what << "'";
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, ModelFileBadInputTest, ::testing::ValuesIn(kBadInputs),
    [](const ::testing::TestParamInfo<BadInput>& param_info) {
      return std::string(param_info.param.label);
    });

TEST(ModelFileTest, BadInputCasesAreMany) {
  EXPECT_GE(sizeof(kBadInputs) / sizeof(kBadInputs[0]), 12u);
}

class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("model_file_test_" + std::to_string(::getpid()) + "_" +
             std::to_string(counter_++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code error;
    std::filesystem::remove_all(path_, error);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  static inline int counter_ = 0;
  std::filesystem::path path_;
};

void WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

TEST(ModelFileTest, LoadModelSpecNamesAMissingFile) {
  TempDir dir;
  const std::string path = (dir.path() / "absent.toml").string();
  try {
    LoadModelSpec(path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind(path + ": ", 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
  EXPECT_THROW(LoadModelSpec(dir.path().string()), InputError);  // a dir
  EXPECT_THROW(LoadModel(path), InputError);
  EXPECT_THROW(LoadModel("no_such_shipped_model"), InputError);
}

TEST(ModelFileTest, LoadModelReadsAFileAndReportsItsPath) {
  TempDir dir;
  const std::string path = (dir.path() / "one.toml").string();
  WriteFile(path, kBody);
  const auto model = LoadModel(path);
  EXPECT_EQ(model->source(), path);
  EXPECT_EQ(model->dof(), 1);

  WriteFile(path, WithBody("lower = 2\nupper = 1\n"));
  try {
    LoadModel(path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ":11: ", 0), 0u) << e.what();
  }
}

TEST(ModelFileTest, ResolvesShippedNamesInTheDataDirectory) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "workbench" / "models");
  WriteFile(dir.path() / "workbench" / "models" / "zz.toml",
            "name = \"zz\"\n[[body]]\nname = \"b\"\nparent = \"world\"\n"
            "mass = 2\ninertia = 1\njoint = { type = \"revolute\" }\n");
  WriteFile(dir.path() / "workbench" / "models" / "aa.toml", kBody);
  WriteFile(dir.path() / "workbench" / "models" / "notes.txt", "not a model");
  const char* old = std::getenv("WORKBENCH_DATA_DIR");
  const std::string saved = old != nullptr ? old : "";
  ::setenv("WORKBENCH_DATA_DIR", dir.path().c_str(), 1);
  EXPECT_EQ(DataDirectory(), dir.path().string());
  EXPECT_EQ(ShippedModelNames(), (std::vector<std::string>{"aa", "zz"}));
  EXPECT_EQ(ResolveShippedFile("models", "zz", ".toml"),
            (dir.path() / "workbench" / "models" / "zz.toml").string());
  EXPECT_EQ(ResolveShippedFile("models", "zz.toml", ".toml"),
            (dir.path() / "workbench" / "models" / "zz.toml").string());
  EXPECT_DOUBLE_EQ(LoadModel("zz")->total_mass(), 2.0);
  {
    // A folder named like a shipped file in the working folder does not
    // hide it; a folder named like nothing shipped is returned, for its
    // reader to refuse.
    const std::filesystem::path cwd = std::filesystem::current_path();
    std::filesystem::create_directories(dir.path() / "run" / "zz");
    std::filesystem::create_directories(dir.path() / "run" / "yy");
    std::filesystem::current_path(dir.path() / "run");
    EXPECT_EQ(ResolveShippedFile("models", "zz", ".toml"),
              (dir.path() / "workbench" / "models" / "zz.toml").string());
    EXPECT_EQ(ResolveShippedFile("models", "yy", ".toml"), "yy");
    std::filesystem::current_path(cwd);
  }
  try {
    ResolveShippedFile("models", "pendulum", ".toml");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("pendulum: ", 0), 0u) << message;
    EXPECT_NE(message.find("aa, zz"), std::string::npos) << message;
  }
  if (old != nullptr) {
    ::setenv("WORKBENCH_DATA_DIR", saved.c_str(), 1);
  } else {
    ::unsetenv("WORKBENCH_DATA_DIR");
  }
  EXPECT_EQ(DataDirectory(),
            old != nullptr ? saved : WORKBENCH_TEST_SOURCE_DIR);
}

TEST(ModelFileTest, EveryShippedModelLoads) {
  const std::vector<std::string> names = ShippedModelNames();
  ASSERT_FALSE(names.empty());
  EXPECT_TRUE(std::is_sorted(names.begin(), names.end()));
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    std::shared_ptr<const MultibodyModel> model;
    ASSERT_NO_THROW(model = LoadModel(name));
    EXPECT_EQ(model->name(), name);
    EXPECT_GT(model->dof(), 0);
    EXPECT_GT(model->total_mass(), 0.0);
    EXPECT_FALSE(model->poses().empty());
    // Every pose lies within the position limits.
    for (const MultibodyModel::Pose& pose : model->poses()) {
      EXPECT_TRUE((pose.q.array() >= model->PositionLower().array()).all())
          << pose.name;
      EXPECT_TRUE((pose.q.array() <= model->PositionUpper().array()).all())
          << pose.name;
    }
  }
}

TEST(ModelFileTest, PendulumMatchesItsDescription) {
  const auto model = LoadModel("pendulum");
  ASSERT_EQ(model->dof(), 1);
  ASSERT_EQ(model->actuated_count(), 1);
  const MultibodyModel::Body& rod = model->bodies()[0];
  EXPECT_DOUBLE_EQ(rod.mass, 1.0);
  EXPECT_NEAR(rod.inertia, 1.0 / 12.0, 1e-15);
  EXPECT_DOUBLE_EQ(rod.com.y(), -0.5);
  EXPECT_DOUBLE_EQ(model->EffortLimit()[0], 10.0);
  EXPECT_DOUBLE_EQ(model->VelocityLimit()[0], 20.0);
  EXPECT_EQ(model->PositionLower()[0], -kInfinity);
  ASSERT_NE(model->FindPose("hanging"), nullptr);
  ASSERT_NE(model->FindPose("horizontal"), nullptr);
  EXPECT_DOUBLE_EQ(model->FindPose("horizontal")->q[0], kPi / 2);
  // Tip 0.5 m above the floor at rest; CoM half a rod below the pivot.
  const Eigen::VectorXd q = model->FindPose("hanging")->q;
  EXPECT_NEAR(Gap<double>(*model, q)[0], 0.5, 1e-12);
  // Pivot inertia m L^2 / 3.
  EXPECT_NEAR(MassMatrix<double>(*model, q)(0, 0), 1.0 / 3.0, 1e-12);
  // Horizontal: the CoM is 0.5 m out along +x.
  const Vector2<double> com =
      CenterOfMass<double>(*model, model->FindPose("horizontal")->q);
  EXPECT_NEAR(com.x(), 0.5, 1e-12);
  EXPECT_NEAR(com.y(), 0.0, 1e-12);
}

TEST(ModelFileTest, MonopedStandsOnItsFoot) {
  const auto model = LoadModel("monoped");
  EXPECT_EQ(model->dof(), 5);
  EXPECT_EQ(model->actuated_count(), 2);
  EXPECT_DOUBLE_EQ(model->total_mass(), 13.0);
  const MultibodyModel::Pose* standing = model->FindPose("standing");
  ASSERT_NE(standing, nullptr);
  const Eigen::VectorXd gap = Gap<double>(*model, standing->q);
  EXPECT_NEAR(gap[model->FindContact("foot")], 0.0, 1e-12);
  EXPECT_NEAR(gap[model->FindContact("knee_contact")], 0.5, 1e-12);
  EXPECT_EQ(model->coordinates()[model->FindCoordinate("knee")].upper, 0.0);
  EXPECT_LT(model->coordinates()[model->FindCoordinate("knee")].lower, 0.0);
  for (int j = 0; j < model->actuated_count(); ++j) {
    EXPECT_DOUBLE_EQ(model->EffortLimit()[j], 100.0);
  }
}

}  // namespace
}  // namespace workbench
