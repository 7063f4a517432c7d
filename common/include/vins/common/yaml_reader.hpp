#pragma once
// Strict YAML reading at the edge: configs are parsed once into plain structs.
// Every key a YamlMap hands out is remembered; Finish() rejects any other key, so a
// typo is an error that names the file, the key path and the value, never a silent default.
//
//   vins::YamlMap m = vins::YamlMap::LoadFile(path);
//   m.Read("rate_hz", cfg.rate_hz);            // optional: keeps the struct's default
//   m.Require("name", cfg.name);               // must be present
//   vins::YamlMap torso = m.Child("torso");    // nested map (checked on its own Finish())
//   m.Finish();
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "vins/common/errors.hpp"

namespace vins {

class YamlMap {
 public:
  YamlMap(YAML::Node node, std::string file, std::string path);
  /// Loads a file; throws InputError for a missing file or a YAML syntax error.
  static YamlMap LoadFile(const std::string& file);
  static YamlMap LoadString(const std::string& text, const std::string& name);

  bool Has(const std::string& key) const;
  template <typename T>
  bool Read(const std::string& key, T& value);  ///< false (value untouched) if absent
  template <typename T>
  void Require(const std::string& key, T& value);
  /// A list of exactly n numbers (a vector, a matrix row by row); another length is an error
  /// naming the key. ReadNumbers: false (value untouched) if absent.
  bool ReadNumbers(const std::string& key, std::size_t n, std::vector<double>& value);
  std::vector<double> RequireNumbers(const std::string& key, std::size_t n);
  /// Nested map; throws if present but not a map. Absent: an empty map.
  YamlMap Child(const std::string& key);
  /// Sequence of nested maps.
  std::vector<YamlMap> ChildList(const std::string& key);
  /// Marks a key as known without reading it (e.g. handled elsewhere).
  void Accept(const std::string& key) { used_.insert(key); }
  /// Throws InputError naming the first key nobody read.
  void Finish() const;

  const std::string& file() const { return file_; }
  std::string KeyPath(const std::string& key) const;
  /// This map's key path ("optimizer", "torso.noise"), or "config" for the top level.
  std::string SectionName() const { return path_.empty() ? std::string("config") : path_; }
  [[noreturn]] void Fail(const std::string& key, const std::string& problem) const;
  /// A config struct's Validate() result, "field: problem" (or "" when valid): Fail(field, problem),
  /// the field taken relative to this map.
  void FailIfInvalid(const std::string& why) const;
  const YAML::Node& node() const { return node_; }

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> used_;
};

template <typename T>
bool YamlMap::Read(const std::string& key, T& value) {
  used_.insert(key);
  if (!node_ || !node_.IsMap()) return false;
  YAML::Node v = node_[key];
  if (!v || v.IsNull()) return false;
  try {
    value = v.as<T>();
  } catch (const YAML::Exception&) {
    Fail(key, "cannot read value '" + YAML::Dump(v) + "' as the expected type");
  }
  return true;
}

template <typename T>
void YamlMap::Require(const std::string& key, T& value) {
  if (!Read(key, value)) Fail(key, "required key is missing");
}

}  // namespace vins
