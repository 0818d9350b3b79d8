// Campaign tests (manual/campaigns.md): statistics against closed-form and
// published values, draws as pure functions of (seed, run, name), campaign
// cards, run decks that rewrite only the varied fields.
#include <doctest/doctest.h>
#include <cmath>
#include <map>
#include "campaign/campaign.hpp"
#include "campaign/draws.hpp"
#include "campaign/stats.hpp"
#include "campaign/summary.hpp"
#include "test_deck_util.hpp"

using namespace tt;
using namespace tt::campaign;
using tt::testing::TempDir;
using tt::testing::inDir;
namespace fs = std::filesystem;

namespace {

// P(X >= s) for X ~ Binomial(n, p), summed term by term.
double binomialTail(int s, int n, double p) {
    double sum = 0;
    for (int k = s; k <= n; ++k)
        sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) + k * std::log(p) +
                        (n - k) * std::log1p(-p));
    return sum;
}

const char* kSpring =
    "$ a spring-mass: comments stay\n"
    "BODY    1           RIGID       1.0         0.0         0.0         0.0\n"
    "+       0.0         0.0         0.0\n"
    "HINGE   1           0           0\n"
    "HTRAN   1           1.0         0.0         0.0\n"
    "HSPRING,1,1,100.0\n"
    "HINIT   1           1           1.0\n"
    "TIME    0.0         1.0         0.1\n"
    "OUTPUT  H1.Q1       H1.U1\n";

std::map<std::string, std::vector<std::string>> valuesByName(const Campaign& c, int runs) {
    std::map<std::string, std::vector<std::string>> out;
    for (int r = 0; r < runs; ++r) {
        const std::vector<std::string> v = runValues(c, r);
        for (size_t i = 0; i < c.vars.size(); ++i) out[c.vars[i].name].push_back(v[i]);
    }
    return out;
}

}  // namespace

TEST_CASE("campaign stats: success-run theorem and zero-failure sample sizes") {
    // 0 failures in 22 runs shows P >= 0.9 at 90 % confidence; 21 runs do not
    CHECK(runsNeeded(0.9, 0.9) == 22);
    CHECK(clopperPearsonLower(22, 22, 0.9) >= 0.9);
    CHECK(clopperPearsonLower(21, 21, 0.9) < 0.9);
    // the classic 0.99 reliability at 95 % confidence: 299 runs
    CHECK(runsNeeded(0.99, 0.95) == 299);
    // n of n: the lower bound is (1 - C)^(1/n); 1000 of 1000 at 90 %: 0.9977
    CHECK(clopperPearsonLower(1000, 1000, 0.9) == doctest::Approx(std::pow(0.1, 1e-3)).epsilon(1e-12));
    CHECK(clopperPearsonLower(1000, 1000, 0.9) > 0.997);
    CHECK(clopperPearsonLower(0, 10, 0.9) == 0.0);
}

TEST_CASE("campaign stats: Clopper-Pearson lower bound solves the binomial tail equation") {
    // 9 of 10 at 95 % one-sided: 0.6058 (the lower end of the exact 90 % two-sided interval)
    CHECK(clopperPearsonLower(9, 10, 0.95) == doctest::Approx(0.6058).epsilon(5e-4));
    for (auto [s, n, c] : {std::tuple{9, 10, 0.95}, {95, 100, 0.9}, {990, 1000, 0.99}, {3, 50, 0.8}}) {
        const double p = clopperPearsonLower(s, n, c);
        CHECK(binomialTail(s, n, p) == doctest::Approx(1 - c).epsilon(1e-8));
    }
}

TEST_CASE("campaign stats: percentiles by the type-7 rule, mean and sample sigma") {
    const std::vector<double> v{4, 1, 3, 2};
    CHECK(percentile(v, 50) == doctest::Approx(2.5));
    CHECK(percentile(v, 25) == doctest::Approx(1.75));   // R: quantile(1:4, 0.25)
    CHECK(percentile(v, 100) == 4);
    CHECK(mean(v) == doctest::Approx(2.5));
    CHECK(stddev(v) == doctest::Approx(std::sqrt(5.0 / 3.0)));
}

