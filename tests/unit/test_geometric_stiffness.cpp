// Geometric (motion-induced) stiffness of flexible bodies (GSTIFF, GEOMSTIF):
// rotating-cantilever frequencies against the published tables, spin-up against
// an independent Rayleigh–Ritz solution of the rotating-beam equation, energy
// and momentum balances, and node loads from child bodies.
#include <algorithm>
#include <cmath>
#include <complex>
#include <fmt/format.h>
#include "fixture.hpp"
#include "flex/beam.hpp"
#include "flex/cards.hpp"
#include "flex/geometric.hpp"
#include "lin/linearize.hpp"

using namespace tt;
using namespace tt::test;

namespace {

// ---------------------------------------------------------------- reference

// Rotating uniform cantilever, hub radius r, spin Ω about an axis normal to the
// beam; small bending v(x, t) in the rotating frame (Kane, Ryan & Banerjee 1987,
// linearized; Hodges & Rutkowski 1981):
//   m v̈ + EI v'''' − (N v')' − s m Ω² v = −s m Ω̇ (r + x),  N = m Ω² ∫ₓᴸ (r + ξ) dξ,
// s = 0 flapwise (out of the plane of rotation), 1 chordwise (in the plane).
// Rayleigh–Ritz with v = Σ a_k (x/L)^(k+1), k = 1…n: exact polynomial integrals.
struct RitzBeam {
    Eigen::MatrixXd M, Ke, Kg;   // mass, elastic stiffness, geometric stiffness per Ω²
    Eigen::VectorXd f;           // ∫ m (r + x) w_k dx: load per unit Ω̇
    Eigen::VectorXd tip;         // w_k(L)
};

RitzBeam ritzBeam(double L, double EI, double m, double r, int n = 7) {
    RitzBeam b;
    b.M.resize(n, n);
    b.Ke.resize(n, n);
    b.Kg.resize(n, n);
    b.f.resize(n);
    b.tip = Eigen::VectorXd::Ones(n);
    const double rho = r / L;
    for (int i = 0; i < n; ++i) {
        const double p = i + 2;
        b.f(i) = m * L * L * (rho / (p + 1) + 1 / (p + 2));
        for (int j = 0; j < n; ++j) {
            const double q = j + 2, e = p + q - 2;
            b.M(i, j) = m * L / (p + q + 1);
            b.Ke(i, j) = EI / (L * L * L) * p * (p - 1) * q * (q - 1) / (p + q - 3);
            b.Kg(i, j) = m * L * p * q * (rho * (1 / (e + 1) - 1 / (e + 2)) + 0.5 * (1 / (e + 1) - 1 / (e + 3)));
        }
    }
    return b;
}

// Nondimensional frequencies λ = ω √(mL⁴/EI) at T = Ω √(mL⁴/EI) (L = EI = m = 1).
std::vector<double> ritzFrequencies(double T, bool chordwise) {
    const RitzBeam b = ritzBeam(1, 1, 1, 0);
    Eigen::MatrixXd K = b.Ke + T * T * b.Kg;
    if (chordwise) K -= T * T * b.M;
    Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, b.M);
    std::vector<double> w;
    for (int i = 0; i < es.eigenvalues().size(); ++i) w.push_back(std::sqrt(std::max(0.0, es.eigenvalues()(i))));
    return w;
}

// Published: uniform cantilever, zero hub radius, flapwise λ1…λ3 (Wright, Smith,
// Thresher & Wang, J. Appl. Mech. 49 (1982) 197–202; the same values in
// Hodges & Rutkowski, AIAA J. 19 (1981) and J. R. Banerjee, JSV 233 (2000) Table 1).
struct Published {
    double T, l1, l2, l3;
};
constexpr Published kFlapwise[] = {
    {0, 3.5160, 22.0345, 61.6972},  {1, 3.6816, 22.1810, 61.8418},  {2, 4.1373, 22.6149, 62.2732},
    {3, 4.7973, 23.3203, 62.9850},  {4, 5.5850, 24.2733, 63.9668},  {5, 6.4495, 25.4461, 65.2050},
    {6, 7.3604, 26.8091, 66.6840},  {7, 8.2996, 28.3341, 68.3860},  {8, 9.2568, 29.9954, 70.2930},
    {9, 10.2257, 31.7705, 72.3867}, {10, 11.2023, 33.6404, 74.6493}, {11, 12.1843, 35.5890, 77.0595},
    {12, 13.1702, 37.6031, 79.6139},
};

