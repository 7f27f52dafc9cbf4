// A task for the distributed tests: the 1-D walk x' = x + 0.1 a (reward -x^2) that can
// sleep per episode (to make a run slow enough to interrupt) and throw from step() in
// the rank that mpirun numbered `fail_rank` (Open MPI's OMPI_COMM_WORLD_RANK), once that
// process has started `fail_after` episodes.
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <thread>

#include "pois/pois.hpp"

namespace pois::mpitest_plugin {

struct RankFailingWalk {
  static ParamSchema schema() {
    return ParamSchema()
        .integer("fail_rank", -1, "rank whose step() throws (-1: none)")
        .at_least(-1)
        .integer("fail_after", 0, "episodes that rank starts before it throws")
        .at_least(0)
        .integer("sleep_ms", 0, "milliseconds each reset() sleeps")
        .at_least(0);
  }
  explicit RankFailingWalk(const Params& p)
      : fail_rank(p.integer("fail_rank")),
        fail_after(p.integer("fail_after")),
        sleep_ms(p.integer("sleep_ms")) {
    const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
    failing = fail_rank >= 0 && rank && std::stoll(rank) == fail_rank;
  }
  Box observation_space() const { return Box::unbounded(1); }
  Box action_space() const { return Box::symmetric(1, 1.0); }
  void reset(Rng& rng, double* obs) {
    if (sleep_ms > 0) std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms));
    ++episodes;
    x = 1.0 + 0.1 * rng.uniform(-1, 1);
    obs[0] = x;
  }
  Transition step(const double* a, Rng&, double* obs) {
    if (failing && episodes > fail_after)
      throw std::runtime_error("rank-failing-walk: failing on purpose after " + std::to_string(fail_after) +
                               " episodes");
    x += 0.1 * a[0];
    obs[0] = x;
    return {-x * x, std::abs(x) > 10.0};
  }
  std::int64_t fail_rank, fail_after, sleep_ms, episodes = 0;
  bool failing = false;
  double x = 0;
};

}  // namespace pois::mpitest_plugin

POIS_ENVIRONMENT(rank_failing_walk, pois::mpitest_plugin::RankFailingWalk,
                 "1-D walk that throws in one MPI rank (tests)")

namespace pois::mpitest_plugin {

// A critic for the distributed tests: V = 0, fitted by one round of one number, whose
// add_partial throws in rank `fail_rank` from its `fail_after`-th fit on, while the other
// ranks wait for that rank inside the round's ordered sum.
class RankFailingCritic final : public ValueFunction {
 public:
  static ParamSchema schema() {
    return ParamSchema()
        .integer("fail_rank", -1, "rank whose add_partial throws (-1: none)")
        .at_least(-1)
        .integer("fail_after", 0, "fits that rank completes before it throws")
        .at_least(0);
  }
  RankFailingCritic(const Params& p, const Context&) : fail_after_(p.integer("fail_after")) {
    const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
    failing_ = p.integer("fail_rank") >= 0 && rank && std::stoll(rank) == p.integer("fail_rank");
  }
  void begin_fit(Eigen::Index, Rng&) override { rounds_left_ = 1; }
  bool next_round(FitRound& round) override {
    if (rounds_left_ == 0) return false;
    --rounds_left_;
    round.over_all_columns(1);
    return true;
  }
  void add_partial(const Eigen::Ref<const Eigen::MatrixXd>&, const Eigen::Ref<const Eigen::VectorXd>&,
                   const Eigen::Ref<const Eigen::VectorXd>& targets,
                   Eigen::Ref<Eigen::VectorXd> out) override {
    if (failing_ && fits_ >= fail_after_)
      throw std::runtime_error("rank-failing-critic: failing on purpose in fit " + std::to_string(fits_));
    out(0) += targets.sum();
  }
  void finish_round(const Eigen::Ref<const Eigen::VectorXd>&) override { ++fits_; }
  void predict(const Eigen::Ref<const Eigen::MatrixXd>&, const Eigen::Ref<const Eigen::VectorXd>&,
               Eigen::Ref<Eigen::VectorXd> values) override {
    values.setZero();
  }
  Eigen::VectorXd state() const override { return Eigen::VectorXd::Constant(1, static_cast<double>(fits_)); }
  void restore(const Eigen::Ref<const Eigen::VectorXd>& state) override {
    fits_ = static_cast<std::int64_t>(state(0));
  }

 private:
  std::int64_t fail_after_, fits_ = 0, rounds_left_ = 0;
  bool failing_ = false;
};

}  // namespace pois::mpitest_plugin

POIS_VALUE_FUNCTION(rank_failing_critic, pois::mpitest_plugin::RankFailingCritic,
                    "V = 0 critic whose fit throws in one MPI rank (tests)")
