// What a failed solve of M u̇ = f reports: which speed makes M lose positive
// definiteness, or which entry is not finite, and when.
#include <fmt/format.h>
#include "fixture.hpp"

using namespace tt;
using namespace tt::test;

namespace {

// Body `good` swings about z; body `bad`, a point mass at its own hinge point,
// turns about x (the line from body `good`'s origin through it, at angle 0) and
// moves no mass at all: its row and column of M are exactly zero.
std::string deadDofDeck(int good, int bad) {
    return fmt::format(
        "BODY,{0},RIGID,1.0,0.5,0,0\n+,0.1,0.1,0.1\nNODE,{0},1,1.0,0,0\n"
        "HINGE,{0},0,0\nHROT,{0},0,0,1\nHINIT,{0},1,0,0.2\n"
        "BODY,{1},RIGID,2.0,0,0,0\n+,0,0,0\nHINGE,{1},{0},1\nHROT,{1},1,0,0\n"
        "GRAVITY,0,-9.81,0\nTIME,0,1,0.1\n",
        good, bad);
}

}  // namespace

TEST_CASE("a DOF that moves no mass: the failure names its speed and the time") {
    for (const auto& [good, bad] : {std::pair{1, 2}, std::pair{5, 2}}) {
        CAPTURE(good);
        const Loaded L = loadOk(deadDofDeck(good, bad));
        const History h = run(L);
        REQUIRE_FALSE(h.complete);
        INFO(h.failCause);
        CHECK(h.failTime == 0.0);
        CHECK(h.failCause.find(fmt::format("mass matrix not positive definite at speed H{}.U1", bad)) == 0);
        CHECK(h.failCause.find("pivot 0, diagonal 0") != std::string::npos);
        CHECK(h.failCause.find("at t = 0") != std::string::npos);
    }
}

TEST_CASE("Plant::evaluate reports the time of the evaluation that failed") {
    const Loaded L = loadOk(deadDofDeck(1, 2));
    Plant plant(L.spec, L.model);
    std::vector<double> y(static_cast<size_t>(plant.layout().n));
    plant.initial(0.0, y.data());
    CHECK_FALSE(plant.evaluate(0.625, y.data()));
    CHECK(plant.failure == "mass matrix not positive definite at speed H2.U1 (pivot 0, diagonal 0) at t = 0.625");
}

TEST_CASE("forces that overflow: non-finite accelerations, naming the speed") {
    // 2 kg under 1e308 m/s²: the weight overflows to infinity
    const Loaded L = loadOk(
        "BODY,1,RIGID,2.0,0.5,0,0\n+,0.1,0.1,0.1\nHINGE,1,0,0\nHROT,1,0,0,1\nHINIT,1,1,0.3\n"
        "GRAVITY,0,-1e308,0\nTIME,0,1,0.1\n");
    const History h = run(L);
    REQUIRE_FALSE(h.complete);
    INFO(h.failCause);
    CHECK(h.failCause.find("non-finite accelerations at t = 0: generalized force on speed H1.U1 is ") == 0);
    CHECK(h.failCause.find("(the state or the forces became NaN or Inf)") != std::string::npos);
}

TEST_CASE("Plant::evaluate does not keep an earlier evaluation's failure") {
    // A failed (perturbed) evaluation followed by one at a good state: the good one
    // succeeds. The failure string used to stay set, so every later evaluation failed.
    const Loaded L = loadOk("BODY,1,RIGID,1.0,0,-1.0,0\n+,0,0,0\nHINGE,1,0,0\nHROT,1,0,0,1\nGRAVITY,0,-9.81,0\nTIME,0,1,0.1\n");
    Plant plant(L.spec, L.model);
    std::vector<double> y(static_cast<size_t>(plant.layout().n)), dydt(y.size());
    plant.initial(0.0, y.data());
    std::vector<double> bad = y;
    bad[1] = 1e308 * 10;   // the speed: infinite
    CHECK_FALSE(plant.rhs(0.0, bad.data(), dydt.data()));
    CHECK_FALSE(plant.failure.empty());
    CHECK(plant.evaluate(0.0, y.data()));
    CHECK(plant.failure.empty());
    CHECK(plant.rhs(0.0, y.data(), dydt.data()));
}
