// Linearization against closed forms and against the nonlinear simulation.
#include <algorithm>
#include <filesystem>
#include <cmath>
#include <complex>
#include <sstream>
#include <fmt/format.h>
#include "fixture.hpp"
#include "lin/linearize.hpp"

using namespace tt;
using namespace tt::test;

namespace {

LinearModel linearizeDeck(const std::string& deck) {
    const Loaded L = loadOk(deck);
    LinearModel lm;
    bool done = false;
    StateHook hook;
    hook.at = L.spec.linear ? L.spec.linear->tlin : 0.0;
    hook.call = [&](Plant& p, double t, const std::vector<double>& y) {
        lm = linearize(p, t, y);
        done = true;
    };
    const History h = simulate(L.spec, L.model, {}, hook);
    REQUIRE(done);
    INFO(lm.failure);
    REQUIRE(lm.failure.empty());
    return lm;
}

std::vector<std::complex<double>> eigenvalues(const Eigen::MatrixXd& A) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(A);
    std::vector<std::complex<double>> v;
    for (int i = 0; i < A.rows(); ++i) v.push_back(es.eigenvalues()(i));
    std::sort(v.begin(), v.end(), [](auto a, auto b) { return a.imag() < b.imag(); });
    return v;
}

std::vector<double> positiveFrequencies(const Eigen::MatrixXd& A) {
    std::vector<double> w;
    for (std::complex<double> l : eigenvalues(A))
        if (l.imag() > 1e-9) w.push_back(l.imag());
    std::sort(w.begin(), w.end());
    return w;
}

}  // namespace

TEST_CASE("linearized damped pendulum: A is [[0,1],[-g/l,-c/(m l^2)]] and B, C, D as derived") {
    // θ'' = −(g/l) sinθ − c θ'/(m l²) + τ/(m l²); sensors POT (θ) and TACH (θ').
    const double m = 2.0, l = 1.5, g = 9.81, c = 0.3;
    const LinearModel lm = linearizeDeck(fmt::format(
        "BODY,1,RIGID,{},0,{},0\n+,0,0,0\nHINGE,1,0,0\nHROT,1,0,0,1\nHSPRING,1,1,0,{}\nGRAVITY,0,-9.81,0\n"
        "SENSOR,1,POT,1,1\nSENSOR,2,TACH,1,1\nACTUATOR,1,TMOTOR,1,1\nCONNECT,S1,A1,0\nTIME,0,1,0.1\nLINEAR,0\n",
        m, -l, c));
    REQUIRE(lm.A.rows() == 2);
    CHECK(lm.A(0, 0) == doctest::Approx(0).scale(1));
    CHECK(lm.A(0, 1) == doctest::Approx(1));
    CHECK(lm.A(1, 0) == doctest::Approx(-g / l).epsilon(1e-8));
    CHECK(lm.A(1, 1) == doctest::Approx(-c / (m * l * l)).epsilon(1e-8));
    CHECK(lm.B(1, 0) == doctest::Approx(1 / (m * l * l)).epsilon(1e-8));
    CHECK(lm.C(0, 0) == doctest::Approx(1));
    CHECK(lm.C(1, 1) == doctest::Approx(1));
    CHECK(lm.D.cwiseAbs().maxCoeff() < 1e-9);
    CHECK(lm.Bp(0, 0) == doctest::Approx(-g / l).epsilon(1e-8));   // paper Bp = ∂f_x/∂z_p
    CHECK(lm.truncationError < 1e-6);
    CHECK(lm.stateNames == std::vector<std::string>{"H1.Q1", "H1.U1"});
}

