// Function generators against hand-computed values (deck.md §5 formulas) and
// finite differences of their own values for the derivatives.
#include <doctest/doctest.h>
#include <cmath>
#include <numbers>
#include "model/func.hpp"

using namespace tt;
using doctest::Approx;
constexpr double pi = std::numbers::pi;

namespace {
FuncSpec make(FuncType type) {
    FuncSpec s;
    s.id = 1;
    s.type = type;
    return s;
}
FuncSpec table(std::vector<double> t, std::vector<double> v) {
    FuncSpec s = make(FuncType::Table);
    s.tableT = std::move(t);
    s.tableV = std::move(v);
    return s;
}
// Central differences of v and dv at t agree with dv and ddv.
void checkDerivatives(const Func& f, double t) {
    const double h = 1e-5;
    const FuncEval e = f.eval(t), p = f.eval(t + h), m = f.eval(t - h);
    CAPTURE(t);
    CHECK((p.v - m.v) / (2 * h) == Approx(e.dv).epsilon(1e-7).scale(1));
    CHECK((p.dv - m.dv) / (2 * h) == Approx(e.ddv).epsilon(1e-7).scale(1));
}
}  // namespace

TEST_CASE("func CONST is VALUE for all t, also before T0") {
    FuncSpec s = make(FuncType::Const);
    s.value = 2.5;
    s.t0 = 3;
    Func f(s);
    CHECK(f.eval(-10).v == 2.5);
    CHECK(f.eval(10).dv == 0);
    CHECK(f.breakpoints(-100, 100).empty());
}

TEST_CASE("func STEP and RAMP start at T0") {
    FuncSpec s = make(FuncType::Step);
    s.t0 = 1;
    s.amp = 2;
    Func step(s);
    CHECK(step.eval(0.5).v == 0);
    CHECK(step.eval(1.0).v == 2);                        // right limit at T0
    CHECK(step.eval(1.0, Func::Side::Left).v == 0);   // left limit
    CHECK(step.eval(7).v == 2);

    FuncSpec r = make(FuncType::Ramp);
    r.t0 = 1;
    r.slope = 3;
    Func ramp(r);
    CHECK(ramp.eval(0.9).v == 0);
    CHECK(ramp.eval(0.9).dv == 0);
    CHECK(ramp.eval(2).v == Approx(3));     // 3·(2−1)
    CHECK(ramp.eval(2).dv == 3);
    CHECK(ramp.eval(2).ddv == 0);
    CHECK(ramp.eval(1.0, Func::Side::Left).dv == 0);
    CHECK(ramp.eval(1.0).dv == 3);
    checkDerivatives(ramp, 2.5);
}

TEST_CASE("func SINE: AMP sin(2π FREQ (t−T0) + PHASE) after T0") {
    FuncSpec s = make(FuncType::Sine);
    s.amp = 2;
    s.freq = 0.5;         // ω = π
    s.phase = pi / 6;
    s.t0 = 1;
    Func f(s);
    CHECK(f.eval(0.99).v == 0);
    // t = 2: θ = π + π/6, sin θ = −1/2, cos θ = −√3/2.
    const FuncEval e = f.eval(2);
    CHECK(e.v == Approx(-1.0));
    CHECK(e.dv == Approx(-std::sqrt(3.0) * pi));
    CHECK(e.ddv == Approx(pi * pi));
    // At T0 the value jumps to AMP sin(PHASE) = 1.
    CHECK(f.eval(1).v == Approx(1.0));
    checkDerivatives(f, 1.7);
    checkDerivatives(f, 3.3);
}

