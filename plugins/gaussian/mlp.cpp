#include "mlp.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace pois::gaussian_plugin {

namespace {

using ConstVectorMap = Eigen::Map<const Eigen::VectorXd>;
using VectorMap = Eigen::Map<Eigen::VectorXd>;

// z.col(c) = W a.col(c) + b for NC columns: z_i = sum_k W(i,k) a_k in increasing k, then
// + b_i. Every column gets the same sequence of operations (see the class comment).
template <int NC>
void dense_columns(const double* w, const double* b, Eigen::Index out, Eigen::Index in, const double* a,
                   Eigen::Index lda, double* z, Eigen::Index ldz) {
  const ConstVectorMap w0(w, out);
  for (int c = 0; c < NC; ++c) VectorMap(z + c * ldz, out).noalias() = a[c * lda] * w0;
  for (Eigen::Index k = 1; k < in; ++k) {
    const ConstVectorMap wk(w + k * out, out);
    for (int c = 0; c < NC; ++c) VectorMap(z + c * ldz, out).noalias() += a[c * lda + k] * wk;
  }
  const ConstVectorMap bias(b, out);
  for (int c = 0; c < NC; ++c) VectorMap(z + c * ldz, out) += bias;
}

// z = W a + b over all columns, 4 at a time.
void dense(const double* w, const double* b, Eigen::Index out, Eigen::Index in, const double* a, double* z,
           Eigen::Index columns) {
  Eigen::Index t = 0;
  for (; t + 4 <= columns; t += 4) dense_columns<4>(w, b, out, in, a + t * in, in, z + t * out, out);
  for (; t < columns; ++t) dense_columns<1>(w, b, out, in, a + t * in, in, z + t * out, out);
}

}  // namespace

Activation parse_activation(std::string_view name) {
  if (name == "tanh") return Activation::tanh;
  if (name == "relu") return Activation::relu;
  if (name == "identity") return Activation::identity;
  throw std::invalid_argument("unknown activation '" + std::string(name) +
                              "' (expected tanh, relu or identity)");
}

std::vector<std::size_t> Mlp::parse_hidden(const std::vector<double>& hidden, const std::string& /*who*/) {
  std::vector<std::size_t> sizes;
  for (std::size_t i = 0; i < hidden.size(); ++i) {
    const double h = hidden[i];
    if (!(h >= 1.0) || h != std::floor(h) || h > 1e6)
      throw ParamError("hidden", "element " + std::to_string(i) +
                                     " must be a positive integer of at most 1e6, got " + format_real(h));
    sizes.push_back(static_cast<std::size_t>(h));
  }
  return sizes;
}

Mlp::Mlp(std::size_t inputs, const std::vector<std::size_t>& hidden, std::size_t outputs,
         Activation activation)
    : activation_(activation) {
  if (inputs == 0 || outputs == 0)
    throw std::invalid_argument("mlp: needs at least one input and one output");
  sizes_.push_back(inputs);
  for (std::size_t h : hidden) sizes_.push_back(h);
  sizes_.push_back(outputs);
  for (std::size_t l = 0; l + 1 < sizes_.size(); ++l) {
    offsets_.push_back(parameter_count_);
    parameter_count_ += sizes_[l + 1] * sizes_[l] + sizes_[l + 1];
  }
  activations_.resize(layers() > 0 ? layers() - 1 : 0);
  std::size_t widest = 0;
  for (std::size_t s : sizes_) widest = std::max(widest, s);
  column_a_.resize(static_cast<Eigen::Index>(widest));
  column_b_.resize(static_cast<Eigen::Index>(widest));
}

void Mlp::initialize(Rng& rng, double* theta) const {
  for (std::size_t l = 0; l < layers(); ++l) {
    const std::size_t in = sizes_[l], out = sizes_[l + 1];
    const double limit = std::sqrt(6.0 / static_cast<double>(in + out));
    double* w = theta + offsets_[l];
    for (std::size_t i = 0; i < in * out; ++i) w[i] = rng.uniform(-limit, limit);
    for (std::size_t i = 0; i < out; ++i) w[in * out + i] = 0.0;
  }
}

void Mlp::ensure_width(Eigen::Index width) {
  for (std::size_t l = 0; l < activations_.size(); ++l)
    if (activations_[l].cols() < width)
      activations_[l].resize(static_cast<Eigen::Index>(sizes_[l + 1]), width);
  width_ = width;
}

void Mlp::activate(Eigen::Ref<Eigen::MatrixXd> z) const {
  double* p = z.data();
  const Eigen::Index n = z.size();
  switch (activation_) {
    case Activation::tanh:
      // std::tanh per coefficient: Eigen's vectorised tanh is an approximation whose
      // result could differ between packet and scalar positions.
      for (Eigen::Index i = 0; i < n; ++i) p[i] = std::tanh(p[i]);
      break;
    case Activation::relu:
      for (Eigen::Index i = 0; i < n; ++i) p[i] = p[i] > 0.0 ? p[i] : 0.0;
      break;
    case Activation::identity:
      break;
  }
}

