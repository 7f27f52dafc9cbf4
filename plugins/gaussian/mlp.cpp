#include "mlp.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "vector_tanh.hpp"

namespace pois::gaussian_plugin {

namespace {

using VectorMap = Eigen::Map<Eigen::VectorXd>;
using Packet = Eigen::internal::packet_traits<double>::type;
constexpr Eigen::Index lanes = Eigen::internal::packet_traits<double>::size;
// Register block of the products: up to max_rows units x max_packets packets of columns,
// one accumulator each, which with the loaded inputs fills most of the vector registers
// (32 with AVX-512, 16 with SSE or AVX).
constexpr int max_rows = lanes >= 8 ? 6 : 4;
constexpr int max_packets = lanes >= 8 ? 4 : 2;

// What a block does with its sums: the forward pass adds the bias and applies the
// activation; the backward pass (delta' = W^T delta * g'(a)) multiplies by the
// activation's derivative at the layer's output a.
enum class Epilogue { tanh, relu, identity, tanh_derivative, relu_derivative, none };
constexpr std::size_t epilogues = 6;

Epilogue forward_epilogue(Activation a) {
  return a == Activation::tanh ? Epilogue::tanh : a == Activation::relu ? Epilogue::relu : Epilogue::identity;
}
Epilogue backward_epilogue(Activation a) {
  return a == Activation::tanh   ? Epilogue::tanh_derivative
         : a == Activation::relu ? Epilogue::relu_derivative
                                 : Epilogue::none;
}

template <Epilogue E>
Packet finish(const Packet& sum, const double* bias, const double* g) {
  using namespace Eigen::internal;
  const Packet zero = pset1<Packet>(0.0);
  if constexpr (E == Epilogue::tanh) return vector_tanh(padd(sum, pset1<Packet>(*bias)));
  if constexpr (E == Epilogue::relu) {
    const Packet z = padd(sum, pset1<Packet>(*bias));
    return pselect(pcmp_lt(z, zero), zero, z);
  }
  if constexpr (E == Epilogue::identity) return padd(sum, pset1<Packet>(*bias));
  if constexpr (E == Epilogue::tanh_derivative) {
    const Packet a = pload<Packet>(g);
    return pmul(sum, psub(pset1<Packet>(1.0), pmul(a, a)));
  }
  if constexpr (E == Epilogue::relu_derivative) return pselect(pcmp_lt(zero, pload<Packet>(g)), sum, zero);
  return sum;
}

// Z(r, c) = finish(sum_k M(r, k) A(k, c)) for R rows and V packets of columns, with
// M(r, k) = m[r rs + k ks] (the forward pass: M = W, rs = 1, ks = units; the backward
// pass: M = W^T, rs = units, ks = 1), A and Z batch-major (strides lda, ldz), bias b(r)
// and the activations g (stride ldg) for the derivative. One accumulator per coefficient,
// k increasing: the same operations in every lane, so every column's result is its own.
template <Epilogue E, int R, int V>
void dense_block(const double* m, Eigen::Index rs, Eigen::Index ks, Eigen::Index in, const double* a,
                 Eigen::Index lda, const double* b, const double* g, Eigen::Index ldg, double* z,
                 Eigen::Index ldz) {
  using namespace Eigen::internal;
  Packet acc[R][V];
  {
    Packet x[V];
    for (int v = 0; v < V; ++v) x[v] = pload<Packet>(a + v * lanes);
    for (int r = 0; r < R; ++r) {
      const Packet mr = pset1<Packet>(m[r * rs]);
      for (int v = 0; v < V; ++v) acc[r][v] = pmul(mr, x[v]);
    }
  }
  for (Eigen::Index k = 1; k < in; ++k) {
    Packet x[V];
    for (int v = 0; v < V; ++v) x[v] = pload<Packet>(a + k * lda + v * lanes);
    for (int r = 0; r < R; ++r) {
      const Packet mr = pset1<Packet>(m[r * rs + k * ks]);
      for (int v = 0; v < V; ++v) acc[r][v] = pmadd(mr, x[v], acc[r][v]);
    }
  }
  for (int r = 0; r < R; ++r)
    for (int v = 0; v < V; ++v)
      pstore(z + r * ldz + v * lanes, finish<E>(acc[r][v], b + r, g + r * ldg + v * lanes));
}

using DenseBlock = void (*)(const double*, Eigen::Index, Eigen::Index, Eigen::Index, const double*,
                            Eigen::Index, const double*, const double*, Eigen::Index, double*, Eigen::Index);

template <Epilogue E, int R, int... V>
constexpr std::array<DenseBlock, sizeof...(V)> dense_row(std::integer_sequence<int, V...>) {
  return {&dense_block<E, R, V + 1>...};
}
template <Epilogue E, int... R>
constexpr std::array<std::array<DenseBlock, max_packets>, sizeof...(R)> dense_table(
    std::integer_sequence<int, R...>) {
  return {dense_row<E, R + 1>(std::make_integer_sequence<int, max_packets>())...};
}
template <std::size_t... E>
constexpr auto dense_tables(std::index_sequence<E...>) {
  return std::array{dense_table<static_cast<Epilogue>(E)>(std::make_integer_sequence<int, max_rows>())...};
}
// dense_blocks[epilogue][R - 1][V - 1]
constexpr auto dense_blocks = dense_tables(std::make_index_sequence<epilogues>());

// Z = finish(M A) over `packets` packets of columns: column blocks outermost, the rows
// in nearly equal blocks of at most max_rows (100 = 15 x 6 + 2 x 5).
void dense(Epilogue e, const double* m, Eigen::Index rs, Eigen::Index ks, Eigen::Index rows, Eigen::Index in,
           const double* a, Eigen::Index lda, const double* b, const double* g, Eigen::Index ldg, double* z,
           Eigen::Index ldz, Eigen::Index p0, int v) {
  const Eigen::Index nb = (rows + max_rows - 1) / max_rows, base = rows / nb, extra = rows % nb;
  const Eigen::Index c0 = p0 * lanes;
  Eigen::Index i0 = 0;
  for (Eigen::Index j = 0; j < nb; ++j) {
    const Eigen::Index r = base + (j < extra ? 1 : 0);
    dense_blocks[static_cast<std::size_t>(e)][static_cast<std::size_t>(r - 1)][static_cast<std::size_t>(
        v - 1)](m + i0 * rs, rs, ks, in, a + c0, lda, b == nullptr ? nullptr : b + i0,
                g == nullptr ? nullptr : g + i0 * ldg + c0, ldg, z + i0 * ldz + c0, ldz);
    i0 += r;
  }
}

// Weight gradient of one chunk: G(i, k) += sum_c D(i, c) A(k, c) over `packets` packets of
// columns, D and A batch-major. Lane-wise partial sums in column order, then each lane
// total added lane 0 first (predux): a fixed order for a given chunk.
constexpr int outer_rows = lanes >= 8 ? 4 : 2;
constexpr int outer_cols = 4;

template <int R, int K>
void outer_block(const double* d, Eigen::Index ldd, const double* a, Eigen::Index lda, Eigen::Index packets,
                 double* gw, Eigen::Index ldg) {
  using namespace Eigen::internal;
  Packet acc[R][K];
  for (int r = 0; r < R; ++r)
    for (int k = 0; k < K; ++k) acc[r][k] = pset1<Packet>(0.0);
  for (Eigen::Index p = 0; p < packets; ++p) {
    Packet x[K];
    for (int k = 0; k < K; ++k) x[k] = pload<Packet>(a + k * lda + p * lanes);
    for (int r = 0; r < R; ++r) {
      const Packet dr = pload<Packet>(d + r * ldd + p * lanes);
      for (int k = 0; k < K; ++k) acc[r][k] = pmadd(dr, x[k], acc[r][k]);
    }
  }
  for (int r = 0; r < R; ++r)
    for (int k = 0; k < K; ++k) gw[r + k * ldg] += predux(acc[r][k]);
}

using OuterBlock = void (*)(const double*, Eigen::Index, const double*, Eigen::Index, Eigen::Index, double*,
                            Eigen::Index);
template <int R, int... K>
constexpr std::array<OuterBlock, sizeof...(K)> outer_row(std::integer_sequence<int, K...>) {
  return {&outer_block<R, K + 1>...};
}
template <int... R>
constexpr std::array<std::array<OuterBlock, outer_cols>, sizeof...(R)> outer_table(
    std::integer_sequence<int, R...>) {
  return {outer_row<R + 1>(std::make_integer_sequence<int, outer_cols>())...};
}
constexpr auto outer_blocks = outer_table(std::make_integer_sequence<int, outer_rows>());

// gw (rows x cols, column-major) += D A^T over `packets` packets of columns.
void outer(const double* d, Eigen::Index ldd, Eigen::Index rows, const double* a, Eigen::Index lda,
           Eigen::Index cols, Eigen::Index packets, double* gw) {
  for (Eigen::Index i0 = 0; i0 < rows; i0 += outer_rows) {
    const Eigen::Index r = std::min<Eigen::Index>(outer_rows, rows - i0);
    for (Eigen::Index k0 = 0; k0 < cols; k0 += outer_cols) {
      const Eigen::Index k = std::min<Eigen::Index>(outer_cols, cols - k0);
      outer_blocks[static_cast<std::size_t>(r - 1)][static_cast<std::size_t>(k - 1)](
          d + i0 * ldd, ldd, a + k0 * lda, lda, packets, gw + i0 + k0 * rows, rows);
    }
  }
}

constexpr Eigen::Index padded(Eigen::Index columns) {
  return (columns + lanes - 1) / lanes * lanes;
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
  buffers_.resize(sizes_.size());
  column_.resize(sizes_.size());
  for (std::size_t l = 0; l < sizes_.size(); ++l)
    column_[l].setZero(static_cast<Eigen::Index>(sizes_[l]), lanes);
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
  const Eigen::Index ld = padded(width);
  if (buffers_.front().cols() < ld)
    for (std::size_t l = 0; l < sizes_.size(); ++l)
      buffers_[l].setZero(static_cast<Eigen::Index>(sizes_[l]), ld);
  // The padding lanes of the last packet compute on zeros (never on stale NaNs or
  // subnormals); their results are never read.
  buffers_.front().middleCols(width, ld - width).setZero();
  width_ = width;
}

void Mlp::run_layers(const double* theta, std::vector<RowMatrix>& buffers, Eigen::Index columns) const {
  const Eigen::Index ld = buffers.front().cols();
  const Eigen::Index packets = (columns + lanes - 1) / lanes;
  // Column blocks outermost, all layers for each: a block's activations are read by the
  // next layer while still in cache.
  for (Eigen::Index p0 = 0; p0 < packets; p0 += max_packets) {
    const auto v = static_cast<int>(std::min<Eigen::Index>(max_packets, packets - p0));
    for (std::size_t l = 0; l < layers(); ++l) {
      const auto n_in = static_cast<Eigen::Index>(sizes_[l]),
                 n_out = static_cast<Eigen::Index>(sizes_[l + 1]);
      const double* w = theta + offsets_[l];
      const Epilogue e = l + 1 == layers() ? Epilogue::identity : forward_epilogue(activation_);
      dense(e, w, 1, n_out, n_out, n_in, buffers[l].data(), ld, w + n_in * n_out, nullptr, 0,
            buffers[l + 1].data(), ld, p0, v);
    }
  }
}

void Mlp::forward(const double* theta, const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                  Eigen::Ref<Eigen::MatrixXd> outputs) {
  const Eigen::Index t = inputs.cols();
  if (inputs.rows() != static_cast<Eigen::Index>(sizes_.front()) || outputs.cols() != t ||
      outputs.rows() != static_cast<Eigen::Index>(sizes_.back()))
    throw std::invalid_argument("mlp: forward() got inputs or outputs of the wrong shape");
  ensure_width(t);
  buffers_.front().leftCols(t) = inputs;
  run_layers(theta, buffers_, t);
  outputs = buffers_.back().leftCols(t);
}

void Mlp::forward_column(const double* theta, const double* input, double* output) {
  const auto n_in = static_cast<Eigen::Index>(sizes_.front()),
             n_out = static_cast<Eigen::Index>(sizes_.back());
  // Lane 0 of a one-packet batch (the other lanes stay zero): the same instructions as
  // forward() gives that column.
  column_.front().col(0) = Eigen::Map<const Eigen::VectorXd>(input, n_in);
  run_layers(theta, column_, 1);
  Eigen::Map<Eigen::VectorXd>(output, n_out) = column_.back().col(0);
}

void Mlp::backward(const double* theta, const Eigen::Ref<const Eigen::MatrixXd>& inputs,
                   const Eigen::Ref<const Eigen::MatrixXd>& upstream, double* gradient) {
  const Eigen::Index t = inputs.cols();
  if (t != width_ || upstream.cols() != t || upstream.rows() != static_cast<Eigen::Index>(sizes_.back()))
    throw std::invalid_argument("mlp: backward() must follow forward() on the same inputs");
  if (delta_.cols() < backward_chunk) {
    const auto widest = static_cast<Eigen::Index>(*std::max_element(sizes_.begin(), sizes_.end()));
    delta_.setZero(widest, backward_chunk);
    delta_next_.setZero(widest, backward_chunk);
  }
  const Eigen::Index ld = buffers_.front().cols();
  // Chunks of backward_chunk columns, so that every layer's deltas of a chunk stay in
  // cache. buffers_[l] holds layer l's input (the clipped states for l = 0), batch-major;
  // the deltas are batch-major too, and zero in the padding lanes of the last packet, so
  // those add nothing to the sums.
  for (Eigen::Index c0 = 0; c0 < t; c0 += backward_chunk) {
    const Eigen::Index w = std::min(backward_chunk, t - c0);
    const Eigen::Index packets = (w + lanes - 1) / lanes;
    // delta_ holds dLoss/dz_l of the layer being processed (rows n_{l+1}).
    delta_.topLeftCorner(upstream.rows(), w) = upstream.middleCols(c0, w);
    delta_.block(0, w, upstream.rows(), packets * lanes - w).setZero();
    for (std::size_t l = layers(); l-- > 0;) {
      const auto n_in = static_cast<Eigen::Index>(sizes_[l]),
                 n_out = static_cast<Eigen::Index>(sizes_[l + 1]);
      const double* weights = theta + offsets_[l];
      double* gw = gradient + offsets_[l];
      VectorMap gb(gradient + offsets_[l] + n_out * n_in, n_out);
      const double* a = buffers_[l].data() + c0;
      outer(delta_.data(), backward_chunk, n_out, a, ld, n_in, packets, gw);
      gb += delta_.topLeftCorner(n_out, w).rowwise().sum();
      if (l == 0) break;
      // delta' = W^T delta * g'(a), a = this layer's input (the previous layer's output).
      for (Eigen::Index p0 = 0; p0 < packets; p0 += max_packets) {
        const auto v = static_cast<int>(std::min<Eigen::Index>(max_packets, packets - p0));
        dense(backward_epilogue(activation_), weights, n_out, 1, n_in, n_out, delta_.data(), backward_chunk,
              nullptr, a, ld, delta_next_.data(), backward_chunk, p0, v);
      }
      delta_.swap(delta_next_);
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
