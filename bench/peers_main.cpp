// make bench-peers: per-evaluation time of the same chains in treetops
// (Plant::rhs), Simbody (realize to Acceleration) and MuJoCo (mj_forward), from
// one run, with the ratio treetops / faster peer, after checking on one state
// that the three give the same accelerations. Example measurements only: no
// test compares the times (manual/bench.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>
#include <string>
#include <unistd.h>
#include <vector>
#include "build_model.hpp"
#include "deck/deck.hpp"
#include "dyn/model.hpp"
#include "model/validate.hpp"
#include "peers.hpp"
#include "sim/simulate.hpp"

namespace {

// The tree of peers.hpp as a deck: body k is BODY k+1; children hang at nodes
// of their parent numbered in order.
std::string treeDeck(const peers::Tree& t) {
    static const char* axes[3] = {"1,0,0", "0,1,0", "0,0,1"};
    std::string d = fmt::format("TITLE peers {}\n", t.name);
    std::vector<int> nodes(t.bodies.size(), 0);
    for (size_t k = 0; k < t.bodies.size(); ++k) {
        const peers::TreeBody& b = t.bodies[k];
        const int id = static_cast<int>(k) + 1;
        d += fmt::format("BODY,{},RIGID,{},{},{},{}\n+,{},{},{}\n", id, b.m, b.cm[0], b.cm[1], b.cm[2], b.I[0], b.I[1],
                         b.I[2]);
        int pnode = 0;
        if (b.parent >= 0) {
            pnode = ++nodes[static_cast<size_t>(b.parent)];
            d += fmt::format("NODE,{},{},{},{},{}\n", b.parent + 1, pnode, b.at[0], b.at[1], b.at[2]);
        }
        d += fmt::format("HINGE,{},{},{},{}\n", id, b.parent + 1, pnode, b.joint == peers::Joint::Pin ? "GIMBAL" : "SPHERE");
        if (b.joint == peers::Joint::Pin) d += fmt::format("HROT,{},{}\n", id, axes[b.axis]);
        if (b.joint == peers::Joint::Free)
            d += fmt::format("HTRAN,{},1,0,0\nHTRAN,{},0,1,0\nHTRAN,{},0,0,1\n", id, id, id);
    }
    return d + "GRAVITY,0,-9.81,0\nTIME,0,1,0.01\n";
}

// Pin axes z, y, x in turn along a chain (link k, 1-based: k mod 3 = 0 z, 1 y, 2 x).
int chainAxis(int k) { return k % 3 == 0 ? 2 : k % 3 == 1 ? 1 : 0; }

peers::Tree chain(bool sphere, int n) {
    peers::Tree t;
    t.name = fmt::format("{} chain {}", sphere ? "sphere" : "pin", n);
    for (int k = 1; k <= n; ++k) {
        peers::TreeBody b;
        b.parent = k - 2;
        if (k > 1) b.at[0] = 1;
        b.joint = sphere ? peers::Joint::Ball : peers::Joint::Pin;
        b.axis = chainAxis(k);
        t.bodies.push_back(b);
    }
    return t;
}

// Fixed base, each body carrying two (at (1, ±0.3, 0)), `levels` deep: 2^levels − 1 bodies.
peers::Tree branched(int levels) {
    peers::Tree t;
    t.name = fmt::format("branched {}", (1 << levels) - 1);
    for (int k = 0; k < (1 << levels) - 1; ++k) {
        peers::TreeBody b;
        b.parent = k == 0 ? -1 : (k - 1) / 2;
        if (k > 0) {
            b.at[0] = 1;
            b.at[1] = k % 2 ? 0.3 : -0.3;
        }
        b.axis = chainAxis(k + 1);
        t.bodies.push_back(b);
    }
    return t;
}

// Free-flying hub (50 kg) with `arms` arms of `len` pin links.
peers::Tree freeBase(int arms, int len) {
    peers::Tree t;
    t.name = fmt::format("free base {}x{}", arms, len);
    peers::TreeBody hub;
    hub.joint = peers::Joint::Free;
    hub.m = 50;
    hub.cm[0] = 0;
    hub.I[0] = 10, hub.I[1] = 12, hub.I[2] = 15;
    t.bodies.push_back(hub);
    for (int a = 0; a < arms; ++a)
        for (int l = 1; l <= len; ++l) {
            peers::TreeBody b;
            const double ang = 2 * M_PI * a / arms;
            b.parent = l == 1 ? 0 : static_cast<int>(t.bodies.size()) - 1;
            b.at[0] = l == 1 ? std::cos(ang) : 1;
            b.at[1] = l == 1 ? std::sin(ang) : 0;
            b.axis = chainAxis(l);
            t.bodies.push_back(b);
        }
    return t;
}

using bench::Built;
using bench::build;

// FLEX body k: nn point-mass nodes along x (as in bench/bench.cpp).
std::string flexBody(int k, int nm, int nn) { return bench::flexBody(k, nm, nn, true); }

// nb FLEX bodies in series, each on a pin at the tip node of the one before.
std::string flexChainDeck(int nb, int nm, int nn) {
    std::string d = fmt::format("TITLE flex {} x {} modes x {} nodes\n", nb, nm, nn);
    for (int k = 1; k <= nb; ++k) {
        d += flexBody(k, nm, nn);
        d += fmt::format("HINGE,{},{},{}\nHROT,{},{}\nHINIT,{},1,0.1,0.2\n", k, k - 1, k == 1 ? 0 : nn, k,
                         k % 2 ? "0,0,1" : "0,1,0", k);
    }
    return d + "GRAVITY,0,-9.81,0\nTIME,0,1,0.01\n";
}

// Treetops alone (no peer has modal bodies): µs per evaluation.
void flexRow(const std::string& name, const std::string& deck, double seconds) {
    const Built b = build(deck);
    if (!b.ok) {
        fmt::print("{:<16} deck rejected\n", name);
        return;
    }
    tt::Plant plant(b.spec, b.model);
    std::vector<double> y(static_cast<size_t>(plant.layout().n)), dy(y.size());
    plant.initial(0.0, y.data());
    const double ns = peers::nsPerCall([&] { plant.rhs(0.0, y.data(), dy.data()); }, seconds);
    fmt::print("{:<16} {:>10.2f} {:>10} {:>10}\n", name, ns / 1000, "-", "-");
    std::fflush(stdout);
}

// One state of the tree.
std::vector<peers::BodyState> treeState(const peers::Tree& t) {
    std::vector<peers::BodyState> x(t.bodies.size());
    for (size_t k = 0; k < x.size(); ++k) {
        const double s = std::sin(k + 1.0), c = std::cos(k + 1.0);
        peers::BodyState& b = x[k];
        b.q = 0.3 * s;
        b.u = 0.5 * c;
        const double e[4] = {1, 0.1 * s, 0.1 * c, 0.05};
        const double n = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3]);
        for (int i = 0; i < 4; ++i) b.e[i] = e[i] / n;
        b.w[0] = 0.2, b.w[1] = -0.1, b.w[2] = 0.3 * s;
        b.p[0] = 0.1, b.p[1] = -0.2, b.p[2] = 0.3;
        b.v[0] = 0.05, b.v[1] = 0.1, b.v[2] = -0.02;
    }
    return x;
}

