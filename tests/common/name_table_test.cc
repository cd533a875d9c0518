// NameTable: names both ways, the accepted list in table order, and the
// tables of the task file agree with what it parses.

#include "workbench/common/name_table.h"

#include <gtest/gtest.h>

#include "workbench/task/task.h"

namespace workbench {
namespace {

enum class Color { kRed, kGreen, kBlue };

TEST(NameTableTest, NamesBothWays) {
  const NameTable<Color> table(
      {{Color::kRed, "red"}, {Color::kGreen, "green"}});
  EXPECT_STREQ(table.Name(Color::kGreen), "green");
  EXPECT_STREQ(table.Name(Color::kBlue), "unknown");
  EXPECT_STREQ(table.Name(Color::kBlue, "none"), "none");
  EXPECT_EQ(table.Find("red"), Color::kRed);
  EXPECT_FALSE(table.Find("Red").has_value());
  EXPECT_EQ(table.Names(), (std::vector<std::string>{"red", "green"}));
  EXPECT_EQ(table.Joined(), "red, green");
  EXPECT_EQ(table.Joined(" | "), "red | green");
}

TEST(NameTableTest, TaskFileTablesParse) {
  for (const std::string& name : DynamicsFormNames().Names()) {
    const TaskSpec task = ParseTask(
        "name = \"t\"\nmodel = \"double_integrator\"\n[horizon]\n"
        "duration = 1.0\n[mesh]\nform = \"" +
            name + "\"\n",
        "t.toml");
    EXPECT_STREQ(DynamicsFormNames().Name(task.transcription.form),
                 name.c_str());
  }
  EXPECT_EQ(GuessMethodNames().Joined(), "linear, hold, file, physics");
  EXPECT_EQ(GuessControllerNames().Joined(), "passive, pd");
}

}  // namespace
}  // namespace workbench
