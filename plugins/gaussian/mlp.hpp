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
// Forward kernel (mlp.cpp): activations are kept batch-major (one row per unit, the batch
// along the row, padded to a multiple of the SIMD packet width), and a register-blocked
// kernel computes blocks of up to 6 units x 4 packets of columns, GEMM-like, with one
// accumulator per output coefficient:
//   z_i = fma(W(i,n-1), a_{n-1}, ... fma(W(i,1), a_1, W(i,0) a_0)) + b_i,
// in increasing k, then the activation (vector_tanh.hpp) on the registers. Each column is
// one SIMD lane and every lane runs the same instructions, so a column's output depends
// only on that column and the parameters, bit for bit, whatever its position in the call,
// the call's width or the blocking (which the sampler's determinism across thread counts
// relies on). Whether "fma" is fused follows Eigen's pmadd: fused where the build targets
// FMA (-march=native on this machine), multiply-then-add otherwise.
// backward() runs on chunks of 256 columns, so that a chunk's deltas stay in cache: the
// deltas of the layer below come from the same kernel (W^T delta, times the activation's
// derivative), and the weight gradient sum_t delta_t a_t^T from a register-blocked kernel
// that sums each chunk lane-wise in column order. Its sums run over the batch, in an order
// fixed by the columns' positions in the call.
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
  using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  static constexpr Eigen::Index backward_chunk = 256;  // a multiple of every packet width

  void ensure_width(Eigen::Index width);
  // Runs the network on `columns` batch-major columns of buffers_[0] (stride ld), writing
  // buffers_[l + 1] (the last is the output).
  void run_layers(const double* theta, std::vector<RowMatrix>& buffers, Eigen::Index columns) const;

  std::vector<std::size_t> sizes_, offsets_;
  std::size_t parameter_count_ = 0;
  Activation activation_ = Activation::tanh;
  Eigen::Index width_ = 0;          // columns of the last forward()
  std::vector<RowMatrix> buffers_;  // per layer boundary l: n_l x padded width, batch-major, grow-only
  std::vector<RowMatrix> column_;   // the same for forward_column (one packet of columns)
  RowMatrix delta_, delta_next_;    // backward scratch, widest x backward_chunk, batch-major
};

}  // namespace pois::gaussian_plugin