TEST_CASE("double pendulum small-oscillation frequencies: ω² = (g/l)(2 ∓ √2)") {
    // Equal point masses and lengths (e.g. Goldstein §6.4 / Marion & Thornton §12):
    // normal-mode frequencies ω² = (g/l)(2 ∓ √2).
    const double l = 0.8, g = 9.81;
    const LinearModel lm = linearizeDeck(fmt::format(
        "BODY,1,RIGID,1.0,0,{},0\n+,0,0,0\nBODY,2,RIGID,1.0,0,{},0\n+,0,0,0\nNODE,1,1,0,{},0\n"
        "HINGE,1,0,0\nHROT,1,0,0,1\nHINGE,2,1,1\nHROT,2,0,0,1\nGRAVITY,0,-9.81,0\nTIME,0,1,0.1\nLINEAR,0\n",
        -l, -l, -l));
    const std::vector<double> w = positiveFrequencies(lm.A);
    REQUIRE(w.size() == 2);
    CHECK(w[0] == doctest::Approx(std::sqrt(g / l * (2 - std::sqrt(2.0)))).epsilon(1e-7));
    CHECK(w[1] == doctest::Approx(std::sqrt(g / l * (2 + std::sqrt(2.0)))).epsilon(1e-7));
}

TEST_CASE("sleeping top: stable and unstable spin from the linearized SPHERE hinge") {
    // Goldstein §5.7 (sleeping top): small tilts obey ω = [I3ω3 ± √(I3²ω3² − 4 I1 m g l)]/(2 I1)
    // with I1 about the fixed point; stable iff I3²ω3² > 4 I1 m g l, else growth rate
    // √(4 I1 m g l − I3²ω3²)/(2 I1).
    const double m = 2.0, l = 0.3, g = 9.81, I1cm = 0.02, I3 = 0.03, I1 = I1cm + m * l * l;
    for (double w3 : {150.0, 20.0}) {
        CAPTURE(w3);
        const LinearModel lm = linearizeDeck(fmt::format(
            "BODY,1,RIGID,{},0,0,{}\n+,{},{},{}\nHINGE,1,0,0,SPHERE\nHINIT,1,3,,{}\nGRAVITY,0,0,-9.81\n"
            "TIME,0,1,0.1\nLINEAR,0\n",
            m, l, I1cm, I1cm, I3, w3));
        REQUIRE(lm.stateNames.size() == 6);
        CHECK(lm.stateNames[0] == "H1.Q1");
        const double disc = I3 * I3 * w3 * w3 - 4 * I1 * m * g * l;
        std::vector<std::complex<double>> ev = eigenvalues(lm.A);
        if (disc > 0) {
            // body-frame angles see the tilt frequencies shifted by the spin: compare
            // |λ| differences — the inertial frequencies ω± relate by ω_b = ω3 − ω±.
            const double wp = (I3 * w3 + std::sqrt(disc)) / (2 * I1), wm = (I3 * w3 - std::sqrt(disc)) / (2 * I1);
            double maxRe = 0;
            std::vector<double> freqs;
            for (auto x : ev) {
                maxRe = std::max(maxRe, std::abs(x.real()));
                if (x.imag() > 1e-6) freqs.push_back(x.imag());
            }
            std::sort(freqs.begin(), freqs.end());
            CHECK(maxRe < 1e-5);
            REQUIRE(freqs.size() >= 2);
            // in b_k axes (spinning at ω3) the tilt modes appear at |ω3 − ω±|
            std::vector<double> expect{std::abs(w3 - wp), std::abs(w3 - wm)};
            std::sort(expect.begin(), expect.end());
            CHECK(freqs[freqs.size() - 2] == doctest::Approx(expect[0]).epsilon(1e-5));
            CHECK(freqs.back() == doctest::Approx(expect[1]).epsilon(1e-5));
        } else {
            double maxRe = 0;
            for (auto x : ev) maxRe = std::max(maxRe, x.real());
            CHECK(maxRe == doctest::Approx(std::sqrt(-disc) / (2 * I1)).epsilon(1e-5));
        }
    }
}

