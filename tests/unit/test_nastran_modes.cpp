// NASTRAN model assembly and modal solution (lib/nastran/assembly): the
// shared pyNastran cantilever against the eigenvalues its f06 prints (typed
// here from beam_modes.f06, page 12), consistent mass (COUPMASS) against the
// closed-form Euler–Bernoulli cantilever (βnL = 1.8751041, 4.6940911,
// 7.8547574, Blevins Table 8-1), and small models solved by hand: massless
// bars with a tip CONM2, a spring-mass of CELAS2/CMASS2, WTMASS, an RBE2
// against the same mass as a CONM2 offset, a free beam's rigid-body modes.
#include <doctest/doctest.h>
#include <cmath>
#include <string>
#include <fmt/format.h>
#include "nastran/assembly.hpp"

using namespace tt::nastran;

namespace {

ModalSolution solve(const std::string& text, int modes = 0, bool keepRigid = false) {
    const Model m = readBulkText(text, "model.bdf");
    return solveModes(m, assemble(m), modes, keepRigid);
}

bool hasEigenvalue(const ModalSolution& s, double lam, double tol) {
    for (double l : s.eigenvalues)
        if (std::abs(l / lam - 1) < tol) return true;
    return false;
}

// A cantilever along x of n elements of length L / n, clamped at GRID 1.
std::string cantilever(int n, double L, const std::string& pbar, const std::string& mat, const std::string& extra) {
    std::string t = "SPC1,1,123456,1\n" + pbar + mat + extra;
    for (int i = 0; i <= n; ++i) t += fmt::format("GRID,{},,{:.12f},0.,0.\n", i + 1, L * i / n);
    for (int i = 1; i <= n; ++i) t += fmt::format("CBAR,{},1,{},{},0.,1.,0.\n", i, i, i + 1);
    return t;
}

}  // namespace

TEST_CASE("nastran modes: the shared cantilever's own modes equal the f06 eigenvalues (lumped mass)") {
    const Model m = readBulk("tests/nastran/beam_modes.dat");
    const Assembled a = assemble(m);
    const ModalSolution s = solveModes(m, a, 0, false);   // EIGRL 1: ND = 10
    const double f06[10] = {8.232777E+06, 8.232777E+06, 2.824056E+08, 2.824056E+08, 4.989076E+08,
                            8.021004E+08, 1.733310E+09, 1.733310E+09, 4.874295E+09, 4.874295E+09};
    REQUIRE(s.eigenvalues.size() == 10);
    for (int i = 0; i < 10; ++i) CHECK_MESSAGE(std::abs(s.eigenvalues[i] / f06[i] - 1) < 1e-3, "mode " << i + 1);
    for (int i = 0; i < 10; ++i) CHECK_MESSAGE(std::abs(s.eigenvalues[i] / f06[i] - 1) < 1e-5, "mode " << i + 1);
    CHECK(s.autospcDofs == 6);   // GRID 12 connects to nothing
    for (int i = 0; i < 10; ++i) {
        CHECK(s.shapes.col(i).dot(a.M * s.shapes.col(i)) == doctest::Approx(1.0).epsilon(1e-12));
        CHECK(s.shapes.col(i).dot(a.K * s.shapes.col(i)) == doctest::Approx(s.eigenvalues[i]).epsilon(1e-9));
    }
    // Total mass: ρ A L + the CONM2 = 7.4851e-4 · π · 10 + 2.59e-3, in each direction.
    const Eigen::VectorXd ux = Eigen::VectorXd::Zero(a.K.rows()).unaryExpr([](double) { return 0.0; });
    Eigen::VectorXd r = ux;
    for (size_t g = 0; g < a.gridIds.size(); ++g) r(6 * g) = 1;
    CHECK(r.dot(a.M * r) == doctest::Approx(7.4851e-4 * M_PI * 10 + 2.59e-3).epsilon(1e-12));
}

TEST_CASE("nastran modes: COUPMASS gives the closed-form cantilever") {
    // L = 2, E = 7e10, ρ = 2700, A = 1e-4, I1 = 1e-9, I2 = 4e-9 (the planes apart), 20 elements.
    const double L = 2, E = 7e10, rho = 2700, A = 1e-4, I1 = 1e-9, I2 = 4e-9;
    const std::string text = cantilever(20, L, "PBAR,1,1,1.-4,1.-9,4.-9,1.-9\n", "MAT1,1,7.e10,,0.33,2700.\n",
                                        "PARAM,COUPMASS,1\n");
    const ModalSolution s = solve(text, 12);
    for (double bl : {1.8751041, 4.6940911, 7.8547574})
        for (double I : {I1, I2}) {
            const double w = bl * bl * std::sqrt(E * I / (rho * A * std::pow(L, 4)));
            CHECK_MESSAGE(hasEigenvalue(s, w * w, 1e-4), "βL " << bl << " I " << I);
        }
}

