#pragma once
// Training of one ResNet-GRU virtual-IMU regressor (seed 000 §3.2.1) on torso/foot windows.
//
// Loss (normalized, stance-weighted MSE):
//   L = sum_{n,t} w_nt * sum_c ((yhat_ntc - y_ntc) / sigma_c)^2 / (6 * sum_{n,t} w_nt),
//   w_nt = valid_nt * (1 + stance_weight * [ |omega_foot,nt| < stance_gyro_rad_s ]).
// Dividing by the per-channel foot std sigma_c (dataset /normalization) keeps the large swing
// accelerations from outweighing the gyro channels; the extra weight on low-motion samples
// (true foot angular rate below the threshold, i.e. stance) keeps their small errors from being
// drowned by the swing errors, which matters because the ZUPT detector of the VINS thresholds
// exactly those small angular rates. Samples with valid = 0 (saturated sensors) do not count.
//
// Drift term (integral_weight > 0): the VINS integrates the virtual foot IMU between two
// stances, so an error that keeps its sign for a swing (a bias, a misplaced peak) costs far more
// in position than the same RMSE as white noise. With e_ntc = valid_nt (yhat_ntc - y_ntc)/sigma_c
// and its running sum E_ntc = sum_{k<=t} e_nkc,
//   L += integral_weight * sum_{n,t,c} E_ntc^2 / (6 N W^2),
// which is O(1/2) for white unit errors and grows with W for correlated ones, so it targets the
// low-frequency error that strapdown integration turns into velocity and attitude drift.
//
// Adam with decoupled weight decay, cosine learning-rate decay, model selection and early
// stopping on the validation loss, a checkpoint after every epoch (atomic), resume.
#include <torch/torch.h>

#include <string>

#include "vins/models/resnet_gru.hpp"
#include "vins/train/imu_augment.hpp"

namespace vins::train {

struct RegressTrainOptions {
  int epochs = 30;                ///< maximum epochs
  int batch_size = 64;            ///< windows per step
  double lr = 2e-3;               ///< peak learning rate
  double weight_decay = 1e-4;     ///< AdamW decoupled weight decay
  int patience = 6;               ///< epochs without validation improvement before stopping
  uint64_t seed = 0;              ///< initialization and shuffling
  double stance_weight = 3.0;     ///< extra loss weight of low-motion (stance) samples
  double stance_gyro_rad_s = 0.5; ///< [rad/s] true foot |omega| below which a sample is stance
  double integral_weight = 0;     ///< weight of the drift (running-sum) term; 0: plain MSE
  double max_train_seconds = 0;   ///< wall-clock cap of the whole run (0: none); breaks determinism
  int threads = 1;                ///< intra-op threads
  int stop_after_epochs = 0;      ///< end this call after so many epochs, as a kill would (tests)
  /// Training-batch augmentation (AugmentRegressBatch); default none, as before it existed.
  ImuAugmentConfig augment = ImuAugmentConfig::None();

  std::string Validate() const;   ///< empty when valid
};

/// Windows for the regressor: raw SI tensors.
struct RegressWindows {
  torch::Tensor X;      ///< (N, W, 6) float32 torso
  torch::Tensor Y;      ///< (N, W, 6) float32 foot
  torch::Tensor valid;  ///< (N, W) uint8, 1 = sample counts (undefined: all count)
  torch::Tensor contact;///< (N, W) uint8 true foot contact (undefined when unknown)
  int64_t size() const { return X.defined() ? X.size(0) : 0; }
  int64_t window() const { return X.defined() ? X.size(1) : 0; }
  /// Rows `index` (int64 tensor) of every defined tensor.
  RegressWindows Index(const torch::Tensor& index) const;
  /// Concatenation along windows.
  static RegressWindows Cat(const std::vector<RegressWindows>& parts);
};

struct RegressTrainResult {
  int epochs_run = 0;
  int best_epoch = 0;
  double best_val_loss = 0;
  double train_seconds = 0;
  double train_windows_per_second = 0;
  bool resumed = false;
  bool stopped_early = false;
  bool hit_time_cap = false;
};

/// Augmented copy of a training batch: time scaling (imu_augment.hpp) resamples torso, foot and
/// the valid mask together (a resampled sample is valid only if both neighbours are), so the
/// mapping stays paired; then noise, bias and a mounting rotation act on the torso input alone
/// (the network learns not to depend on the exact sensor placement). contact is dropped.
RegressWindows AugmentRegressBatch(const RegressWindows& batch, const ImuAugmentConfig& a);

/// Loss of the header on raw windows (model output normalized inside).
torch::Tensor RegressLoss(models::ResNetGru& model, const torch::Tensor& pred_norm,
                          const torch::Tensor& Y, const torch::Tensor& valid,
                          const RegressTrainOptions& o);

/// Mean validation loss in eval mode.
double EvaluateRegressLoss(models::ResNetGru& model, const RegressWindows& data,
                           const RegressTrainOptions& o);

/// Predictions (N, W, 6) raw SI, eval mode, batched.
torch::Tensor PredictRegressor(models::ResNetGru& model, const torch::Tensor& X, int batch = 256);

/// Trains `model` (normalization already set) and leaves the best-validation weights in it.
/// `checkpoint_path` (empty: none) is rewritten after each epoch; with `resume` an existing
/// checkpoint there is loaded first and training continues from its epoch. `label` names the
/// run in the progress output.
RegressTrainResult TrainRegressor(models::ResNetGru& model, const RegressWindows& train,
                                  const RegressWindows& val, const RegressTrainOptions& o,
                                  const std::string& checkpoint_path, bool resume,
                                  const std::string& label);

}  // namespace vins::train
