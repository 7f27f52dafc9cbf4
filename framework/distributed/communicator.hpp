// The run loop's agreement between ranks (the Communicator itself is the SDK's,
// pois/communicator.hpp; MpiCommunicator in distributed/mpi/).
#pragma once

#include <string>

#include "pois/communicator.hpp"

namespace pois {

// What the ranks agreed on at a synchronisation point.
struct Agreement {
  bool stop = false;  // some rank was asked to stop (SIGINT/SIGTERM)
  int signal = 0;     // the signal that asked the lowest such rank (0: not known)
};

// Collective: every rank passes its error (empty: none), whether it was asked to stop and
// by which signal (0: none or not known). Throws RankFailure naming the lowest failing rank
// on every rank if any failed.
Agreement agree(Communicator& communicator, const std::string& error, bool stop = false, int signal = 0);

}  // namespace pois