TEST_CASE("closed-loop linear model of a PD loop has the closed-loop poles") {
    // CLOSED: J θ'' = −kp θ − kd θ' + d: A = [[0,1],[−kp/J,−kd/J]], B = [0; 1/J].
    const double J = 2.0, kp = 8.0, kd = 2.0;
    const LinearModel lm = linearizeDeck(
        "BODY,1,RIGID,1.0,0,0,0\n+,1.5,1.5,2.0\nHINGE,1,0,0\nHROT,1,0,0,1\n"
        "SENSOR,1,POT,1,1\nSENSOR,2,TACH,1,1\nACTUATOR,1,TMOTOR,1,1\n"
        "CONNECT,S1,A1,-8.0\nCONNECT,S2,A1,-2.0\nTIME,0,1,0.1\nLINEAR,0,,CLOSED\n");
    CHECK(lm.A(1, 0) == doctest::Approx(-kp / J).epsilon(1e-8));
    CHECK(lm.A(1, 1) == doctest::Approx(-kd / J).epsilon(1e-8));
    CHECK(lm.B(1, 0) == doctest::Approx(1 / J).epsilon(1e-8));
}

TEST_CASE("HYDR lag, IGYRO integral and controller states are states of the linear model") {
    // HYDR τ ẋ = g·cmd − x: A(x,x) = −1/τ, B(x,cmd) = g/τ. IGYRO: ẋ = ω·axis.
    const LinearModel lm = linearizeDeck(
        "BODY,1,RIGID,2.0,0.5,0,0\n+,0.1,0.2,0.2\nNODE,1,1,0.5,0,0\nNODE,0,1,0.5,0.5,0\nHINGE,1,0,0\nHROT,1,0,0,1\n"
        "ACTUATOR,1,HYDR,1,1,0,1\n+,,,,3.0,,0.25\nSENSOR,1,IGYRO,1,1\n+,0,0,1\nSENSOR,2,POT,1,1\n"
        "TF,5,0,1\n+,1.0,1.0,2.0\nCONNECT,S2,C5\nCONNECT,C5,A1\nTIME,0,1,0.1\nLINEAR,0,,CLOSED\n");
    const std::vector<std::string> names{"H1.Q1", "H1.U1", "A1.X", "S1.X", "C5.X1"};
    REQUIRE(lm.stateNames == names);
    CHECK(lm.A(2, 2) == doctest::Approx(-4.0).epsilon(1e-8));
    CHECK(lm.B(2, 0) == doctest::Approx(3.0 / 0.25).epsilon(1e-8));
    CHECK(lm.A(3, 1) == doctest::Approx(1.0).epsilon(1e-8));
    CHECK(lm.A(4, 4) == doctest::Approx(-2.0).epsilon(1e-8));   // 1/(s+2) in controllable form
}

TEST_CASE("linearized frequency agrees with a small free oscillation of the nonlinear model") {
    // Branched rigid tree with springs: the slowest mode's period from the linear
    // model vs the period of the nonlinear response started along that mode.
    const std::string base =
        "BODY,1,RIGID,3.0,0,-0.5,0\n+,0.2,0.1,0.2\nNODE,1,1,0,-1.0,0\nHINGE,1,0,0\nHROT,1,0,0,1\nHSPRING,1,1,20.0\n"
        "BODY,2,RIGID,1.0,0,-0.4,0\n+,0.05,0.02,0.05\nHINGE,2,1,1\nHROT,2,0,0,1\nHSPRING,2,1,5.0\n"
        "GRAVITY,0,-9.81,0\n";
    const LinearModel lm = linearizeDeck(base + "TIME,0,1,0.1\nLINEAR,0\n");
    Eigen::EigenSolver<Eigen::MatrixXd> es(lm.A);
    int slow = -1;
    for (int i = 0; i < 4; ++i)
        if (es.eigenvalues()(i).imag() > 0 && (slow < 0 || es.eigenvalues()(i).imag() < es.eigenvalues()(slow).imag()))
            slow = i;
    REQUIRE(slow >= 0);
    const double w = es.eigenvalues()(slow).imag();
    // mode shape (coordinates) of the slow mode, real part, scaled to 1e-4 rad
    Eigen::VectorXcd v = es.eigenvectors().col(slow);
    v /= v(0);
    const double q1 = 1e-4, q2 = 1e-4 * v(1).real();
    const History h = run(loadOk(base + fmt::format("HINIT,1,1,{:.17g}\nHINIT,2,1,{:.17g}\nTIME,0,12,0.002\n"
                                                    "OUTPUT,H1.Q1,H1.U1\n", q1, q2)));
    const std::vector<double> t = downCrossings(h, series(h, "H1.U1"));
    REQUIRE(t.size() >= 2);
    CHECK((t.back() - t.front()) / (t.size() - 1) == doctest::Approx(2 * M_PI / w).epsilon(1e-4));
}

