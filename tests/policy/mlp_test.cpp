// The exported-policy evaluator against a hand-worked network, and its file reader against
// broken files (each refused naming the file and the field).
#include "policy/mlp.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace stride::policy {
namespace {

using ::testing::HasSubstr;

TEST(Mlp, EvaluatesAHandWorkedNetwork) {
  // x = (in - mean) / std = (1, -2); h = tanh(W1 x + b1); out = clip(W2 h + b2).
  MlpLayer l1{(Eigen::MatrixXd(2, 2) << 0.5, 0.25, -1.0, 0.0).finished(), Eigen::Vector2d(0.1, 0.0),
              Activation::kTanh};
  MlpLayer l2{(Eigen::MatrixXd(2, 2) << 2.0, 0.0, 0.0, 3.0).finished(), Eigen::Vector2d(0.0, -0.5),
              Activation::kLinear};
  Mlp mlp({l1, l2}, Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(0.5, 2.0));
  const std::array<double, 2> in = {1.5, -4.0};
  std::array<double, 2> out{};
  mlp.evaluate(in, out);
  const double h0 = std::tanh(0.5 * 1.0 + 0.25 * -2.0 + 0.1), h1 = std::tanh(-1.0 * 1.0);
  EXPECT_NEAR(out[0], std::clamp(2.0 * h0, -1.0, 1.0), 1e-15);
  EXPECT_NEAR(out[1], std::clamp(3.0 * h1 - 0.5, -1.0, 1.0), 1e-15);
  EXPECT_EQ(out[1], -1.0);  // clipped
}

TEST(Mlp, ANanInputGivesAZeroActionNotANan) {
  MlpLayer l{Eigen::MatrixXd::Identity(2, 2), Eigen::Vector2d::Zero(), Activation::kLinear};
  Mlp mlp({l}, Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones());
  const std::array<double, 2> in = {NAN, 0.5};
  std::array<double, 2> out{};
  mlp.evaluate(in, out);
  // A NaN reaches every output through a dense product (NaN x 0 is NaN): no residual at all.
  EXPECT_EQ(out[0], 0.0);
  EXPECT_EQ(out[1], 0.0);
}

TEST(Mlp, InconsistentShapesAreRefused) {
  MlpLayer l{Eigen::MatrixXd::Zero(2, 3), Eigen::Vector2d::Zero(), Activation::kTanh};
  EXPECT_THROW(Mlp({l}, Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones()), std::invalid_argument);
  EXPECT_THROW(Mlp({}, Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones()), std::invalid_argument);
  MlpLayer ok{Eigen::MatrixXd::Zero(2, 2), Eigen::Vector2d::Zero(), Activation::kTanh};
  EXPECT_THROW(Mlp({ok}, Eigen::Vector2d::Zero(), Eigen::Vector2d(1.0, 0.0)),
               std::invalid_argument);  // a zero std
}

class PolicyFile : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& text) {
    const auto p =
        std::filesystem::temp_directory_path() /
        ("stride-mlp-" + std::to_string(getpid()) + "-" + std::to_string(n_++) + ".json");
    std::ofstream(p) << text;
    files_.push_back(p);
    return p;
  }
  void TearDown() override {
    for (const auto& f : files_) std::filesystem::remove(f);
  }
  std::vector<std::filesystem::path> files_;
  int n_ = 0;
};

TEST_F(PolicyFile, ReadsWhatTheExporterWrites) {
  const auto p = write(
      R"({"format": "stride-mlp-1", "observation": ["a", "b"], "obs_mean": [0, 0],
          "obs_std": [1, 1], "layers": [{"weight": [[1, 0], [0, 1]], "bias": [0, 0],
          "activation": "linear"}], "action": "step_residual", "ticks_per_step": 50,
          "step_length_scale_m": 0.04, "step_time_scale_s": 0.03})");
  PolicyInfo info;
  Mlp mlp = load_mlp(p, &info);
  EXPECT_EQ(mlp.input_size(), 2);
  EXPECT_EQ(mlp.output_size(), 2);
  EXPECT_EQ(info.ticks_per_step, 50);
  EXPECT_DOUBLE_EQ(info.step_length_scale_m, 0.04);
  EXPECT_EQ(info.observation, (std::vector<std::string>{"a", "b"}));
}

TEST_F(PolicyFile, BrokenFilesNameTheFileAndTheField) {
  const std::string head = R"({"format": "stride-mlp-1", "observation": ["a", "b"],
                              "obs_mean": [0, 0], "obs_std": [1, 1], )";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"not json", "not a JSON object"},
      {R"({"format": "other"})", "format"},
      {head + R"("layers": [{"weight": [[1, 0], [0]], "bias": [0, 0]}]})", "ragged"},
      {head + R"("layers": [{"weight": [[1, 0], [0, 1]], "bias": [0, "x"]}]})", "bias[1]"},
      {head + R"("layers": [{"weight": [[1, 0], [0, 1]], "bias": [0, 0],
                             "activation": "sigmoid"}]})",
       "activation"},
      {head + R"("layers": [{"weight": [[1, 0, 0], [0, 1, 0]], "bias": [0, 0]}]})", "columns"},
      {head + R"("layers": [{"weight": [[1, 0], [0, 1]], "bias": [0, 0]}],
                 "ticks_per_step": 0})",
       "ticks_per_step"},
  };
  for (const auto& [text, field] : cases) {
    const auto p = write(text);
    try {
      load_mlp(p);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      EXPECT_THAT(e.what(), HasSubstr(p.string())) << text;
      EXPECT_THAT(e.what(), HasSubstr(field)) << text;
    }
  }
  EXPECT_THROW(load_mlp("/no/such/policy.json"), std::runtime_error);
}

}  // namespace
}  // namespace stride::policy
