// Shared by the benchmarks (bench.cpp, peers_main.cpp): a model built from deck
// text through a private scratch file, as treetops builds it, and the FLEX bodies
// of the benchmark decks.
#pragma once
#include <cmath>
#include <cstdio>
#include <fmt/format.h>
#include <string>
#include <unistd.h>
#include "deck/deck.hpp"
#include "dyn/model.hpp"
#include "model/validate.hpp"

namespace bench {

struct Built {
    tt::ModelSpec spec;
    tt::Model model;
    bool ok = false;
};

inline Built build(const std::string& text) {
    Built b;
    // a fresh file (mkstemps: O_EXCL), never one planted at a predictable name
    std::string path = "/tmp/tt_bench_XXXXXX.dat";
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

// FLEX body k, nn nodes along x (mass 0.5 each, rotary inertia unless
// `pointMasses`), nm bending modes in y and z.
inline std::string flexBody(int k, int nm, int nn = 20, bool pointMasses = false) {
    std::string d = fmt::format("BODY,{},FLEX\n", k);
    for (int n = 1; n <= nn; ++n)
        d += fmt::format("NODE,{},{},{:.4f},0,0,0.5\n{}", k, n, 2.0 * n / nn, pointMasses ? "" : "+,0.002,0.001,0.001\n");
    for (int l = 1; l <= nm; ++l) {
        d += fmt::format("MODE,{},{},{:.1f},0.01\nMINIT,{},{},0.01,0.02\n", k, l, 1.0 + l, k, l);
        // sampled cantilever-like shapes: independent for l ≤ 20
        const double beta = (2 * ((l + 1) / 2) - 1) * M_PI / 2;
        for (int n = 1; n <= nn; ++n) {
            const double s = static_cast<double>(n) / nn;
            const double u = std::sin(beta * s), r = beta * std::cos(beta * s) / 2.0;
            d += l % 2 == 1 ? fmt::format("SHAPE,{},{},{},0,{:.6f},0\n+,0,0,{:.6f}\n", k, l, n, u, r)
                            : fmt::format("SHAPE,{},{},{},0,0,{:.6f}\n+,0,{:.6f},0\n", k, l, n, u, -r);
        }
    }
    return d;
}

}  // namespace bench