TEST_CASE("nastran modes: massless bars with a tip CONM2 are condensed, not singular") {
    // Two massless elements, tip mass 3: axial EA/(L m), bending 3EI/(L³ m) (exact for cubic elements).
    const double L = 2, E = 7e10, A = 1e-4, I1 = 1e-9, I2 = 4e-9, m = 3;
    const std::string text = cantilever(2, L, "PBAR,1,1,1.-4,1.-9,4.-9,1.-9\n", "MAT1,1,7.e10,,0.33\n",
                                        "CONM2,100,3,,3.\n");
    const ModalSolution s = solve(text);
    REQUIRE(s.eigenvalues.size() == 3);
    CHECK(s.massless > 0);
    CHECK(hasEigenvalue(s, E * A / (L * m), 1e-9));
    CHECK(hasEigenvalue(s, 3 * E * I1 / (L * L * L * m), 1e-9));
    CHECK(hasEigenvalue(s, 3 * E * I2 / (L * L * L * m), 1e-9));
}

TEST_CASE("nastran modes: a CELAS2/CMASS2 spring-mass, and WTMASS on all mass") {
    const std::string sm = "GRID,1,,0.,0.,0.\nCELAS2,1,8.,1,1\nCMASS2,2,2.,1,1\n";
    const ModalSolution s = solve(sm);
    REQUIRE(s.eigenvalues.size() == 1);
    CHECK(s.eigenvalues[0] == doctest::Approx(4.0).epsilon(1e-12));   // k / m = 8 / 2
    CHECK(s.autospcDofs == 5);
    const ModalSolution w = solve(sm + "PARAM,WTMASS,0.5\n");
    CHECK(w.eigenvalues[0] == doctest::Approx(8.0).epsilon(1e-12));   // k / (0.5 m)
}

TEST_CASE("nastran modes: an RBE2 carries a mass exactly as the same mass offset on a CONM2") {
    const std::string beam = cantilever(4, 2.0, "PBAR,1,1,1.-4,1.-9,4.-9,1.-9\n", "MAT1,1,7.e10,,0.33,2700.\n", "");
    const ModalSolution viaRbe2 = solve(beam + "GRID,50,,2.5,0.3,-0.2\nRBE2,60,5,123456,50\nCONM2,70,50,,0.4,,,,+\n+,1.-3,,2.-3,,,3.-3\n", 8);
    const ModalSolution offset = solve(beam + "CONM2,70,5,,0.4,0.5,0.3,-0.2,+\n+,1.-3,,2.-3,,,3.-3\n", 8);
    REQUIRE(viaRbe2.eigenvalues.size() == 8);
    REQUIRE(offset.eigenvalues.size() == 8);
    for (int i = 0; i < 8; ++i) CHECK(viaRbe2.eigenvalues[i] == doctest::Approx(offset.eigenvalues[i]).epsilon(1e-9));
}

TEST_CASE("nastran modes: a chain of RBE2s in any card order equals one RBE2") {
    const std::string beam = cantilever(4, 2.0, "PBAR,1,1,1.-4,1.-9,4.-9,1.-9\n", "MAT1,1,7.e10,,0.33,2700.\n",
                                        "GRID,50,,2.5,0.3,0.\nGRID,51,,3.,0.,0.2\nCONM2,70,51,,0.4\n");
    const ModalSolution one = solve(beam + "RBE2,60,5,123456,50,51\n", 6);
    // RBE2 61 hangs GRID 51 on GRID 50, which RBE2 62 (a later card) hangs on GRID 5.
    const ModalSolution chain = solve(beam + "RBE2,61,50,123456,51\nRBE2,62,5,123456,50\n", 6);
    REQUIRE(chain.eigenvalues.size() == 6);
    for (int i = 0; i < 6; ++i) CHECK(chain.eigenvalues[i] == doctest::Approx(one.eigenvalues[i]).epsilon(1e-9));
    CHECK_THROWS_AS(solve(beam + "RBE2,61,50,123456,51\nRBE2,62,51,123456,50\n", 6), BulkError);
}

TEST_CASE("nastran modes: a free beam's rigid-body modes, kept with keepRigid, an error without") {
    std::string free = cantilever(4, 2.0, "PBAR,1,1,1.-4,1.-9,4.-9,1.-9\n", "MAT1,1,7.e10,,0.33,2700.\n", "");
    free = free.substr(free.find('\n') + 1);   // no SPC1
    // Consistent mass: six rigid-body modes, all with mass.
    const ModalSolution c = solve(free + "PARAM,COUPMASS,1\n", 8, true);
    CHECK(c.rigidModes == 6);
    for (int i = 0; i < 6; ++i) CHECK(c.eigenvalues[i] == 0.0);
    CHECK(c.eigenvalues[6] > 0);
    // Lumped mass (no rotational inertia on a CBAR): the spin about the bar's axis has no
    // mass and no stiffness, so it is no mode; five rigid-body modes remain.
    const ModalSolution l = solve(free, 8, true);
    CHECK(l.rigidModes == 5);
    CHECK(l.masslessMechanisms == 1);
    CHECK_THROWS_AS(solve(free, 8, false), SolveError);
}
