// The statistics of a study, over each seed's final value (its return_mean at the budget,
// as final.csv takes it): per figure and curve (statistics.csv), per figure and pair of
// curves (pairs.csv, power.csv), and across figures on normalised scores
// (aggregate-scores.csv and the performance profiles of profiles.svg), as rliable computes
// them (Agarwal et al. 2021) with Welch's test and its power (Colas et al. 2018).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace pois::campaign {

struct CurveFinals {
  std::string figure, curve;   // the figure's name, the curve's label
  std::vector<double> finals;  // per seed
  double trajectories = 0;     // at the budget
};

// A figure's scores normalised as (x - random) / (reference - random).
struct FigureScale {
  std::string figure;
  double random = 0, reference = 1;
};

struct ProfileSeries {
  std::string curve;
  std::vector<double> tau, fraction, lo, hi;  // fraction of runs scoring above tau, 95% band
};

struct StudyStatistics {
  std::string statistics_csv, pairs_csv, power_csv;
  std::string aggregate_scores_csv;     // empty when the study has no normalisation
  std::vector<ProfileSeries> profiles;  // idem
  std::vector<std::string> warnings;    // e.g. intervals from 2 seeds
};

inline constexpr std::size_t default_bootstrap_samples = 50000;
// Resamples per seed count of the bootstrap power (each runs a Welch test).
inline constexpr std::size_t power_bootstrap_samples = 2000;
// The most seeds per curve power.csv looks for.
inline constexpr std::size_t power_most_seeds = 1000;

// `scales` empty: no normalised scores. Intervals are left empty (with a warning) for
// curves of fewer than 3 seeds.
StudyStatistics study_statistics(const std::vector<CurveFinals>& curves,
                                 const std::vector<FigureScale>& scales, std::size_t bootstrap_samples);

}  // namespace pois::campaign