TEST_CASE("func PULSE is AMP on [T0, T0+WIDTH)") {
    FuncSpec s = make(FuncType::Pulse);
    s.t0 = 1;
    s.width = 0.5;
    s.amp = 4;
    Func f(s);
    CHECK(f.eval(0.999).v == 0);
    CHECK(f.eval(1).v == 4);
    CHECK(f.eval(1.25).v == 4);
    CHECK(f.eval(1.5).v == 0);
    CHECK(f.eval(1.5, Func::Side::Left).v == 4);
    CHECK(f.eval(1, Func::Side::Left).v == 0);
    const std::vector<double> b = f.breakpoints(0, 10);
    REQUIRE(b.size() == 2);
    CHECK(b[0] == 1);
    CHECK(b[1] == 1.5);
    CHECK(f.breakpoints(1.2, 10) == std::vector<double>{1.5});
    CHECK(f.breakpoints(2, 10).empty());
}

TEST_CASE("func CYCLOID rises as AMP (s − sin 2πs / 2π)") {
    FuncSpec s = make(FuncType::Cycloid);
    s.t0 = 1;
    s.duration = 2;
    s.amp = 3;
    Func f(s);
    CHECK(f.eval(0.5).v == 0);
    // s = 1/2: v = 3·1/2, v' = (3/2)(1 − cos π) = 3, v'' = (3/4)·2π·sin π = 0.
    FuncEval e = f.eval(2);
    CHECK(e.v == Approx(1.5));
    CHECK(e.dv == Approx(3.0));
    CHECK(e.ddv == Approx(0.0).scale(1));
    // s = 1/4: v = 3(1/4 − 1/2π), v' = 3/2, v'' = (3/4)·2π = 3π/2.
    e = f.eval(1.5);
    CHECK(e.v == Approx(3 * (0.25 - 1 / (2 * pi))));
    CHECK(e.dv == Approx(1.5));
    CHECK(e.ddv == Approx(1.5 * pi));
    CHECK(f.eval(3).v == 3);
    CHECK(f.eval(3).dv == 0);
    CHECK(f.eval(10).v == 3);
    checkDerivatives(f, 1.3);
    checkDerivatives(f, 2.8);
    // Value, rate and acceleration are continuous: jumps only of order 3.
    const std::vector<FuncBreak> d = f.discontinuities(0, 10);
    REQUIRE(d.size() == 2);
    CHECK(d[0].t == 1);
    CHECK(d[0].order == 3);
    CHECK(d[1].t == 3);
    CHECK(d[1].order == 3);
}

TEST_CASE("func jump orders: STEP 0, RAMP 1, SINE phase 0 is 1, phase π/2 is 0") {
    FuncSpec s = make(FuncType::Step);
    s.t0 = 1;
    s.amp = 1;
    CHECK(Func(s).discontinuities(0, 5).at(0).order == 0);
    s.type = FuncType::Ramp;
    s.slope = 1;
    CHECK(Func(s).discontinuities(0, 5).at(0).order == 1);
    s.type = FuncType::Sine;
    s.freq = 1;
    s.phase = 0;
    CHECK(Func(s).discontinuities(0, 5).at(0).order == 1);
    s.phase = pi / 2;
    CHECK(Func(s).discontinuities(0, 5).at(0).order == 0);
    // Outside [t0, tf] nothing is listed.
    CHECK(Func(s).discontinuities(2, 5).empty());
}

TEST_CASE("func TABLE with two points is linear, constant outside") {
    Func f(table({0, 2}, {1, 5}));
    CHECK(f.eval(-1).v == 1);
    CHECK(f.eval(-1).dv == 0);
    CHECK(f.eval(0.5).v == Approx(2));
    CHECK(f.eval(0.5).dv == Approx(2));
    CHECK(f.eval(0.5).ddv == Approx(0).scale(1));
    CHECK(f.eval(3).v == 5);
    CHECK(f.eval(2).v == 5);
    CHECK(f.eval(2, Func::Side::Left).dv == Approx(2));
    CHECK(f.eval(2).dv == 0);
    const std::vector<FuncBreak> d = f.discontinuities(-1, 3);
    REQUIRE(d.size() == 2);
    CHECK(d[0].order == 1);
    CHECK(d[1].order == 1);
}

