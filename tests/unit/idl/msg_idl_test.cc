// The ROS 2 .msg definitions in idl/pilesafe_msgs/msg must describe the same types as the IDL
// that fastddsgen compiles: same fields, same order, same types, same constants; and the ROS 2
// package around them (package.xml, CMakeLists.txt) must build every one of them.
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;
const fs::path kMsgDir = fs::path(PILESAFE_IDL_DIR) / "pilesafe_msgs" / "msg";

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// "type name" for each field, and "NAME=value" for each constant, in order.
struct Definition {
  std::vector<std::string> fields;
  std::vector<std::string> constants;
};

// ROS 2 field type → IDL type.
std::string IdlType(std::string type) {
  static const std::map<std::string, std::string> kPrimitives = {
      {"float64", "double"}, {"bool", "boolean"}, {"string", "string"}, {"uint8", "uint8"},  {"uint32", "uint32"},
      {"uint64", "uint64"},  {"int32", "int32"},  {"uint16", "uint16"}, {"float32", "float"}};
  const bool sequence = type.ends_with("[]");
  if (sequence) type.resize(type.size() - 2);
  std::string array;  // "[36]": a fixed-size array
  if (const auto bracket = type.find('['); bracket != std::string::npos) {
    array = type.substr(bracket);
    type.resize(bracket);
  }
  std::string idl;
  if (const auto it = kPrimitives.find(type); it != kPrimitives.end()) {
    idl = it->second;
  } else {
    const auto slash = type.find('/');
    idl = type.substr(0, slash) + "::msg::" + type.substr(slash + 1);
  }
  return (sequence ? "sequence<" + idl + ">" : idl) + array;
}

Definition ParseMsg(const fs::path& path) {
  Definition d;
  std::istringstream in(Slurp(path));
  std::string line;
  const std::regex constant(R"(^\s*(\w+)\s+(\w+)\s*=\s*(\S+))"), field(R"(^\s*(\S+)\s+(\w+)\s*$)");
  std::smatch m;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find('#'));
    if (std::regex_search(line, m, constant)) {
      d.constants.push_back(m[2].str() + "=" + m[3].str());
    } else if (std::regex_search(line, m, field)) {
      d.fields.push_back(IdlType(m[1]) + " " + m[2].str());
    }
  }
  return d;
}

Definition ParseIdl(const fs::path& path, const std::string& name) {
  Definition d;
  std::string text = Slurp(path);
  text = std::regex_replace(text, std::regex("//[^\n]*"), "");
  std::smatch m;
  if (std::regex_search(text, m, std::regex("module " + name + "_Constants\\s*\\{([^}]*)\\}"))) {
    const std::string body = m[1];
    const std::regex constant(R"(const\s+\w+\s+(\w+)\s*=\s*([^;]+);)");
    for (auto it = std::sregex_iterator(body.begin(), body.end(), constant); it != std::sregex_iterator(); ++it) {
      d.constants.push_back((*it)[1].str() + "=" + (*it)[2].str());
    }
  }
  if (std::regex_search(text, m, std::regex("struct " + name + "\\s*\\{([^}]*)\\}"))) {
    const std::string body = m[1];
    const std::regex field(R"(([\w:<>]+)\s+(\w+)\s*(\[\d+\])?\s*;)");
    for (auto it = std::sregex_iterator(body.begin(), body.end(), field); it != std::sregex_iterator(); ++it) {
      d.fields.push_back((*it)[1].str() + (*it)[3].str() + " " + (*it)[2].str());
    }
  }
  return d;
}

TEST(MsgIdlTest, EveryMsgMatchesItsIdl) {
  int checked = 0;
  for (const auto& entry : fs::directory_iterator(kMsgDir)) {
    if (entry.path().extension() != ".idl") continue;
    const std::string name = entry.path().stem();
    SCOPED_TRACE(name);
    const fs::path msg = kMsgDir / (name + ".msg");
    ASSERT_TRUE(fs::exists(msg)) << "no " << msg;
    const Definition from_idl = ParseIdl(entry.path(), name);
    const Definition from_msg = ParseMsg(msg);
    EXPECT_FALSE(from_idl.fields.empty());
    EXPECT_EQ(from_msg.fields, from_idl.fields);
    EXPECT_EQ(from_msg.constants, from_idl.constants);
    ++checked;
  }
  EXPECT_EQ(checked, 15);
}

