#include "vins/common/yaml_reader.hpp"

#include <gtest/gtest.h>

namespace vins {
namespace {

TEST(YamlMap, ReadsKnownKeysAndKeepsDefaults) {
  YamlMap m = YamlMap::LoadString("rate_hz: 250\nname: torso\n", "cfg.yaml");
  double rate = 200;
  std::string name;
  int window = 128;
  EXPECT_TRUE(m.Read("rate_hz", rate));
  m.Require("name", name);
  EXPECT_FALSE(m.Read("window", window));
  EXPECT_DOUBLE_EQ(rate, 250);
  EXPECT_EQ(name, "torso");
  EXPECT_EQ(window, 128);
  EXPECT_NO_THROW(m.Finish());
}

TEST(YamlMap, UnknownKeyIsAnErrorNamingFileKeyAndValue) {
  YamlMap m = YamlMap::LoadString("rate_hz: 250\nrate_hzz: 3\n", "cfg.yaml");
  double rate = 0;
  m.Read("rate_hz", rate);
  try {
    m.Finish();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cfg.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("rate_hzz"), std::string::npos) << what;
    EXPECT_NE(what.find("3"), std::string::npos) << what;
  }
}

TEST(YamlMap, NestedKeysCarryTheirPath) {
  YamlMap m = YamlMap::LoadString("torso:\n  noise: abc\n", "cfg.yaml");
  YamlMap torso = m.Child("torso");
  double noise = 0;
  try {
    torso.Read("noise", noise);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("torso.noise"), std::string::npos) << e.what();
  }
}

TEST(YamlMap, MissingFileAndRequiredKey) {
  EXPECT_THROW(YamlMap::LoadFile("/nonexistent/x.yaml"), InputError);
  YamlMap m = YamlMap::LoadString("a: 1\n", "cfg.yaml");
  int b = 0;
  EXPECT_THROW(m.Require("b", b), InputError);
}

TEST(YamlMap, NumberListsHaveTheirLength) {
  YamlMap m = YamlMap::LoadString("p: [1, 2, 3]\nq: [1, 2]\n", "cfg.yaml");
  std::vector<double> v{9};
  EXPECT_FALSE(m.ReadNumbers("absent", 3, v));
  EXPECT_EQ(v, std::vector<double>{9});  // untouched when absent
  EXPECT_TRUE(m.ReadNumbers("p", 3, v));
  EXPECT_EQ(v, (std::vector<double>{1, 2, 3}));
  try {
    m.RequireNumbers("q", 3);
    FAIL() << "a 2-list read as 3 numbers";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("cfg.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("q"), std::string::npos) << what;
    EXPECT_NE(what.find("3 numbers, got 2"), std::string::npos) << what;
  }
  EXPECT_THROW(m.RequireNumbers("absent", 3), InputError);
}

}  // namespace
}  // namespace vins
