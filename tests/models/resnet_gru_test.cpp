// ResNet-GRU regressor: shapes, options validation, and the TorchScript export reproducing the
// training-time model's output (eval mode) after a save/load round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>

#include <torch/script.h>

#include "vins/common/errors.hpp"
#include "vins/models/resnet_gru.hpp"
#include "vins/models/resnet_gru_export.hpp"

namespace vm = vins::models;

namespace {
vm::ResNetGru MakeModel(const vm::ResNetGruOptions& o) {
  torch::manual_seed(7);
  vm::ResNetGru model(o);
  model->SetNormalization({0.1, -0.2, 9.8, 0, 0.01, 0}, {1, 2, 3, 0.5, 0.6, 0.7},
                          {0, 0, 9.8, 0, 0, 0}, {5, 6, 7, 2, 3, 4});
  // One training step so BN running statistics differ from their initial values.
  model->train();
  torch::Tensor x = torch::randn({8, 40, 6}) * 3;
  model->forward(x).sum().backward();
  model->eval();
  return model;
}
}  // namespace

TEST(ResNetGru, OutputShapeAndParams) {
  vm::ResNetGruOptions o;
  vm::ResNetGru model(o);
  model->eval();
  torch::Tensor y = model->forward(torch::randn({3, 40, 6}));
  EXPECT_EQ(y.sizes(), (std::vector<int64_t>{3, 40, 6}));
  EXPECT_GT(model->NumParameters(), 1000);
  EXPECT_LT(model->NumParameters(), 200000);
}

TEST(ResNetGru, RejectsBadOptions) {
  vm::ResNetGruOptions o;
  o.kernel = 4;
  EXPECT_FALSE(o.Validate().empty());
  EXPECT_THROW(vm::ResNetGru{o}, vins::InputError);
  o = {};
  o.gru_layers = 0;
  EXPECT_NE(o.Validate().find("gru_layers"), std::string::npos);
}

class ResNetGruExport : public ::testing::TestWithParam<vm::ResNetGruOptions> {};

TEST_P(ResNetGruExport, ScriptReproducesModelAfterSaveLoad) {
  vm::ResNetGru model = MakeModel(GetParam());
  vm::VirtualImuExportMeta meta;
  meta.gait = "walk";
  meta.window = 40;
  meta.rate_hz = 200;
  // One file per variant: ctest runs the variants side by side (-j), and one shared path raced
  // (a variant read the file another had just removed).
  std::string variant = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  std::replace(variant.begin(), variant.end(), '/', '_');
  const std::string path = std::string(VINS_BINARY_DIR) + "/resnet_gru_export_test_" + variant + ".pt";
  vm::ExportResNetGru(model, meta, path);
  torch::jit::ExtraFilesMap extra{{vm::kMetadataFile, ""}};
  torch::jit::Module loaded = torch::jit::load(path, c10::nullopt, extra);
  EXPECT_NE(extra[vm::kMetadataFile].find("\"virtual_imu\""), std::string::npos);
  std::remove(path.c_str());

  torch::manual_seed(3);
  torch::Tensor x = torch::randn({4, 40, 6}) * 2 + 1;
  torch::NoGradGuard ng;
  torch::Tensor y_ref = model->forward(x);
  torch::Tensor y = loaded.forward({x}).toTensor();
  ASSERT_EQ(y.sizes(), y_ref.sizes());
  EXPECT_LT((y - y_ref).abs().max().item<double>(), 1e-5);
  // Output is not trivially constant (the check above could pass on a broken constant model).
  EXPECT_GT(y.std().item<double>(), 1e-3);
  EXPECT_EQ(loaded.attr("window").toInt(), 40);
  EXPECT_EQ(loaded.attr("gait").toStringRef(), "walk");
  EXPECT_DOUBLE_EQ(loaded.attr("rate_hz").toDouble(), 200.0);
  EXPECT_EQ(loaded.attr("params").toInt(), model->NumParameters());
}

vm::ResNetGruOptions Variant(int blocks, int downsample, int layers) {
  vm::ResNetGruOptions o;
  o.channels = 8;
  o.gru_hidden = 12;
  o.blocks = blocks;
  o.downsample = downsample;
  o.gru_layers = layers;
  return o;
}

INSTANTIATE_TEST_SUITE_P(Variants, ResNetGruExport,
                         ::testing::Values(Variant(0, 1, 1), Variant(2, 2, 1), Variant(1, 4, 2)));

TEST(ResNetGruExportMeta, RejectsWindowNotDivisible) {
  vm::ResNetGru model(Variant(1, 4, 1));
  vm::VirtualImuExportMeta meta;
  meta.window = 42;
  meta.rate_hz = 200;
  EXPECT_THROW(vm::BuildResNetGruScript(model, meta), vins::InputError);
}
