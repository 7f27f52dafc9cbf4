// An algorithm's checkpointed state as one flat vector: counters, then blocks of
// sub-states (a step rule's, a critic's, Adam's), each preceded by its length.
#pragma once

#include <Eigen/Core>
#include <stdexcept>
#include <string>
#include <vector>

namespace pois {

class StateWriter {
 public:
  StateWriter& value(double x) {
    values_.push_back(x);
    return *this;
  }
  StateWriter& block(const Eigen::Ref<const Eigen::VectorXd>& v) {
    values_.push_back(static_cast<double>(v.size()));
    values_.insert(values_.end(), v.data(), v.data() + v.size());
    return *this;
  }
  Eigen::VectorXd done() const {
    return Eigen::Map<const Eigen::VectorXd>(values_.data(), std::ssize(values_));
  }

 private:
  std::vector<double> values_;
};

// Throws std::invalid_argument naming `what` when the vector is too short or too long.
class StateReader {
 public:
  StateReader(const Eigen::VectorXd& state, std::string what) : state_(state), what_(std::move(what)) {}
  double value() {
    need(1);
    return state_(at_++);
  }
  Eigen::VectorXd block() {
    const double n = value();
    if (!(n >= 0.0) || n != static_cast<double>(static_cast<Eigen::Index>(n))) fail();
    need(static_cast<Eigen::Index>(n));
    Eigen::VectorXd v = state_.segment(at_, static_cast<Eigen::Index>(n));
    at_ += static_cast<Eigen::Index>(n);
    return v;
  }
  void finish() const {
    if (at_ != state_.size()) fail();
  }

 private:
  void need(Eigen::Index n) const {
    if (at_ + n > state_.size()) fail();
  }
  [[noreturn]] void fail() const {
    throw std::invalid_argument(what_ + ": the saved state (" + std::to_string(state_.size()) +
                                " values) does not fit this algorithm");
  }
  const Eigen::VectorXd& state_;
  std::string what_;
  Eigen::Index at_ = 0;
};

}  // namespace pois
