// A time-dependent baseline V(s, t) = b_t: the mean return-to-go at time step t, averaged
// over the batch and smoothed across batches. A value function for the [value_function]
// slot of reinforce (baseline = "value"), trpo and ppo.
//
// It ignores the state, so it cannot tell a good state from a bad one at the same time
// step, but on finite-horizon tasks the return-to-go shrinks with t, and subtracting b_t
// already removes much of the variance of a policy gradient (the baseline never biases
// it: it does not depend on the action).
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <pois/pois.hpp>

namespace {

class TimeBaseline final : public pois::ValueFunction {
 public:
  static pois::ParamSchema schema() {
    return pois::ParamSchema()
        .real("decay", 0.5, "b_t = decay b_t + (1 - decay) batch mean (0: each fit starts afresh)")
        .range(0, 1, false, true)
        .integer("max_steps", 10000, "time steps with their own b_t; later steps share the last one")
        .range(1, 10000000);
  }
  TimeBaseline(const pois::Params& p, const pois::Context&)
      : decay_(p.real("decay")), table_(Eigen::VectorXd::Zero(p.integer("max_steps"))) {}

  // A fit is one round over every column of the batch (pois/value_function.hpp): the host
  // has add_partial sum the targets and counts per time step over each block of columns
  // it holds, adds the blocks' sums in block order (across processes in a distributed
  // run) and hands the total to finish_round. `rng` is the only randomness a value
  // function may use; this one needs none.
  void begin_fit(Eigen::Index columns_total, pois::Rng&) override {
    if (columns_total < 1) throw std::invalid_argument("time-baseline: nothing to fit");
    rounds_left_ = 1;
  }
  bool next_round(pois::FitRound& round) override {
    if (rounds_left_ == 0) return false;
    --rounds_left_;
    round.over_all_columns(2 * table_.size());  // [sums per step; counts per step]
    return true;
  }
  // out += the sums and counts of these columns only: additive over any split of the batch.
  void add_partial(const Eigen::Ref<const Eigen::MatrixXd>& observations,
                   const Eigen::Ref<const Eigen::VectorXd>& time_steps,
                   const Eigen::Ref<const Eigen::VectorXd>& targets,
                   Eigen::Ref<Eigen::VectorXd> out) override {
    if (time_steps.size() != targets.size() || observations.cols() != targets.size())
      throw std::invalid_argument("time-baseline: observations, time steps and targets differ in length");
    if (out.size() != 2 * table_.size())
      throw std::invalid_argument("time-baseline: a partial of the wrong size");
    if (!targets.allFinite()) throw std::invalid_argument("time-baseline: a target is not finite");
    for (Eigen::Index k = 0; k < targets.size(); ++k) {
      const Eigen::Index t = bucket(time_steps(k));
      out(t) += targets(k);
      out(table_.size() + t) += 1.0;
    }
  }
  // The batch's sums and counts, the same on every process.
  void finish_round(const Eigen::Ref<const Eigen::VectorXd>& sum) override {
    if (sum.size() != 2 * table_.size())
      throw std::invalid_argument("time-baseline: a sum of the wrong size");
    if (!sum.allFinite()) throw std::invalid_argument("time-baseline: the batch's sums are not finite");
    const auto sums = sum.head(table_.size()), counts = sum.tail(table_.size());
    for (Eigen::Index t = 0; t < table_.size(); ++t) {
      if (counts(t) == 0.0) continue;  // no episode reached t: keep what was learned
      const double mean = sums(t) / counts(t);
      table_(t) = fitted_ ? decay_ * table_(t) + (1.0 - decay_) * mean : mean;
    }
    fitted_ = true;
  }

  // values(k) from column k's time step only; 0 before the first fit.
  void predict(const Eigen::Ref<const Eigen::MatrixXd>&, const Eigen::Ref<const Eigen::VectorXd>& time_steps,
               Eigen::Ref<Eigen::VectorXd> values) override {
    if (values.size() != time_steps.size())
      throw std::invalid_argument("time-baseline: values and time steps differ in length");
    for (Eigen::Index k = 0; k < time_steps.size(); ++k) values(k) = table_(bucket(time_steps(k)));
  }

  // For checkpoints: [fitted; b_0 ... b_{max_steps-1}]. restore(state()) on a fresh
  // instance made from the same table continues exactly.
  Eigen::VectorXd state() const override {
    Eigen::VectorXd s(table_.size() + 1);
    s(0) = fitted_ ? 1.0 : 0.0;
    s.tail(table_.size()) = table_;
    return s;
  }
  void restore(const Eigen::Ref<const Eigen::VectorXd>& s) override {
    if (s.size() != table_.size() + 1)
      throw std::invalid_argument("time-baseline: the state has the wrong size");
    fitted_ = s(0) != 0.0;
    table_ = s.tail(table_.size());
  }

 private:
  Eigen::Index bucket(double t) const {
    if (!std::isfinite(t) || t < 0)
      throw std::invalid_argument("time-baseline: a time step is not a step index");
    return std::min<Eigen::Index>(static_cast<Eigen::Index>(t), table_.size() - 1);
  }

  double decay_;
  bool fitted_ = false;
  int rounds_left_ = 0;
  Eigen::VectorXd table_;
};

}  // namespace

POIS_VALUE_FUNCTION(time_baseline, TimeBaseline,
                    "V(s, t) = b_t, the mean return-to-go at step t, smoothed over batches")
