// The streamed parts of the writers (lib/sim/report): the .csv row and marker
// text, the rows read back from a .csv, and the TIME HISTORIES tables made
// from them, against hand-written text.
#include <doctest/doctest.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <unistd.h>
#include "sim/report.hpp"

using namespace tt;

TEST_CASE("report stream: csv header, rows and the incomplete marker") {
    CHECK(csvHeader({"H1.Q1", "ENERGY"}) == "TIME,H1.Q1,ENERGY\n");
    CHECK(csvRow(0.25, {0.5, -8.5}) == "0.25,0.5,-8.5\n");
    CHECK(csvRow(1, {2}) == "1.0,2.0\n");
    History h;
    CHECK(csvIncomplete(h) == "");
    h.complete = false;
    h.failTime = 1.5;
    h.failCause = "interrupted by SIGTERM at 2026-12-24T03:40:00Z";
    CHECK(csvIncomplete(h) == "# incomplete: t=1.5: interrupted by SIGTERM at 2026-12-24T03:40:00Z\n");
}

TEST_CASE("report stream: rows read back from a .csv give the tables of the in-memory rows") {
    std::string path = (std::filesystem::temp_directory_path() / "tt_stream_XXXXXX").string();
    const int fd = ::mkstemp(path.data());
    REQUIRE(fd >= 0);
    ::close(fd);
    std::ofstream(path) << "TIME,A,B,C,D,E,F\n"
                           "0.0,1.0,2.0,3.0,4.0,5.0,6.0\n"
                           "0.5,-1.5,1e-300,nan,inf,-inf,0.125\n"
                           "# incomplete: t=0.75: stopped\n";
    History h;
    h.names = {"A", "B", "C", "D", "E", "F"};
    h.complete = false;
    h.failTime = 0.75;
    h.failCause = "stopped";
    std::vector<double> times;
    std::vector<std::vector<double>> rows;
    REQUIRE(csvRows(path, 6)([&](double t, const std::vector<double>& r) {
        times.push_back(t);
        rows.push_back(r);
    }));
    REQUIRE(rows.size() == 2);
    CHECK(times == std::vector<double>{0.0, 0.5});
    CHECK(rows[0] == std::vector<double>{1, 2, 3, 4, 5, 6});
    CHECK(rows[1][0] == -1.5);
    CHECK(rows[1][1] == 1e-300);
    CHECK(std::isnan(rows[1][2]));
    CHECK(rows[1][3] == std::numeric_limits<double>::infinity());
    CHECK(rows[1][4] == -std::numeric_limits<double>::infinity());
    CHECK(rows[1][5] == 0.125);
    std::string fromCsv;
    REQUIRE(writeTables(h, csvRows(path, 6), [&](std::string_view s) { fromCsv += s; }));
    // two tables (five columns, then one), each with both rows, then the marker
    const std::string expectSecond = "          TIME             F\n"
                                     "  0.000000e+00  6.000000e+00\n"
                                     "  5.000000e-01  1.250000e-01\n\n";
    CHECK(fromCsv.find("          TIME             A             B             C             D             E\n"
                       "  0.000000e+00  1.000000e+00  2.000000e+00  3.000000e+00  4.000000e+00  5.000000e+00\n"
                       "  5.000000e-01 -1.500000e+00 1.000000e-300           nan           inf          -inf\n\n") !=
          std::string::npos);
    CHECK(fromCsv.find(expectSecond) != std::string::npos);
    const std::string marker = "*** SIMULATION INCOMPLETE: stopped at t = 0.75: stopped\n";
    REQUIRE(fromCsv.size() > marker.size());
    CHECK(fromCsv.substr(fromCsv.size() - marker.size()) == marker);
    std::remove(path.c_str());
}