peers::Result treetopsTree(const peers::Tree& t, const std::vector<peers::BodyState>& x, double seconds) {
    peers::Result r;
    const Built b = build(treeDeck(t));
    if (!b.ok) {
        r.error = "deck rejected";
        return r;
    }
    const tt::Model& m = b.model;
    tt::Plant plant(b.spec, m);
    std::vector<double> y(static_cast<size_t>(plant.layout().n)), dy(y.size());
    plant.initial(0.0, y.data());
    auto q = [&](int i) -> double& { return y[static_cast<size_t>(i)]; };
    auto u = [&](int i) -> double& { return y[static_cast<size_t>(m.nq + i)]; };
    for (size_t k = 0; k < t.bodies.size(); ++k) {
        const tt::Body& body = m.bodies[k];
        const peers::BodyState& s = x[k];
        if (t.bodies[k].joint == peers::Joint::Pin) {
            q(body.rot[0].q) = s.q;
            u(body.rot[0].u) = s.u;
            continue;
        }
        for (int i = 0; i < 4; ++i) q(body.qSphere + i) = s.e[i];
        for (int i = 0; i < 3; ++i) u(body.rot[static_cast<size_t>(i)].u) = s.w[i];
        if (t.bodies[k].joint == peers::Joint::Free)
            for (int i = 0; i < 3; ++i) {
                q(body.tran[static_cast<size_t>(i)].q) = s.p[i];
                u(body.tran[static_cast<size_t>(i)].u) = s.v[i];
            }
    }
    if (!plant.rhs(0.0, y.data(), dy.data())) {
        r.error = "rhs failed";
        return r;
    }
    for (size_t k = 0; k < t.bodies.size(); ++k) {
        const tt::Body& body = m.bodies[k];
        for (const tt::HingeDof& d : body.rot) r.udot.push_back(dy[static_cast<size_t>(m.nq + d.u)]);
        for (const tt::HingeDof& d : body.tran) r.udot.push_back(dy[static_cast<size_t>(m.nq + d.u)]);
    }
    r.nsPerEval = peers::nsPerCall([&] { plant.rhs(0.0, y.data(), dy.data()); }, seconds);
    r.ok = true;
    return r;
}

