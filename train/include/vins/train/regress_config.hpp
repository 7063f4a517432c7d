#pragma once
// Configuration of the virtual-IMU regressor trainers (configs/virtual_imu.yaml,
// configs/hugadb.yaml), parsed once from YAML (strict: unknown keys are errors).
#include <string>
#include <vector>

#include "vins/models/resnet_gru_options.hpp"
#include "vins/train/regress_trainer.hpp"

namespace vins::train {

struct RegressConfig {
  models::ResNetGruOptions model;
  RegressTrainOptions train;
  int64_t max_train_windows = 0;        ///< per gait: evenly spaced subset of the training windows (0: all); the pooled model gets the union
  std::vector<double> ridge_lambdas{1e-2, 1e-1, 1, 10, 100};  ///< grid, per standardized feature
  int64_t ridge_max_windows = 3000;     ///< training windows the ridge fit uses (0: all)
  int stance_window = 9;                ///< [samples] stance detector moving average
  /// Per-gait models start from the pooled model's weights (transfer learning: the pooled model
  /// sees ~4x the windows; each gait then specializes), trained with lr x finetune_lr_scale.
  /// Needs the pooled model, which vins_train_regressor then trains even without --pooled.
  bool init_from_pooled = false;
  double finetune_lr_scale = 0.3;

  std::string Validate() const;
};

/// HuGaDB thigh -> foot experiment (configs/hugadb.yaml, key `hugadb`).
struct HugadbConfig {
  int window = 64;                      ///< [samples] (~1.1 s at 58.8 Hz)
  int stride = 16;                      ///< [samples] between validation and test windows
  int train_stride = 0;                 ///< [samples] between training windows (0: stride)
  double rate_hz = 58.8;                ///< [Hz] nominal (files carry no timestamps)
  std::string input = "thigh";          ///< body location fed to the model
  std::string output = "foot";          ///< body location predicted
  std::vector<std::string> sides{"right", "left"};  ///< both legs give sequences
  std::string test_marker = "-Test";    ///< files whose name contains it form the test split
  std::vector<std::string> val_files{"HuGaDB_v1_walking_17_00.csv", "HuGaDB_v1_walking_17_02.csv"};
  /// Signs (acc xyz, gyro xyz) applied to both sensors of the left leg, so that both legs share
  /// the right leg's frame (empty: none). The legs are mirror images across the sagittal plane:
  /// with y lateral, a reflection flips y of a polar vector (acc) and x, z of an axial vector
  /// (angular rate), i.e. [1, -1, 1, -1, 1, -1]. Metrics are computed back in the sensors' frames.
  std::vector<double> left_mirror;

  int TrainStride() const { return train_stride > 0 ? train_stride : stride; }

  std::string Validate() const;
};

/// Reads the `model`, `train`, `ridge`, `stance_detector` sections; `hugadb` (if non-null)
/// reads the `hugadb` section too (and it is then allowed).
RegressConfig LoadRegressConfig(const std::string& path, HugadbConfig* hugadb = nullptr);

}  // namespace vins::train
