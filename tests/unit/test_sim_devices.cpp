// Plant feed-through (deck.md §6 algebraic loops, manual/control.md): which
// actuator forces reach which ACCEL sensors instantly through u̇ = M⁻¹ f, the
// loops that this accepts and rejects, and closed loops through accelerometers
// on bodies the commanded force does not reach, against their hand solutions.
// Then the realism extensions (manual/deck-reference.md §9): SQUANT, SLAG,
// SNOISE and JETLOGIC against hand-worked histories, and the linear model.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include "fixture.hpp"
#include "lin/linearize.hpp"
#include "sim/devices.hpp"

using namespace tt;
using namespace tt::test;

namespace {

using Pairs = std::vector<std::pair<int, int>>;

Pairs pairsOf(const Loaded& l) {
    Pairs p = plantFeedthrough(l.model, buildDevices(l.spec, l.model)).pairs;
    std::sort(p.begin(), p.end());
    return p;
}

std::string controllerErrors(const Loaded& l) {
    Diagnostics d;
    checkController(l.spec, l.model, d);
    std::string s;
    for (const Diagnostic& x : d.all())
        if (x.severity == Severity::Error) s += x.format() + "\n";
    return s;
}

// A free slider body: mass m, along x, hinged to N at the origin (HPOINT y).
std::string slider(int id, double m, double y) {
    return fmt::format("BODY,{0},RIGID,{1},0,0,0\n+,1.0,1.0,1.0\nNODE,{0},1,0,0,0\nHINGE,{0},0,0\nHPOINT,{0},0,{2},0\n"
                       "HTRAN,{0},1,0,0\n",
                       id, m, y);
}

}  // namespace

TEST_CASE("plant feed-through: an accelerometer on one free body, a jet on another, unconnected one") {
    // Bodies 1 and 2 each on their own slider to N: M = diag(m1, m2), so a force on
    // body 2 never changes body 1's acceleration.
    const Loaded l = loadOk(slider(1, 2.0, 0) + slider(2, 3.0, 1) +
                            "SENSOR,1,ACCEL,1,1\n+,1,0,0\nSENSOR,2,ACCEL,2,1\n+,1,0,0\n"
                            "ACTUATOR,1,JET,1,1\n+,1,0,0\nACTUATOR,2,JET,2,1\n+,1,0,0\n"
                            "CONNECT,S1,A2,-4.0\n"
                            "TIME,0,1,0.1\n");
    CHECK(pairsOf(l) == Pairs{{1, 1}, {2, 2}});
    // the conservative pairs would have made S1 -> A2 a loop through the plant
    CHECK(defaultPlantFeedthrough(l.spec).pairs.size() == 4);
    CHECK(controllerErrors(l).empty());
}

TEST_CASE("plant feed-through: an accelerometer and a jet on the same body are an algebraic loop") {
    const Loaded l = loadOk(slider(1, 2.0, 0) + slider(2, 3.0, 1) +
                            "SENSOR,1,ACCEL,1,1\n+,1,0,0\nACTUATOR,1,JET,1,1\n+,0,1,0\n"
                            "TF,3,0,0\n+,2.0,1.0\nCONNECT,S1,C3\nCONNECT,C3,A1\nTIME,0,1,0.1\n");
    // structural: the jet's axis (y) is normal to the slider, yet the pair stands
    CHECK(pairsOf(l) == Pairs{{1, 1}});
    CHECK(controllerErrors(l).find("error: algebraic loop: C3 -> A1 -> S1 -> C3") != std::string::npos);
}