TEST_CASE("campaign draws: pure functions of seed, run and name") {
    CHECK(uniform01(7, 3, "MASS") == uniform01(7, 3, "MASS"));
    CHECK(uniform01(7, 3, "MASS") != uniform01(7, 3, "IXX"));
    CHECK(uniform01(7, 3, "MASS") != uniform01(7, 4, "MASS"));
    CHECK(uniform01(7, 3, "MASS") != uniform01(8, 3, "MASS"));
    const int n = 20000;
    double su = 0, sz = 0, szz = 0;
    for (int r = 0; r < n; ++r) {
        const double u = uniform01(1, r, "U");
        REQUIRE(u > 0);
        REQUIRE(u < 1);
        su += u;
        const double z = standardNormal(1, r, "Z");
        sz += z;
        szz += z * z;
    }
    // 4-sigma bands of the sample means: sd/sqrt(n)
    CHECK(std::abs(su / n - 0.5) < 4 * std::sqrt(1.0 / 12 / n));
    CHECK(std::abs(sz / n) < 4 / std::sqrt(n));
    CHECK(std::abs(szz / n - 1) < 4 * std::sqrt(2.0 / n));
}

TEST_CASE("campaign draws: truncated normal resamples (no value at the bounds) and keeps its mean") {
    const int n = 20000;
    int atBound = 0;
    double s = 0;
    for (int r = 0; r < n; ++r) {
        const double x = truncatedNormal(5, r, "T", 10.0, 2.0, 9.0, 11.0);
        REQUIRE(x >= 9.0);
        REQUIRE(x <= 11.0);
        atBound += x == 9.0 || x == 11.0;
        s += x;
    }
    CHECK(atBound == 0);
    // symmetric bounds: the mean stays 10; the truncated sd is below 1/sqrt(3) of the width
    CHECK(std::abs(s / n - 10.0) < 4 * (2.0 / std::sqrt(12.0)) / std::sqrt(n));
    CHECK(normalMass(0, 1, -1.959963985, 1.959963985) == doctest::Approx(0.95).epsilon(1e-8));
}

TEST_CASE("campaign draws: discrete weights and the Cholesky factor") {
    CHECK(discreteIndex(0.1, {1, 3}) == 0);
    CHECK(discreteIndex(0.3, {1, 3}) == 1);
    std::vector<double> l;
    REQUIRE(choleskyLower({4, 2, 2, 5}, 2, l));
    CHECK(l[0] == doctest::Approx(2));
    CHECK(l[2] == doctest::Approx(1));
    CHECK(l[3] == doctest::Approx(2));
    CHECK(l[1] == 0);
    CHECK_FALSE(choleskyLower({1, 2, 2, 1}, 2, l));
}

