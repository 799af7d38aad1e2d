#include "policy/mlp.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace stride::policy {

Mlp::Mlp(std::vector<MlpLayer> layers, Eigen::VectorXd obs_mean, Eigen::VectorXd obs_std)
    : layers_(std::move(layers)), mean_(std::move(obs_mean)) {
  if (layers_.empty()) throw std::invalid_argument("policy: no layers");
  if (obs_std.size() != mean_.size()) throw std::invalid_argument("policy: obs_std size");
  if ((obs_std.array() <= 0.0).any() || !obs_std.allFinite() || !mean_.allFinite()) {
    throw std::invalid_argument("policy: obs_std must be > 0 and finite, obs_mean finite");
  }
  inv_std_ = obs_std.cwiseInverse();
  Eigen::Index in = mean_.size();
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    const MlpLayer& l = layers_[i];
    const std::string at = "policy: layer " + std::to_string(i) + ": ";
    if (l.weight.cols() != in) {
      throw std::invalid_argument(at + "weight has " + std::to_string(l.weight.cols()) +
                                  " columns, its input " + std::to_string(in) + " values");
    }
    if (l.bias.size() != l.weight.rows()) throw std::invalid_argument(at + "bias size");
    if (!l.weight.allFinite() || !l.bias.allFinite()) {
      throw std::invalid_argument(at + "non-finite weight");
    }
    h_.emplace_back(Eigen::VectorXd::Zero(l.weight.rows()));
    in = l.weight.rows();
  }
  x_ = Eigen::VectorXd::Zero(mean_.size());
}

void Mlp::evaluate(std::span<const double> in, std::span<double> out) noexcept {
  for (Eigen::Index i = 0; i < x_.size(); ++i) x_[i] = (in[i] - mean_[i]) * inv_std_[i];
  const Eigen::VectorXd* x = &x_;
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    Eigen::VectorXd& h = h_[i];
    h.noalias() = layers_[i].weight * *x;
    h += layers_[i].bias;
    switch (layers_[i].activation) {
      case Activation::kTanh:
        h = h.array().tanh();
        break;
      case Activation::kRelu:
        h = h.cwiseMax(0.0);
        break;
      case Activation::kLinear:
        break;
    }
    x = &h;
  }
  for (Eigen::Index i = 0; i < x->size(); ++i) {
    const double v = (*x)[i];
    out[i] = std::isfinite(v) ? std::clamp(v, -1.0, 1.0) : 0.0;
  }
}

namespace {

Eigen::VectorXd vector_of(const nlohmann::json& j, const std::string& where) {
  if (!j.is_array()) throw std::runtime_error(where + ": expected a list of numbers");
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number())
      throw std::runtime_error(where + "[" + std::to_string(i) + "]: not a number");
    v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  return v;
}

}  // namespace

Mlp load_mlp(const std::filesystem::path& file, PolicyInfo* info) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the policy file");
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  const std::string f = file.string();
  if (j.is_discarded() || !j.is_object()) throw std::runtime_error(f + ": not a JSON object");
  if (j.value("format", "") != "stride-mlp-1") {
    throw std::runtime_error(f + ": format: expected \"stride-mlp-1\"");
  }
  try {
    PolicyInfo p;
    for (const auto& n : j.at("observation")) p.observation.push_back(n.get<std::string>());
    p.action = j.value("action", "step_residual");
    p.ticks_per_step = j.value("ticks_per_step", 1);
    p.step_length_scale_m = j.value("step_length_scale_m", 0.05);
    p.step_time_scale_s = j.value("step_time_scale_s", 0.05);
    if (p.ticks_per_step < 1 || p.ticks_per_step > 10000) {
      throw std::runtime_error("ticks_per_step: expected 1..10000");
    }
    std::vector<MlpLayer> layers;
    const auto& jl = j.at("layers");
    for (std::size_t i = 0; i < jl.size(); ++i) {
      const std::string at = "layers[" + std::to_string(i) + "]";
      const auto& w = jl[i].at("weight");
      MlpLayer l;
      l.bias = vector_of(jl[i].at("bias"), at + ".bias");
      l.weight.resize(static_cast<Eigen::Index>(w.size()),
                      w.empty() ? 0 : static_cast<Eigen::Index>(w[0].size()));
      for (std::size_t r = 0; r < w.size(); ++r) {
        const Eigen::VectorXd row = vector_of(w[r], at + ".weight[" + std::to_string(r) + "]");
        if (row.size() != l.weight.cols()) throw std::runtime_error(at + ".weight: ragged rows");
        l.weight.row(static_cast<Eigen::Index>(r)) = row;
      }
      const std::string act = jl[i].value("activation", "tanh");
      l.activation =
          act == "tanh"   ? Activation::kTanh
          : act == "relu" ? Activation::kRelu
          : act == "linear"
              ? Activation::kLinear
              : throw std::runtime_error(at + ".activation: '" + act + "' (tanh, relu, linear)");
      layers.push_back(std::move(l));
    }
    Mlp mlp(std::move(layers), vector_of(j.at("obs_mean"), "obs_mean"),
            vector_of(j.at("obs_std"), "obs_std"));
    if (static_cast<int>(p.observation.size()) != mlp.input_size()) {
      throw std::runtime_error("observation names " + std::to_string(p.observation.size()) +
                               ", inputs " + std::to_string(mlp.input_size()));
    }
    if (info != nullptr) *info = p;
    return mlp;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(f + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(f + ": " + e.what());
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    if (what.rfind(f, 0) == 0) throw;
    throw std::runtime_error(f + ": " + what);
  }
}

}  // namespace stride::policy