// The ROS 2 types pilesafe copies (std_msgs, geometry_msgs, ...) have .msg twins too, which
// MCAP exports give as the ros2msg schemas of their channels.
TEST(MsgIdlTest, EveryCopiedRos2TypeHasAMatchingMsgTwin) {
  int checked = 0;
  for (const auto& package : fs::directory_iterator(PILESAFE_IDL_DIR)) {
    if (!fs::is_directory(package.path() / "msg") || package.path().filename() == "pilesafe_msgs") continue;
    for (const auto& entry : fs::directory_iterator(package.path() / "msg")) {
      if (entry.path().extension() != ".idl") continue;
      const std::string name = entry.path().stem();
      SCOPED_TRACE(package.path().filename().string() + "/" + name);
      const fs::path msg = entry.path().parent_path() / (name + ".msg");
      ASSERT_TRUE(fs::exists(msg)) << "no " << msg;
      const Definition from_idl = ParseIdl(entry.path(), name);
      EXPECT_FALSE(from_idl.fields.empty());
      EXPECT_EQ(ParseMsg(msg).fields, from_idl.fields);
      EXPECT_EQ(ParseMsg(msg).constants, from_idl.constants);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 17);
}

// Changing the types (docs/interfaces.md): fields are appended, never removed, reordered or
// retyped, so each type's fields at version 1 are the start of its fields now.
TEST(MsgIdlTest, EveryTypeKeepsItsVersion1FieldsInOrder) {
  std::istringstream baseline(Slurp(kMsgDir.parent_path() / "interface_v1.txt"));
  std::string line;
  int checked = 0;
  while (std::getline(baseline, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto colon = line.find(':');
    const std::string name = line.substr(0, colon);
    SCOPED_TRACE(name);
    std::vector<std::string> v1;
    std::istringstream fields(line.substr(colon + 1));
    std::string field;
    while (std::getline(fields, field, ';')) v1.push_back(field.substr(field.find_first_not_of(' ')));
    const Definition now = ParseIdl(kMsgDir / (name + ".idl"), name);
    ASSERT_GE(now.fields.size(), v1.size());
    EXPECT_EQ(std::vector<std::string>(now.fields.begin(), now.fields.begin() + v1.size()), v1);
    ++checked;
  }
  EXPECT_EQ(checked, 15);
}

// The ROS 2 package: rosidl_generate_interfaces names exactly the .msg files, and both its
// DEPENDENCIES and package.xml's <depend>s are exactly the other packages the messages use.
TEST(MsgIdlTest, TheRos2PackageBuildsEveryMessageWithTheDependenciesItUses) {
  const fs::path package = kMsgDir.parent_path();
  std::set<std::string> messages;
  std::set<std::string> used;  // packages other than pilesafe_msgs that a field's type names
  const std::regex type_of_field(R"(^([a-z_]+)/[A-Z]\w*)");
  for (const auto& entry : fs::directory_iterator(kMsgDir)) {
    if (entry.path().extension() != ".msg") continue;
    messages.insert("msg/" + entry.path().filename().string());
    std::istringstream lines(Slurp(entry.path()));
    std::string line;
    std::smatch m;
    while (std::getline(lines, line)) {
      if (std::regex_search(line, m, type_of_field) && m[1] != "pilesafe_msgs") used.insert(m[1]);
    }
  }
  ASSERT_EQ(messages.size(), 15u);
  EXPECT_EQ(used, (std::set<std::string>{"builtin_interfaces", "geometry_msgs", "std_msgs"}));

  const std::string cmake = Slurp(package / "CMakeLists.txt");
  const auto begin = cmake.find("rosidl_generate_interfaces(${PROJECT_NAME}");
  ASSERT_NE(begin, std::string::npos);
  const std::string call = cmake.substr(begin, cmake.find(')', begin) - begin);
  std::set<std::string> listed;
  const std::regex quoted("\"(msg/[A-Za-z]+\\.msg)\"");
  for (auto it = std::sregex_iterator(call.begin(), call.end(), quoted); it != std::sregex_iterator(); ++it) {
    listed.insert((*it)[1]);
  }
  EXPECT_EQ(listed, messages);
  std::set<std::string> dependencies;
  std::istringstream words(call.substr(call.find("DEPENDENCIES") + std::string("DEPENDENCIES").size()));
  for (std::string word; words >> word;) dependencies.insert(word);
  EXPECT_EQ(dependencies, used);
  for (const std::string& dependency : used) {
    EXPECT_NE(cmake.find("find_package(" + dependency + " REQUIRED)"), std::string::npos) << dependency;
  }

  const std::string xml = Slurp(package / "package.xml");
  EXPECT_NE(xml.find("<name>pilesafe_msgs</name>"), std::string::npos);
  EXPECT_NE(xml.find("<member_of_group>rosidl_interface_packages</member_of_group>"), std::string::npos);
  EXPECT_NE(xml.find("<buildtool_depend>rosidl_default_generators</buildtool_depend>"), std::string::npos);
  EXPECT_NE(xml.find("<exec_depend>rosidl_default_runtime</exec_depend>"), std::string::npos);
  std::set<std::string> depends;
  const std::regex depend("<depend>([a-z_]+)</depend>");
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), depend); it != std::sregex_iterator(); ++it) {
    depends.insert((*it)[1]);
  }
  EXPECT_EQ(depends, used);
}

}  // namespace