// max |a − b| / max |b|
double relDiff(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return INFINITY;
    double d = 0, s = 1e-300;
    for (size_t i = 0; i < a.size(); ++i) {
        d = std::max(d, std::abs(a[i] - b[i]));
        s = std::max(s, std::abs(b[i]));
    }
    return d / s;
}

// The three must agree to this, relative to the largest acceleration: rounding
// in the solve grows with the condition of M, which for a 300-link chain is
// large (1e-7 differences there, 1e-14 at 3 links).
constexpr double kAgree = 1e-6;

std::string firstLine(const std::string& e) {
    const size_t p = e.find("nesting is too deep");
    return p != std::string::npos ? "XML element nesting too deep for the parser" : e.substr(0, e.find('\n'));
}

std::string us(double ns) { return fmt::format("{:.2f}", ns / 1000); }

}  // namespace

int main(int argc, char** argv) {
    const double seconds = argc > 1 ? std::atof(argv[1]) : 0.3;
    fmt::print("one run; µs per evaluation (positions to accelerations); accel check: max relative difference\n");
    fmt::print("{:<16} {:>10} {:>10} {:>10} {:>12} {:>10} {:>10}\n", "case", "treetops", "Simbody", "MuJoCo",
               "tt / best", "d(Simbody)", "d(MuJoCo)");
    fmt::print("{}\n", std::string(84, '-'));
    bool agree = true;
    std::vector<std::string> notes;
    std::vector<peers::Tree> trees;
    for (int n : {3, 10, 30, 100, 300}) trees.push_back(chain(false, n));
    for (int n : {3, 10, 30, 100}) trees.push_back(chain(true, n));
    trees.push_back(branched(4));
    trees.push_back(freeBase(4, 3));
    for (const peers::Tree& tree : trees) {
        const std::vector<peers::BodyState> x = treeState(tree);
        const peers::Result t = treetopsTree(tree, x, seconds);
        const peers::Result s = peers::simbodyTree(tree, x, seconds);
        const peers::Result j = peers::mujocoTree(tree, x, seconds);
        const std::string& name = tree.name;
        if (!t.ok) {
            fmt::print("{:<16} treetops failed: {}\n", name, t.error);
            agree = false;
            continue;
        }
        // a peer that cannot build the model (MuJoCo 2.2.2's XML parser nests at most
        // about 100 elements deep, so a chain of 100 bodies is beyond it) prints n/a
        auto time = [](const peers::Result& r) { return r.ok ? us(r.nsPerEval) : std::string("n/a"); };
        auto diff = [&](const peers::Result& r) {
            if (!r.ok) return std::string("n/a");
            const double d = relDiff(r.udot, t.udot);
            agree = agree && d < kAgree;
            return fmt::format("{:.1e}", d);
        };
        double best = INFINITY;
        for (const peers::Result* r : {&s, &j})
            if (r->ok) best = std::min(best, r->nsPerEval);
        const std::string ds = diff(s), dj = diff(j);
        fmt::print("{:<16} {:>10} {:>10} {:>10} {:>12.2f} {:>10} {:>10}\n", name, us(t.nsPerEval), time(s), time(j),
                   t.nsPerEval / best, ds, dj);
        for (const peers::Result* r : {&s, &j})
            if (!r->ok) notes.push_back(fmt::format("{}: {}", name, firstLine(r->error)));
        std::fflush(stdout);
    }
    for (const std::string& n : notes) fmt::print("n/a  {}\n", n);
    fmt::print("treetops only: FLEX bodies of point-mass nodes (modal-integral form)\n");
    for (int nn : {20, 200, 2000}) flexRow(fmt::format("flex {}n 6m", nn), flexChainDeck(1, 6, nn), seconds);
    for (int nm : {1, 5, 20}) flexRow(fmt::format("flex 20n {}m", nm), flexChainDeck(1, nm, 20), seconds);
    for (int nb : {1, 4, 16}) flexRow(fmt::format("flex {}x 20n 5m", nb), flexChainDeck(nb, 5, 20), seconds);
    if (!agree) {
        fmt::print("the accelerations differ by more than {:.0e} relative: the models are not the same\n", kAgree);
        return 1;
    }
    return 0;
}