TEST_CASE("the .m script defines A, B, C, D and the name cell arrays, and reads back") {
    const LinearModel lm = linearizeDeck(
        "BODY,1,RIGID,1.0,0,-1.0,0\n+,0,0,0\nHINGE,1,0,0\nHROT,1,0,0,1\nGRAVITY,0,-9.81,0\n"
        "SENSOR,1,POT,1,1\nACTUATOR,1,TMOTOR,1,1\nCONNECT,S1,A1,0\nTIME,0,1,0.1\nLINEAR,0\n");
    const std::string m = mText(lm, "t");
    CHECK(m.find("A = [0.0 1.0;\n     ") != std::string::npos);
    CHECK(m.find("StateName = {'H1.Q1'; 'H1.U1'};") != std::string::npos);
    CHECK(m.find("InputName = {'A1'};") != std::string::npos);
    CHECK(m.find("OutputName = {'S1'};") != std::string::npos);
    // read A back: the second row is −g/l and 0
    const size_t p = m.find(";\n     ");
    double a21 = 0, a22 = 1;
    REQUIRE(std::sscanf(m.c_str() + p + 7, "%lf %lf", &a21, &a22) == 2);
    CHECK(a21 == doctest::Approx(-9.81).epsilon(1e-9));
    CHECK(a22 == doctest::Approx(0).scale(1));
}

#include "flex/beam.hpp"
#include "flex/cards.hpp"

namespace {

// Uniform beam along x bending mainly in the x–y plane (out-of-plane, axial and
// torsion made stiff so the lowest modes are in-plane bending).
flex::BeamSpec planarBeam(int elements, int modes) {
    flex::BeamSpec b;
    b.length = 2.0;
    b.EIz = 500.0;
    b.EIy = 5e4;
    b.GJ = 5e4;
    b.EA = 1e8;
    b.massPerLength = 3.0;
    b.rotaryPolar = 1e-4;
    b.rotaryY = 5e-5;
    b.rotaryZ = 5e-5;
    b.elements = elements;
    b.modes = modes;
    return b;
}

std::string beamDeck(int body, int elements, int modes, double& freq1) {
    const flex::BeamModel model = flex::buildBeam(planarBeam(elements, modes));
    freq1 = model.modes.front().freqHz;
    ModelSpec spec;
    flex::addBeamToSpec(model, body, 0.0, true, spec);
    return flex::writeFlexCards(spec);
}

double brentRoot(double (*f)(double, double), double p, double a, double b) {
    double fa = f(a, p);
    for (int i = 0; i < 200; ++i) {
        const double c = 0.5 * (a + b), fc = f(c, p);
        if ((fa < 0) == (fc < 0)) {
            a = c;
            fa = fc;
        } else {
            b = c;
        }
    }
    return 0.5 * (a + b);
}

// Hub–beam frequency equation (derivation in test_flex_dynamics.cpp):
// ρ(βL)³(1 + cos βL cosh βL) + sin βL cosh βL − cos βL sinh βL = 0, ρ = I_h/(mL³).
double hubBeam(double b, double rho) {
    return rho * b * b * b * (1 + std::cos(b) * std::cosh(b)) + std::sin(b) * std::cosh(b) - std::cos(b) * std::sinh(b);
}

}  // namespace

