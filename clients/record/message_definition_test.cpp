#include "clients/record/message_definition.h"

#include <map>
#include <string>

#include <gtest/gtest.h>

#include "clients/record/message_texts.h"

namespace xhmap::record {
namespace {

const std::string kSeparator(80, '=');

TEST(MessageDependenciesTest, FindsFieldTypesAndQualifiesThemWithThePackage) {
  const std::string text =
      "# a comment\n"
      "std_msgs/Header header\n"
      "MapMetaData info  # same package\n"
      "int8[] data\n"
      "byte OK=0\n"
      "geometry_msgs/Point[4] corners\n"
      "string<=8 short_name\n";
  EXPECT_EQ(
      MessageDependencies(text, "nav_msgs"),
      (std::set<std::string>{"geometry_msgs/Point", "nav_msgs/MapMetaData", "std_msgs/Header"}));
}

// The layout rosbag2 writes: dependencies depth first, sorted at each
// level, each once, after a blank line, the separator and "MSG: pkg/Type".
TEST(FullMessageDefinitionTest, ConcatenatesDependenciesAsRosbag2Does) {
  const std::map<std::string, std::string> texts = {
      {"a/Top", "b/Mid mid\nc/Leaf leaf\n"},
      {"b/Mid", "c/Leaf leaf\nLocal local\n"},
      {"b/Local", "int32 x\n"},
      {"c/Leaf", "float64 y\n"},
  };
  const auto lookup = [&](const std::string& type) -> const std::string* {
    const auto it = texts.find(type);
    return it == texts.end() ? nullptr : &it->second;
  };
  EXPECT_EQ(FullMessageDefinition("a/msg/Top", lookup),
            "b/Mid mid\nc/Leaf leaf\n"
            "\n" +
                kSeparator +
                "\nMSG: b/Mid\n"
                "c/Leaf leaf\nLocal local\n"
                "\n" +
                kSeparator +
                "\nMSG: b/Local\n"
                "int32 x\n"
                "\n" +
                kSeparator +
                "\nMSG: c/Leaf\n"
                "float64 y\n");
}

TEST(FullMessageDefinitionTest, TheGridCarriesEveryTypeItUses) {
  const std::string full = FullMessageDefinition("nav_msgs/msg/OccupancyGrid");
  EXPECT_EQ(full.rfind("std_msgs/Header header\nMapMetaData info\nint8[] data\n", 0), 0u) << full;
  for (const char* type :
       {"nav_msgs/MapMetaData", "std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Pose",
        "geometry_msgs/Point", "geometry_msgs/Quaternion"}) {
    EXPECT_NE(full.find("\n" + kSeparator + "\nMSG: " + type + "\n"), std::string::npos) << type;
  }
}

TEST(FullMessageDefinitionTest, EveryBuiltInTypeResolves) {
  for (const auto& [type, text] : BuiltInMessageTexts()) {
    EXPECT_NO_THROW(FullMessageDefinition(type)) << type;
    EXPECT_FALSE(text.empty()) << type;
  }
  EXPECT_GE(BuiltInMessageTexts().size(), 18u);
}

TEST(FullMessageDefinitionTest, AnUnknownTypeIsNamed) {
  try {
    FullMessageDefinition("nope_msgs/msg/Nothing");
    FAIL() << "no error";
  } catch (const UnknownMessageType& e) {
    EXPECT_NE(std::string(e.what()).find("nope_msgs/Nothing"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace xhmap::record
