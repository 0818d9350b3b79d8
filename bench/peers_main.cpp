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
#include "deck/deck.hpp"
#include "dyn/model.hpp"
#include "model/validate.hpp"
#include "peers.hpp"
#include "sim/simulate.hpp"

namespace {

// The chain of peers.hpp as a deck (links as in bench/bench.cpp).
std::string chainDeck(const peers::Chain& c) {
    static const char* axes[3] = {"0,0,1", "0,1,0", "1,0,0"};
    std::string d = fmt::format("TITLE peers chain {}\n", c.n);
    for (int k = 1; k <= c.n; ++k) {
        d += fmt::format("BODY,{},RIGID,1.0,0.5,0,0\n+,0.01,0.1,0.1\nNODE,{},1,1.0,0,0\n", k, k);
        d += fmt::format("HINGE,{},{},{},{}\n", k, k - 1, k == 1 ? 0 : 1, c.sphere ? "SPHERE" : "GIMBAL");
        if (!c.sphere) d += fmt::format("HROT,{},{}\n", k, axes[k % 3]);
    }
    return d + "GRAVITY,0,-9.81,0\nTIME,0,1,0.01\n";
}

struct Built {
    tt::ModelSpec spec;
    tt::Model model;
    bool ok = false;
};

Built build(const std::string& text) {
    Built b;
    std::string path = "/tmp/tt_peers_XXXXXX.dat";
    const int fd = ::mkstemps(path.data(), 4);
    if (fd < 0 || ::write(fd, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
        if (fd >= 0) ::close(fd);
        return b;
    }
    ::close(fd);
    tt::Diagnostics d;
    tt::DeckPtr deck = tt::readDeck(path, d);
    b.spec = tt::buildSpec(*deck, d);
    if (!d.hasErrors()) tt::validate(b.spec, d);
    if (!d.hasErrors()) b.model = tt::buildModel(b.spec, d);
    std::remove(path.c_str());
    for (const tt::Diagnostic& x : d.all())
        if (x.severity == tt::Severity::Error) std::fprintf(stderr, "%s\n", x.format().c_str());
    b.ok = !d.hasErrors();
    return b;
}

// One state of the chain: angles and rates, or unit quaternions and angular velocities.
void chainState(const peers::Chain& c, std::vector<double>& q, std::vector<double>& u) {
    q.clear();
    u.clear();
    for (int k = 0; k < c.n; ++k) {
        if (c.sphere) {
            double e[4] = {1, 0.1 * std::sin(k + 1.0), 0.1 * std::cos(k + 1.0), 0.05};
            const double s = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3]);
            for (double v : e) q.push_back(v / s);
            u.insert(u.end(), {0.2, -0.1, 0.3 * std::sin(k + 1.0)});
        } else {
            q.push_back(0.3 * std::sin(k + 1.0));
            u.push_back(0.5 * std::cos(k + 1.0));
        }
    }
}

peers::Result treetopsChain(const peers::Chain& c, const std::vector<double>& q, const std::vector<double>& u,
                            double seconds) {
    peers::Result r;
    const Built b = build(chainDeck(c));
    if (!b.ok) {
        r.error = "deck rejected";
        return r;
    }
    const tt::Model& m = b.model;
    tt::Plant plant(b.spec, m);
    std::vector<double> y(static_cast<size_t>(plant.layout().n)), dy(y.size());
    plant.initial(0.0, y.data());
    for (int k = 0; k < c.n; ++k) {
        const tt::Body& body = m.bodies[static_cast<size_t>(k)];
        if (c.sphere) {
            for (int i = 0; i < 4; ++i) y[static_cast<size_t>(body.qSphere + i)] = q[static_cast<size_t>(4 * k + i)];
            for (int i = 0; i < 3; ++i) y[static_cast<size_t>(m.nq + body.rot[i].u)] = u[static_cast<size_t>(3 * k + i)];
        } else {
            y[static_cast<size_t>(body.rot[0].q)] = q[static_cast<size_t>(k)];
            y[static_cast<size_t>(m.nq + body.rot[0].u)] = u[static_cast<size_t>(k)];
        }
    }
    if (!plant.rhs(0.0, y.data(), dy.data())) {
        r.error = "rhs failed";
        return r;
    }
    for (int k = 0; k < c.n; ++k) {
        const tt::Body& body = m.bodies[static_cast<size_t>(k)];
        for (size_t i = 0; i < body.rot.size(); ++i) r.udot.push_back(dy[static_cast<size_t>(m.nq + body.rot[i].u)]);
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
    std::vector<peers::Chain> chains;
    for (int n : {3, 10, 30, 100, 300}) chains.push_back({false, n});
    for (int n : {3, 10, 30, 100}) chains.push_back({true, n});
    for (const peers::Chain& c : chains) {
        std::vector<double> q, u;
        chainState(c, q, u);
        const peers::Result t = treetopsChain(c, q, u, seconds);
        const peers::Result s = peers::simbodyChain(c, q, u, seconds);
        const peers::Result j = peers::mujocoChain(c, q, u, seconds);
        const std::string name = fmt::format("{} chain {}", c.sphere ? "sphere" : "pin", c.n);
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
    if (!agree) {
        fmt::print("the accelerations differ by more than {:.0e} relative: the models are not the same\n", kAgree);
        return 1;
    }
    return 0;
}
