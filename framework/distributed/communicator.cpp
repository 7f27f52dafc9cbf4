#include "distributed/communicator.hpp"

#include <cstdlib>

namespace pois {

Agreement agree(Communicator& communicator, const std::string& error, bool stop, int signal) {
  // "e<message>" for a failed rank, "s<signal>" asked to stop, "-" neither.
  std::string mine = !error.empty() ? "e" : stop ? "s" : "-";
  mine += !error.empty() ? error : stop ? std::to_string(signal) : std::string();
  const std::vector<std::string> all = communicator.all_gather(mine);
  Agreement a;
  for (std::size_t r = 0; r < all.size(); ++r) {
    if (!all[r].empty() && all[r][0] == 'e') throw RankFailure(static_cast<int>(r), all[r].substr(1));
    if (all[r].empty() || all[r][0] != 's') continue;
    // The signal goes with the stop, so that every rank exits 128 + the signal that was sent.
    const int s = std::atoi(all[r].c_str() + 1);
    if (!a.stop || a.signal == 0) a.signal = s;
    a.stop = true;
  }
  return a;
}

}  // namespace pois