void Mlp::forward(const double* theta, const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                  Eigen::Ref<Eigen::MatrixXd> outputs) {
  const Eigen::Index t = inputs.cols();
  if (inputs.rows() != static_cast<Eigen::Index>(sizes_.front()) || outputs.cols() != t ||
      outputs.rows() != static_cast<Eigen::Index>(sizes_.back()))
    throw std::invalid_argument("mlp: forward() got inputs or outputs of the wrong shape");
  if (inputs.outerStride() != inputs.rows() || outputs.outerStride() != outputs.rows())
    throw std::invalid_argument("mlp: forward() needs contiguous columns");
  ensure_width(t);
  const double* in = inputs.data();
  for (std::size_t l = 0; l < layers(); ++l) {
    const auto n_in = static_cast<Eigen::Index>(sizes_[l]), n_out = static_cast<Eigen::Index>(sizes_[l + 1]);
    const double* w = theta + offsets_[l];
    const bool last = l + 1 == layers();
    double* out = last ? outputs.data() : activations_[l].data();
    dense(w, w + n_in * n_out, n_out, n_in, in, out, t);
    if (!last) activate(activations_[l].leftCols(t));
    in = out;
  }
}

void Mlp::forward_column(const double* theta, const double* input, double* output) {
  const double* in = input;
  for (std::size_t l = 0; l < layers(); ++l) {
    const auto n_in = static_cast<Eigen::Index>(sizes_[l]), n_out = static_cast<Eigen::Index>(sizes_[l + 1]);
    const double* w = theta + offsets_[l];
    const bool last = l + 1 == layers();
    double* out = last ? output : (l % 2 == 0 ? column_a_.data() : column_b_.data());
    dense_columns<1>(w, w + n_in * n_out, n_out, n_in, in, n_in, out, n_out);
    if (!last) activate(Eigen::Map<Eigen::MatrixXd>(out, n_out, 1));
    in = out;
  }
}

void Mlp::backward(const double* theta, const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                   const Eigen::Ref<const Eigen::MatrixXd>& upstream, double* gradient) {
  const Eigen::Index t = inputs.cols();
  if (t != width_ || upstream.cols() != t || upstream.rows() != static_cast<Eigen::Index>(sizes_.back()))
    throw std::invalid_argument("mlp: backward() must follow forward() on the same inputs");
  const auto widest = column_a_.size();
  if (delta_.cols() < backward_chunk) {
    delta_.resize(widest, backward_chunk);
    delta_next_.resize(widest, backward_chunk);
  }
  // Chunks of backward_chunk columns keep Eigen's matrix-matrix packing buffers small
  // enough for its stack allocation, so this allocates nothing.
  for (Eigen::Index c0 = 0; c0 < t; c0 += backward_chunk) {
    const Eigen::Index w = std::min(backward_chunk, t - c0);
    // delta_ holds dLoss/dz_l of the layer being processed (rows n_{l+1}).
    delta_.topLeftCorner(upstream.rows(), w) = upstream.middleCols(c0, w);
    for (std::size_t l = layers(); l-- > 0;) {
      const auto n_in = static_cast<Eigen::Index>(sizes_[l]),
                 n_out = static_cast<Eigen::Index>(sizes_[l + 1]);
      const Eigen::Map<const Eigen::MatrixXd> weights(theta + offsets_[l], n_out, n_in);
      Eigen::Map<Eigen::MatrixXd> gw(gradient + offsets_[l], n_out, n_in);
      VectorMap gb(gradient + offsets_[l] + n_out * n_in, n_out);
      const auto delta = delta_.topLeftCorner(n_out, w);
      if (l == 0)
        gw.noalias() += delta * inputs.middleCols(c0, w).transpose();
      else
        gw.noalias() += delta * activations_[l - 1].middleCols(c0, w).transpose();
      gb += delta.rowwise().sum();
      if (l == 0) break;
      auto next = delta_next_.topLeftCorner(n_in, w);
      next.noalias() = weights.transpose() * delta;
      const auto a = activations_[l - 1].middleCols(c0, w).array();
      switch (activation_) {
        case Activation::tanh:
          next.array() *= 1.0 - a.square();
          break;
        case Activation::relu:
          next.array() *= (a > 0.0).cast<double>();
          break;
        case Activation::identity:
          break;
      }
      delta_.topLeftCorner(n_in, w) = next;
    }
  }
}

std::vector<std::size_t> Mlp::parameter_groups(std::string_view grouping) const {
  std::vector<std::size_t> groups(parameter_count_, 0);
  if (grouping == "all") return groups;
  const bool neuron = grouping == "neuron";
  if (!neuron && grouping != "layer") return {};
  std::size_t first = 0;  // first group index of the current layer
  for (std::size_t l = 0; l < layers(); ++l) {
    const std::size_t in = sizes_[l], out = sizes_[l + 1], off = offsets_[l];
    for (std::size_t k = 0; k < in; ++k)
      for (std::size_t i = 0; i < out; ++i) groups[off + i + out * k] = neuron ? first + i : first;
    for (std::size_t i = 0; i < out; ++i) groups[off + out * in + i] = neuron ? first + i : first;
    first += neuron ? out : 1;
  }
  return groups;
}

}  // namespace pois::gaussian_plugin
