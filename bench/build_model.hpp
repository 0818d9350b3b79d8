// Shared by the benchmarks (bench.cpp, peers_main.cpp): a model built from deck
// text through a private scratch file, as treetops builds it.
#pragma once
#include <cstdio>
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

}  // namespace bench