TEST_CASE("linearized cantilever: eigenfrequencies equal the MODE frequencies of its cards") {
    // A FLEX body clamped to the ground (no hinge DOFs): the linear model is
    // M_ηη η'' + K η = 0 with K = ω²μ from the MODE cards, so its frequencies are FREQ.
    double f1 = 0;
    const std::string cards = beamDeck(1, 12, 4, f1);
    const LinearModel lm = linearizeDeck(cards + "HINGE,1,0,0\nTIME,0,0.1,0.01\nLINEAR,0\n");
    const Loaded L = loadOk(cards + "HINGE,1,0,0\nTIME,0,0.1,0.01\n");
    std::vector<double> freqs;
    for (const ModeSpec& m : L.spec.modes) freqs.push_back(m.freq);
    std::sort(freqs.begin(), freqs.end());
    const std::vector<double> w = positiveFrequencies(lm.A);
    REQUIRE(w.size() == freqs.size());
    for (size_t i = 0; i < w.size(); ++i) CHECK(w[i] / (2 * M_PI) == doctest::Approx(freqs[i]).epsilon(1e-7));
}

TEST_CASE("linearized free hub with a cantilever: first frequency from the hub-beam equation") {
    // Hub inertia I_h = ρ m L³ on a free rotation about z, beam clamped to it at its
    // origin. Exact continuum root vs the linear model of a 30-element treeflx beam
    // with 6 modes (lumped-mass discretization and modal truncation: 1% allowed).
    double f1 = 0;
    const std::string cards = beamDeck(2, 30, 6, f1);
    const double mL3 = 3.0 * 8.0, EI = 500.0, m = 3.0, L = 2.0;
    for (double rho : {0.5, 2.0}) {
        CAPTURE(rho);
        const double Ih = rho * mL3;
        const LinearModel lm = linearizeDeck(fmt::format("BODY,1,RIGID,5.0,0,0,0\n+,{},{},{}\n", Ih, Ih, Ih) +
                                             "HINGE,1,0,0\nHROT,1,0,0,1\n" + cards +
                                             "HINGE,2,1,0\nTIME,0,0.1,0.01\nLINEAR,0\n");
        const std::vector<double> w = positiveFrequencies(lm.A);
        REQUIRE(!w.empty());
        const double bl = brentRoot(hubBeam, rho, 1.8751, 3.9266);
        const double exact = bl * bl * std::sqrt(EI / (m * L * L * L * L));
        CHECK(w.front() == doctest::Approx(exact).epsilon(1e-2));
    }
}

TEST_CASE("FREQRESP: the frequency response of the damped pendulum is 1/(m l²) / (s² + c/(m l²) s + g/l)") {
    const double m = 2.0, l = 1.5, g = 9.81, c = 0.3;
    const std::string deck = fmt::format(
        "BODY,1,RIGID,{},0,{},0\n+,0,0,0\nHINGE,1,0,0\nHROT,1,0,0,1\nHSPRING,1,1,0,{}\nGRAVITY,0,-9.81,0\n"
        "SENSOR,1,POT,1,1\nACTUATOR,1,TMOTOR,1,1\nCONNECT,S1,A1,0\nTIME,0,1,0.1\nLINEAR,0\n"
        "FREQRESP,A1,S1,0.01,10.0,7\n",
        m, -l, c);
    const Loaded L = loadOk(deck);
    const LinearModel lm = linearizeDeck(deck);
    const std::vector<FreqResponse> fr = frequencyResponses(L.spec, lm);
    REQUIRE(fr.size() == 1);
    REQUIRE(fr[0].freq.size() == 7);
    CHECK(fr[0].freq.front() == doctest::Approx(0.01));
    CHECK(fr[0].freq.back() == doctest::Approx(10.0));
    const double J = m * l * l;
    for (size_t k = 0; k < fr[0].freq.size(); ++k) {
        const std::complex<double> s(0, 2 * M_PI * fr[0].freq[k]);
        const std::complex<double> G = (1 / J) / (s * s + (c / J) * s + g / l);
        CHECK(std::abs(fr[0].value[k] - G) < 1e-7 * std::abs(G));
    }
    CHECK(linText(lm, "t", fr).find("Frequency response A1 -> S1") != std::string::npos);
}