TEST_CASE("plant feed-through: a prescribed hinge breaks the coupling, a free one does not") {
    // Body 1 turns about z by a prescribed angle; body 2 slides on it along x
    // (node 1 of body 1 at x = 1). Body 1 has no speed: a force on it goes into its
    // driving force, and body 2's speed moves nothing of body 1.
    const std::string two =
        "BODY,1,RIGID,1.0,0,0,0\n+,1.0,1.0,1.0\nNODE,1,1,1.0,0,0\nHINGE,1,0,0\nHROT,1,0,0,1\n"
        "BODY,2,RIGID,2.0,0,0,0\n+,1.0,1.0,1.0\nNODE,2,1,0,0,0\nHINGE,2,1,1\nHTRAN,2,1,0,0\n"
        "SENSOR,1,ACCEL,1,1\n+,0,1,0\nSENSOR,2,ACCEL,2,1\n+,1,0,0\n"
        "ACTUATOR,1,JET,1,1\n+,0,1,0\nACTUATOR,2,JET,2,1\n+,1,0,0\n"
        "CONNECT,S1,A2,0.5\nCONNECT,S2,A1,0.5\nTIME,0,1,0.1\n";
    const Loaded presc = loadOk(two + "FUNC,1,CYCLOID,0,1.0,0.1\nHPRESC,1,1,POS,1\n");
    CHECK(pairsOf(presc) == Pairs{{2, 2}});
    CHECK(controllerErrors(presc).empty());
    // with body 1 free, its speed carries body 2: everything is coupled
    const Loaded free = loadOk(two);
    CHECK(pairsOf(free) == Pairs{{1, 1}, {1, 2}, {2, 1}, {2, 2}});
    CHECK(controllerErrors(free).find("algebraic loop:") != std::string::npos);
}

TEST_CASE("plant feed-through: siblings couple through a free parent only; TMOTOR and WHEEL reach their speeds") {
    // Body 1 on N (SLIDE = its hinge DOFs); bodies 2 and 3 turn on it about z at x = ±1.
    auto deck = [](const std::string& hinge1, const std::string& extra) {
        return "BODY,1,RIGID,1.0,0,0,0\n+,1.0,1.0,1.0\nNODE,1,1,1.0,0,0\nNODE,1,2,-1.0,0,0\nHINGE,1,0,0\n" + hinge1 +
               "BODY,2,RIGID,1.0,0.5,0,0\n+,1.0,1.0,1.0\nNODE,2,1,1.0,0,0\nHINGE,2,1,1\nHROT,2,0,0,1\n"
               "BODY,3,RIGID,1.0,0.5,0,0\n+,1.0,1.0,1.0\nNODE,3,1,1.0,0,0\nHINGE,3,1,2\nHROT,3,0,0,1\n"
               "SENSOR,1,ACCEL,2,1\n+,0,1,0\nACTUATOR,1,JET,3,1\n+,0,1,0\n" + extra + "TIME,0,1,0.1\n";
    };
    // body 1 welded to N (no DOF): M = diag(M22, M33)
    CHECK(pairsOf(loadOk(deck("", ""))) == Pairs{});
    // body 1 on a slider: M22 and M33 both couple with its speed
    CHECK(pairsOf(loadOk(deck("HTRAN,1,0,1,0\n", ""))) == Pairs{{1, 1}});
    // TMOTOR on hinge 3: reaches body 3's speed only; on hinge 2, body 2's
    CHECK(pairsOf(loadOk(deck("", "ACTUATOR,2,TMOTOR,3,1\nACTUATOR,3,TMOTOR,2,1\n"))) == Pairs{{3, 1}});
    // a WHEEL on body 3 couples its spin with body 3's speed, not with body 2
    CHECK(pairsOf(loadOk(deck("", "ACTUATOR,2,WHEEL,3,1\n+,0,0,1,,,0.01\n"))) == Pairs{});
    CHECK(pairsOf(loadOk(deck("", "ACTUATOR,2,WHEEL,2,1\n+,0,0,1,,,0.01\n"))) == Pairs{{2, 1}});
    // a HYDR between bodies 2 and 3: lag-free it reaches body 2, with a lag nothing instantly
    CHECK(pairsOf(loadOk(deck("", "ACTUATOR,2,HYDR,2,1,3,1\n"))) == Pairs{{2, 1}});
    CHECK(pairsOf(loadOk(deck("", "ACTUATOR,2,HYDR,2,1,3,1\n+,,,,,,0.1\n"))) == Pairs{});
}

