// make bench: cost of one right-hand-side evaluation (Plant::rhs) for serial
// chains, a branched spacecraft, planar versus spatial chains and flexible
// bodies; then the mass-matrix factorization alone, Eigen's LLT against
// tt::Cholesky. Models come from deck text generated here, read like any deck.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <unistd.h>
#include <vector>
#include "build_model.hpp"
#include "deck/deck.hpp"
#include "dyn/cholesky.hpp"
#include "dyn/model.hpp"
#include "model/validate.hpp"
#include "sim/simulate.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// ------------------------------------------------------------ deck text

// Rigid link k of length 1 along x: centre of mass at 0.5, tip node 1.
std::string rigidLink(int k) {
    return fmt::format("BODY,{},RIGID,1.0,0.5,0,0\n+,0.01,0.1,0.1\nNODE,{},1,1.0,0,0\n", k, k);
}

// Serial chain of n links. hinge "GIMBAL1" (one rotation, axes cycling z, y, x),
// "SPHERE", "PLANAR" (one rotation about z), "GIMBAL3" (z, x, y) or "LOCKED"
// (GIMBAL3 with x and y prescribed to 0: planar motion, 3-rotation kinematics).
std::string chainDeck(int n, const std::string& hinge) {
    static const char* axes[3] = {"0,0,1", "0,1,0", "1,0,0"};
    std::string d = fmt::format("TITLE chain {} {}\n", n, hinge);
    if (hinge == "LOCKED") d += "FUNC,1,CONST,0\n";
    for (int k = 1; k <= n; ++k) {
        d += rigidLink(k);
        const int pnode = k == 1 ? 0 : 1;
        if (hinge == "SPHERE") {
            d += fmt::format("HINGE,{},{},{},SPHERE\nHINIT,{},1,,0.1\nHINIT,{},2,,-0.2\n", k, k - 1, pnode, k, k);
            continue;
        }
        d += fmt::format("HINGE,{},{},{},GIMBAL\n", k, k - 1, pnode);
        if (hinge == "GIMBAL1") d += fmt::format("HROT,{},{}\n", k, axes[k % 3]);
        else d += fmt::format("HROT,{},0,0,1\n", k);
        if (hinge == "GIMBAL3" || hinge == "LOCKED") d += fmt::format("HROT,{},1,0,0\nHROT,{},0,1,0\n", k, k);
        d += fmt::format("HINIT,{},1,0.1,0.2\n", k);
        if (hinge == "GIMBAL3") d += fmt::format("HINIT,{},2,0.05,0.1\nHINIT,{},3,-0.05,0.1\n", k, k);
        if (hinge == "LOCKED") d += fmt::format("HPRESC,{},2,POS,1\nHPRESC,{},3,POS,1\n", k, k);
    }
    return d + "GRAVITY,0,-9.81,0\nTIME,0,1,0.01\n";
}

// Hub on a free hinge (SPHERE + 3 HTRAN) with `arms` appendages of `len` links.
std::string spacecraftDeck(int arms, int len) {
    std::string d = "TITLE spacecraft\nBODY,1,RIGID,500,0,0,0.1\n+,300,320,400,1,2,3\n";
    d += "HINGE,1,0,0,SPHERE\nHTRAN,1,1,0,0\nHTRAN,1,0,1,0\nHTRAN,1,0,0,1\n";
    d += "HINIT,1,1,,0.01\nHINIT,1,2,,0.02\nHINIT,1,3,,0.03\n";
    int id = 2;
    for (int a = 0; a < arms; ++a) {
        const double ang = 2 * M_PI * a / arms;
        d += fmt::format("NODE,1,{},{:.6f},{:.6f},0\n", a + 1, std::cos(ang), std::sin(ang));
        for (int j = 0; j < len; ++j, ++id) {
            d += rigidLink(id);
            const int parent = j == 0 ? 1 : id - 1, pnode = j == 0 ? a + 1 : 1;
            d += fmt::format("HINGE,{},{},{}\nHROT,{},0,{}\nHINIT,{},1,0.05,0.01\n", id, parent, pnode, id,
                             j % 2 == 0 ? "0,1" : "1,0", id);
            if (j == 0) d += fmt::format("HFRAME,{},0,0,{:.6f}\n", id, ang);
            d += fmt::format("HSPRING,{},1,50,0.5\n", id);
        }
    }
    return d + "TIME,0,1,0.01\n";
}

using bench::flexBody;

// Chain of nb FLEX bodies of nm modes, each on a 1-DOF hinge at the previous tip.
std::string flexChainDeck(int nb, int nm) {
    std::string d = fmt::format("TITLE flex {} x {}\n", nb, nm);
    for (int k = 1; k <= nb; ++k) {
        d += flexBody(k, nm);
        d += fmt::format("HINGE,{},{},{}\nHROT,{},{}\nHINIT,{},1,0.1,0.2\n", k, k - 1, k == 1 ? 0 : 20, k,
                         k % 2 ? "0,0,1" : "0,1,0", k);
    }
    return d + "GRAVITY,0,-9.81,0\nTIME,0,1,0.01\n";
}

