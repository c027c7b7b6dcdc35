// The statistics of one effect's DAF in one cell, and the one list of them: each statistic is
// declared once, in kDafStatisticFields, with its name (the column of cell_effect_stats and of
// the view daf_stats, the key of `study report --json`, the header of `study report --csv
// --cells`), the member that holds it, the schema version that added it and what it is. The
// schema's DDL, its migrations and its views of older files (schema.cpp), the store's insert and
// read (study_store.cpp), the report (study/cli/cmd_study.cpp) and verify's recomputation
// (study/study_verify.cpp) all walk this list; study/daf_statistics.cpp computes the values.
//
// To add a statistic: a member of DafStatistics and a row of kDafStatisticFields here (with the
// schema version that adds its column: kSchemaVersion, raised by one in schema.hpp if a released
// version lacks it), and its computation in study/daf_statistics.cpp (Summarise).
//
// Invariants:
//  1. the list is in column order, and a statistic's column, JSON key and CSV header are its
//     name (one spelling);
//  2. every statistic is a REAL column, NULL where it is undefined (NaN in memory: too few
//     samples, no spread); n, the samples summarised, is the one integer and is not in the list;
//  3. a statistic added after schema version 2 is NULL in a file summarised by a version that
//     lacked it, until its statistics are recomputed (verify accepts NULL there, for a file of
//     another bridgemc only).
#pragma once

#include <array>

namespace bridgemc::storage {

// Definitions: study/daf_statistics.hpp.
struct DafStatistics {
  long n = 0;
  double mean = 0, std = 0, ci95_low = 0, ci95_high = 0, p50 = 0, p90 = 0, p95 = 0, p99 = 0,
         max = 0;
  // The p95's distribution-free bounds; NaN: too few samples.
  double p95_ci_low = 0, p95_ci_high = 0, p95_upper95 = 0;
  // The Gumbel fit: location, scale, A*^2, 0.999 quantile; NaN: n < 10.
  double gumbel_loc = 0, gumbel_scale = 0, gumbel_ad = 0, gumbel_p999 = 0;
};

struct DafStatisticField {
  const char* name;              // invariant 1
  double DafStatistics::*value;  // the member that holds it
  int since_version;             // the schema version that added its column (2: the first)
  const char* what;              // the comment of its column in the DDL
};

inline constexpr std::array<DafStatisticField, 16> kDafStatisticFields = {{
    {"mean", &DafStatistics::mean, 2, ""},
    {"std", &DafStatistics::std, 2, "sample standard deviation (n - 1)"},
    {"ci95_low", &DafStatistics::ci95_low, 2, "mean -+ t(0.975, n-1) std / sqrt(n)"},
    {"ci95_high", &DafStatistics::ci95_high, 2, ""},
    {"p50", &DafStatistics::p50, 2, "quantiles, linear interpolation (type 7)"},
    {"p90", &DafStatistics::p90, 2, ""},
    {"p95", &DafStatistics::p95, 2, ""},
    {"p99", &DafStatistics::p99, 2, ""},
    {"max", &DafStatistics::max, 2, ""},
    {"p95_ci_low", &DafStatistics::p95_ci_low, 3,
     "order statistics holding the true p95 with >= 95 %"},
    {"p95_ci_high", &DafStatistics::p95_ci_high, 3,
     "(NULL: too few samples; README, \"Statistics\")"},
    {"p95_upper95", &DafStatistics::p95_upper95, 3,
     "the characteristic value: p95 at 95 % confidence"},
    {"gumbel_loc", &DafStatistics::gumbel_loc, 4,
     "Gumbel fit by maximum likelihood (NULL: n < 10)"},
    {"gumbel_scale", &DafStatistics::gumbel_scale, 4, ""},
    {"gumbel_ad", &DafStatistics::gumbel_ad, 4,
     "its Anderson-Darling A*^2: rejected at 5 % > 0.757"},
    {"gumbel_p999", &DafStatistics::gumbel_p999, 4, "the fit's 0.999 quantile"},
}};

}  // namespace bridgemc::storage