TEST_CASE("plant feed-through: a chain of accelerometer-driven jets on unconnected sliders, by hand") {
    // F1 = CONST F0 drives jet A1 on slider 1 (mass m1): S1 (ACCEL) reads a1 = F0/m1.
    // S1 drives jet A2 on slider 2 (gain g2): a2 = g2 a1/m2; S2 drives A3 on slider 3:
    // a3 = g3 a2/m3. The sliders start at rest at x = 0: x_k = a_k t²/2, and every
    // evaluation must see this instant's readings (two chained ACCEL links).
    const double F0 = 3.0, m1 = 2.0, m2 = 4.0, m3 = 0.5, g2 = 5.0, g3 = -0.25;
    const double a1 = F0 / m1, a2 = g2 * a1 / m2, a3 = g3 * a2 / m3;
    const Loaded l = loadOk(slider(3, m3, 2) + slider(2, m2, 1) + slider(1, m1, 0) +
                            "SENSOR,1,ACCEL,1,1\n+,1,0,0\nSENSOR,2,ACCEL,2,1\n+,1,0,0\nSENSOR,3,ACCEL,3,1\n+,1,0,0\n"
                            "ACTUATOR,3,JET,1,1\n+,1,0,0\nACTUATOR,2,JET,2,1\n+,1,0,0\nACTUATOR,1,JET,3,1\n+,1,0,0\n" +
                            fmt::format("FUNC,1,CONST,{}\nCONNECT,F1,A3\nCONNECT,S1,A2,{}\nCONNECT,S2,A1,{}\n", F0, g2, g3) +
                            "INTEG,RK4,0.01\nTIME,0,1,0.25\nOUTPUT,H1.Q1,H2.Q1,H3.Q1,H3.UD1,S1,S2\nOUTPUT,S3,A2,A1\n");
    CHECK(controllerErrors(l).empty());
    const History h = run(l);
    REQUIRE(h.complete);
    for (size_t r = 0; r < h.times.size(); ++r) {
        const double t = h.times[r];
        const std::vector<double>& v = h.rows[r];
        CAPTURE(t);
        CHECK(v[0] == doctest::Approx(a1 * t * t / 2).epsilon(1e-12).scale(1));
        CHECK(v[1] == doctest::Approx(a2 * t * t / 2).epsilon(1e-12).scale(1));
        CHECK(v[2] == doctest::Approx(a3 * t * t / 2).epsilon(1e-12).scale(1));
        CHECK(v[3] == doctest::Approx(a3).epsilon(1e-14));
        CHECK(v[4] == doctest::Approx(a1).epsilon(1e-14));
        CHECK(v[5] == doctest::Approx(a2).epsilon(1e-14));
        CHECK(v[6] == doctest::Approx(a3).epsilon(1e-14));
        CHECK(v[7] == doctest::Approx(g2 * a1).epsilon(1e-14));
        CHECK(v[8] == doctest::Approx(g3 * a2).epsilon(1e-14));
    }
}

// ------------------------------------------------------------ realism extensions

namespace {

// A slider that does not move unless pushed: POT 1 reads its coordinate.
std::string potOnSlider(double q0, double u0) {
    return slider(1, 2.0, 0) + fmt::format("HINIT,1,1,{},{}\nSENSOR,1,POT,1,1\n", q0, u0);
}

LinearModel linearizeAt0(const Loaded& L) {
    LinearModel lm;
    bool done = false;
    StateHook hook;
    hook.at = 0;
    hook.call = [&](Plant& p, double t, const std::vector<double>& y) {
        lm = linearize(p, t, y);
        done = true;
    };
    simulate(L.spec, L.model, {}, hook);
    REQUIRE(done);
    REQUIRE(lm.failure.empty());
    return lm;
}

int indexOf(const std::vector<std::string>& v, const std::string& name) {
    const auto it = std::find(v.begin(), v.end(), name);
    REQUIRE(it != v.end());
    return static_cast<int>(it - v.begin());
}

}  // namespace

TEST_CASE("SQUANT: a ramp read through a quantizer, nearest level, halves away from zero") {
    // The slider moves at 1 m/s from 0: POT reads t. With STEP 0.25 the output is
    // the nearest multiple of 0.25 (by hand, t = 0, 0.1, …, 1.0); S2 reads −t
    // (GAIN −1) and gives the negatives.
    const History h = run(loadOk(potOnSlider(0, 1.0) + "SENSOR,2,POT,1,1\n+,,,,-1.0\nSQUANT,1,0.25\nSQUANT,2,0.25\n"
                                                      "TIME,0,1,0.1\nOUTPUT,S1,S2,H1.Q1\n"));
    REQUIRE(h.complete);
    const std::vector<double> expected = {0, 0, 0.25, 0.25, 0.5, 0.5, 0.5, 0.75, 0.75, 1.0, 1.0};
    REQUIRE(h.rows.size() == expected.size());
    for (size_t r = 0; r < h.rows.size(); ++r) {
        CAPTURE(h.times[r]);
        CHECK(h.rows[r][2] == doctest::Approx(h.times[r]).epsilon(1e-12));
        CHECK(h.rows[r][0] == expected[r]);
        CHECK(h.rows[r][1] == -expected[r]);
    }
}

