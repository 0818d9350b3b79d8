// Test helpers: decks from text, models, simulations, numeric helpers.
#pragma once
#include <doctest/doctest.h>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include "deck/deck.hpp"
#include "dyn/dynamics.hpp"
#include "dyn/model.hpp"
#include "model/validate.hpp"
#include "sim/simulate.hpp"

namespace tt::test {

// Writes `text` to a fresh temporary deck file and returns its path.
inline std::string tempDeck(const std::string& text, const std::string& name = "deck") {
    static int counter = 0;
    const std::string path = "/tmp/tt_test_" + std::to_string(::getpid()) + "_" + name + "_" +
                             std::to_string(counter++) + ".dat";
    std::ofstream(path) << text;
    return path;
}

struct Loaded {
    ModelSpec spec;
    Model model;
    std::string errors;
};

inline Loaded load(const std::string& text) {
    Loaded l;
    Diagnostics d;
    const std::string path = tempDeck(text);
    DeckPtr deck = readDeck(path, d);
    l.spec = buildSpec(*deck, d);
    validateBuilt(l.spec, d);
    if (!d.hasErrors()) l.model = buildModel(l.spec, d);
    std::ostringstream os;
    for (const Diagnostic& x : d.all())
        if (x.severity == Severity::Error) os << x.format() << "\n";
    l.errors = os.str();
    std::remove(path.c_str());
    return l;
}

inline Loaded loadOk(const std::string& text) {
    Loaded l = load(text);
    INFO(l.errors);
    REQUIRE(l.errors.empty());
    return l;
}

inline History run(const Loaded& l) { return simulate(l.spec, l.model); }

inline int column(const History& h, const std::string& name) {
    for (size_t i = 0; i < h.names.size(); ++i)
        if (h.names[i] == name) return static_cast<int>(i);
    FAIL("no output column " << name);
    return -1;
}

inline std::vector<double> series(const History& h, const std::string& name) {
    const int c = column(h, name);
    std::vector<double> v;
    for (const std::vector<double>& r : h.rows) v.push_back(r[c]);
    return v;
}

// Times where s crosses zero downward (linear interpolation between rows).
inline std::vector<double> downCrossings(const History& h, const std::vector<double>& s) {
    std::vector<double> t;
    for (size_t i = 0; i + 1 < s.size(); ++i)
        if (s[i] > 0 && s[i + 1] <= 0) t.push_back(h.times[i] + (h.times[i + 1] - h.times[i]) * s[i] / (s[i] - s[i + 1]));
    return t;
}

inline double maxDeviation(const std::vector<double>& s) {
    double d = 0;
    for (double x : s) d = std::max(d, std::abs(x - s.front()));
    return d;
}

}  // namespace tt::test
