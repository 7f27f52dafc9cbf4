#include "run/batch_file.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

namespace pois {

namespace {

// Round-trip precision; "" for NaN (not computed), as progress.csv's cells.
void append_real(std::string& out, double v) {
  if (std::isnan(v)) return;
  if (std::isinf(v)) {
    out += v > 0 ? "inf" : "-inf";
    return;
  }
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  out += text;
}

}  // namespace

std::string batch_file_name(std::size_t iteration) {
  char name[40];
  std::snprintf(name, sizeof name, "iteration-%06zu.csv", iteration);
  return name;
}

std::string format_batch_file(const IterationRecord& record, const Batch& batch, std::string_view algorithm) {
  const IterationReport& r = record.report;
  const std::size_t n = batch.episodes();
  std::string out = "# pois batch: iteration=" + std::to_string(record.iteration) +
                    " algorithm=" + std::string(algorithm) + " episodes=" + std::to_string(n);
  const std::pair<const char*, double> header[] = {{"estimate", r.estimate},
                                                   {"bound", r.bound},
                                                   {"bound_start", r.bound_start},
                                                   {"divergence", r.divergence},
                                                   {"ess", r.ess}};
  for (const auto& [name, value] : header) {
    out += std::string(" ") + name + "=";
    append_real(out, value);
  }
  out += "\nepisode,return,discounted_return,length,terminated,log_weight,normalized_weight";
  const auto d = static_cast<std::size_t>(
      batch.parameters.cols() == static_cast<Eigen::Index>(n) && n > 0 ? batch.parameters.rows() : 0);
  for (std::size_t j = 0; j < d; ++j) {
    out += ",theta_";
    out += std::to_string(j);
  }
  out += "\n";

  // Normalised weights in log space: exp(l_i - LSE(l)).
  const Eigen::VectorXd& l = r.log_weights;
  const bool weighted = l.size() == static_cast<Eigen::Index>(n) && n > 0;
  double lse = std::numeric_limits<double>::quiet_NaN();
  if (weighted) {
    const double m = l.maxCoeff();
    lse = std::isfinite(m) ? m + std::log((l.array() - m).exp().sum()) : m;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    out += std::to_string(i);
    out += ',';
    append_real(out, batch.undiscounted_returns(e));
    out += ",";
    append_real(out, batch.returns(e));
    // Appended piece by piece: g++ 12 warns falsely (-Wrestrict) on "," + std::to_string().
    out += ',';
    out += std::to_string(batch.length(i));
    out += batch.terminated[i] ? ",1," : ",0,";
    if (weighted) {
      append_real(out, l(e));
      out += ",";
      append_real(out, std::isfinite(lse) ? std::exp(l(e) - lse) : std::numeric_limits<double>::quiet_NaN());
    } else {
      out += ",";
    }
    for (std::size_t j = 0; j < d; ++j) {
      out += ",";
      append_real(out, batch.parameters(static_cast<Eigen::Index>(j), e));
    }
    out += "\n";
  }
  return out;
}

}  // namespace pois