TEST_CASE("campaign: a grid rewrites only the varied fields of an INCLUDEd base deck") {
    TempDir dir;
    dir.write("base.dat", kSpring);
    dir.write("c.dat",
              "INCLUDE base.dat\n"
              "CAMPAIGN\n"
              "VARY    K           HSPRING     1/1         K           LIST        10.0\n"
              "+       20.0        30.0\n"
              "VARY    Q0          HINIT       1/1         Q0          LIN         0.0\n"
              "+       1.0         3\n");
    inDir(dir.path(), [&] {
        Diagnostics diags;
        Campaign c = readCampaign("c.dat", diags);
        REQUIRE_FALSE(diags.hasErrors());
        REQUIRE(c.runCount() == 9);
        CHECK(runValues(c, 0) == std::vector<std::string>{"10.0", "0.0"});
        CHECK(runValues(c, 1) == std::vector<std::string>{"10.0", "0.5"});   // the last variable varies fastest
        CHECK(runValues(c, 5) == std::vector<std::string>{"20.0", "1.0"});
        const std::string deck = runDeckText(c, runValues(c, 5));
        CHECK(deck.find("$ a spring-mass: comments stay\n") != std::string::npos);
        CHECK(deck.find("HSPRING,1,1,20.0\n") != std::string::npos);                      // free field stays free
        CHECK(deck.find("HINIT   1           1           1.0\n") != std::string::npos);   // fixed columns
        CHECK(deck.find("BODY    1           RIGID       1.0         0.0         0.0         0.0\n") != std::string::npos);
        CHECK(deck.find("CAMPAIGN") == std::string::npos);
        CHECK(deck.find("VARY") == std::string::npos);
        REQUIRE(generate(c, "out", diags));
        CHECK(dir.read("out/runs/00005/deck.dat") == deck);
        CHECK(dir.read("out/manifest.csv").rfind("RUN,K,Q0,DECK_HASH\n0,10.0,0.0," + hashText(runDeckText(c, runValues(c, 0))) + "\n", 0) == 0);
        // generating again keeps the results of unchanged decks; a smaller campaign drops the extra runs
        dir.write("out/runs/00005/out/status.txt", "ok\n");
        REQUIRE(generate(c, "out", diags));
        CHECK(dir.read("out/runs/00005/out/status.txt") == "ok\n");
        dir.write("small.dat", "INCLUDE base.dat\nCAMPAIGN\nVARY    K           HSPRING     1/1         K           LIST        10.0\n");
        Campaign small = readCampaign("small.dat", diags);
        REQUIRE(generate(small, "out", diags));
        CHECK(fs::exists("out/runs/00000/deck.dat"));
        CHECK_FALSE(fs::exists("out/runs/00001"));
        CHECK_FALSE(fs::exists("out/runs/00005"));
    });
}

TEST_CASE("campaign: one more variable leaves the other variables' draws unchanged") {
    TempDir dir;
    dir.write("base.dat", kSpring);
    const std::string two =
        "INCLUDE base.dat\n"
        "CAMPAIGN 99          200\n"
        "VARY    M           BODY        1           MASS        NORMAL      1.0\n"
        "+       0.1\n"
        "VARY    K           HSPRING     1/1         K           UNIFORM     50.0\n"
        "+       150.0\n";
    dir.write("two.dat", two);
    dir.write("three.dat", two +
        "VARY    Q0          HINIT       1/1         Q0          TNORMAL     1.0\n"
        "+       0.2         0.8         1.2\n");
    inDir(dir.path(), [&] {
        Diagnostics diags;
        Campaign a = readCampaign("two.dat", diags), b = readCampaign("three.dat", diags);
        REQUIRE_FALSE(diags.hasErrors());
        auto va = valuesByName(a, 200), vb = valuesByName(b, 200);
        CHECK(va["M"] == vb["M"]);
        CHECK(va["K"] == vb["K"]);
        CHECK(vb["Q0"].size() == 200);
    });
}

TEST_CASE("campaign: correlated normals have the stated correlation") {
    TempDir dir;
    dir.write("base.dat", kSpring);
    dir.write("c.dat",
              "INCLUDE base.dat\n"
              "CAMPAIGN 3           4000\n"
              "VARY    M           BODY        1           MASS        NORMAL      1.0\n"
              "+       0.1\n"
              "VARY    K           HSPRING     1/1         K           NORMAL      100.0\n"
              "+       10.0\n"
              "CORREL  M           K           0.8\n");
    inDir(dir.path(), [&] {
        Diagnostics diags;
        Campaign c = readCampaign("c.dat", diags);
        REQUIRE_FALSE(diags.hasErrors());
        const int n = c.runCount();
        double sm = 0, sk = 0, smm = 0, skk = 0, smk = 0;
        for (int r = 0; r < n; ++r) {
            const std::vector<std::string> v = runValues(c, r);
            const double m = std::stod(v[0]), k = std::stod(v[1]);
            sm += m; sk += k; smm += m * m; skk += k * k; smk += m * k;
        }
        const double cov = smk / n - sm / n * sk / n;
        const double rho = cov / std::sqrt((smm / n - sm / n * sm / n) * (skk / n - sk / n * sk / n));
        // sd of a sample correlation: (1 - rho^2)/sqrt(n) = 0.0057; 4 of them
        CHECK(rho == doctest::Approx(0.8).epsilon(0.03));
        CHECK(std::sqrt(skk / n - sk / n * sk / n) == doctest::Approx(10.0).epsilon(0.05));
    });
}