TEST_CASE("linearized gyrostat: the wheel spin is a state and sets the stability of the spin") {
    // Body A = 4, B = 2, C = 3 spinning at ν about its intermediate axis 3 with a wheel of
    // relative momentum h along 3: ω̈1 = −(k1 k2/(A B)) ω1, k1 = (C − B)ν + h,
    // k2 = (C − A)ν + h (linearized Euler equations with the rotor term; Hughes,
    // Spacecraft Attitude Dynamics, gyrostats; derivation in test_control_more.cpp).
    const double A = 4.0, B = 2.0, C = 3.0, nu = 1.0, Jw = 0.1;
    for (double h : {2.0, 0.5}) {
        CAPTURE(h);
        const LinearModel lm = linearizeDeck(fmt::format(
            "BODY,1,RIGID,50.0,0,0,0\n+,{},{},{}\nHINGE,1,0,0,SPHERE\nHINIT,1,3,,{}\n"
            "ACTUATOR,1,WHEEL,1,0\n+,0,0,1,,,{}\nWINIT,1,{}\nTIME,0,1,0.1\nLINEAR,0\n",
            A, B, C, nu, Jw, h / Jw));
        CHECK(std::find(lm.stateNames.begin(), lm.stateNames.end(), "A1.W") != lm.stateNames.end());
        const double k1 = (C - B) * nu + h, k2 = (C - A) * nu + h, disc = k1 * k2 / (A * B);
        double maxRe = 0, maxIm = 0;
        for (std::complex<double> l : eigenvalues(lm.A)) {
            maxRe = std::max(maxRe, l.real());
            maxIm = std::max(maxIm, l.imag());
        }
        // the attitude angles add the nutation seen in b_k; check the rate dynamics' growth or
        // frequency through the largest real part and the nutation frequency sqrt(k1 k2/(A B))
        if (disc > 0) {
            CHECK(maxRe < 1e-6);
            bool found = false;
            for (std::complex<double> l : eigenvalues(lm.A)) found = found || std::abs(l.imag() - std::sqrt(disc)) < 1e-6;
            CHECK(found);
        } else {
            CHECK(maxRe == doctest::Approx(std::sqrt(-disc)).epsilon(1e-6));
        }
    }
}

TEST_CASE("linearized cantilever with a tip mass: first frequency from the tip-mass equation") {
    // 1 + cos βL cosh βL + (M/mL) βL (cos βL sinh βL − sin βL cosh βL) = 0 (Blevins,
    // Table 8-8); M/mL = 0.5 gives βL = 1.4200. A 30-element treeflx beam, 6 modes.
    flex::BeamSpec b = planarBeam(30, 6);
    b.tipMass = 0.5 * 3.0 * 2.0;
    const flex::BeamModel model = flex::buildBeam(b);
    ModelSpec spec;
    flex::addBeamToSpec(model, 1, 0.0, true, spec);
    const LinearModel lm = linearizeDeck(flex::writeFlexCards(spec) + "HINGE,1,0,0\nTIME,0,0.1,0.01\nLINEAR,0\n");
    auto tipEq = [](double x, double r) {
        return 1 + std::cos(x) * std::cosh(x) + r * x * (std::cos(x) * std::sinh(x) - std::sin(x) * std::cosh(x));
    };
    double lo = 1.0, hi = 1.875;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        if ((tipEq(lo, 0.5) < 0) == (tipEq(mid, 0.5) < 0)) lo = mid;
        else hi = mid;
    }
    CHECK(lo == doctest::Approx(1.4200).epsilon(1e-4));
    const double exact = lo * lo * std::sqrt(500.0 / (3.0 * 16.0));
    CHECK(positiveFrequencies(lm.A).front() == doctest::Approx(exact).epsilon(5e-3));
}