TEST_CASE("SLAG: first-order step response; SETTLED starts at the measurement; a lagged ACCEL breaks the loop") {
    // POT of a slider held at 0.5 (nothing moves it): with a lag τ = 0.2 from x(0) = 0
    // S1 = 0.5 (1 − e^{−t/τ}); with START SETTLED it reads 0.5 throughout. GAIN 2 and
    // BIAS 0.1 act on the filtered value: S3 = 2·0.5 (1 − e^{−t/τ}) + 0.1.
    const double tau = 0.2;
    const History h = run(loadOk(potOnSlider(0.5, 0) +
                                 "SENSOR,2,POT,1,1\nSENSOR,3,POT,1,1\n+,,,,2.0,0.1\n"
                                 "SLAG,1,0.2\nSLAG,2,0.2,SETTLED\nSLAG,3,0.2,ZERO\n"
                                 "INTEG,RK8PD,,1e-12,1e-14\nTIME,0,1,0.05\nOUTPUT,S1,S2,S3\n"));
    REQUIRE(h.complete);
    for (size_t r = 0; r < h.rows.size(); ++r) {
        const double t = h.times[r], e = 1 - std::exp(-t / tau);
        CAPTURE(t);
        CHECK(h.rows[r][0] == doctest::Approx(0.5 * e).epsilon(1e-9).scale(0.5));
        CHECK(h.rows[r][1] == doctest::Approx(0.5).epsilon(1e-12));
        CHECK(h.rows[r][2] == doctest::Approx(2 * 0.5 * e + 0.1).epsilon(1e-9).scale(1));
    }
    // An ACCEL on a slider of mass 2 under a STEP force 3 N at t = 0.3 reads 0 then
    // 1.5 m/s²; lagged it reads 1.5 (1 − e^{−(t−0.3)/τ}). It drives a second jet on
    // the same slider (gain 0 N per m/s², so the motion stays the hand one): without
    // the lag that would be an algebraic loop, with it the reading is a state.
    const Loaded l = loadOk(slider(1, 2.0, 0) +
                            "SENSOR,1,ACCEL,1,1\n+,1,0,0\nSLAG,1,0.2\n"
                            "ACTUATOR,1,JET,1,1\n+,1,0,0\nACTUATOR,2,JET,1,1\n+,1,0,0\n"
                            "FUNC,1,STEP,0.3,3.0\nCONNECT,F1,A1\nCONNECT,S1,A2,0.0\n"
                            "INTEG,RK8PD,,1e-12,1e-14\nTIME,0,1,0.05\nOUTPUT,S1,H1.UD1\n");
    CHECK(pairsOf(l) == Pairs{});
    CHECK(controllerErrors(l).empty());
    const History a = run(l);
    REQUIRE(a.complete);
    for (size_t r = 0; r < a.rows.size(); ++r) {
        const double t = a.times[r];
        CAPTURE(t);
        const double expected = t < 0.3 - 1e-12 ? 0.0 : 1.5 * (1 - std::exp(-(t - 0.3) / tau));
        CHECK(a.rows[r][0] == doctest::Approx(expected).epsilon(1e-9).scale(1.5));
        CHECK(a.rows[r][1] == doctest::Approx(t < 0.3 - 1e-12 ? 0.0 : 1.5).epsilon(1e-12));
    }
}

TEST_CASE("SNOISE: the draws are standard normal, reproducible, and independent per seed and sensor") {
    // Sample mean and standard deviation of N = 200000 draws: within 4 standard
    // errors (1/√N and 1/√(2N)) of 0 and 1; the same (seed, id, k) always gives the
    // same value.
    const long long N = 200000;
    double sum = 0, sum2 = 0, cross = 0;
    for (long long k = 0; k < N; ++k) {
        const double x = noiseSample(7, 1, k);
        sum += x;
        sum2 += x * x;
        cross += x * noiseSample(8, 1, k);   // another seed: uncorrelated
    }
    const double mean = sum / N, sd = std::sqrt(sum2 / N - mean * mean);
    CHECK(std::abs(mean) < 4 / std::sqrt(double(N)));
    CHECK(std::abs(sd - 1) < 4 / std::sqrt(2.0 * N));
    CHECK(std::abs(cross / N) < 4 / std::sqrt(double(N)));
    CHECK(noiseSample(7, 1, 12345) == noiseSample(7, 1, 12345));
    CHECK(noiseSample(7, 1, 12345) != noiseSample(7, 2, 12345));
    CHECK(noiseSample(7, 1, 12345) != noiseSample(8, 1, 12345));
}