TEST_CASE("campaign: bad campaign cards are errors at their field") {
    TempDir dir;
    dir.write("base.dat", kSpring);
    auto firstError = [&](const std::string& cards) {
        dir.write("c.dat", "INCLUDE base.dat\nCAMPAIGN 1           10\n" + cards);
        std::string msg;
        inDir(dir.path(), [&] {
            Diagnostics diags;
            readCampaign("c.dat", diags);
            if (diags.hasErrors()) msg = diags.all().front().format();
        });
        return msg;
    };
    CHECK(firstError("VARY    K           SPRONG      1           K           LIST        1.0\n").rfind("c.dat:3:21: error: VARY field CARD", 0) == 0);
    CHECK(firstError("VARY    K           HSPRING     2/1         K           LIST        1.0\n").rfind("c.dat:3:33: error: VARY K: the deck has no HSPRING card with key \"2/1\"", 0) == 0);
    CHECK(firstError("VARY    K           HSPRING     1/1         KK          LIST        1.0\n").rfind("c.dat:3:45: error: VARY K: HSPRING has no field \"KK\"", 0) == 0);
    CHECK(firstError("VARY    K           HSPRING     1/1         K           NORMAL      1.0\n").rfind("c.dat:3:57: error: VARY K: NORMAL takes MEAN and SIGMA", 0) == 0);
    CHECK(firstError("VARY    K           HSPRING     1/1         K           TNORMAL     0.0\n+       1.0         10.0        11.0\n").find("less than 0.1 %") != std::string::npos);
    CHECK(firstError("VARY    ID          BODY        1           ID          UNIFORM     1.0\n+       2.0\n").find("integer field takes LIST or DISCRETE") != std::string::npos);
    CHECK(firstError("VARY    K           HSPRING     1/1         K           UNIFORM     1.0\n+       2.0\nCORREL  K           K           0.5\n").find("CORREL: \"K\" is not a NORMAL") != std::string::npos);
}

TEST_CASE("campaign summary: metrics of a series and requirements") {
    Series s;
    s.names = {"TIME", "X"};
    s.rows = {{0, 1}, {1, -2}, {2, 5}, {3, 4}};
    const std::vector<double> m = metricsOf(s, 1);
    CHECK(m[kMin] == -2);
    CHECK(m[kTmin] == 1);
    CHECK(m[kMax] == 5);
    CHECK(m[kTmax] == 2);
    CHECK(m[kFinal] == 4);
    Requirement r;
    CHECK(parseRequirement("clear.min>0.1", r) == "");
    CHECK(r.output == "CLEAR");
    CHECK(r.metric == kMin);
    CHECK(r.met(0.2));
    CHECK_FALSE(r.met(0.1));
    CHECK(parseRequirement("H1.Q1.MAX<0.5", r) == "");
    CHECK(r.output == "H1.Q1");
    CHECK_FALSE(r.greater);
    CHECK(parseRequirement("X.MEAN>1", r) != "");
}

TEST_CASE("campaign: a run deck that fails the checks is reported at its path and nothing is written") {
    TempDir dir;
    dir.write("base.dat", kSpring);
    dir.write("c.dat",
              "INCLUDE base.dat\n"
              "CAMPAIGN\n"
              "VARY    M           BODY        1           MASS        LIST        1.0\n"
              "+       -1.0\n");
    inDir(dir.path(), [&] {
        Diagnostics diags;
        Campaign c = readCampaign("c.dat", diags);
        REQUIRE_FALSE(diags.hasErrors());
        CHECK_FALSE(generate(c, "out", diags));
        REQUIRE(diags.hasErrors());
        CHECK(diags.all().front().format().rfind("out/runs/00001/deck.dat:3:33: error: ", 0) == 0);
        bool named = false;
        for (const Diagnostic& d : diags.all()) named = named || d.message.find("run 1 of the campaign (M=-1.0)") != std::string::npos;
        CHECK(named);
        CHECK_FALSE(fs::exists(dir.path() / "out"));
    });
}

