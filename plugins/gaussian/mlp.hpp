// A fully connected network (multi-layer perceptron) over a flat parameter vector:
// the shared core of mlp-policy and mlp-controller.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <pois/params.hpp>
#include <pois/rng.hpp>

namespace pois::gaussian_plugin {

enum class Activation { tanh, relu, identity };

Activation parse_activation(std::string_view name);

// Parameter layout: layer by layer (l = 0 .. L-1, sizes n_0 = input, ..., n_L = output),
//   W_l   n_{l+1} x n_l, column-major (W_l(i, k) at offset_l + i + n_{l+1} k)
//   b_l   n_{l+1}
// Hidden layers apply the activation, the output layer is linear.
//
// Bit stability: forward() computes every output coefficient as the sequential sum
// z_i = (((W(i,0) a_0) + W(i,1) a_1) + ...) + b_i, in increasing k, by the same
// expression whatever the column's position in the call and however many columns the
// call has (blocks of 4 columns and the remainder run the same template). No blocked
// matrix-matrix kernel is used there, because those change the summation order at the
// edges of their blocks. A column's output therefore depends only on that column and
// the parameters, which the sampler's determinism across thread counts relies on.
// backward() uses Eigen matrix-matrix products on chunks of 32 columns (its sums run
// over the batch; chunks keep Eigen's packing buffers on the stack).
class Mlp {
 public:
  Mlp() = default;
  Mlp(std::size_t inputs, const std::vector<std::size_t>& hidden, std::size_t outputs, Activation activation);

  std::size_t inputs() const { return sizes_.front(); }
  std::size_t outputs() const { return sizes_.back(); }
  std::size_t layers() const { return sizes_.size() - 1; }
  const std::vector<std::size_t>& sizes() const { return sizes_; }
  std::size_t parameter_count() const { return parameter_count_; }
  // Columns of the last forward() (whose activations backward() uses).
  Eigen::Index width() const { return width_; }
  // Offset of W_l in the parameter vector (b_l follows it).
  std::size_t weight_offset(std::size_t l) const { return offsets_[l]; }

  // Xavier (Glorot) uniform weights U(-sqrt(6/(n_in+n_out)), +...), zero biases.
  void initialize(Rng& rng, double* theta) const;

  // outputs (n_L x T) = network(inputs (n_0 x T)); keeps every layer's activations for
  // backward(). Grows its scratch only when T exceeds every earlier call.
  void forward(const double* theta, const Eigen::Ref<const Eigen::MatrixXd>& inputs,
               Eigen::Ref<Eigen::MatrixXd> outputs);
  // After forward() with the same theta and inputs: adds sum_t (d out_t / d theta)^T
  // upstream_t to gradient (parameter_count() entries).
  void backward(const double* theta, const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                const Eigen::Ref<const Eigen::MatrixXd>& upstream, double* gradient);

  // Forward for one column with its own parameters, through the same kernel as forward()
  // (bit-identical to forward() on that column). Uses `a` and `b` (max width) as scratch.
  void forward_column(const double* theta, const double* input, double* output);

  // Group index of each parameter: "neuron" (W_l row i and b_l(i) form a group),
  // "layer" (W_l and b_l), "all" (one group); empty for any other name.
  std::vector<std::size_t> parameter_groups(std::string_view grouping) const;

  // Parses the `hidden` real_list (positive integers) and throws std::invalid_argument otherwise.
  static std::vector<std::size_t> parse_hidden(const std::vector<double>& hidden, const std::string& who);

 private:
  static constexpr Eigen::Index backward_chunk = 32;

  void ensure_width(Eigen::Index width);
  void activate(Eigen::Ref<Eigen::MatrixXd> z) const;

  std::vector<std::size_t> sizes_, offsets_;
  std::size_t parameter_count_ = 0;
  Activation activation_ = Activation::tanh;
  Eigen::Index width_ = 0;                    // columns of the last forward()
  std::vector<Eigen::MatrixXd> activations_;  // layer l's output (hidden layers), grow-only
  Eigen::MatrixXd delta_, delta_next_;        // backward scratch
  Eigen::VectorXd column_a_, column_b_;       // forward_column scratch
};

}  // namespace pois::gaussian_plugin
