# Demo (tools/demo.sh) variant of configs/virtual_imu.yaml: the same model and loss, with a shorter
# training cap so that the whole demo fits its 15-minute budget on 2 cores. Full quality: configs/virtual_imu.yaml.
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
  epochs: 40
  batch_size: 64
  lr: 0.003
  weight_decay: 0.0001
  patience: 8
  seed: 0
  stance_weight: 3.0          # extra weight of low-motion samples (see regress_trainer.hpp)
  stance_gyro_rad_s: 0.5      # [rad/s] true foot |omega| below which a sample counts as stance
  max_train_seconds: 120      # [s] per per-gait model (demo budget; a safety cap, ~40 s at load 1)
  threads: 1                  # see configs/virtual_imu.yaml: 2 threads are 20-50x slower on a shared machine
  max_train_windows: 2000     # per gait, evenly spaced (windows overlap by half); pooled gets the union
ridge:
  lambdas: [0.00001, 0.0001, 0.001, 0.01, 0.1, 1, 10]
  max_windows: 3000
stance_detector:
  window: 9                   # [samples] moving average of |omega| (45 ms at 200 Hz)
