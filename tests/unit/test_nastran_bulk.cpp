// NASTRAN bulk-data reader (lib/nastran): number forms and field formats
// against hand-written values (NASTRAN Quick Reference Guide), the shared
// pyNastran cantilever (tests/nastran, values read off its cards by hand),
// coordinate systems, and every malformed model of tests/bad_nastran, whose
// first line says the error expected: "$ expect: LINE:COL: text".
#include <doctest/doctest.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include "nastran/bulk.hpp"

using namespace tt::nastran;

TEST_CASE("nastran numbers: the NASTRAN real forms") {
    CHECK(*parseNastranReal("1.-3") == doctest::Approx(1e-3).epsilon(1e-15));
    CHECK(*parseNastranReal("2.5900-3") == doctest::Approx(2.59e-3).epsilon(1e-15));
    CHECK(*parseNastranReal("1.+7") == 1e7);
    CHECK(*parseNastranReal(".5") == 0.5);
    CHECK(*parseNastranReal("1.D0") == 1.0);
    CHECK(*parseNastranReal("-2.E4") == -2e4);
    CHECK(*parseNastranReal("+3.5E-2") == doctest::Approx(0.035).epsilon(1e-15));
    CHECK(*parseNastranReal("7.4851-4") == doctest::Approx(7.4851e-4).epsilon(1e-15));
    CHECK(*parseNastranReal("0.") == 0.0);
    for (const char* bad : {"1", "", "1.2.3", "E5", "1.-", "ABC", ".", "1.E", "1.5X", "--1.", "1.e+1.5"})
        CHECK_MESSAGE(!parseNastranReal(bad), bad);
    CHECK(*parseNastranInt("12") == 12);
    CHECK(*parseNastranInt("-3") == -3);
    CHECK(!parseNastranInt("1."));
    CHECK(!parseNastranInt("+"));
}

TEST_CASE("nastran shared cantilever: every card read as written") {
    const Model m = readBulk("tests/nastran/beam_modes.dat");   // INCLUDE 'cbar_cbeam.blk' beside it
    CHECK(m.grids.size() == 12);
    CHECK(m.grids.at(11).basic[0] == 10.0);
    CHECK(m.grids.at(12).basic[0] == doctest::Approx(5.49607).epsilon(1e-15));
    CHECK(m.elements.size() == 10);
    CHECK(m.elements.at(1).type == "CBAR");
    CHECK(m.elements.at(10).type == "CBEAM");
    CHECK(m.elements.at(10).pid == 3);
    CHECK(m.elements.at(3).v == std::array<double, 3>{0, 1, 0});
    const Conm2& c = m.conm2.at(21);
    CHECK(c.grid == 11);
    CHECK(c.m == doctest::Approx(2.59e-3).epsilon(1e-15));
    CHECK(c.inertia[0] == doctest::Approx(2.59e-3).epsilon(1e-15));
    CHECK(c.inertia[1] == 0.0);
    CHECK(c.inertia[2] == doctest::Approx(2.59e-3).epsilon(1e-15));
    CHECK(c.inertia[5] == doctest::Approx(2.59e-3).epsilon(1e-15));
    const Material& mat = m.materials.at(2);   // "3.0000+71.1628+7.29000007.4851-4": four packed fields
    CHECK(mat.e == 3e7);
    CHECK(mat.g == doctest::Approx(1.1628e7).epsilon(1e-15));
    CHECK(mat.nu == doctest::Approx(0.29).epsilon(1e-15));
    CHECK(mat.rho == doctest::Approx(7.4851e-4).epsilon(1e-15));
    CHECK(m.properties.at(1).type == "PBARL");
    CHECK(m.properties.at(1).shape == "ROD");
    CHECK(m.properties.at(1).dims == std::vector<double>{1.0});
    CHECK(m.properties.at(3).type == "PBEAML");
    CHECK(m.properties.at(2).a == 1.0);
    REQUIRE(m.spcs.size() == 1);
    CHECK(m.spcs[0].grid == 1);
    CHECK(m.spcs[0].components == "123456");
    CHECK(m.caseSpc == 1);
    CHECK(m.caseMethod == 1);
    CHECK(m.eigen.at(1).nd == 10);
    CHECK(m.autospc());
    CHECK(m.coupmass() == -1);
    CHECK(m.wtmass() == 1.0);
    REQUIRE(m.warnings.size() == 1);   // USET: not used, said so
    CHECK(m.warnings[0].find("cbar_cbeam") == std::string::npos);
    CHECK(m.warnings[0].find("beam_modes.dat:58:1: warning: USET") != std::string::npos);
}