TEST_CASE("SNOISE: held on its interval, reproducible run to run, integrated exactly by an adaptive method") {
    // POT of a resting slider reads 0, so S1 is the noise: draw k of (seed 7, sensor 1)
    // times SIGMA, held on [k·DT, (k+1)·DT). Its mean and standard deviation over
    // the rows are those of SIGMA·N(0, 1); a TF 1/s integrating it holds, at
    // t_k = k·DT, exactly SIGMA·DT·Σ_{j<k} n_j (the integrator stops at every draw).
    const double sigma = 0.1, dt = 0.05;
    const std::string deck = potOnSlider(0, 0) + fmt::format("SNOISE,1,{},7,{}\n", sigma, dt) +
                             "TF,1,0,1\n+,1.0,1.0,0\nCONNECT,S1,C1\n"
                             "INTEG,RK8PD,,1e-10,1e-12\nTIME,0,100,0.05\nOUTPUT,S1,C1\n";
    const History h = run(loadOk(deck));
    REQUIRE(h.complete);
    const size_t N = h.rows.size();
    REQUIRE(N == 2001);
    double sum = 0, sum2 = 0, integral = 0;
    for (size_t r = 0; r < N; ++r) {
        const double n = sigma * noiseSample(7, 1, static_cast<long long>(r));
        CAPTURE(h.times[r]);
        CHECK(h.rows[r][0] == n);
        CHECK(h.rows[r][1] == doctest::Approx(integral).epsilon(1e-10).scale(sigma * dt));
        integral += n * dt;
        sum += h.rows[r][0];
        sum2 += h.rows[r][0] * h.rows[r][0];
    }
    const double mean = sum / N, sd = std::sqrt(sum2 / N - mean * mean);
    CHECK(std::abs(mean) < 4 * sigma / std::sqrt(double(N)));
    CHECK(std::abs(sd / sigma - 1) < 4 / std::sqrt(2.0 * N));
    // the same deck again: the same bytes; another seed: another history
    const History again = run(loadOk(deck));
    CHECK(again.rows == h.rows);
    std::string other = deck;
    other.replace(other.find(",7,"), 3, ",8,");
    CHECK(run(loadOk(other)).rows != h.rows);
}

TEST_CASE("JETLOGIC: on/off jet with deadband and hysteresis on a sine command, by hand") {
    // Command sin(2πt), logic every 0.05 s, THRESH 0.5, HYST 0.2 (off below 0.3),
    // thrust LIMIT 4 N on a 2 kg slider. By hand at t_k = 0.05 k: sin = 0, .309,
    // .588 (fires +) … .309 at k = 9 (stays, ≥ 0.3), 0 at k = 10 (off); −.309 at 11,
    // −.588 at 12 (fires −) … −.309 at 19, 0 at 20 (off); .309 at 21, .588 at 22 (fires +).
    const Loaded l = loadOk(slider(1, 2.0, 0) +
                            "ACTUATOR,1,JET,1,1\n+,1,0,0,1.0,4.0\nJETLOGIC,1,0.5,0.2,,0.05\n"
                            "FUNC,1,SINE,1.0,1.0\nCONNECT,F1,A1\n"
                            "INTEG,RK8PD,,1e-12,1e-14\nTIME,0,1.2,0.05\nOUTPUT,A1,H1.U1\n");
    const History h = run(l);
    REQUIRE(h.complete);
    REQUIRE(h.rows.size() == 25);
    auto expectedForce = [](int k) { return k >= 2 && k <= 9 ? 4.0 : k >= 12 && k <= 19 ? -4.0 : k >= 22 ? 4.0 : 0.0; };
    for (int k = 0; k < 25; ++k) {
        CAPTURE(k);
        CHECK(h.rows[k][0] == expectedForce(k));
    }
    // impulse: +4 N for 0.4 s, −4 N for 0.4 s, +4 N from 1.1 s, on 2 kg
    CHECK(h.rows[10][1] == doctest::Approx(0.8).epsilon(1e-10));
    CHECK(h.rows[20][1] == doctest::Approx(0.0).scale(1e-10));
    CHECK(h.rows[24][1] == doctest::Approx(0.2).epsilon(1e-10));
}

