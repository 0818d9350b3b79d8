// The integrators of INTEG (spec §7) against closed forms, print times, T0 ≠ 0
// and restarts at function breakpoints.
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <gsl/gsl_sf_elljac.h>
#include <gsl/gsl_sf_ellint.h>
#include "fixture.hpp"

using namespace tt;
using namespace tt::test;

namespace {

// Harmonic oscillator: mass m on one HTRAN DOF along x, HSPRING K, released at
// rest from A: x = A cos ωt, u = −Aω sin ωt, ω = √(K/m) (here m = 2, K = 8, ω = 2).
const double kOscA = 0.3, kOscW = 2.0;
std::string oscillator(const std::string& integ, double tf = 10, double dt = 0.1) {
    return fmt::format(
        "BODY,1,RIGID,2.0,0,0,0\n+,0,0,0\nHINGE,1,0,0\nHTRAN,1,1,0,0\nHSPRING,1,1,8.0\nHINIT,1,1,{}\n"
        "{}TIME,0,{},{}\nOUTPUT,H1.Q1,H1.U1\n",
        kOscA, integ, tf, dt);
}

// max over the rows of |x − A cos ωt| and |u/ω + A sin ωt|
double oscillatorError(const History& h) {
    const std::vector<double> x = series(h, "H1.Q1"), u = series(h, "H1.U1");
    double e = 0;
    for (size_t r = 0; r < h.times.size(); ++r) {
        const double t = h.times[r];
        e = std::max(e, std::abs(x[r] - kOscA * std::cos(kOscW * t)));
        e = std::max(e, std::abs(u[r] / kOscW + kOscA * std::sin(kOscW * t)));
    }
    return e;
}

// Simple pendulum: 1 kg point mass 1 m below a z hinge, g = 9.81 along −y,
// released at rest from θ0. Exact solution (Lawden, Elliptic Functions and
// Applications §5.1): sin(θ/2) = k sn(K(k) − ω0 t | k²), k = sin(θ0/2), ω0 = √(g/l).
const double kPenTh0 = 0.01, kPenW0 = std::sqrt(9.81);
std::string pendulum(const std::string& integ) {
    return fmt::format(
        "BODY,1,RIGID,1.0,0,-1.0,0\n+,0,0,0\nHINGE,1,0,0\nHROT,1,0,0,1\nHINIT,1,1,{}\n"
        "GRAVITY,0,-9.81,0\n{}TIME,0,10,0.1\nOUTPUT,H1.Q1\n",
        kPenTh0, integ);
}

double pendulumExact(double t) {
    const double k = std::sin(kPenTh0 / 2), K = gsl_sf_ellint_Kcomp(k, GSL_PREC_DOUBLE);
    double sn, cn, dn;
    gsl_sf_elljac_e(K - kPenW0 * t, k * k, &sn, &cn, &dn);
    return 2 * std::asin(k * sn);
}

double pendulumError(const History& h) {
    const std::vector<double> th = series(h, "H1.Q1");
    double e = 0;
    for (size_t r = 0; r < h.times.size(); ++r) e = std::max(e, std::abs(th[r] - pendulumExact(h.times[r])));
    return e;
}

}  // namespace

TEST_CASE("pendulum reference: the elliptic solution is θ0 cos ω0 t to first order") {
    // Self-check of the reference (no simulation): the period lengthens by
    // θ0²/16 (Landau & Lifshitz §12), so |θ_exact − θ0 cos ω0 t| ≤ θ0 (θ0²/16 ω0 t + θ0²/100).
    CHECK(pendulumExact(0) == doctest::Approx(kPenTh0).epsilon(1e-14));
    for (double t = 0; t <= 10; t += 0.1)
        CHECK(std::abs(pendulumExact(t) - kPenTh0 * std::cos(kPenW0 * t)) <=
              kPenTh0 * (kPenTh0 * kPenTh0 / 16 * kPenW0 * t + kPenTh0 * kPenTh0 / 100));
}