TEST_CASE("campaign expressions: precedence, functions and errors") {
    const std::vector<std::string> names{"A", "B", "C.X"};
    const std::vector<double> values{1.5, 2.5, 16.0};
    auto value = [&](const std::string& text) {
        Expr e;
        int column = 0;
        const std::string why = compileExpr(text, names, e, column);
        REQUIRE_MESSAGE(why.empty(), why);
        return evalExpr(e, values);
    };
    CHECK(value("2*(A+B)^2 - SQRT(c.x)/4") == doctest::Approx(2 * 16.0 - 1.0));
    CHECK(value("-2^2") == -4);            // ^ binds tighter than unary minus
    CHECK(value("2^3^2") == 512);          // and to the right
    CHECK(value("A - B - 1") == -2);       // - to the left
    CHECK(value("1.5e1 / 3 * 2") == 10);
    CHECK(value("EXP(LOG(B)) + ABS(-A) + SIN(0) + COS(0)") == doctest::Approx(2.5 + 1.5 + 1));
    auto error = [&](const std::string& text, int& column) {
        Expr e;
        return compileExpr(text, names, e, column);
    };
    int column = -1;
    CHECK(error("A +", column).find("ends too early") != std::string::npos);
    CHECK(error("A + FOO", column).find("\"FOO\" is not a variable declared above") != std::string::npos);
    CHECK(column == 4);
    CHECK(error("(A + B", column).find("')' is missing") != std::string::npos);
    CHECK(error("A B", column).find("unexpected \"B\"") != std::string::npos);
    CHECK(error("SQRT A", column).find("SQRT needs its argument in parentheses") != std::string::npos);
}

TEST_CASE("campaign: a DERIVE card sets a field from the written values above it") {
    TempDir dir;
    dir.write("base.dat", kSpring);
    dir.write("c.dat",
              "INCLUDE base.dat\n"
              "CAMPAIGN 4           30\n"
              "VARY    IXX         BODY        1           IXX         NORMAL      1.0\n"
              "+       0.1\n"
              "VARY    IYY         BODY        1           IYY         UNIFORM     1.0\n"
              "+       2.0\n"
              "$ a thin plate in the x-y plane: IZZ = IXX + IYY\n"
              "DERIVE  IZZ         BODY        1           IZZ         IXX + IYY\n"
              "DERIVE,K,HSPRING,1/1,K,100 * (IZZ - 1) ^ 2\n");
    inDir(dir.path(), [&] {
        Diagnostics diags;
        Campaign c = readCampaign("c.dat", diags);
        REQUIRE_FALSE(diags.hasErrors());
        REQUIRE(c.runCount() == 30);
        for (int r = 0; r < 30; ++r) {
            const std::vector<std::string> v = runValues(c, r);
            const double ixx = std::stod(v[0]), iyy = std::stod(v[1]), izz = std::stod(v[2]), k = std::stod(v[3]);
            CHECK(izz == doctest::Approx(ixx + iyy).epsilon(1e-9));
            CHECK(k == doctest::Approx(100 * (izz - 1) * (izz - 1)).epsilon(1e-9));
            const std::string deck = runDeckText(c, v);
            CHECK(deck.find("DERIVE") == std::string::npos);
            CHECK(deck.find("+       " + v[0]) != std::string::npos);
            CHECK(deck.find("HSPRING,1,1," + v[3] + "\n") != std::string::npos);
        }
        REQUIRE(generate(c, "out", diags));
        CHECK(dir.read("out/manifest.csv").rfind("RUN,IXX,IYY,IZZ,K,DECK_HASH\n", 0) == 0);
    });
    dir.write("bad.dat", "INCLUDE base.dat\nCAMPAIGN\nVARY    M           BODY        1           MASS        LIST        1.0\n"
                         "DERIVE  K           HSPRING     1/1         K           M*KK\n");
    inDir(dir.path(), [&] {
        Diagnostics diags;
        readCampaign("bad.dat", diags);
        REQUIRE(diags.hasErrors());
        CHECK(diags.all().front().format().rfind("bad.dat:4:57: error: DERIVE K: in \"M*KK\" at character 3: \"KK\" is not a variable declared above", 0) == 0);
    });
}