// ---------------------------------------------------------------- models

// A uniform beam along x on a hub at the origin spinning about z: bending out of
// the plane of rotation (z, EIy) or in it (y, EIz) is the soft plane, the other
// plane, torsion and stretching are stiff so the lowest modes are all soft-plane.
flex::BeamSpec rotorBeam(bool chordwise, double L, double EI, double m, int elements, int modes) {
    flex::BeamSpec b;
    b.length = L;
    b.EIy = chordwise ? 1e4 * EI : EI;
    b.EIz = chordwise ? EI : 1e4 * EI;
    b.GJ = 1e4 * EI;
    b.EA = 1e6 * EI / (L * L);
    b.massPerLength = m;
    b.elements = elements;
    b.modes = modes;
    return b;
}

std::string beamCards(const flex::BeamSpec& spec, int body, bool geometric, std::vector<int> loadNodes = {}) {
    const flex::BeamModel model = flex::buildBeam(spec);
    ModelSpec s;
    flex::addBeamToSpec(model, body, 0.0, true, s);
    if (geometric) flex::addGeometricStiffnessToSpec(flex::beamGeometricStiffness(model, loadNodes), body, s);
    return flex::writeFlexCards(s);
}

// Hub (body 1) turning about z at the rate of FUNC 1, beam body 2 welded to it.
std::string rotorDeck(const std::string& beam, const std::string& func, const std::string& extra) {
    return "BODY,1,RIGID,1,0,0,0\n+,1,1,1\nHINGE,1,0,0\nHROT,1,0,0,1\nHPRESC,1,1,RATE,1\n" + func + "\n" + beam +
           "HINGE,2,1,0\n" + extra;
}

LinearModel linearizeDeck(const std::string& deck) {
    const Loaded L = loadOk(deck);
    LinearModel lm;
    StateHook hook;
    hook.at = L.spec.linear ? L.spec.linear->tlin : 0.0;
    hook.call = [&](Plant& p, double t, const std::vector<double>& y) { lm = linearize(p, t, y); };
    simulate(L.spec, L.model, {}, hook);
    INFO(lm.failure);
    REQUIRE(lm.failure.empty());
    return lm;
}

// Imaginary parts > 0 of the eigenvalues, ascending; `unstable` gets the largest real part.
std::vector<double> frequencies(const Eigen::MatrixXd& A, double* unstable = nullptr) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(A);
    std::vector<double> w;
    double re = -1e300;
    for (int i = 0; i < A.rows(); ++i) {
        const std::complex<double> l = es.eigenvalues()(i);
        re = std::max(re, l.real());
        if (l.imag() > 1e-9) w.push_back(l.imag());
    }
    std::sort(w.begin(), w.end());
    if (unstable) *unstable = re;
    return w;
}

std::vector<double> rotorFrequencies(bool chordwise, double T, bool geometric, double* unstable = nullptr) {
    const std::string beam = beamCards(rotorBeam(chordwise, 1, 1, 1, 30, 4), 2, true);
    const std::string deck = rotorDeck(beam, fmt::format("FUNC,1,CONST,{}", T),
                                       std::string(geometric ? "" : "GEOMSTIF,2,OFF\n") + "TIME,0,0.1,0.01\nLINEAR,0\n");
    return frequencies(linearizeDeck(deck).A, unstable);
}

}  // namespace

TEST_CASE("rotating-beam reference: Rayleigh-Ritz reproduces the published flapwise table") {
    // Checks the independent reference (and the table as transcribed) before either is used.
    for (const Published& p : kFlapwise) {
        const std::vector<double> w = ritzFrequencies(p.T, false);
        INFO("T = " << p.T);
        CHECK(w[0] == doctest::Approx(p.l1).epsilon(2e-5));
        CHECK(w[1] == doctest::Approx(p.l2).epsilon(2e-4));
        CHECK(w[2] == doctest::Approx(p.l3).epsilon(2e-3));
    }
}