TEST_CASE("a linearization that cannot be computed says why") {
    // The run diverges (negative stiffness) before TLIN: the .lin names the cause.
    const Loaded L = loadOk(
        "BODY,1,RIGID,2.0,0,-1,0\n+,0,0,0\nHINGE,1,0,0\nHROT,1,0,0,1\nHSPRING,1,1,-1e6\nHINIT,1,1,1e-3\n"
        "TIME,0,1,0.01\nLINEAR,0.9\n");
    bool called = false;
    StateHook hook;
    hook.at = 0.9;
    hook.call = [&](Plant&, double, const std::vector<double>&) { called = true; };
    const History h = simulate(L.spec, L.model, {}, hook);
    CHECK_FALSE(h.complete);
    CHECK_FALSE(called);
    CHECK(h.failCause.find("diverged") != std::string::npos);
    LinearModel lm;
    lm.failure = "the simulation stopped before TLIN";
    CHECK(linText(lm, "t").find("LINEARIZATION FAILED: the simulation stopped before TLIN") != std::string::npos);
}

TEST_CASE("CLOSED linearization with a continuous USER block: its state is U<id>.X1") {
    // PID from pd_user.so (u = KP e + KD ė + KI x, ẋ = e; e = POT, ė = TACH) on J θ'' = u:
    // closed-loop A over (θ, θ', x) is [[0,1,0],[KP/J, KD/J, KI/J],[1,0,0]].
    const double J = 2.0, KP = -8.0, KD = -2.0, KI = -0.5;
    const std::string lib = std::filesystem::absolute("data/userctl/pd_user.so").string();
    REQUIRE(std::filesystem::exists(lib));
    const LinearModel lm = linearizeDeck(
        "BODY,1,RIGID,1.0,0,0,0\n+,1.5,1.5,2.0\nHINGE,1,0,0\nHROT,1,0,0,1\n"
        "SENSOR,1,POT,1,1\nSENSOR,2,TACH,1,1\nACTUATOR,1,TMOTOR,1,1\n"
        "USER,1,2,1,1,0,1\nUSERPAR,1,-8.0,-2.0,-0.5\nUSERLIB 1 " + lib + " pd_user\n"
        "CONNECT,S1,U1.1\nCONNECT,S2,U1.2\nCONNECT,U1.1,A1\nTIME,0,1,0.1\nLINEAR,0,,CLOSED\n");
    REQUIRE(lm.stateNames == std::vector<std::string>{"H1.Q1", "H1.U1", "U1.X1"});
    CHECK(lm.A(1, 0) == doctest::Approx(KP / J).epsilon(1e-8));
    CHECK(lm.A(1, 1) == doctest::Approx(KD / J).epsilon(1e-8));
    CHECK(lm.A(1, 2) == doctest::Approx(KI / J).epsilon(1e-8));
    CHECK(lm.A(2, 0) == doctest::Approx(1.0).epsilon(1e-8));
}

