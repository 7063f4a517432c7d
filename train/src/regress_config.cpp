#include "vins/train/regress_config.hpp"

#include "vins/common/errors.hpp"
#include "vins/common/yaml_reader.hpp"

namespace vins::train {

std::string RegressConfig::Validate() const {
  std::string p = model.Validate();
  if (!p.empty()) return "model." + p;
  p = train.Validate();
  if (!p.empty()) return "train." + p;
  if (max_train_windows < 0) return "train.max_train_windows must be >= 0";
  if (ridge_lambdas.empty()) return "ridge.lambdas must not be empty";
  for (double l : ridge_lambdas)
    if (!(l > 0)) return "ridge.lambdas: " + std::to_string(l) + " must be > 0";
  if (ridge_max_windows < 0) return "ridge.max_windows must be >= 0";
  if (!(finetune_lr_scale > 0 && finetune_lr_scale <= 1))
    return "train.finetune_lr_scale = " + std::to_string(finetune_lr_scale) + " must be in (0, 1]";
  if (stance_window < 1) return "stance_detector.window = " + std::to_string(stance_window) + " must be >= 1";
  return {};
}

std::string HugadbConfig::Validate() const {
  if (window < 2) return "hugadb.window = " + std::to_string(window) + " must be >= 2";
  if (stride < 1) return "hugadb.stride = " + std::to_string(stride) + " must be >= 1";
  if (train_stride < 0)
    return "hugadb.train_stride = " + std::to_string(train_stride) + " must be >= 0";
  if (!left_mirror.empty()) {
    if (left_mirror.size() != 6) return "hugadb.left_mirror must have 6 signs (acc xyz, gyro xyz)";
    for (double v : left_mirror)
      if (v != 1.0 && v != -1.0) return "hugadb.left_mirror: " + std::to_string(v) + " is not +-1";
  }
  if (!(rate_hz > 0)) return "hugadb.rate_hz must be > 0";
  for (const auto& loc : {input, output})
    if (loc != "foot" && loc != "shin" && loc != "thigh")
      return "hugadb.input/output = '" + loc + "': must be foot, shin or thigh";
  if (sides.empty()) return "hugadb.sides must not be empty";
  for (const auto& s : sides)
    if (s != "right" && s != "left") return "hugadb.sides: '" + s + "' must be right or left";
  return {};
}

RegressConfig LoadRegressConfig(const std::string& path, HugadbConfig* hugadb) {
  YamlMap root = YamlMap::LoadFile(path);
  RegressConfig c;
  {
    YamlMap m = root.Child("model");
    m.Read("channels", c.model.channels);
    m.Read("blocks", c.model.blocks);
    m.Read("kernel", c.model.kernel);
    m.Read("downsample", c.model.downsample);
    m.Read("gru_hidden", c.model.gru_hidden);
    m.Read("gru_layers", c.model.gru_layers);
    m.Read("dropout", c.model.dropout);
    m.Finish();
  }
  {
    YamlMap t = root.Child("train");
    t.Read("epochs", c.train.epochs);
    t.Read("batch_size", c.train.batch_size);
    t.Read("lr", c.train.lr);
    t.Read("weight_decay", c.train.weight_decay);
    t.Read("patience", c.train.patience);
    t.Read("seed", c.train.seed);
    t.Read("stance_weight", c.train.stance_weight);
    t.Read("stance_gyro_rad_s", c.train.stance_gyro_rad_s);
    t.Read("integral_weight", c.train.integral_weight);
    t.Read("max_train_seconds", c.train.max_train_seconds);
    t.Read("threads", c.train.threads);
    t.Read("max_train_windows", c.max_train_windows);
    t.Read("init_from_pooled", c.init_from_pooled);
    t.Read("finetune_lr_scale", c.finetune_lr_scale);
    t.Finish();
  }
  {
    YamlMap r = root.Child("ridge");
    r.Read("lambdas", c.ridge_lambdas);
    r.Read("max_windows", c.ridge_max_windows);
    r.Finish();
  }
  if (root.Has("augment")) {  // absent: no augmentation (RegressTrainOptions default)
    YamlMap a = root.Child("augment");
    ReadImuAugmentConfig(a, c.train.augment);
    a.Finish();
  }
  {
    YamlMap s = root.Child("stance_detector");
    s.Read("window", c.stance_window);
    s.Finish();
  }
  if (hugadb) {
    YamlMap h = root.Child("hugadb");
    h.Read("window", hugadb->window);
    h.Read("stride", hugadb->stride);
    h.Read("train_stride", hugadb->train_stride);
    h.Read("left_mirror", hugadb->left_mirror);
    h.Read("rate_hz", hugadb->rate_hz);
    h.Read("input", hugadb->input);
    h.Read("output", hugadb->output);
    h.Read("sides", hugadb->sides);
    h.Read("test_marker", hugadb->test_marker);
    h.Read("val_files", hugadb->val_files);
    h.Finish();
    const std::string p = hugadb->Validate();
    if (!p.empty()) throw InputError(path, "hugadb", p);
  }
  root.Finish();
  const std::string p = c.Validate();
  if (!p.empty()) throw InputError(path, "config", p);
  if (hugadb && !c.model.AcceptsWindow(hugadb->window))
    throw InputError(path, "hugadb.window",
                     std::to_string(hugadb->window) + " is not a multiple of model.downsample");
  return c;
}

}  // namespace vins::train
