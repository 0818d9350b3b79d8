// Campaign draws: every random number is a pure function of (seed, run index,
// variable name, attempt), a counter-based hash (SplitMix64 finalizer), so a
// run's draws do not depend on the order, the worker count or which other
// variables exist (manual/campaigns.md "Draws").
#pragma once
#include <cstdint>
#include <string_view>
#include <vector>

namespace tt::campaign {

// 64 well-mixed bits for (seed, run, name, attempt).
std::uint64_t drawBits(std::uint64_t seed, std::uint64_t run, std::string_view name, std::uint64_t attempt);

// Uniform on the open interval (0, 1), 53 bits.
double uniform01(std::uint64_t seed, std::uint64_t run, std::string_view name, std::uint64_t attempt = 0);

// Standard normal by the inverse CDF of uniform01.
double standardNormal(std::uint64_t seed, std::uint64_t run, std::string_view name, std::uint64_t attempt = 0);

// Normal(mean, sigma) truncated to [lo, hi] by resampling (attempt 0, 1, ...):
// the first draw inside is kept, never a clamped value. `maxAttempts` bounds
// the loop; the caller checks beforehand that [lo, hi] holds enough probability.
double truncatedNormal(std::uint64_t seed, std::uint64_t run, std::string_view name, double mean, double sigma,
                       double lo, double hi, int maxAttempts = 100000);

// Probability that Normal(mean, sigma) falls in [lo, hi].
double normalMass(double mean, double sigma, double lo, double hi);

// Index into `weights` (non-negative, positive sum) drawn with those weights.
int discreteIndex(double u, const std::vector<double>& weights);

// Lower-triangular L with L L^T = a (row-major n x n); false when a is not
// symmetric positive definite.
bool choleskyLower(std::vector<double> a, int n, std::vector<double>& l);

}  // namespace tt::campaign
