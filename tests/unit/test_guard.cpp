// The outermost frame of the programs (util/guard.hpp): nothing thrown ends a
// program with abort() (exit 134); out of memory is status 1, anything else 70.
#include <doctest/doctest.h>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <vector>
#include "util/guard.hpp"

namespace {
struct CaptureStderr {
    std::ostringstream text;
    std::streambuf* old = std::cerr.rdbuf(text.rdbuf());
    ~CaptureStderr() { std::cerr.rdbuf(old); }
};
}  // namespace

TEST_CASE("guardedMain: the body's status passes through") {
    CHECK(tt::guardedMain("prog", [] { return 0; }) == 0);
    CHECK(tt::guardedMain("prog", [] { return 2; }) == 2);
}

TEST_CASE("guardedMain: out of memory is a failure of the run with a message") {
    CaptureStderr err;
    // a real allocation failure, not a hand-thrown one: more elements than a vector can hold
    const int status = tt::guardedMain("prog", [] {
        std::vector<double> v;
        v.reserve(v.max_size() / 2);
        return 0;
    });
    CHECK(status == 1);
    CHECK(err.text.str().find("prog: error: out of memory") != std::string::npos);
}

TEST_CASE("guardedMain: any other exception is an internal error, status 70, with its text") {
    CaptureStderr err;
    CHECK(tt::guardedMain("prog", []() -> int { throw std::out_of_range("vector::_M_range_check"); }) == 70);
    CHECK(err.text.str().find("prog: internal error: vector::_M_range_check") != std::string::npos);
    CHECK(err.text.str().find("please report it") != std::string::npos);
    CHECK(tt::guardedMain("prog", []() -> int { throw 42; }) == 70);
}
