// Regressor training: the loss falls on a learnable synthetic mapping, a run resumed from its
// checkpoint ends with the same weights as an uninterrupted one, and the stance weighting and
// the validity mask act on the loss as documented.
#include <gtest/gtest.h>

#include <filesystem>

#include "vins/train/regress_trainer.hpp"

namespace vt = vins::train;
namespace vm = vins::models;

namespace {
vt::RegressWindows Synthetic(int n, int W, uint64_t seed) {
  torch::manual_seed(seed);
  vt::RegressWindows w;
  w.X = torch::randn({n, W, 6});
  // Foot = smoothed, scaled torso (a learnable map), gyro channels in rad/s.
  w.Y = (torch::roll(w.X, 1, 1) + w.X) * 0.7 + 0.1;
  return w;
}

vm::ResNetGru Tiny(uint64_t seed) {
  torch::manual_seed(seed);
  vm::ResNetGruOptions o;
  o.channels = 8;
  o.blocks = 1;
  o.gru_hidden = 8;
  o.downsample = 2;
  return vm::ResNetGru(o);
}

std::vector<torch::Tensor> Params(vm::ResNetGru& m) {
  std::vector<torch::Tensor> p;
  for (const auto& t : m->parameters()) p.push_back(t.detach().clone());
  return p;
}
}  // namespace

TEST(RegressTrainer, LossFallsAndResumeMatchesUninterrupted) {
  const auto train = Synthetic(64, 20, 1), val = Synthetic(16, 20, 2);
  vt::RegressTrainOptions o;
  o.epochs = 8;
  o.batch_size = 16;
  o.lr = 1e-2;
  o.patience = 20;
  o.seed = 3;
  const std::string dir = std::string(VINS_BINARY_DIR) + "/test_tmp/regress_trainer";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);

  auto straight = Tiny(5);
  const double before = vt::EvaluateRegressLoss(straight, val, o);
  const vt::RegressTrainResult r = vt::TrainRegressor(straight, train, val, o, dir + "/a.pt", false, "a");
  EXPECT_EQ(r.epochs_run, 8);
  EXPECT_LT(r.best_val_loss, 0.9 * before);  // 8 short epochs of a tiny model

  // Killed after 3 epochs, then resumed from the checkpoint: the same weights at the end.
  auto killed = Tiny(5);
  vt::RegressTrainOptions stop = o;
  stop.stop_after_epochs = 3;
  EXPECT_EQ(vt::TrainRegressor(killed, train, val, stop, dir + "/b.pt", false, "b").epochs_run, 3);
  auto resumed = Tiny(99);  // different init: everything must come from the checkpoint
  const vt::RegressTrainResult rr = vt::TrainRegressor(resumed, train, val, o, dir + "/b.pt", true, "b");
  EXPECT_TRUE(rr.resumed);
  EXPECT_EQ(rr.epochs_run, 8);
  EXPECT_DOUBLE_EQ(rr.best_val_loss, r.best_val_loss);
  const auto pa = Params(straight), pb = Params(resumed);
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(torch::equal(pa[i], pb[i])) << i;
}

TEST(RegressTrainer, StanceWeightAndMask) {
  auto m = Tiny(1);
  m->eval();
  torch::Tensor Y = torch::zeros({1, 4, 6});
  Y[0][0][3] = 2.0;  // sample 0 swings (|omega| 2 rad/s), samples 1-3 are still
  torch::Tensor pred = torch::zeros({1, 4, 6});
  pred[0][0][0] = 1.0;  // error only on the swing sample
  vt::RegressTrainOptions o;
  o.stance_gyro_rad_s = 0.5;
  o.stance_weight = 0;
  const double plain = vt::RegressLoss(m, pred, Y, {}, o).item<double>();
  o.stance_weight = 3;
  const double weighted = vt::RegressLoss(m, pred, Y, {}, o).item<double>();
  // Weights: swing 1, stance 1 + 3 = 4 each: the swing error's share drops from 1/4 to 1/13.
  EXPECT_NEAR(weighted / plain, 4.0 / 13.0, 1e-5);
  torch::Tensor valid = torch::ones({1, 4}, torch::kUInt8);
  valid[0][0] = 0;  // masking the swing sample removes the only error
  EXPECT_NEAR(vt::RegressLoss(m, pred, Y, valid, o).item<double>(), 0.0, 1e-9);
}

TEST(RegressTrainer, DriftTermPunishesASteadyErrorMoreThanAnAlternatingOne) {
  auto m = Tiny(1);
  m->eval();
  const int64_t W = 16;
  torch::Tensor Y = torch::zeros({1, W, 6});
  Y.select(2, 3).fill_(2.0);  // all swing: stance weighting out of the way
  torch::Tensor steady = torch::zeros({1, W, 6}), alternating = torch::zeros({1, W, 6});
  for (int64_t t = 0; t < W; ++t) {
    steady[0][t][0] = 1.0;                          // a bias: its running sum grows with t
    alternating[0][t][0] = (t % 2 == 0) ? 1.0 : -1.0;  // same MSE, running sum stays in {0, 1}
  }
  steady = m->NormalizeOutput(Y + steady);  // predictions in normalized units, error on acc_x only
  alternating = m->NormalizeOutput(Y + alternating);
  vt::RegressTrainOptions o;
  o.integral_weight = 0;
  const double mse_s = vt::RegressLoss(m, steady, Y, {}, o).item<double>();
  const double mse_a = vt::RegressLoss(m, alternating, Y, {}, o).item<double>();
  EXPECT_NEAR(mse_s, mse_a, 1e-6) << "same plain MSE";
  o.integral_weight = 1;
  const double drift_s = vt::RegressLoss(m, steady, Y, {}, o).item<double>() - mse_s;
  const double drift_a = vt::RegressLoss(m, alternating, Y, {}, o).item<double>() - mse_a;
  // Running sums: steady 1..W, alternating 1,0,1,0...; one channel of six, divided by W.
  double ss = 0, sa = 0;
  for (int64_t t = 1; t <= W; ++t) { ss += double(t) * t; sa += (t % 2) ? 1.0 : 0.0; }
  EXPECT_NEAR(drift_s, ss / (6.0 * W * W), 1e-5);
  EXPECT_NEAR(drift_a, sa / (6.0 * W * W), 1e-6);
  EXPECT_GT(drift_s, 20 * drift_a);
}