TEST_CASE("func TABLE natural spline through (0,0),(1,1),(2,0)") {
    // By hand: (h/6)M0 + (2h/3)M1 + (h/6)M2 = Δ1 − Δ0 = −2, M0 = M2 = 0 → M1 = −3;
    // on [0,1] S = −t³/2 + 3t/2, S' = −3t²/2 + 3/2, S'' = −3t; symmetric on [1,2].
    Func f(table({0, 1, 2}, {0, 1, 0}));
    FuncEval e = f.eval(0.5);
    CHECK(e.v == Approx(0.6875));
    CHECK(e.dv == Approx(1.125));
    CHECK(e.ddv == Approx(-1.5));
    e = f.eval(1.5);
    CHECK(e.v == Approx(0.6875));
    CHECK(e.dv == Approx(-1.125));
    CHECK(e.ddv == Approx(-1.5));
    e = f.eval(1);
    CHECK(e.v == Approx(1));
    CHECK(e.dv == Approx(0).scale(1));
    CHECK(e.ddv == Approx(-3));
    CHECK(f.eval(0).ddv == Approx(0).scale(1));   // natural end condition
    checkDerivatives(f, 0.3);
    checkDerivatives(f, 1.7);
    const std::vector<FuncBreak> d = f.discontinuities(0, 2);
    REQUIRE(d.size() == 3);
    CHECK(d[0].order == 1);   // slope 3/2 meets the constant extension
    CHECK(d[1].order == 3);
    CHECK(d[2].order == 1);
    CHECK(f.breakpoints(0, 2) == std::vector<double>{0, 1, 2});
}

TEST_CASE("func TABLE reproduces a known natural piecewise cubic exactly") {
    // The piecewise cubic with M = (0, −4, 4, 0) at t = 0,1,2,3 through y = 0,1,0,1
    // (hand solution of (2/3)M1 + (1/6)M2 = −2, (1/6)M1 + (2/3)M2 = 2). On [1,2]:
    // S = −(2/3)(2−t)³ + (2/3)(t−1)³ + (5/3)(2−t) − (2/3)(t−1).
    Func f(table({0, 1, 2, 3}, {0, 1, 0, 1}));
    for (double t : {1.0, 1.1, 1.25, 1.5, 1.8, 1.999}) {
        const double b = 2 - t, a = t - 1;
        const FuncEval e = f.eval(t);
        CAPTURE(t);
        CHECK(e.v == Approx(-(2.0 / 3) * b * b * b + (2.0 / 3) * a * a * a + (5.0 / 3) * b - (2.0 / 3) * a));
        CHECK(e.dv == Approx(2 * b * b + 2 * a * a - 7.0 / 3));
        CHECK(e.ddv == Approx(-4 * b + 4 * a).scale(1));
    }
    // On [0,1]: S = −(2/3)t³ + (5/3)t.
    CHECK(f.eval(0.5).v == Approx(-(2.0 / 3) * 0.125 + (5.0 / 6)));
    CHECK(f.eval(0.5).dv == Approx(-2 * 0.25 + 5.0 / 3));
    // A linear table is reproduced exactly (its S'' = 0 satisfies the natural condition).
    Func lin(table({0, 0.5, 2, 3.5}, {1, 2, 5, 8}));
    CHECK(lin.eval(1.2).v == Approx(3.4));
    CHECK(lin.eval(1.2).dv == Approx(2));
    CHECK(lin.eval(1.2).ddv == Approx(0).scale(1));
    checkDerivatives(f, 2.6);
}

TEST_CASE("naturalSplineM solves the unequal-spacing system") {
    // Knots 0, 1, 3 with values 0, 1, 1: 2(1+2)M1 = 6(0 − 1) → M1 = −1.
    const std::vector<double> m = naturalSplineM({0, 1, 3}, {0, 1, 1});
    REQUIRE(m.size() == 3);
    CHECK(m[0] == 0);
    CHECK(m[1] == Approx(-1));
    CHECK(m[2] == 0);
}
