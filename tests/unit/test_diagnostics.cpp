#include <doctest/doctest.h>
#include <sstream>
#include "util/diagnostics.hpp"

using namespace tt;

TEST_CASE("diagnostics format as file:line:column: error: message") {
    Diagnostics d;
    d.error({"a.dat", 3, 21}, "BODY 3 field MASS: expected a real, got \"1.2.3\"");
    REQUIRE(d.all().size() == 1);
    CHECK(d.all()[0].format() == "a.dat:3:21: error: BODY 3 field MASS: expected a real, got \"1.2.3\"");
}

TEST_CASE("diagnostics keep 50 errors and count the rest") {
    Diagnostics d;
    for (int i = 0; i < 60; ++i) d.error({"x", i + 1, 1}, "e");
    CHECK(d.errorCount() == 60);
    CHECK(d.all().size() == 50);
    std::ostringstream os;
    d.print(os);
    CHECK(os.str().find("10 more errors not shown") != std::string::npos);
}

TEST_CASE("did you mean: the nearest known name within a typo's distance") {
    const std::vector<std::string> cards{"BODY", "HINGE", "HSPRING", "OUTPUT", "TIME", "TF", "SS"};
    CHECK(nearestName("BODDY", cards) == "BODY");        // one insertion
    CHECK(nearestName("hinge", cards).empty());          // the same name is not a typo of itself
    CHECK(nearestName("HINEG", cards) == "HINGE");       // two neighbours swapped: one edit
    CHECK(nearestName("OUTPT", cards) == "OUTPUT");
    CHECK(nearestName("TIMX", cards) == "TIME");         // up to 4 characters: one edit
    CHECK(nearestName("TIXX", cards).empty());           // two edits in a short name: no guess
    CHECK(nearestName("GRAVITY", cards).empty());        // nothing near
    CHECK(didYouMean("HSPRNG", cards) == "; did you mean \"HSPRING\"?");
    CHECK(didYouMean("XYZZY", cards).empty());
}
