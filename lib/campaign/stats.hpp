// Campaign statistics: binomial confidence bounds for a requirement's
// probability and the success-run sample size (manual/campaigns.md "Statistics").
#pragma once
#include <vector>

namespace tt::campaign {

// One-sided Clopper-Pearson lower bound of P(success) at `confidence` from
// `successes` in `runs`: the p with P(X >= successes | p) = 1 - confidence.
double clopperPearsonLower(int successes, int runs, double confidence);

// Runs with zero failures needed to show P(success) >= p at `confidence`:
// the least n with p^n <= 1 - confidence (n >= ln(1-C)/ln(p)).
int runsNeeded(double p, double confidence);

// Percentile q in [0, 100] of `values` (sorted inside), linear between order
// statistics (the "type 7" rule of R and NumPy).
double percentile(std::vector<double> values, double q);

double mean(const std::vector<double>& values);
double stddev(const std::vector<double>& values);   // sample (n - 1) standard deviation

}  // namespace tt::campaign