TEST_CASE("spinning cantilever, flapwise: frequencies follow the published Southwell stiffening") {
    for (const Published& p : kFlapwise) {
        if (p.T != 0 && p.T != 1 && p.T != 3 && p.T != 5 && p.T != 8 && p.T != 12) continue;
        const std::vector<double> w = rotorFrequencies(false, p.T, true);
        INFO("T = " << p.T);
        REQUIRE(w.size() >= 3);
        CHECK(w[0] == doctest::Approx(p.l1).epsilon(3e-3));
        CHECK(w[1] == doctest::Approx(p.l2).epsilon(5e-3));
        CHECK(w[2] == doctest::Approx(p.l3).epsilon(1e-2));
    }
    // Conventional model: the spin leaves the flapwise frequencies where they were.
    const std::vector<double> w = rotorFrequencies(false, 8, false);
    CHECK(w[0] == doctest::Approx(3.5160).epsilon(3e-3));
}

TEST_CASE("spinning cantilever, chordwise: λ² = λ_flap² − T² with geometric stiffness, unstable past λ1 without") {
    // In the plane of rotation the centrifugal force on the deflection softens by
    // m Ω² v: λ_chord² = λ_flap² − T² for the uniform beam with zero hub radius.
    for (const Published& p : kFlapwise) {
        if (p.T != 2 && p.T != 4 && p.T != 6 && p.T != 10) continue;
        const std::vector<double> w = rotorFrequencies(true, p.T, true);
        const std::vector<double> ref = ritzFrequencies(p.T, true);
        INFO("T = " << p.T);
        CHECK(w[0] == doctest::Approx(std::sqrt(p.l1 * p.l1 - p.T * p.T)).epsilon(5e-3));
        CHECK(w[0] == doctest::Approx(ref[0]).epsilon(5e-3));
        CHECK(w[1] == doctest::Approx(std::sqrt(p.l2 * p.l2 - p.T * p.T)).epsilon(5e-3));
    }
    double growth = 0;
    rotorFrequencies(true, 4, false, &growth);   // conventional: λ² = 3.516² − 16 < 0
    CHECK(growth == doctest::Approx(std::sqrt(16 - 3.5160 * 3.5160)).epsilon(5e-3));
    rotorFrequencies(true, 4, true, &growth);
    CHECK(growth < 1e-6);
}

namespace {

// KRB-style spin-up: Ω(t) = Ωs (s − sin 2πs / 2π), s = t/Ts, then Ωs (FUNC CYCLOID).
struct SpinUp {
    double L = 10, EI = 1.4e4, m = 1.2;   // Kane, Ryan & Banerjee (1987) beam: ω1 = 3.80 rad/s
    double Ts = 30, Ws = 6, tf = 40;      // spun up to 1.6 ω1
    double omega(double t) const {
        if (t >= Ts) return Ws;
        const double s = t / Ts;
        return Ws * (s - std::sin(2 * M_PI * s) / (2 * M_PI));
    }
    double omegaDot(double t) const { return t >= Ts ? 0.0 : Ws / Ts * (1 - std::cos(2 * M_PI * t / Ts)); }
};

// Tip deflection v(L, t) of the linear rotating-beam equation (chordwise), RK4.
std::vector<double> ritzSpinUp(const SpinUp& c, const std::vector<double>& times) {
    const RitzBeam b = ritzBeam(c.L, c.EI, c.m, 0);
    const int n = static_cast<int>(b.M.rows());
    const Eigen::LLT<Eigen::MatrixXd> Mf(b.M);
    auto rate = [&](double t, const Eigen::VectorXd& y) {
        const double w = c.omega(t);
        const Eigen::MatrixXd K = b.Ke + w * w * (b.Kg - b.M);
        Eigen::VectorXd d(2 * n);
        d.head(n) = y.tail(n);
        d.tail(n) = Mf.solve(-K * y.head(n) - c.omegaDot(t) * b.f);
        return d;
    };
    Eigen::VectorXd y = Eigen::VectorXd::Zero(2 * n);
    std::vector<double> tip;
    const double h = 1e-3;
    double t = 0;
    for (double target : times) {
        while (t < target - 1e-12) {
            const double s = std::min(h, target - t);
            const Eigen::VectorXd k1 = rate(t, y), k2 = rate(t + s / 2, y + s / 2 * k1),
                                  k3 = rate(t + s / 2, y + s / 2 * k2), k4 = rate(t + s, y + s * k3);
            y += s / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
            t += s;
        }
        tip.push_back(b.tip.dot(y.head(n)));
    }
    return tip;
}

std::string spinUpDeck(const SpinUp& c, bool geometric, double printDt) {
    const int ne = 20;
    const std::string beam = beamCards(rotorBeam(true, c.L, c.EI, c.m, ne, 4), 2, true);
    return rotorDeck(beam, fmt::format("FUNC,1,CYCLOID,0,{},{}", c.Ts, c.Ws),
                     fmt::format("{}SENSOR,1,POS,2,{},2,0\n+,0,1,0\nINTEG,RK8PD,0.01,1e-9,1e-12\nTIME,0,{},{}\n"
                                 "OUTPUT,S1,ENERGY,WORK,H1.F1,H1.U1\n",
                                 geometric ? "" : "GEOMSTIF,2,OFF\n", ne + 1, c.tf, printDt));
}

}  // namespace