// One FLEX body of nn nodes and 6 modes on a 1-DOF hinge, a rigid body at its tip.
std::string flexNodesDeck(int nn, bool pointMasses) {
    std::string d = fmt::format("TITLE flex {} nodes\n", nn) + flexBody(1, 6, nn, pointMasses);
    d += "HINGE,1,0,0\nHROT,1,0,0,1\nHINIT,1,1,0.1,0.2\n";
    d += fmt::format("BODY,2,RIGID,1,0.1,0,0\n+,0.01,0.01,0.01\nHINGE,2,1,{}\nHROT,2,0,1,0\n", nn);
    return d + "GRAVITY,0,-9.81,0\nTIME,0,1,0.01\n";
}

// ------------------------------------------------------------ models

using bench::Built;
using bench::build;

// ------------------------------------------------------------ timing

struct Timing {
    double perSecond = 0, nsPerEval = 0;
};

// Seconds for `reps` evaluations at slightly different times.
double batch(tt::Plant& plant, std::vector<double>& y, std::vector<double>& dy, long reps) {
    const Clock::time_point t0 = Clock::now();
    for (long i = 0; i < reps; ++i) {
        plant.rhs(1e-3 * static_cast<double>(i & 7), y.data(), dy.data());
        y[0] += 1e-12 * dy[0];   // keep the compiler from hoisting the call
    }
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Doubles the batch until it takes minSeconds/3, then the fastest of three
// such batches (the machine is shared: the minimum is the least disturbed).
Timing timeRhs(tt::Plant& plant, double minSeconds) {
    const int n = plant.layout().n;
    std::vector<double> y(n), dy(n);
    plant.initial(0.0, y.data());
    for (int i = 0; i < 10; ++i) plant.rhs(0.0, y.data(), dy.data());   // warm-up
    long reps = 1;
    double best = batch(plant, y, dy, reps);
    while (best < minSeconds / 3) best = batch(plant, y, dy, reps *= 2);
    for (int i = 0; i < 2; ++i) best = std::min(best, batch(plant, y, dy, reps));
    const double r = static_cast<double>(reps);
    return {r / best, 1e9 * best / r};
}

struct Case {
    std::string name, deck;
    bool flexByNodes = false;   // FLEX bodies in the node-by-node reference form
};

// One table line; returns ns per evaluation (0 when the deck is rejected).
double row(const Case& c, double minSeconds) {
    const Built b = build(c.deck);
    if (!b.ok) {
        fmt::print("{:<24} deck rejected (see stderr)\n", c.name);
        return 0;
    }
    tt::Model model = b.model;
    model.flexByNodes = c.flexByNodes;
    tt::Plant plant(b.spec, model);
    const Timing t = timeRhs(plant, minSeconds);
    const double perDof = b.model.ns > 0 ? t.nsPerEval / b.model.ns : 0.0;
    fmt::print("{:<24} {:>6} {:>5} {:>12.0f} {:>12.0f} {:>10.1f}\n", c.name, b.model.bodies.size(), b.model.ns,
               t.perSecond, t.nsPerEval, perDof);
    std::fflush(stdout);
    return t.nsPerEval;
}

std::string cpuName() {
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
    return "unknown CPU";
}

void header() {
#ifdef __OPTIMIZE__
    const char* opt = "optimized";
#else
    const char* opt = "-O0";
#endif
#ifdef NDEBUG
    const char* asserts = "NDEBUG";
#else
    const char* asserts = "Eigen asserts on";
#endif
    fmt::print("{:.28}, {} threads; g++ {}, {}, {}\n", cpuName(), std::thread::hardware_concurrency(), __VERSION__,
               opt, asserts);
    fmt::print("{:<24} {:>6} {:>5} {:>12} {:>12} {:>10}\n", "case", "bodies", "NS", "rhs/s", "ns/rhs", "ns/DOF");
    fmt::print("{}\n", std::string(74, '-'));
}

std::vector<Case> cases() {
    std::vector<Case> v;
    for (int n : {1, 3, 10, 30, 100, 300}) v.push_back({fmt::format("chain gimbal-1 x{}", n), chainDeck(n, "GIMBAL1")});
    for (int n : {1, 3, 10, 30, 100, 300}) v.push_back({fmt::format("chain sphere x{}", n), chainDeck(n, "SPHERE")});
    v.push_back({"spacecraft 6+4x3", spacecraftDeck(4, 3)});
    v.push_back({"planar x10 (1 rot)", chainDeck(10, "PLANAR")});
    v.push_back({"spatial x10 (3 rot)", chainDeck(10, "GIMBAL3")});
    v.push_back({"3 rot, 2 locked x10", chainDeck(10, "LOCKED")});
    for (int nm : {1, 2, 5, 10, 20}) v.push_back({fmt::format("flex 1 body {} modes", nm), flexChainDeck(1, nm)});
    for (int nb : {2, 4, 8}) v.push_back({fmt::format("flex {} bodies 5 modes", nb), flexChainDeck(nb, 5)});
    // the cost against the node count: point masses (integral form, then node by node), rotary inertia
    for (int nn : {20, 200, 2000}) v.push_back({fmt::format("flex pm {}n 6m", nn), flexNodesDeck(nn, true)});
    for (int nn : {20, 200, 2000})
        v.push_back({fmt::format("flex pm {}n 6m nodes", nn), flexNodesDeck(nn, true), true});
    for (int nn : {20, 200, 2000}) v.push_back({fmt::format("flex rot {}n 6m", nn), flexNodesDeck(nn, false)});
    return v;
}

// ------------------------------------------------------------ mass-matrix factorization

// Seconds per call of f: doubles the batch until it takes minSeconds/3, then the
// fastest of three such batches.
template <class F>
double secondsPerCall(F f, double minSeconds) {
    auto batchOf = [&](long reps) {
        const Clock::time_point t0 = Clock::now();
        for (long i = 0; i < reps; ++i) f();
        return std::chrono::duration<double>(Clock::now() - t0).count();
    };
    f();
    long reps = 1;
    double best = batchOf(reps);
    while (best < minSeconds / 3) best = batchOf(reps *= 2);
    for (int i = 0; i < 2; ++i) best = std::min(best, batchOf(reps));
    return best / static_cast<double>(reps);
}

// The model's M (after one rhs) factored by Eigen's LLT (what solveAccelerations
// used before) and by tt::Cholesky, then one solve with each.
void factorRow(const Case& c, double minSeconds) {
    const Built b = build(c.deck);
    if (!b.ok) {
        fmt::print("{:<24} deck rejected (see stderr)\n", c.name);
        return;
    }
    tt::Plant plant(b.spec, b.model);
    const int ns = b.model.ns;
    std::vector<double> y(plant.layout().n), dy(y.size());
    plant.initial(0.0, y.data());
    plant.rhs(0.0, y.data(), dy.data());
    const Eigen::MatrixXd M = plant.ws().M;
    const Eigen::VectorXd f = plant.ws().f;
    Eigen::LLT<Eigen::MatrixXd> llt(ns);
    tt::Cholesky chol(ns);
    const double eigenFactor = secondsPerCall([&] { llt.compute(M); }, minSeconds);
    const double oursFactor = secondsPerCall([&] { chol.compute(M); }, minSeconds);
    Eigen::VectorXd xe = f, xo = f;
    const double eigenSolve = secondsPerCall([&] { xe = f; llt.solveInPlace(xe); }, minSeconds);
    const double oursSolve = secondsPerCall([&] { xo = f; chol.solveInPlace(xo); }, minSeconds);
    // backward errors |M x − f| / (|M| |x|): both at rounding level
    auto residual = [&](const Eigen::VectorXd& x) { return (M * x - f).norm() / (M.norm() * x.norm()); };
    fmt::print("{:<24} {:>5} {:>12.1f} {:>12.1f} {:>7.2f} {:>10.2f} {:>10.2f} {:>9.1e} {:>9.1e}\n", c.name, ns,
               1e6 * eigenFactor, 1e6 * oursFactor, oursFactor / eigenFactor, 1e6 * eigenSolve, 1e6 * oursSolve,
               residual(xe), residual(xo));
    std::fflush(stdout);
}

void factorTable(double minSeconds) {
    fmt::print("\nmass-matrix factorization alone (µs per call; ratio = tt::Cholesky / Eigen LLT)\n");
    fmt::print("{:<24} {:>5} {:>12} {:>12} {:>7} {:>10} {:>10} {:>9} {:>9}\n", "case", "NS", "Eigen LLT", "tt::Cholesky",
               "ratio", "solve E", "solve tt", "resid E", "resid tt");
    fmt::print("{}\n", std::string(106, '-'));
    for (const Case& c : {Case{"chain gimbal-1 x30", chainDeck(30, "GIMBAL1")}, Case{"chain gimbal-1 x100", chainDeck(100, "GIMBAL1")},
                          Case{"chain sphere x100", chainDeck(100, "SPHERE")}, Case{"chain sphere x300", chainDeck(300, "SPHERE")}})
        factorRow(c, minSeconds);
}

}  // namespace

// bench [SECONDS]: least timing per case (default 0.2 s).
int main(int argc, char** argv) {
    const double minSeconds = argc > 1 ? std::atof(argv[1]) : 0.2;
    header();
    std::map<std::string, double> ns;
    for (const Case& c : cases()) ns[c.name] = row(c, minSeconds);
    // the planar chain pays for its 10 DOFs, not for 30 spatial ones
    const double planar = ns["planar x10 (1 rot)"], spatial = ns["spatial x10 (3 rot)"];
    if (planar > 0 && spatial > 0)
        fmt::print("planar x10 (NS 10) costs {:.2f} of spatial x10 (NS 30); locked 3-rot x10: {:.2f}\n",
                   planar / spatial, ns["3 rot, 2 locked x10"] / spatial);
    factorTable(minSeconds);
    return 0;
}
