// The reader's protections and size limits (manual/limits.md §8): special
// files, FIFOs, fan-outs of INCLUDEs, long lines, one error per bad line, and
// counts checked before anything is allocated or counted from them. Expected
// messages and positions are written from the limits stated in the manual.
#include <doctest/doctest.h>
#include <sys/stat.h>
#include <chrono>
#include <fmt/format.h>
#include "model/validate.hpp"
#include "test_deck_util.hpp"

using namespace tt;
using namespace tt::testing;

namespace {

std::string firstError(const Parsed& p) {
    std::vector<std::string> e = p.errors();
    return e.empty() ? std::string() : e.front();
}

bool anyErrorContains(const Parsed& p, const std::string& part) {
    for (const std::string& e : p.errors())
        if (e.find(part) != std::string::npos) return true;
    return false;
}

}  // namespace

TEST_CASE("deck limits: INCLUDE of a device or a FIFO is refused without reading it") {
    const std::string why = "not a regular file (a device, FIFO or socket); a deck and its INCLUDEs must be regular files";
    for (const char* dev : {"/dev/zero", "/dev/urandom"}) {
        Parsed p;
        parseInto(p, std::string("INCLUDE ") + dev + "\n" + kTime);
        CHECK(p.hasError(fmt::format("deck.dat:1:9: error: cannot read INCLUDE file \"{}\": {}", dev, why)));
    }
    Parsed p;
    REQUIRE(::mkfifo((p.dir.path() / "pipe").c_str(), 0600) == 0);
    parseInto(p, "INCLUDE pipe\n" + kTime);   // blocked forever before the fix
    CHECK(p.hasError("deck.dat:1:9: error: cannot read INCLUDE file \"pipe\": " + why));
}

TEST_CASE("deck limits: a deck that is a device gives one error and nothing else") {
    Diagnostics d;
    DeckPtr deck = readDeck("/dev/zero", d);
    ModelSpec s = buildSpec(*deck, d);
    validateBuilt(s, d);
    REQUIRE(d.errorCount() == 1);
    CHECK(d.all()[0].message.find("not a regular file") != std::string::npos);
    Diagnostics missing;
    deck = readDeck("/nonexistent/deck.dat", missing);
    s = buildSpec(*deck, missing);
    validateBuilt(s, missing);
    CHECK(missing.errorCount() == 1);   // not also "no body" and "no TIME card"
}

TEST_CASE("deck limits: a fan-out of INCLUDEs without a cycle stops at the included-file limit, quickly") {
    // 16 files, each INCLUDEs the next 4 times: 4^15 reads without the limit
    std::vector<std::pair<std::string, std::string>> files;
    for (int i = 1; i <= 16; ++i) {
        std::string text;
        for (int k = 0; i < 16 && k < 4; ++k) text += fmt::format("INCLUDE f{}.dat\n", i + 1);
        files.push_back({fmt::format("f{}.dat", i), i < 16 ? text : "$ leaf\n"});
    }
    const auto start = std::chrono::steady_clock::now();
    Parsed p;
    parseInto(p, "INCLUDE f1.dat\n" + kTime, files);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    CHECK(seconds < 5);
    CHECK(anyErrorContains(p, fmt::format("error: more than {} INCLUDE files read", kMaxIncludedFiles)));
    CHECK(p.deck->files.size() <= static_cast<size_t>(kMaxIncludedFiles) + 1);
    CHECK(p.diags.errorCount() == 1);   // one error, not one per INCLUDE left
}

TEST_CASE("deck limits: a line longer than the line limit is one error at the first column past it") {
    Parsed p;
    parseInto(p, "GRAVITY," + std::string(5000, ' ') + "0,0,-9.81\n" + kTime);
    CHECK(p.hasError(fmt::format("deck.dat:1:{}: error: line longer than {} characters (the limit of a free-field "
                                 "line): split it with \"+,\" continuation lines", kMaxLineBytes + 1, kMaxLineBytes)));
    CHECK(p.diags.errorCount() == 1);
}

TEST_CASE("deck limits: a line with several TABs gets one error, at the first") {
    Parsed p;
    parseInto(p, "GRAVITY\t0.0\t0.0\t-9.81\n" + kTime);
    CHECK(firstError(p) == "deck.dat:1:8: error: TAB character (the deck takes blanks only)");
    CHECK(p.diags.errorCount() == 1);
}

