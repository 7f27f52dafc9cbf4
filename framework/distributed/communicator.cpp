#include "distributed/communicator.hpp"

namespace pois {

Agreement agree(Communicator& communicator, const std::string& error, bool stop) {
  // "e<message>" for a failed rank, "s" asked to stop, "-" neither.
  const std::vector<std::string> all = communicator.all_gather(!error.empty() ? "e" + error
                                                               : stop         ? std::string("s")
                                                                              : std::string("-"));
  Agreement a;
  for (std::size_t r = 0; r < all.size(); ++r) {
    if (!all[r].empty() && all[r][0] == 'e') throw RankFailure(static_cast<int>(r), all[r].substr(1));
    a.stop = a.stop || all[r] == "s";
  }
  return a;
}

}  // namespace pois