TEST_CASE("every INTEG method follows the harmonic oscillator x = A cos ωt") {
    struct Case {
        const char* integ;
        double tol;   // max error over 10 s (≈ 3 periods), A = 0.3
    };
    // RK4 with STEP 1e-3: global phase error ≈ ωT (ωh)⁴/120 ≈ 3e-12 · A, so roundoff-bound.
    // Adaptive methods: a local tolerance RELTOL·|y| + ABSTOL per step; the global
    // error after a few hundred steps stays within ~1e3 local tolerances.
    const Case cases[] = {
        {"INTEG,RK4,0.001\n", 1e-10},
        {"INTEG,RKF45,,1e-8,1e-10\n", 1e-6},
        {"INTEG,RK8PD,,1e-8,1e-10\n", 1e-7},
        {"", 1e-7},   // default RK8PD
        {"INTEG,RK8PD,,1e-12,1e-14\n", 1e-10},
    };
    for (const Case& c : cases) {
        CAPTURE(std::string(c.integ));
        const History h = run(loadOk(oscillator(c.integ)));
        REQUIRE(h.complete);
        REQUIRE(h.times.size() == 101);
        const double e = oscillatorError(h);
        INFO("error " << e);
        CHECK(e < c.tol);
    }
}


TEST_CASE("MSBDF follows the harmonic oscillator and the small-amplitude pendulum") {
    const History h = run(loadOk(oscillator("INTEG,MSBDF,,1e-8,1e-10\n")));
    INFO(h.failCause);
    REQUIRE(h.complete);
    REQUIRE(h.times.size() == 101);
    CHECK(oscillatorError(h) < 1e-5);
    const History p = run(loadOk(pendulum("INTEG,MSBDF,,1e-8,1e-10\n")));
    INFO(p.failCause);
    REQUIRE(p.complete);
    // θ0 = 0.01: a global error of 1e-4·θ0 for RELTOL 1e-8
    CHECK(pendulumError(p) < 1e-6);
}

namespace {
// Error at t = 10 of the oscillator with a single print interval, so that the
// adaptive step is limited by the tolerance only.
double oscillatorErrorLong(const std::string& integ) {
    const History h = run(loadOk(oscillator(integ, 10, 10)));
    INFO(h.failCause);
    REQUIRE(h.complete);
    REQUIRE(h.times.size() == 2);
    return oscillatorError(h);
}
}  // namespace

TEST_CASE("tightening RELTOL makes the adaptive methods more accurate") {
    // The global error of a tolerance-controlled method is a modest multiple of the
    // local tolerance: for RELTOL 1e-6 it stays below 1e-3·A, and 1e4 times tighter
    // tolerances give at least 10 times smaller errors.
    for (const char* m : {"RKF45", "RK8PD"}) {
        CAPTURE(std::string(m));
        const double loose = oscillatorErrorLong(fmt::format("INTEG,{},,1e-6,1e-8\n", m));
        const double tight = oscillatorErrorLong(fmt::format("INTEG,{},,1e-10,1e-12\n", m));
        INFO("RELTOL 1e-6: " << loose << ", 1e-10: " << tight);
        CHECK(loose < 1e-3 * kOscA);
        CHECK(tight < 1e-7 * kOscA);
        CHECK(tight < loose / 10);
    }
}

TEST_CASE("tightening RELTOL makes MSBDF more accurate") {
    const double loose = oscillatorErrorLong("INTEG,MSBDF,,1e-6,1e-8\n");
    const double tight = oscillatorErrorLong("INTEG,MSBDF,,1e-10,1e-12\n");
    CHECK(loose < 1e-3 * kOscA);
    CHECK(tight < loose / 10);
}

