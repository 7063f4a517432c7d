#include "vins/common/yaml_reader.hpp"

#include <filesystem>

namespace vins {

YamlMap::YamlMap(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

YamlMap YamlMap::LoadFile(const std::string& file) {
  if (!std::filesystem::exists(file)) throw InputError(file, "", "config file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw InputError(file, "", std::string("YAML syntax error: ") + e.what());
  }
  if (root && !root.IsNull() && !root.IsMap())
    throw InputError(file, "", "top level must be a map of keys");
  return YamlMap(root, file, "");
}

YamlMap YamlMap::LoadString(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(name, "", std::string("YAML syntax error: ") + e.what());
  }
  return YamlMap(root, name, "");
}

std::string YamlMap::KeyPath(const std::string& key) const {
  if (key.empty()) return path_;  // the map itself
  return path_.empty() ? key : path_ + "." + key;
}

void YamlMap::FailIfInvalid(const std::string& why) const {
  if (why.empty()) return;
  const auto colon = why.find(": ");
  if (colon == std::string::npos) Fail("", why);
  Fail(why.substr(0, colon), why.substr(colon + 2));
}

void YamlMap::Fail(const std::string& key, const std::string& problem) const {
  throw InputError(file_, KeyPath(key), problem);
}

bool YamlMap::ReadNumbers(const std::string& key, std::size_t n, std::vector<double>& value) {
  std::vector<double> v;
  if (!Read(key, v)) return false;
  if (v.size() != n)
    Fail(key, "must be a list of " + std::to_string(n) + " numbers, got " + std::to_string(v.size()));
  value = std::move(v);
  return true;
}

std::vector<double> YamlMap::RequireNumbers(const std::string& key, std::size_t n) {
  std::vector<double> v;
  if (!ReadNumbers(key, n, v)) Fail(key, "required key is missing");
  return v;
}

bool YamlMap::Has(const std::string& key) const {
  return node_ && node_.IsMap() && node_[key] && !node_[key].IsNull();
}

YamlMap YamlMap::Child(const std::string& key) {
  used_.insert(key);
  if (!Has(key)) return YamlMap(YAML::Node(YAML::NodeType::Map), file_, KeyPath(key));
  YAML::Node v = node_[key];
  if (!v.IsMap()) Fail(key, "must be a map");
  return YamlMap(v, file_, KeyPath(key));
}

std::vector<YamlMap> YamlMap::ChildList(const std::string& key) {
  used_.insert(key);
  std::vector<YamlMap> out;
  if (!Has(key)) return out;
  YAML::Node v = node_[key];
  if (!v.IsSequence()) Fail(key, "must be a list");
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].IsMap()) Fail(key + "[" + std::to_string(i) + "]", "must be a map");
    out.emplace_back(v[i], file_, KeyPath(key) + "[" + std::to_string(i) + "]");
  }
  return out;
}

void YamlMap::Finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    if (!used_.count(k))
      throw InputError(file_, KeyPath(k), "unknown config key (value '" +
                                              YAML::Dump(kv.second) + "')");
  }
}

}  // namespace vins
