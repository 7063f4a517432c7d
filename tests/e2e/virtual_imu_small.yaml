# End-to-end test (tests/python/pipeline_e2e_test.py): configs/demo/virtual_imu.yaml for the small
# dataset of tests/e2e/gait_sessions_small.yaml. Model, loss and stance detector are the
# default's; no wall-clock cap (it would make the result depend on the machine's load) and one
# thread (two threads on two shared cores are many times slower, and one is bit-reproducible).
# ResNet-GRU virtual foot IMU, one model per gait (vins_train_regressor). Seed 000 §3.2.1.
# Sized for a shared 2-core CPU: ~30k parameters, GRU over W/downsample steps.
model:
  channels: 24        # residual block feature channels
  blocks: 3           # residual blocks (2 convolutions each)
  kernel: 5           # [samples] convolution kernel
  downsample: 8       # stem stride; the head emits 8 samples per GRU step (GRU over W/8 steps)
  gru_hidden: 48
  gru_layers: 1
  dropout: 0.0
train:
  epochs: 30
  batch_size: 64
  lr: 0.003
  weight_decay: 0.0001
  patience: 6
  seed: 0
  stance_weight: 3.0          # extra weight of low-motion samples (see regress_trainer.hpp)
  stance_gyro_rad_s: 0.5      # [rad/s] true foot |omega| below which a sample counts as stance
  max_train_seconds: 0        # [s] no cap: epochs and patience end the training
  threads: 1
  max_train_windows: 1000     # per gait, evenly spaced (windows overlap by half); pooled gets the union
ridge:
  lambdas: [0.00001, 0.0001, 0.001, 0.01, 0.1, 1, 10]
  max_windows: 3000
stance_detector:
  window: 9                   # [samples] moving average of |omega| (45 ms at 200 Hz)
