// Cells of the CSV files a campaign writes (aggregate.csv, final.csv, statistics.csv, ...).
#pragma once

#include <string>

namespace pois::campaign {

// A number as a CSV cell: %.10g, empty for NaN.
std::string csv_number(double v);
// Text as a CSV cell (RFC 4180): quoted, inner quotes doubled, when it holds a comma,
// quote or line break (a curve's label may: "PPO, linear critic").
std::string csv_text(const std::string& text);

}  // namespace pois::campaign