TEST_CASE("campaign: ROWS tables give whole rows, each run one row drawn for all its variables") {
    TempDir dir;
    dir.write("base.dat", kSpring);
    dir.write("tables/massprops.csv", "# measured sets\nMASS,IXX,IYY\n1.0,10.0,20.0\n2.0,11.0,21.0\n3.0,12.0,22.0\n");
    dir.write("c.dat",
              "INCLUDE base.dat\n"
              "CAMPAIGN 8           100\n"
              "ROWS,MP,tables/massprops.csv\n"
              "VARY    IYY         BODY        1           IYY         ROWS        MP\n"
              "VARY    MASS        BODY        1           MASS        ROWS        MP\n"
              "VARY    K           HSPRING     1/1         K           UNIFORM     1.0\n"
              "+       2.0\n");
    inDir(dir.path(), [&] {
        Diagnostics diags;
        Campaign c = readCampaign("c.dat", diags);
        REQUIRE_FALSE(diags.hasErrors());
        std::map<std::string, int> seen;
        for (int r = 0; r < 100; ++r) {
            const std::vector<std::string> v = runValues(c, r);
            ++seen[v[1] + "/" + v[0]];
        }
        // only the table's (MASS, IYY) pairs, and every one of them
        CHECK(seen.size() == 3);
        CHECK(seen.count("1.0/20.0") == 1);
        CHECK(seen.count("2.0/21.0") == 1);
        CHECK(seen.count("3.0/22.0") == 1);
    });
    auto firstError = [&](const std::string& table, const std::string& vary) {
        dir.write("t.csv", table);
        dir.write("bad.dat", "INCLUDE base.dat\nCAMPAIGN 1           5\nROWS,MP,t.csv\n" + vary);
        std::string msg;
        inDir(dir.path(), [&] {
            Diagnostics diags;
            readCampaign("bad.dat", diags);
            if (diags.hasErrors()) msg = diags.all().front().format();
        });
        return msg;
    };
    const std::string vary = "VARY    IXX         BODY        1           IXX         ROWS        MP\n";
    CHECK(firstError("IXX\n1.0\nx\n", vary).rfind("t.csv:3:1: error: ROWS MP: \"x\" is not a number", 0) == 0);
    CHECK(firstError("IXX,IYY\n1.0\n", vary).rfind("t.csv:2:1: error: ROWS MP: 1 values on this line, the header names 2", 0) == 0);
    CHECK(firstError("IYY\n1.0\n", vary).find("the ROWS table MP has no column headed IXX") != std::string::npos);
    CHECK(firstError("IXX\n1.0\n", "VARY    IXX         BODY        1           IXX         ROWS        NO\n").find("ROWS needs the name of a ROWS table above") != std::string::npos);
}

TEST_CASE("campaign: a run deck's USERLIB path is made absolute (the run deck lives elsewhere)") {
    TempDir dir;
    dir.write("base/deck.dat", std::string(kSpring) + "USERLIB 1 lib/ctl.so ctl\n");
    dir.write("c.dat", "INCLUDE base/deck.dat\nCAMPAIGN\nVARY    K           HSPRING     1/1         K           LIST        1.0\n");
    inDir(dir.path(), [&] {
        Diagnostics diags;
        Campaign c = readCampaign("c.dat", diags);
        REQUIRE_FALSE(diags.hasErrors());
        const std::string deck = runDeckText(c, runValues(c, 0));
        CHECK(deck.find("USERLIB 1 " + (fs::current_path() / "base/lib/ctl.so").string() + " ctl\n") != std::string::npos);
    });
}