TEST_CASE("every INTEG method follows the small-amplitude pendulum") {
    struct Case {
        const char* integ;
        double tol;   // θ0 = 0.01 rad
    };
    const Case cases[] = {
        {"INTEG,RK4,0.001\n", 1e-11},
        {"INTEG,RKF45,,1e-8,1e-10\n", 1e-7},
        {"INTEG,RK8PD,,1e-8,1e-10\n", 1e-8},
    };
    for (const Case& c : cases) {
        CAPTURE(std::string(c.integ));
        const History h = run(loadOk(pendulum(c.integ)));
        REQUIRE(h.complete);
        const double e = pendulumError(h);
        INFO("error " << e);
        CHECK(e < c.tol);
        // and θ0 cos ω0 t within the nonlinear drift bound above
        const std::vector<double> th = series(h, "H1.Q1");
        for (size_t r = 0; r < h.times.size(); ++r)
            CHECK(std::abs(th[r] - kPenTh0 * std::cos(kPenW0 * h.times[r])) <=
                  kPenTh0 * (kPenTh0 * kPenTh0 / 16 * kPenW0 * h.times[r] + kPenTh0 * kPenTh0 / 100) + c.tol);
    }
}

TEST_CASE("RK4 global error scales as STEP⁴") {
    // RK4 on x'' = −ω²x advances the phase by arg R(iωh) = ωh − (ωh)⁵/120 + … per
    // step h, so after time T the position error is A·ωT·(ωh)⁴/120. GSL's rk4
    // stepper estimates its error by step doubling and returns the result of the two
    // half steps, so the step actually taken is h = STEP/2. Halving STEP divides the
    // error by 2⁴ = 16.
    double prev = 0;
    for (double step : {0.05, 0.025, 0.0125}) {
        const History h = run(loadOk(oscillator(fmt::format("INTEG,RK4,{}\n", step))));
        REQUIRE(h.complete);
        const double e = oscillatorError(h);
        const double hh = step / 2, predicted = kOscA * kOscW * 10 * std::pow(kOscW * hh, 4) / 120;
        INFO("STEP " << step << " error " << e << " predicted " << predicted);
        CHECK(e == doctest::Approx(predicted).epsilon(0.1));
        if (prev > 0) {
            CHECK(prev / e > 14);
            CHECK(prev / e < 18);
        }
        prev = e;
    }
}

namespace {
// One body, two HTRAN DOFs along x and y (orthogonal, so the mass matrix is m I):
// x: K = m·1², x = A cos t;  y: K = m ω², C = 2 m ω (critical), y = B (1 + ωt) e^{−ωt}.
const double kStiffM = 1.5, kStiffW = 1e4, kStiffA = 0.2, kStiffB = 0.05;
std::string stiffDeck(const std::string& integ, double tf, double dt) {
    return fmt::format(
        "BODY,1,RIGID,{},0,0,0\n+,0,0,0\nHINGE,1,0,0\nHTRAN,1,1,0,0\nHTRAN,1,0,1,0\n"
        "HSPRING,1,1,{}\nHSPRING,1,2,{},{}\nHINIT,1,1,{}\nHINIT,1,2,{}\n"
        "{}TIME,0,{},{}\nOUTPUT,H1.Q1,H1.Q2\n",
        kStiffM, kStiffM, kStiffM * kStiffW * kStiffW, 2 * kStiffM * kStiffW, kStiffA, kStiffB, integ, tf, dt);
}
// max errors of the slow and the fast DOF
std::pair<double, double> stiffErrors(const History& h) {
    const std::vector<double> x = series(h, "H1.Q1"), y = series(h, "H1.Q2");
    double ex = 0, ey = 0;
    for (size_t r = 0; r < h.times.size(); ++r) {
        const double t = h.times[r];
        ex = std::max(ex, std::abs(x[r] - kStiffA * std::cos(t)));
        ey = std::max(ey, std::abs(y[r] - kStiffB * (1 + kStiffW * t) * std::exp(-kStiffW * t)));
    }
    return {ex, ey};
}
}  // namespace

TEST_CASE("the stiff reference deck: RK8PD over the fast transient") {
    // Checks the deck and its closed form where an explicit method can still afford it.
    const History h = run(loadOk(stiffDeck("INTEG,RK8PD,1e-6,1e-10,1e-12\n", 0.003, 0.0001)));
    REQUIRE(h.complete);
    const auto [ex, ey] = stiffErrors(h);
    CHECK(ex < 1e-10);
    CHECK(ey < 1e-9);
}