TEST_CASE("spin-up past the first bending frequency: bounded with geometric stiffness, unbounded without") {
    const SpinUp c;
    const Loaded stiff = loadOk(spinUpDeck(c, true, 0.01));
    const History h = run(stiff);
    INFO(h.failCause);
    REQUIRE(h.complete);
    const std::vector<double> tip = series(h, "S1");
    double peak = 0;
    for (double v : tip) peak = std::max(peak, std::abs(v));
    CHECK(peak < 0.05 * c.L);
    // Against the independent solution of the linear rotating-beam equation.
    std::vector<double> times;
    std::vector<double> ours;
    for (size_t i = 0; i < h.times.size(); i += 250) {
        times.push_back(h.times[i]);
        ours.push_back(tip[i]);
    }
    const std::vector<double> ref = ritzSpinUp(c, times);
    for (size_t i = 0; i < times.size(); ++i) {
        INFO("t = " << times[i] << " treetops " << ours[i] << " reference " << ref[i]);
        CHECK(std::abs(ours[i] - ref[i]) < 0.02 * peak);
    }
    // Energy: ENERGY − WORK constant (WORK holds the drive and the geometric-stiffness
    // forces), and the drive's work ∫ F u dt alone matches the change of energy.
    const std::vector<double> E = series(h, "ENERGY"), W = series(h, "WORK"), F = series(h, "H1.F1"),
                              U = series(h, "H1.U1");
    double drift = 0, drive = 0;
    for (size_t i = 0; i < E.size(); ++i) drift = std::max(drift, std::abs((E[i] - W[i]) - (E[0] - W[0])));
    for (size_t i = 1; i < E.size(); ++i)
        drive += 0.5 * (F[i] * U[i] + F[i - 1] * U[i - 1]) * (h.times[i] - h.times[i - 1]);
    const double dE = E.back() - E.front();
    CHECK(dE == doctest::Approx(0.5 * (c.m * std::pow(c.L, 3) / 3) * c.Ws * c.Ws).epsilon(0.01));
    CHECK(drift < 1e-6 * dE);
    CHECK(drive == doctest::Approx(dE).epsilon(1e-3));

    // Conventional model: the deflection runs away once Ω passes ω1.
    const Loaded conv = loadOk(spinUpDeck(c, false, 0.1));
    const History hc = run(conv);
    double peakConv = 0;
    for (double v : series(hc, "S1")) peakConv = std::max(peakConv, std::abs(v));
    CHECK((!hc.complete || peakConv > c.L));
}

