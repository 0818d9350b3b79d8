// NASTRAN's own modes from the .f06 (lib/nastran/f06): the shared cantilever's
// eigenvector tables (values typed here from beam_modes.f06) read, matched to
// the bulk data's GRIDs, re-normalized to unit modal mass and checked:
// mass-orthonormal to 1e-6 and Rayleigh quotients equal to the f06
// eigenvalues; a changed eigenvalue or a missing GRID is an error naming the mode.
#include <doctest/doctest.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <unistd.h>
#include "nastran/f06.hpp"

using namespace tt::nastran;

namespace {

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

// A changed copy of the shared f06 in a temporary folder.
std::string changedF06(const std::string& from, const std::string& to) {
    std::string text = slurp("tests/nastran/beam_modes.f06");
    const size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
    const std::string path = (std::filesystem::temp_directory_path() / ("tt_f06_" + std::to_string(getpid()) + ".f06")).string();
    std::ofstream(path) << text;
    return path;
}

std::string errorOf(const Model& m, const Assembled& a, const std::string& f06) {
    try {
        modesFromF06(m, a, readF06(f06), 0, false);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_CASE("nastran f06: the shared cantilever's eigenvectors read, renormalized and checked") {
    const std::vector<F06Mode> f = readF06("tests/nastran/beam_modes.f06");
    REQUIRE(f.size() == 10);
    CHECK(f[0].number == 1);
    CHECK(f[0].eigenvalue == 8.232777E+06);
    CHECK(f[4].eigenvalue == 4.989076E+08);
    CHECK(f[0].grids.size() == 12);
    CHECK(f[0].grids.at(11)[2] == 1.0);              // NORM MAX: T3 of GRID 11
    CHECK(f[0].grids.at(2)[1] == -3.315288E-03);     // T2 of GRID 2
    const Model m = readBulk("tests/nastran/beam_modes.dat");
    const Assembled a = assemble(m);
    const ModalSolution s = modesFromF06(m, a, f, 0, false);
    REQUIRE(s.shapes.cols() == 10);
    const Eigen::MatrixXd g = s.shapes.transpose() * a.M * s.shapes;
    CHECK((g - Eigen::MatrixXd::Identity(10, 10)).cwiseAbs().maxCoeff() < 1e-6);
    for (int i = 0; i < 10; ++i) {
        const double rq = s.shapes.col(i).dot(a.K * s.shapes.col(i));
        CHECK_MESSAGE(std::abs(rq / f[i].eigenvalue - 1) < 1e-5, "mode " << i + 1);
    }
    // --modes 4: the first four.
    CHECK(modesFromF06(m, a, f, 4, false).shapes.cols() == 4);
}

TEST_CASE("nastran f06: a mismatch is an error naming the mode") {
    const Model m = readBulk("tests/nastran/beam_modes.dat");
    const Assembled a = assemble(m);
    // Mode 3's eigenvalue in the table changed by 6 %.
    const std::string wrong = changedF06("        3         3        2.824056E+08", "        3         3        3.000000E+08");
    std::string e = errorOf(m, a, wrong);
    CHECK_MESSAGE(e.find("mode 3: the Rayleigh quotient") != std::string::npos, e);
    std::remove(wrong.c_str());
    // GRID 7 left out of mode 1's vector.
    const std::string missing = changedF06(
        "             7      G      8.029411E-18  -8.161613E-02   4.572993E-01   3.216527E-17  -1.231883E-01  -2.198594E-02\n",
        "");
    e = errorOf(m, a, missing);
    CHECK_MESSAGE(e.find("mode 1: GRID 7 of the bulk data is not in the eigenvector") != std::string::npos, e);
    std::remove(missing.c_str());
}
