// A small multilayer perceptron, the file format a trained policy is exported to
// (stride.policy.export_mlp) and its evaluator for the 1 kHz loop. Written on Eigen rather than
// taken from libtorch: a policy of a few thousand weights needs two matrix-vector products, and
// Eigen's with preallocated buffers never allocate, which TorchScript's interpreter does on every
// call (docs/python.md, "Deploying a policy").
//
// File (JSON): {"format": "stride-mlp-1", "observation": [names...], "obs_mean": [...],
//   "obs_std": [...], "layers": [{"weight": [[...] x out], "bias": [...],
//   "activation": "tanh" | "relu" | "linear"}, ...], "action": "step_residual",
//   "ticks_per_step": N, "step_length_scale_m": s, "step_time_scale_s": s}
// The output is clipped to [-1, 1], as the environment clips an action.
#pragma once

#include <Eigen/Dense>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace stride::policy {

enum class Activation { kTanh, kRelu, kLinear };

struct MlpLayer {
  Eigen::MatrixXd weight;  ///< out x in
  Eigen::VectorXd bias;
  Activation activation = Activation::kTanh;
};

/// What a policy file says besides its weights.
struct PolicyInfo {
  std::vector<std::string> observation;  ///< the names of its inputs, in order
  std::string action = "step_residual";
  int ticks_per_step = 1;
  double step_length_scale_m = 0.05;
  double step_time_scale_s = 0.05;
};

class Mlp {
 public:
  Mlp() = default;
  /// Throws std::invalid_argument on inconsistent shapes or a non-finite weight.
  Mlp(std::vector<MlpLayer> layers, Eigen::VectorXd obs_mean, Eigen::VectorXd obs_std);

  int input_size() const { return static_cast<int>(mean_.size()); }
  int output_size() const {
    return layers_.empty() ? 0 : static_cast<int>(layers_.back().bias.size());
  }
  /// out = clip(f((in - mean) / std), -1, 1). No allocation; sizes must match.
  void evaluate(std::span<const double> in, std::span<double> out) noexcept;

 private:
  std::vector<MlpLayer> layers_;
  Eigen::VectorXd mean_, inv_std_;
  std::vector<Eigen::VectorXd> h_;  // one buffer per layer's output, sized once
  Eigen::VectorXd x_;
};

/// Reads a policy file. Throws std::runtime_error naming the file and the field.
Mlp load_mlp(const std::filesystem::path& file, PolicyInfo* info = nullptr);

}  // namespace stride::policy
