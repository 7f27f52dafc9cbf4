#include "algorithms/algorithm.hpp"

#include <string>

namespace pois {

void Algorithm::restore(const Eigen::VectorXd& state) {
  if (state.size() != 0)
    throw std::invalid_argument("the algorithm keeps no state, the checkpoint has " +
                                std::to_string(state.size()) + " values");
}

}  // namespace pois