TEST_CASE("MSBDF solves a stiff problem: critically damped ω = 1e4 rad/s plus a slow mode") {
    // 20 s of the slow mode with printing every 0.05 s: an explicit method would need
    // steps below ~3/ω = 3e-4 s throughout; BDF steps are limited by the slow mode only.
    const auto start = std::chrono::steady_clock::now();
    const History h = run(loadOk(stiffDeck("INTEG,MSBDF,1e-6,1e-8,1e-10\n", 20, 0.05)));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    INFO(h.failCause);
    REQUIRE(h.complete);
    const auto [ex, ey] = stiffErrors(h);
    INFO("stiff: slow error " << ex << " fast error " << ey << " in " << seconds << " s");
    CHECK(ex < 1e-5);
    CHECK(ey < 1e-6);
    CHECK(seconds < 2.0);
}

TEST_CASE("print rows fall exactly on T0 + k·PRINTDT and on TF") {
    struct Case {
        double t0, tf, dt;
    };
    // (TF−T0)/PRINTDT: 3.33…, 5.2, 3 (0.3/0.1 = 2.9999999999999996 in doubles), 7
    const Case cases[] = {{0, 1, 0.3}, {0.7, 2.0, 0.25}, {0, 0.3, 0.1}, {-1.5, 2.0, 0.5}, {0.1, 0.8, 0.1}};
    for (const char* integ : {"INTEG,RK4,0.01\n", "INTEG,RKF45\n", "INTEG,RK8PD\n", "INTEG,MSBDF\n"})
        for (const Case& c : cases) {
            CAPTURE(std::string(integ));
            CAPTURE(c.t0);
            CAPTURE(c.tf);
            CAPTURE(c.dt);
            const std::string deck = fmt::format(
                "BODY,1,RIGID,2.0,0,0,0\n+,0,0,0\nHINGE,1,0,0\nHTRAN,1,1,0,0\nHSPRING,1,1,8.0\nHINIT,1,1,0.3\n"
                "{}TIME,{},{},{}\nOUTPUT,H1.Q1\n",
                integ, c.t0, c.tf, c.dt);
            const History h = run(loadOk(deck));
            REQUIRE(h.complete);
            REQUIRE(h.times.size() >= 2);
            // every row but the last is T0 + k·PRINTDT, computed the same way; the last is TF
            for (size_t k = 0; k + 1 < h.times.size(); ++k) CHECK(h.times[k] == c.t0 + static_cast<double>(k) * c.dt);
            CHECK(h.times.back() == c.tf);
            // no row beyond TF, none twice, and none missing: k runs while T0 + k·dt < TF
            size_t expected = 1;
            while (c.t0 + static_cast<double>(expected) * c.dt < c.tf - 1e-9) ++expected;
            CHECK(h.times.size() == expected + 1);
            for (size_t k = 0; k + 1 < h.times.size(); ++k) CHECK(h.times[k] < h.times[k + 1]);
            // and the values are the solution at those times, T0 ≠ 0 included
            const std::vector<double> x = series(h, "H1.Q1");
            for (size_t r = 0; r < h.times.size(); ++r)
                CHECK(x[r] == doctest::Approx(0.3 * std::cos(2 * (h.times[r] - c.t0))).epsilon(1e-6).scale(1));
        }
}

// When T0 + n·PRINTDT falls a rounding error short of TF (49 · fl(1/49) =
// 0.9999999999999999), the last row must still be at TF exactly.
TEST_CASE("the last print row is TF even when T0 + n·PRINTDT rounds just below it") {
    const double dt = 1.0 / 49;
    REQUIRE(49 * dt < 1.0);
    const std::string deck = fmt::format(
        "BODY,1,RIGID,2.0,0,0,0\n+,0,0,0\nHINGE,1,0,0\nHTRAN,1,1,0,0\nHSPRING,1,1,8.0\nHINIT,1,1,0.3\n"
        "TIME,0,1,{}\nOUTPUT,H1.Q1\n",
        dt);
    const History h = run(loadOk(deck));
    REQUIRE(h.complete);
    CHECK(h.times.back() == 1.0);
    for (size_t k = 0; k + 1 < h.times.size(); ++k) CHECK(h.times[k] == static_cast<double>(k) * dt);
}

