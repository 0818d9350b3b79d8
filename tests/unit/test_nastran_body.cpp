// A NASTRAN model as FLEX-body node data (lib/nastran/body): the rigid-body
// mass against the grid point weight generator of the shared f06 (its "MO"
// matrix and I(S), typed here from beam_modes.f06 page 8), the NODE masses and
// inertias carrying the FE mass exactly (unit modal mass of every mode through
// the node data), and a consistent-mass model refused for NODE cards.
#include <doctest/doctest.h>
#include <cmath>
#include "flex/beam.hpp"
#include "nastran/body.hpp"

using namespace tt::nastran;

TEST_CASE("nastran body: rigid-body mass equals NASTRAN's grid point weight generator") {
    const Model m = readBulk("tests/nastran/beam_modes.dat");
    const Assembled a = assemble(m);
    const Eigen::Matrix<double, 6, 6> mo = rigidBodyMass(a, m);
    for (int i = 0; i < 3; ++i) CHECK(mo(i, i) == doctest::Approx(2.610514E-02).epsilon(1e-6));
    CHECK(mo(3, 3) == doctest::Approx(3.765757E-03).epsilon(1e-6));
    CHECK(mo(4, 4) == doctest::Approx(1.049347E+00).epsilon(1e-6));
    CHECK(mo(5, 5) == doctest::Approx(1.049347E+00).epsilon(1e-6));
    CHECK(mo(1, 5) == doctest::Approx(1.434757E-01).epsilon(1e-6));
    CHECK(mo(2, 4) == doctest::Approx(-1.434757E-01).epsilon(1e-6));
    CHECK(std::abs(mo(0, 4)) < 1e-15);
    const std::string s = massSummary(a, m);
    CHECK_MESSAGE(s.find("total mass 0.02610514") != std::string::npos, s);
    CHECK_MESSAGE(s.find("centre of mass 5.496071 0 0") != std::string::npos, s);
    CHECK_MESSAGE(s.find("IXX 0.003765757 IYY 0.2607945 IZZ 0.2607945") != std::string::npos, s);
}

TEST_CASE("nastran body: a CBEAM's lumped torsional inertia alone is no rigid node inertia: an error") {
    const Model m = readBulk("tests/nastran/beam_modes.dat");   // element 10 is a CBEAM
    const Assembled a = assemble(m);
    const ModalSolution s = solveModes(m, a, 0, false);
    CHECK_THROWS_WITH_AS(toFlexModel(m, a, s, 1), doctest::Contains("GRID 10"), SolveError);
}

TEST_CASE("nastran body: the node data carries the FE mass (unit modal mass of every mode)") {
    const Model m = readBulk("tests/nastran/cbar_only.dat");
    const Assembled a = assemble(m);
    const ModalSolution s = solveModes(m, a, 0, false);
    CHECK(defaultRootGrid(m) == 1);
    const tt::flex::BeamModel b = toFlexModel(m, a, s, 1);
    REQUIRE(b.modes.size() == 10);
    for (const tt::flex::Mode& mode : b.modes) CHECK(tt::flex::modalMass(b, mode) == doctest::Approx(1.0).epsilon(1e-12));
    double total = 0;
    for (double x : b.mass) total += x;
    CHECK(total == doctest::Approx(7.4851e-4 * M_PI * 10 + 2.59e-3).epsilon(1e-12));
    CHECK(b.position[10].x() == 10.0);   // GRID 11, from the root GRID 1
    // Bending does not see the CBEAM's torsional inertia: the f06's first modes.
    CHECK(b.modes[0].freqHz == doctest::Approx(4.566603E+02).epsilon(1e-6));
    CHECK(b.modes[2].freqHz == doctest::Approx(2.674588E+03).epsilon(1e-6));
}

TEST_CASE("nastran body: consistent mass cannot be carried by NODE cards (yet): an error saying so") {
    const Model m = readBulkText("GRID,1,,0.,0.,0.\nGRID,2,,1.,0.,0.\nSPC1,1,123456,1\nCBAR,1,1,1,2,0.,1.,0.\n"
                                 "PBAR,1,1,1.,1.,1.,1.\nMAT1,1,1.e7,,0.3,1.\nPARAM,COUPMASS,1\n", "c.bdf");
    const Assembled a = assemble(m);
    const ModalSolution s = solveModes(m, a, 0, false);
    CHECK_THROWS_WITH_AS(toFlexModel(m, a, s, 1), doctest::Contains("modal-integral"), SolveError);
}
