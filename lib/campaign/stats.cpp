#include "campaign/stats.hpp"
#include <algorithm>
#include <cmath>
#include <gsl/gsl_cdf.h>

namespace tt::campaign {

double clopperPearsonLower(int successes, int runs, double confidence) {
    if (successes <= 0 || runs <= 0) return 0.0;
    // the lower limit is the (1 - C) quantile of Beta(s, n - s + 1)
    return gsl_cdf_beta_Pinv(1.0 - confidence, successes, runs - successes + 1);
}

int runsNeeded(double p, double confidence) {
    if (p <= 0) return 1;
    const double n = std::log(1.0 - confidence) / std::log(p);
    // a hair below an integer is that integer (0.9^22 vs 0.1 in floating point)
    return static_cast<int>(std::ceil(n - 1e-9));
}

double percentile(std::vector<double> values, double q) {
    if (values.empty()) return std::nan("");
    std::sort(values.begin(), values.end());
    const double h = (static_cast<double>(values.size()) - 1) * q / 100.0;
    const size_t lo = static_cast<size_t>(std::floor(h));
    const size_t hi = std::min(lo + 1, values.size() - 1);
    return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

double mean(const std::vector<double>& values) {
    if (values.empty()) return std::nan("");
    double s = 0;
    for (double v : values) s += v;
    return s / static_cast<double>(values.size());
}

double stddev(const std::vector<double>& values) {
    if (values.size() < 2) return 0.0;
    const double m = mean(values);
    double s = 0;
    for (double v : values) s += (v - m) * (v - m);
    return std::sqrt(s / static_cast<double>(values.size() - 1));
}

}  // namespace tt::campaign
