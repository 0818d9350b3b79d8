// make bench-peers: the same models in treetops, Simbody 3.7 and MuJoCo 2.2.2.
// Each side builds the model, sets one state, returns its accelerations in the
// treetops convention, and times one full evaluation (positions to
// accelerations). Not part of the programs: only bench-peers links these peers.
#pragma once
#include <chrono>
#include <string>
#include <vector>

namespace peers {

// Serial chain of n links (1 kg, cm 0.5 m along x, inertia 0.01, 0.1, 0.1 kg·m²
// about the cm, the next hinge 1 m along x), gravity −9.81 along y. Pin: one
// rotation per hinge, axes z, y, x in turn (link k: axis k mod 3). Sphere: a
// ball joint. State: pin q, u per link; sphere the quaternion (w, x, y, z) of
// the link relative to its parent and the relative angular velocity in the link.
struct Chain {
    bool sphere = false;
    int n = 0;
};

struct Result {
    bool ok = false;
    double nsPerEval = 0;
    std::vector<double> udot;   // pin: q̈; sphere: relative angular acceleration in the link
    std::string error;
};

// q: n angles or 4n quaternion components; u: n rates or 3n angular velocities.
Result simbodyChain(const Chain& c, const std::vector<double>& q, const std::vector<double>& u, double seconds);
Result mujocoChain(const Chain& c, const std::vector<double>& q, const std::vector<double>& u, double seconds);

// Nanoseconds per call of f: doubles the batch until it takes seconds/3, the
// fastest of three such batches.
template <class F>
double nsPerCall(F f, double seconds) {
    using Clock = std::chrono::steady_clock;
    auto batch = [&](long reps) {
        const Clock::time_point t0 = Clock::now();
        for (long i = 0; i < reps; ++i) f();
        return std::chrono::duration<double>(Clock::now() - t0).count();
    };
    for (int i = 0; i < 10; ++i) f();
    long reps = 1;
    double best = batch(reps);
    while (best < seconds / 3) best = batch(reps *= 2);
    for (int i = 0; i < 2; ++i) {
        const double b = batch(reps);
        best = b < best ? b : best;
    }
    return 1e9 * best / static_cast<double>(reps);
}

}  // namespace peers
