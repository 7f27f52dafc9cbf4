// The baselines POIS is compared with, as algorithms: pois-baselines.so.
#include <pois/plugin.hpp>

#include "pgpe.hpp"
#include "ppo.hpp"
#include "reinforce.hpp"
#include "trpo.hpp"

POIS_ALGORITHM(reinforce, pois::Reinforce,
               "REINFORCE / G(PO)MDP: action-based likelihood-ratio policy gradient, one step per batch")
POIS_ALGORITHM(pgpe, pois::Pgpe,
               "PGPE: parameter-based policy gradient over a hyperpolicy, one step per batch")
POIS_ALGORITHM(trpo, pois::Trpo,
               "TRPO: natural gradient by conjugate gradient, KL trust region, GAE with a critic")
POIS_ALGORITHM(ppo, pois::Ppo, "PPO: clipped surrogate, minibatch Adam epochs, GAE with a critic")