TEST_CASE("T0 ≠ 0: functions and motion start at T0") {
    // Free 2 kg mass pushed by a 3 N JET from a STEP at T0 = 1.5 (its own T0 equal
    // to the run's): x = F/(2m)(t − T0)², v = F/m (t − T0).
    const double m = 2.0, F = 3.0, t0 = 1.5;
    const std::string deck = fmt::format(
        "BODY,1,RIGID,{},0,0,0\n+,0,0,0\nHINGE,1,0,0\nHTRAN,1,1,0,0\n"
        "ACTUATOR,1,JET,1,0\n+,1,0,0\nFUNC,1,STEP,{},{}\nCONNECT,F1,A1\n"
        "TIME,{},3.0,0.1\nOUTPUT,H1.Q1,H1.U1,F1\n",
        m, t0, F, t0);
    const History h = run(loadOk(deck));
    REQUIRE(h.complete);
    CHECK(h.times.front() == t0);
    const std::vector<double> x = series(h, "H1.Q1"), v = series(h, "H1.U1"), f = series(h, "F1");
    for (size_t r = 0; r < h.times.size(); ++r) {
        const double s = h.times[r] - t0;
        CHECK(f[r] == F);
        CHECK(x[r] == doctest::Approx(F / (2 * m) * s * s).epsilon(1e-9).scale(1));
        CHECK(v[r] == doctest::Approx(F / m * s).epsilon(1e-9).scale(1));
    }
}

TEST_CASE("a STEP breakpoint inside the run: the integrator stops and restarts there") {
    // Free mass m on x, JET along x at its origin commanded by FUNC STEP (T0 = 0.37,
    // AMP F). x(t) = 0 before T0, F/(2m)(t − T0)² after: a piecewise quadratic that
    // an RK method of order ≥ 2 integrates exactly when no step straddles T0.
    // A step across T0 would leave an O(h·F/m) error (h ≈ 0.01–0.1 here).
    const double m = 2.0, F = 3.0, T = 0.37;
    for (const char* integ : {"INTEG,RK4,0.1\n", "INTEG,RKF45,0.1\n", "INTEG,RK8PD,0.1\n", ""}) {
        CAPTURE(std::string(integ));
        const std::string deck = fmt::format(
            "BODY,1,RIGID,{},0,0,0\n+,0,0,0\nHINGE,1,0,0\nHTRAN,1,1,0,0\n"
            "ACTUATOR,1,JET,1,0\n+,1,0,0\nFUNC,1,STEP,{},{}\nCONNECT,F1,A1\n"
            "{}TIME,0,2.0,0.25\nOUTPUT,H1.Q1,H1.U1,A1\n",
            m, T, F, integ);
        const History h = run(loadOk(deck));
        REQUIRE(h.complete);
        const std::vector<double> x = series(h, "H1.Q1"), v = series(h, "H1.U1"), a = series(h, "A1");
        for (size_t r = 0; r < h.times.size(); ++r) {
            const double t = h.times[r], s = t > T ? t - T : 0;
            CAPTURE(t);
            CHECK(a[r] == (t >= T ? F : 0.0));
            CHECK(std::abs(x[r] - F / (2 * m) * s * s) < 1e-9);
            CHECK(std::abs(v[r] - F / m * s) < 1e-9);
        }
    }
}

TEST_CASE("a STEP breakpoint inside the run with MSBDF") {
    // BDF restarts at order 1 after the breakpoint: exact only to its tolerance.
    const double m = 2.0, F = 3.0, T = 0.37;
    const std::string deck = fmt::format(
        "BODY,1,RIGID,{},0,0,0\n+,0,0,0\nHINGE,1,0,0\nHTRAN,1,1,0,0\n"
        "ACTUATOR,1,JET,1,0\n+,1,0,0\nFUNC,1,STEP,{},{}\nCONNECT,F1,A1\n"
        "INTEG,MSBDF,0.01,1e-10,1e-12\nTIME,0,2.0,0.25\nOUTPUT,H1.Q1,H1.U1\n",
        m, T, F);
    const History h = run(loadOk(deck));
    INFO(h.failCause);
    REQUIRE(h.complete);
    const std::vector<double> x = series(h, "H1.Q1");
    for (size_t r = 0; r < h.times.size(); ++r) {
        const double t = h.times[r], s = t > T ? t - T : 0;
        CHECK(std::abs(x[r] - F / (2 * m) * s * s) < 1e-7);
    }
}

