// The ROS 2 .msg files (idl/ros2/cairn/msg/) must mirror idl/cairn_msgs.idl field for field, or
// a ROS 2 node would read Cairn's topics as garbage: same names, same types, same order.

#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

namespace {

using Fields = std::vector<std::pair<std::string, std::string>>;  // (IDL type, name)

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A .msg type in IDL spelling.
std::string IdlType(std::string type) {
  static const std::map<std::string, std::string> kPrimitive = {
      {"bool", "boolean"},  {"byte", "octet"},    {"float64", "double"},
      {"int32", "int32"},   {"int64", "int64"},   {"uint8", "uint8"},
      {"uint32", "uint32"}, {"uint64", "uint64"}, {"string", "string"}};
  bool sequence = false;
  if (type.size() > 2 && type.compare(type.size() - 2, 2, "[]") == 0) {
    sequence = true;
    type.resize(type.size() - 2);
  }
  std::string idl;
  if (kPrimitive.count(type)) {
    idl = kPrimitive.at(type);
  } else if (type.find('/') != std::string::npos) {
    const std::string package = type.substr(0, type.find('/'));
    idl = package + "::msg::dds_::" + type.substr(type.find('/') + 1) + "_";
  } else {
    idl = "cairn::msg::dds_::" + type + "_";
  }
  return sequence ? "sequence<" + idl + ">" : idl;
}

Fields MsgFields(const std::string& path) {
  Fields fields;
  std::istringstream in(ReadFile(path));
  std::string line;
  const std::regex field(R"(^\s*([A-Za-z0-9_/]+(\[\d*\])?)\s+([a-z][a-z0-9_]*)\s*(#.*)?$)");
  while (std::getline(in, line)) {
    std::smatch m;
    if (line.find('=') != std::string::npos && line.find('#') > line.find('=')) continue;
    if (!std::regex_match(line, m, field)) continue;
    std::string type = m[1];
    std::string name = m[3];
    const std::smatch::size_type bracket = type.find('[');
    if (bracket != std::string::npos && type[bracket + 1] != ']') {  // fixed array float64[36]
      name += type.substr(bracket);
      type.resize(bracket);
    }
    fields.emplace_back(IdlType(type), name);
  }
  return fields;
}

Fields IdlFields(const std::string& idl, const std::string& struct_name) {
  Fields fields;
  const std::size_t start = idl.find("struct " + struct_name + " {");
  if (start == std::string::npos) return fields;
  const std::size_t end = idl.find("};", start);
  std::istringstream in(idl.substr(start, end - start));
  std::string line;
  std::getline(in, line);  // "struct X_ {"
  const std::regex field(R"(^\s*([A-Za-z0-9_:<>]+)\s+([a-z][a-z0-9_]*(\[\d+\])?);.*$)");
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, field)) fields.emplace_back(m[1], m[2]);
  }
  return fields;
}

TEST(DdsRos2Messages, MsgFilesMirrorTheIdl) {
  const std::string idl = ReadFile(std::string(CAIRN_SOURCE_DIR) + "/idl/cairn_msgs.idl");
  ASSERT_FALSE(idl.empty());
  for (const char* name : {"RgbdFrame", "LandmarkCluster", "Keyframe", "Constraint", "KeyframePose",
                           "OptimizedPoses", "StreamSequence", "NodeStatus"}) {
    const Fields msg =
        MsgFields(std::string(CAIRN_SOURCE_DIR) + "/idl/ros2/cairn/msg/" + name + ".msg");
    const Fields expected = IdlFields(idl, std::string(name) + "_");
    ASSERT_FALSE(expected.empty()) << name;
    ASSERT_EQ(msg.size(), expected.size()) << name;
    for (std::size_t i = 0; i < msg.size(); ++i) {
      EXPECT_EQ(msg[i].first, expected[i].first) << name << " field " << i;
      EXPECT_EQ(msg[i].second, expected[i].second) << name << " field " << i;
    }
  }
}

}  // namespace