TEST_CASE("geometric stiffness from a child body at the tip equals that of the same mass lumped in the beam") {
    // (a) beam with a tip mass M on its tip node; (b) the same modes, the tip node
    // lighter by M, and a rigid point mass M welded at the tip (body 3): its pull
    // reaches the beam through the FX matrix of the tip node and the hinge load.
    const double M = 0.7, T = 5;
    flex::BeamSpec spec = rotorBeam(false, 1, 1, 1, 20, 4);
    spec.tipMass = M;
    const flex::BeamModel a = flex::buildBeam(spec);
    flex::BeamModel b = a;
    const int tip = static_cast<int>(b.mass.size()) - 1;
    b.mass[tip] -= M;
    ModelSpec sa, sb;
    flex::addBeamToSpec(a, 2, 0.0, true, sa);
    flex::addGeometricStiffnessToSpec(flex::beamGeometricStiffness(a, {}), 2, sa);
    flex::addBeamToSpec(b, 2, 0.0, true, sb);
    flex::addGeometricStiffnessToSpec(flex::beamGeometricStiffness(b, {b.nodeIds[tip]}), 2, sb);
    // (b)'s modal stiffness stays that of (a): unit modal mass over the whole system.
    for (size_t l = 0; l < a.modes.size(); ++l) {
        MStiffSpec k;
        k.body = 2;
        k.i = k.j = static_cast<int>(l) + 1;
        k.k = std::pow(2 * M_PI * a.modes[l].freqHz, 2);
        sb.mstiff.push_back(k);
    }
    const std::string func = fmt::format("FUNC,1,CONST,{}", T);
    const std::string run = "MINIT,2,1,0.01\nTIME,0,2,0.01\nOUTPUT,E2.1,E2.2\nLINEAR,0\n";
    std::string cardsB = flex::writeFlexCards(sb);
    for (const MStiffSpec& k : sb.mstiff) cardsB += fmt::format("MSTIFF,2,{},{},{}\n", k.i, k.j, k.k);
    const std::string deckA = rotorDeck(flex::writeFlexCards(sa), func, run);
    const std::string deckB = rotorDeck(cardsB, func,
                                        fmt::format("BODY,3,RIGID,{},0,0,0\n+,0,0,0\nHINGE,3,2,{}\n", M, b.nodeIds[tip]) + run);
    const std::vector<double> wa = frequencies(linearizeDeck(deckA).A), wb = frequencies(linearizeDeck(deckB).A);
    REQUIRE(wa.size() == wb.size());
    for (size_t i = 0; i < wa.size(); ++i) CHECK(wb[i] == doctest::Approx(wa[i]).epsilon(1e-7));
    // …and the stiffening is there: without GSTIFF (b) would be at the bare frequency.
    CHECK(wa[0] > 1.2 * 2 * M_PI * a.modes[0].freqHz);
    // The nonlinear runs agree too (the tip load iterates with the accelerations).
    const History ha = tt::test::run(loadOk(deckA)), hb = tt::test::run(loadOk(deckB));
    REQUIRE(ha.complete);
    REQUIRE(hb.complete);
    const std::vector<double> ea = series(ha, "E2.1"), eb = series(hb, "E2.1");
    for (size_t i = 0; i < ea.size(); i += 20) CHECK(eb[i] == doctest::Approx(ea[i]).epsilon(1e-6).scale(0.01));
}

TEST_CASE("free spinning hub with a stiffened beam: angular momentum and ENERGY − WORK are conserved") {
    // The geometric-stiffness forces act on the modes only: they are internal,
    // self-equilibrated loads (like the elastic ones), so H is conserved exactly; their
    // power is booked in WORK. The hub rate is free, so the loads iterate with u̇.
    const std::string beam = beamCards(rotorBeam(true, 1, 1, 1, 12, 3), 2, true, {13});
    const std::string deck = "BODY,1,RIGID,2,0,0,0\n+,0.1,0.1,0.1\nHINGE,1,0,0\nHROT,1,0,0,1\nHINIT,1,1,0,6\n" + beam +
                             "HINGE,2,1,0\nMINIT,2,1,0.05,0.3\nINTEG,RK8PD,0.001,1e-11,1e-13\nTIME,0,5,0.05\n"
                             "OUTPUT,HZ,ENERGY,WORK,H1.U1,E2.1\n";
    const History h = run(loadOk(deck));
    INFO(h.failCause);
    REQUIRE(h.complete);
    const std::vector<double> H = series(h, "HZ"), E = series(h, "ENERGY"), W = series(h, "WORK"),
                              U = series(h, "H1.U1");
    for (size_t i = 0; i < H.size(); ++i) {
        CHECK(H[i] == doctest::Approx(H[0]).epsilon(1e-8));
        CHECK((E[i] - W[i]) == doctest::Approx(E[0] - W[0]).epsilon(1e-8));
    }
    CHECK(maxDeviation(U) > 1e-3);   // the hub rate does exchange momentum with the beam
}