TEST_CASE("nastran formats: small, large, free field and continuations give the same card") {
    const char* forms[] = {
        "GRID           7       0     1.5    -2.0   3.+00\n",
        "GRID*                  7               0             1.5            -2.0\n*                   3.+00\n",
        "GRID,7,0,1.5,-2.,3.\n",
        "GRID*,7,0,1.5,-2.\n*,3.\n",
        "GRID           7       0     1.5    -2.0     3.0                        +G7\n+G7\n",
        "GRID\t7\t0\t1.5\t-2.0\t3.0\n",
        "$ a comment line\ngrid           7       0     1.5    -2.0     3.0 $ trailing comment\n",
    };
    for (const char* text : forms) {
        const Model m = readBulkText(text, "form.bdf");
        REQUIRE_MESSAGE(m.grids.count(7), text);
        const std::array<double, 3> expected{1.5, -2.0, 3.0};
        CHECK_MESSAGE(m.grids.at(7).x == expected, text);
    }
    // Implicit continuation (blank field 1) and free-field continuation of a CONM2.
    const std::string conm2 = "GRID,1,,0.,0.,0.\n";
    for (const std::string c : {"CONM2         21       1       0     2.0\n             1.0     0.0     2.0     0.0     0.0     3.0\n",
                                "CONM2,21,1,0,2.0,,,,+\n+,1.,0.,2.,0.,0.,3.\n",
                                "CONM2,21,1,0,2.0\n,1.,0.,2.,0.,0.,3.\n"}) {
        const Model m = readBulkText(conm2 + c, "conm2.bdf");
        const std::array<double, 6> expected{1, 0, 2, 0, 0, 3};
        CHECK_MESSAGE(m.conm2.at(21).inertia == expected, c);
    }
}

TEST_CASE("nastran sections: executive and case control skipped, ENDDATA ends the bulk data") {
    const Model m = readBulkText("SOL 103\nCEND\nTITLE = X\nMETHOD = 4\nSUBCASE 1\n  SPC = 2\nBEGIN BULK\n"
                                 "GRID,1,,0.,0.,0.\nEIGRL,4,,,6\nSPC1,2,123456,1\nENDDATA\nGARBAGE after the end\n",
                                 "sections.bdf");
    CHECK(m.caseMethod == 4);
    CHECK(m.caseSpc == 2);
    CHECK(m.eigen.at(4).nd == 6);
    CHECK(m.warnings.empty());
}

TEST_CASE("nastran coordinate systems resolve GRIDs to basic") {
    // CORD2R 1: origin (1,2,3), z along basic z, x along basic y (a 90° turn about z).
    // CORD2C 2: at the basic origin; (r = 2, θ = 90°, z = 1) is basic (0, 2, 1).
    // CORD1R 3 from GRIDs 10 (origin), 11 (on z), 12 (in the xz plane): the basic axes moved by (5,0,0).
    const Model m = readBulkText(
        "CORD2R,1,0,1.,2.,3.,1.,2.,4.,+\n+,1.,3.,3.\n"
        "CORD2C,2,0,0.,0.,0.,0.,0.,1.,+\n+,1.,0.,0.\n"
        "GRID,1,1,1.,0.,0.\nGRID,2,2,2.,90.,1.\n"
        "GRID,10,,5.,0.,0.\nGRID,11,,5.,0.,1.\nGRID,12,,6.,0.,0.\nCORD1R,3,10,11,12\nGRID,4,3,1.,2.,3.\n",
        "coords.bdf");
    const auto near = [](const std::array<double, 3>& a, std::array<double, 3> b) {
        return std::abs(a[0] - b[0]) < 1e-12 && std::abs(a[1] - b[1]) < 1e-12 && std::abs(a[2] - b[2]) < 1e-12;
    };
    CHECK(near(m.grids.at(1).basic, {1, 3, 3}));
    CHECK(near(m.grids.at(2).basic, {0, 2, 1}));
    CHECK(near(m.grids.at(4).basic, {6, 2, 3}));
}

TEST_CASE("nastran MAT1: the missing one of E, G, NU by NASTRAN's rule") {
    const Model m = readBulkText("MAT1,1,2.e11,,0.25,7800.\nMAT1,2,2.e11,8.e10\nMAT1,3,,8.e10,0.25\n", "mat.bdf");
    CHECK(m.materials.at(1).g == doctest::Approx(8e10));
    CHECK(m.materials.at(2).nu == doctest::Approx(0.25));
    CHECK(m.materials.at(3).e == doctest::Approx(2e11));
    CHECK(m.materials.at(1).rho == 7800.0);
}

TEST_CASE("nastran bad models: each error at its file:line:col, naming card and field") {
    namespace fs = std::filesystem;
    int n = 0;
    for (const fs::directory_entry& e : fs::directory_iterator("tests/bad_nastran")) {
        if (e.path().extension() != ".bdf") continue;
        ++n;
        std::ifstream in(e.path());
        std::string first;
        std::getline(in, first);
        REQUIRE_MESSAGE(first.rfind("$ expect: ", 0) == 0, e.path().string());
        const std::string expect = first.substr(10);
        const std::string where = expect.substr(0, expect.find(' '));
        const std::string text = expect.substr(expect.find(' ') + 1);
        std::string got;
        try {
            readBulk(e.path().string());
        } catch (const BulkError& err) {
            got = err.what();
        }
        const std::string head = e.path().string() + ":" + where + " error: ";
        CHECK_MESSAGE(got.rfind(head, 0) == 0, e.path().string() << ": got \"" << got << "\"");
        CHECK_MESSAGE(got.find(text) != std::string::npos, e.path().string() << ": got \"" << got << "\"");
    }
    CHECK(n >= 30);
}
