# End-to-end test (tests/python/pipeline_e2e_test.py): configs/gait_classifier.yaml with fewer
# epochs for the small dataset of tests/e2e/gait_sessions_small.yaml. Model, optimizer, loss and
# augmentation are the default's.
classes: [walk, run, uphill, downhill]   # must equal the dataset's /@classes, in order
model:
  channels: 32        # feature channels of the stem and every SE block
  blocks: 3           # SE residual blocks (block i > 0 halves the time axis)
  kernel: 5           # convolution kernel [samples], odd
  stem_stride: 4      # time downsampling of the stem (200 Hz -> 50 Hz features)
  reduction: 4        # SE reduction ratio
  dropout: 0.2        # before the head, training only
optimizer:
  type: adamw         # adam | adamw
  lr: 0.003           # peak learning rate
  weight_decay: 0.0001
  schedule: cosine    # cosine | step | constant
  warmup_epochs: 1
  min_lr_ratio: 0.02
  grad_clip_norm: 5.0 # 0 = off
loop:
  epochs: 10
  patience: 5         # early stopping on validation accuracy (0 = off)
  seed: 1
batch_size: 64
eval_batch_size: 512
class_weighting: balanced   # balanced | none
label_smoothing: 0.05
augment:              # a real IMU's errors, applied to raw SI windows
  probability: 0.9
  noise_acc: 0.05     # [m/s^2] white noise std
  noise_gyro: 0.005   # [rad/s]
  bias_acc: 0.15      # [m/s^2] per-window offsets, uniform +-
  bias_gyro: 0.01     # [rad/s]
  rotation_deg: 3.0   # [deg] mounting misalignment
  time_scale: 0.08    # cadence scaling, uniform in [1 - s, 1 + s]
export_check_windows: 16
inference_timing_windows: 20