namespace {
// Impulse F·W on a free mass m: x = F/(2m)(t−a)² during the pulse [a, a+W), then
// x(a+W) + v (t − a − W) with v = F W / m.
void checkPulse(const std::string& integ, double dt, double a, double W) {
    const double m = 2.0, F = 3.0;
    const std::string deck = fmt::format(
        "BODY,1,RIGID,{},0,0,0\n+,0,0,0\nHINGE,1,0,0\nHTRAN,1,1,0,0\n"
        "ACTUATOR,1,JET,1,0\n+,1,0,0\nFUNC,1,PULSE,{},{},{}\nCONNECT,F1,A1\n"
        "{}TIME,0,1.0,{}\nOUTPUT,H1.Q1,H1.U1\n",
        m, a, W, F, integ, dt);
    const History h = run(loadOk(deck));
    REQUIRE(h.complete);
    const std::vector<double> x = series(h, "H1.Q1"), v = series(h, "H1.U1");
    for (size_t r = 0; r < h.times.size(); ++r) {
        const double t = h.times[r];
        double xe = 0, ve = 0;
        if (t > a + W) {
            ve = F * W / m;
            xe = F / (2 * m) * W * W + ve * (t - a - W);
        } else if (t > a) {
            ve = F / m * (t - a);
            xe = F / (2 * m) * (t - a) * (t - a);
        }
        CAPTURE(t);
        CHECK(std::abs(x[r] - xe) < 1e-9);
        CHECK(std::abs(v[r] - ve) < 1e-9);
    }
}
}  // namespace

TEST_CASE("PULSE breakpoints at T0 and T0+WIDTH inside one print interval (adaptive methods)") {
    for (const char* integ : {"INTEG,RKF45,0.1\n", "INTEG,RK8PD,0.1\n", ""})
        for (double dt : {0.25, 0.1, 0.05, 0.5}) {
            CAPTURE(std::string(integ));
            CAPTURE(dt);
            checkPulse(integ, dt, 0.31, 0.07);
        }
}

// With RK4 the last stage of GSL's second half step lands at (t + h/2) + h/2, which
// can pass the breakpoint by an ulp (0.25 + 0.03 + 0.03 = 0.31000000000000005); that
// stage must still see the functions' left limits at the breakpoint (a force acting
// for one extra stage gave v = 0.1125 instead of F W/m = 0.105 with STEP 0.1,
// PRINTDT 0.25).
TEST_CASE("PULSE breakpoints with RK4: no step or stage crosses a breakpoint") {
    for (double step : {0.1, 0.03, 0.01})
        for (double dt : {0.25, 0.2, 0.1, 0.05, 0.5}) {
            CAPTURE(step);
            CAPTURE(dt);
            checkPulse(fmt::format("INTEG,RK4,{}\n", step), dt, 0.31, 0.07);
        }
}

TEST_CASE("an adaptive method's first STEP is only a hint: an absurd one still runs to TF") {
    // These stopped with "step size underflow" at the first step; the hint is now
    // clamped to [1e-9 PRINTDT, PRINTDT] and the method finds its own step.
    for (const char* integ : {"INTEG,RK8PD,1e-16\n", "INTEG,MSBDF,1e-300\n", "INTEG,RKF45,1e-300\n",
                              "INTEG,RK8PD,1e300\n"}) {
        INFO(integ);
        const History p = run(loadOk(pendulum(integ)));
        INFO(p.failCause);
        REQUIRE(p.complete);
        REQUIRE(p.times.size() == 101);
        CHECK(pendulumError(p) < 1e-6);   // the tolerances still hold: the default RELTOL 1e-8
    }
}