TEST_CASE("the .lin eigenvalue table marks rigid-body modes instead of printing a damping ratio of noise") {
    // A free coordinate (a double zero eigenvalue, perturbed to ±1e-10 as the
    // central differences leave it) beside an undamped 1 rad/s oscillator: the
    // damping ratio of +1e-10 would print as -1. Rigid: |λ| <= 1e-4 of the largest.
    LinearModel lm;
    lm.stateNames = {"Q1", "U1", "Q2", "U2"};
    lm.A = Eigen::MatrixXd::Zero(4, 4);
    lm.A(0, 1) = 1;
    lm.A(1, 0) = 1e-20;   // λ = ±1e-10
    lm.A(2, 3) = 1;
    lm.A(3, 2) = -1;      // λ = ±j, 1/2π Hz
    lm.B = Eigen::MatrixXd::Zero(4, 0);
    lm.C = Eigen::MatrixXd::Zero(0, 4);
    lm.D = Eigen::MatrixXd::Zero(0, 0);
    const std::string text = linText(lm, "rigid");
    INFO(text);
    std::istringstream in(text.substr(text.find("Eigenvalues")));
    std::string line, heading;
    std::getline(in, heading);
    CHECK(heading.find("\"rigid\": a rigid-body mode, |lambda| <= 0.0001 x the largest |lambda|") != std::string::npos);
    std::getline(in, line);   // column names
    int rigid = 0, oscillating = 0;
    for (int k = 0; k < 4 && std::getline(in, line); ++k) {
        std::istringstream row(line);
        std::string n, re, im, freq, damping;
        row >> n >> re >> im >> freq >> damping;
        if (damping == "rigid") {
            ++rigid;
            CHECK(freq == "0");
        } else {
            ++oscillating;
            CHECK(std::stod(freq) == doctest::Approx(1 / (2 * M_PI)).epsilon(1e-6));
            CHECK(std::abs(std::stod(damping)) < 1e-12);
        }
    }
    CHECK(rigid == 2);
    CHECK(oscillating == 2);
}

namespace {

// A slider with noise, quantization, lags, ACCEL feedback and on/off jets
// (tests/decks/good/realism.dat in free field): discrete state everywhere.
const char* kRealismDeck =
    "BODY,1,RIGID,2.0,0.0,0.0,0.0\n+,0.1,0.1,0.1\nNODE,1,1,0.0,0.0,0.0\nHINGE,1,0,0\nHTRAN,1,1.0,0.0,0.0\n"
    "HSPRING,1,1,8.0,0.4\nHINIT,1,1,0.2\nSENSOR,1,POT,1,1\nSENSOR,2,TACH,1,1\nSENSOR,3,ACCEL,1,1\n+,1.0,0.0,0.0\n"
    "SNOISE,1,1.0e-3,42,0.01\nSNOISE,2,5e-4,,0.005\nSQUANT,1,1.0E-3\nSLAG,2,0.02\nSLAG,3,0.01,zero\n"
    "SLAG,1,0.05,settled\nACTUATOR,1,JET,1,1\n+,1.0,0.0,0.0,1.0,3.0\nJETLOGIC,1,0.05,.01,,0.01\n"
    "ACTUATOR,2,JET,1,1\n+,-1.0,0,0,1.0,3.0\nJETLOGIC,2,0.05,0.01,0.03,0.01\nCONNECT,S1,A1,-1.0\n"
    "CONNECT,S2,A1,-0.5\nCONNECT,S3,A2,0.1\nINTEG,RK8PD\nTIME,0.0,1.0,0.01\nOUTPUT,S1,S2,S3,A1,H1.Q1\n"
    "LINEAR,0.37,,closed\n";

}  // namespace

TEST_CASE("a linearization, failed or not, leaves the rest of the run bit-identical to a run without one") {
    for (const double delta : {1e-6, 1e308}) {
        CAPTURE(delta);
        Loaded L = loadOk(kRealismDeck);
        REQUIRE(L.spec.linear);
        L.spec.linear->delta = delta;   // 1e308: the perturbed spring force overflows
        StateHook plain;
        plain.at = 0.37;
        plain.call = [](Plant&, double, const std::vector<double>&) {};
        const History without = simulate(L.spec, L.model, {}, plain);
        LinearModel lm;
        StateHook linear = plain;
        linear.call = [&](Plant& p, double t, const std::vector<double>& y) { lm = linearize(p, t, y); };
        const History with = simulate(L.spec, L.model, {}, linear);
        CHECK(lm.failure.empty() == (delta < 1));
        REQUIRE(without.complete);
        REQUIRE(with.complete);
        REQUIRE(with.times == without.times);
        REQUIRE(with.rows.size() == without.rows.size());
        for (size_t k = 0; k < with.rows.size(); ++k) {
            CAPTURE(with.times[k]);
            CHECK(with.rows[k] == without.rows[k]);   // bit for bit
        }
    }
}