TEST_CASE("JETLOGIC: minimum on-time stretches a short command to whole periods") {
    // A 0.02 s PULSE of 1 at t = 0.1 is seen by the sample at 0.1 only. MINON 0.12 with
    // PERIOD 0.05 holds the jet for ceil(0.12/0.05) = 3 periods: 4 N for 0.15 s on 2 kg,
    // 0.3 m/s; without MINON it fires one period: 0.1 m/s.
    auto finalSpeed = [](const std::string& minon) {
        const History h = run(loadOk(slider(1, 2.0, 0) + "ACTUATOR,1,JET,1,1\n+,1,0,0,1.0,4.0\nJETLOGIC,1,0.5,,"
                                     + minon + ",0.05\nFUNC,1,PULSE,0.1,0.02,1.0\nCONNECT,F1,A1\n"
                                     "INTEG,RK8PD,,1e-12,1e-14\nTIME,0,0.5,0.05\nOUTPUT,A1,H1.U1\n"));
        REQUIRE(h.complete);
        std::vector<double> on;
        for (const std::vector<double>& r : h.rows) on.push_back(r[0]);
        return std::pair(on, h.rows.back()[1]);
    };
    const auto [held, u1] = finalSpeed("0.12");
    CHECK(held == std::vector<double>{0, 0, 4, 4, 4, 0, 0, 0, 0, 0, 0});
    CHECK(u1 == doctest::Approx(0.3).epsilon(1e-10));
    const auto [once, u0] = finalSpeed("");
    CHECK(once == std::vector<double>{0, 0, 4, 0, 0, 0, 0, 0, 0, 0, 0});
    CHECK(u0 == doctest::Approx(0.1).epsilon(1e-10));
}

TEST_CASE("linear model: SLAG is a state S<id>.L; noise, quantization and jet logic are ignored") {
    // Slider of mass 2 pushed by JET 1 (GAIN 1.5, on/off logic ignored: B = 1.5/2);
    // POT 1 with noise and quantization (ignored: C = 1 on H1.Q1); POT 2 through a lag
    // τ = 0.25 with GAIN 3: ẋ = (q − x)/τ, S2 = 3 x.
    const Loaded l = loadOk(slider(1, 2.0, 0) +
                            "SENSOR,1,POT,1,1\nSENSOR,2,POT,1,1\n+,,,,3.0\n"
                            "SNOISE,1,0.5,3,0.01\nSQUANT,1,0.3\nSLAG,2,0.25\n"
                            "ACTUATOR,1,JET,1,1\n+,1,0,0,1.5,10.0\nJETLOGIC,1,0.5,0.1,0.02,0.01\n"
                            "TIME,0,1,0.1\nLINEAR,0\n");
    const LinearModel lm = linearizeAt0(l);
    REQUIRE(lm.stateNames == std::vector<std::string>{"H1.Q1", "H1.U1", "S2.L"});
    const int q = indexOf(lm.stateNames, "H1.Q1"), u = indexOf(lm.stateNames, "H1.U1"), x = indexOf(lm.stateNames, "S2.L");
    CHECK(lm.A(q, u) == doctest::Approx(1));
    CHECK(lm.A(x, q) == doctest::Approx(4).epsilon(1e-8));
    CHECK(lm.A(x, x) == doctest::Approx(-4).epsilon(1e-8));
    CHECK(lm.B(u, 0) == doctest::Approx(0.75).epsilon(1e-8));
    CHECK(lm.C(0, q) == doctest::Approx(1).epsilon(1e-8));
    CHECK(lm.C(1, x) == doctest::Approx(3).epsilon(1e-8));
    CHECK(std::abs(lm.C(1, q)) < 1e-9);
    CHECK(lm.D.cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("realism: the hand-written deck with every extension card validates and runs") {
    std::ifstream in("tests/decks/good/realism.dat");
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const Loaded l = loadOk(text);
    CHECK(controllerErrors(l).empty());
    const History h = run(l);
    REQUIRE(h.complete);
    // S1 (SETTLED lag, noise 1e-3, quantized to 1e-3) starts at the spring's 0.2
    CHECK(h.rows.front()[0] == doctest::Approx(0.2).epsilon(0.02));
    // the jets are on/off: every applied A1 is 0 or ±3
    for (const std::vector<double>& r : h.rows) CHECK((r[3] == 0 || std::abs(r[3]) == 3.0));
}
