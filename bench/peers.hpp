// make bench-peers: the same models in treetops, Simbody 3.7 and MuJoCo 2.2.2.
// Each side builds the model, sets one state, returns its accelerations in the
// treetops convention, and times one full evaluation (positions to
// accelerations). Not part of the programs: only bench-peers links these peers.
#pragma once
#include <chrono>
#include <string>
#include <vector>

namespace peers {

// A tree of rigid bodies, gravity −9.81 along y. Body k hangs from body
// `parent` (−1: the ground, at the origin) at `at` (parent frame); its hinge is
// a pin about `axis` (a unit coordinate axis), a ball, or free (ball plus the
// three translations of the ground). Mass m, centre of mass cm, principal
// inertia I about the cm, all in the body frame (= the parent frame at q = 0).
enum class Joint { Pin, Ball, Free };

struct TreeBody {
    int parent = -1;
    double at[3] = {0, 0, 0};
    Joint joint = Joint::Pin;
    int axis = 2;                  // pin: 0 x, 1 y, 2 z
    double m = 1, cm[3] = {0.5, 0, 0}, I[3] = {0.01, 0.1, 0.1};
};

// One state: pin angle and rate; ball/free the quaternion (w, x, y, z) of the
// body relative to its parent and the relative angular velocity in the body;
// free also the position and velocity of the body origin in the ground.
struct BodyState {
    double q = 0, u = 0;
    double e[4] = {1, 0, 0, 0}, w[3] = {0, 0, 0}, p[3] = {0, 0, 0}, v[3] = {0, 0, 0};
};

struct Tree {
    std::string name;
    std::vector<TreeBody> bodies;   // parents before children
};

struct Result {
    bool ok = false;
    double nsPerEval = 0;
    // per body: pin q̈; ball the angular acceleration in the body; free the same, then the
    // acceleration of the body origin in the ground
    std::vector<double> udot;
    std::string error;
};

Result simbodyTree(const Tree& t, const std::vector<BodyState>& x, double seconds);
Result mujocoTree(const Tree& t, const std::vector<BodyState>& x, double seconds);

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
