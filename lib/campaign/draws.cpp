#include "campaign/draws.hpp"
#include <cmath>
#include <gsl/gsl_cdf.h>

namespace tt::campaign {
namespace {

std::uint64_t splitmix(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

// FNV-1a of the name: the variable's stream does not depend on its position.
std::uint64_t nameHash(std::string_view name) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char c : name) h = (h ^ c) * 0x100000001b3ULL;
    return h;
}

}  // namespace

std::uint64_t drawBits(std::uint64_t seed, std::uint64_t run, std::string_view name, std::uint64_t attempt) {
    std::uint64_t h = splitmix(seed);
    h = splitmix(h ^ run);
    h = splitmix(h ^ nameHash(name));
    return splitmix(h ^ attempt);
}

double uniform01(std::uint64_t seed, std::uint64_t run, std::string_view name, std::uint64_t attempt) {
    return (static_cast<double>(drawBits(seed, run, name, attempt) >> 11) + 0.5) * 0x1.0p-53;
}

double standardNormal(std::uint64_t seed, std::uint64_t run, std::string_view name, std::uint64_t attempt) {
    return gsl_cdf_ugaussian_Pinv(uniform01(seed, run, name, attempt));
}

double truncatedNormal(std::uint64_t seed, std::uint64_t run, std::string_view name, double mean, double sigma,
                       double lo, double hi, int maxAttempts) {
    for (int k = 0; k < maxAttempts; ++k) {
        const double x = mean + sigma * standardNormal(seed, run, name, static_cast<std::uint64_t>(k));
        if (x >= lo && x <= hi) return x;
    }
    return std::nan("");
}

double normalMass(double mean, double sigma, double lo, double hi) {
    return gsl_cdf_ugaussian_P((hi - mean) / sigma) - gsl_cdf_ugaussian_P((lo - mean) / sigma);
}

int discreteIndex(double u, const std::vector<double>& weights) {
    double total = 0;
    for (double w : weights) total += w;
    double acc = 0;
    for (size_t i = 0; i < weights.size(); ++i) {
        acc += weights[i];
        if (u * total < acc) return static_cast<int>(i);
    }
    return static_cast<int>(weights.size()) - 1;
}

bool choleskyLower(std::vector<double> a, int n, std::vector<double>& l) {
    l.assign(static_cast<size_t>(n) * n, 0.0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            if (std::abs(a[i * n + j] - a[j * n + i]) > 1e-12) return false;
    for (int j = 0; j < n; ++j) {
        double d = a[j * n + j];
        for (int k = 0; k < j; ++k) d -= l[j * n + k] * l[j * n + k];
        if (!(d > 0)) return false;
        l[j * n + j] = std::sqrt(d);
        for (int i = j + 1; i < n; ++i) {
            double s = a[i * n + j];
            for (int k = 0; k < j; ++k) s -= l[i * n + k] * l[j * n + k];
            l[i * n + j] = s / l[j * n + j];
        }
    }
    return true;
}

}  // namespace tt::campaign