TEST_CASE("deck limits: block sizes are checked against their limits before counting entries") {
    SUBCASE("SS NX whose square overflows an int") {
        Parsed p;
        parseInto(p, "SS,1,65536,1,1\n" + kTime);
        CHECK(p.hasError("deck.dat:1:6: error: SS 1 field NX: expected a size of at most 1000, got 65536"));
    }
    SUBCASE("SS NX whose square is negative in 32 bits") {
        Parsed p;
        parseInto(p, "SS,1,46341,1,1\n" + kTime);
        CHECK(p.hasError("deck.dat:1:6: error: SS 1 field NX: expected a size of at most 1000, got 46341"));
    }
    SUBCASE("TF NDEN of INT_MAX") {
        Parsed p;
        const auto start = std::chrono::steady_clock::now();
        parseInto(p, "TF,1,0,2147483647\n" + kTime);
        CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < 1);
        CHECK(p.hasError("deck.dat:1:8: error: TF 1 field NDEN: expected a degree of at most 100, got 2147483647"));
    }
    SUBCASE("USER NSTATE") {
        Parsed p;
        parseInto(p, "USER,1,1,1,1001\n" + kTime);
        CHECK(p.hasError("deck.dat:1:12: error: USER 1 field NSTATE: expected a count of at most 1000, got 1001"));
    }
    SUBCASE("at the limits the counts are right") {
        Parsed p;
        parseInto(p, "TF,1,0,100\n" + kTime);
        CHECK(anyErrorContains(p, "expected 102 coefficients (NNUM+1 = 1 numerator, NDEN+1 = 101 denominator)"));
        Parsed q;
        parseInto(q, "SS,1,1000,1000,1000\n" + kTime);
        CHECK(anyErrorContains(q, "expected 4000000 matrix entries (A 1000000, B 1000000, C 1000000, D 1000000)"));
    }
}

namespace {

// The deck `text` after reading, building and validating.
Parsed validated(const std::string& text) {
    Parsed p;
    parseInto(p, text);
    validateBuilt(p.spec, p.diags);
    return p;
}

const std::string kPendulum = "BODY,1,RIGID,1,0,0,-1\n+,0,0,0\nHINGE,1,0,0,GIMBAL\nHROT,1,1,0,0\n";

}  // namespace

TEST_CASE("run limits: what cannot finish is refused at check time, at its field") {
    SUBCASE("a subnormal PRINTDT (its default RK4 step would be 0)") {
        Parsed p = validated(kPendulum + "TIME,0,1,4.9e-324\n");
        CHECK(anyErrorContains(p, "deck.dat:5:10: error: TIME field PRINTDT: print interval 4.94e-324 is below the smallest normal number"));
    }
    SUBCASE("more print rows than the limit") {
        Parsed p = validated(kPendulum + "TIME,0,1e300,1e-300\n");
        CHECK(anyErrorContains(p, "deck.dat:5:14: error: TIME field PRINTDT: print interval 1e-300 is too small to advance the time"));
        Parsed q = validated(kPendulum + "TIME,0,1e6,1e-4\n");   // 1e10 rows
        CHECK(anyErrorContains(q, "deck.dat:5:12: error: TIME field PRINTDT: print interval 0.0001 over TF - T0 = 1e+06 makes 1e+10 intervals, more than the limit of 1e+07"));
    }
    SUBCASE("an RK4 step that does not advance T0 = 1e14") {
        Parsed p = validated(kPendulum + "TIME,1e14,1.0001e14,1e6\nINTEG,RK4,0.001\n");
        CHECK(anyErrorContains(p, "deck.dat:6:11: error: INTEG field STEP: RK4 step 0.001 is too small to advance the time at |t| = 1.0001e+14"));
    }
    SUBCASE("RK4 steps beyond the limit") {
        Parsed p = validated(kPendulum + "TIME,0,1,0.1\nINTEG,RK4,1e-10\n");
        CHECK(anyErrorContains(p, "deck.dat:6:11: error: INTEG field STEP: RK4 step 1e-10 over TF - T0 = 1 makes 1e+10 intervals, more than the limit of 1e+09"));
        Parsed r = validated(kPendulum + "TIME,0,1,0.1\nINTEG,RK4,1e-300\n");
        CHECK(anyErrorContains(r, "deck.dat:6:11: error: INTEG field STEP: RK4 step 1e-300 is too small to advance the time at |t| = 1"));
        Parsed q = validated(kPendulum + "TIME,0,1,0.1\nINTEG,RK4,1e-320\n");
        CHECK(anyErrorContains(q, "deck.dat:6:11: error: INTEG field STEP: RK4 step 1e-320 is below the smallest normal number"));
    }
    SUBCASE("a ZTF period of 1e-15 s") {
        Parsed p = validated(kPendulum + "TIME,0,1,0.1\nZTF,1,0,0,1e-15\n+,1,1\n");
        CHECK(anyErrorContains(p, "deck.dat:6:11: error: ZTF 1 field PERIOD: sample period 1e-15 is too small to advance the time"));
        Parsed q = validated(kPendulum + "TIME,0,100,0.1\nZTF,1,0,0,1e-8\n+,1,1\n");
        CHECK(anyErrorContains(q, "deck.dat:6:11: error: ZTF 1 field PERIOD: sample period 1e-08 over TF - T0 = 100 makes 1e+10 intervals"));
    }
    SUBCASE("an adaptive method's STEP is only a hint: not refused") {
        Parsed p = validated(kPendulum + "TIME,0,1,0.1\nINTEG,RK8PD,1e-300\n");
        CHECK(p.errors().empty());
    }
}
