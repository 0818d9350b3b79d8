// Setup core, the later parts of the guided setup: the flexible beam
// (core/beam: questions checked by flex::checkSpec, modes by flex::buildBeam),
// USER controller blocks, the check after each card (Wizard::checkUnit) and
// the treetops runner (core/runner: progress bar parsing, a real run, cancel).
#include <doctest/doctest.h>
#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <thread>
#include <unistd.h>
#include "core/beam.hpp"
#include "core/document.hpp"
#include "core/question.hpp"
#include "core/runner.hpp"
#include "core/wizard.hpp"
#include "setup_fixture.hpp"
#include "model/validate.hpp"

using namespace tt::setup;
namespace fs = std::filesystem;

namespace {

using Script = tt::test::ScriptAsker;

std::string tempDeck(const std::string& name) { return tt::test::scratchDeck("setup_guided", name); }

bool contains(const std::vector<std::string>& v, const std::string& part) {
    for (const std::string& s : v)
        if (s.find(part) != std::string::npos) return true;
    return false;
}

// The treetops next to the unit tests (both are in the build folder).
std::string treetops() {
    std::error_code ec;
    return (fs::read_symlink("/proc/self/exe", ec).parent_path() / "treetops").string();
}

}  // namespace

TEST_CASE("beam: checkSpec's option names become the names of the questions") {
    CHECK(beamMessage("--ei-y: must be positive, got 0") == "EI y: must be positive, got 0");
    CHECK(beamMessage("--mass-per-length: the beam has no mass (give it or a --tip-mass)") ==
          "MASS/LENGTH: the beam has no mass (give it or a TIP MASS)");
    CHECK(beamMessage("--rotary: exceeds (give --rotary-y and --rotary-z too)") ==
          "ROTARY polar: exceeds (give ROTARY y and ROTARY z too)");
    CHECK(beamMessage("") == "");
}

TEST_CASE("beam: each answer is checked by flex::checkSpec with the answers so far") {
    // Not yet asked questions take neutral values: every first answer alone is fine.
    CHECK(tt::flex::checkSpec(beamOf({"2"})) == "");
    CHECK(beamMessage(tt::flex::checkSpec(beamOf({"-1"}))) == "LENGTH: must be positive, got -1");
    // MASS/LENGTH 0 is accepted until TIP MASS says there is no tip mass either.
    CHECK(tt::flex::checkSpec(beamOf({"2", "1e4", "5e3", "1e7", "0"})) == "");
    CHECK(beamMessage(tt::flex::checkSpec(beamOf({"2", "1e4", "5e3", "1e7", "0", "0", "0"}))) ==
          "MASS/LENGTH: the beam has no mass (give it or a TIP MASS)");
    // Rotary inertias must be physical: polar <= y + z.
    std::string rot = beamMessage(tt::flex::checkSpec(beamOf({"2", "1e4", "5e3", "1e7", "1", "2 0 0"})));
    CHECK(rot.rfind("ROTARY polar: ", 0) == 0);
    CHECK(beamSyntax(5, "1") == "expected 0 or three values (polar, y, z)");
    CHECK(beamSyntax(1, "1 2 3") == "expected one value (both planes) or two (EIy EIz), got 3 values");
    CHECK(beamSyntax(10, "fixed") == "expected one of CLAMPED, FREE, PINNED, got \"fixed\"");
    CHECK(beamSyntax(11, "-y") == "");
    // Two EI values: EIy then EIz.
    tt::flex::BeamSpec s = beamOf({"2", "1e4 2e4"});
    CHECK(s.EIy == 1e4);
    CHECK(s.EIz == 2e4);
    double zeta = -1;
    beamOf({"2", "1", "1", "1", "1", "0", "0", "0", "10", "4", "PINNED", "y", "0 1 0", "0.02"}, &zeta);
    CHECK(zeta == 0.02);
}

TEST_CASE("beam: the guided FLEX body writes the modes of a clamped beam (Euler-Bernoulli frequencies)") {
    Document doc(tempDeck("beam.dat"));
    // ID, TYPE FLEX, beam; L 2, EI 1e4, GJ 5e3, EA 1e7, m 1.5; ELEMENTS 0 refused, then 20; 3 modes; defaults; yes;
    // no geometric stiffness.
    Script ui{"", "FLEX", "", "2", "1e4", "5e3", "1e7", "1.5", "", "", "", "0", "20", "3", "", "", "", "", "", "", "", "", ""};
    ui.answers.push_front("1");   // number of bodies
    Wizard(doc, ui).section(Section::Bodies);
    CHECK(ui.answers.empty());
    REQUIRE(ui.errors.size() == 1);
    CHECK(ui.errors[0] == "ELEMENTS: must be 1 to 500, got 0");
    tt::ModelSpec spec = doc.spec();
    REQUIRE(spec.bodies.size() == 1);
    CHECK(spec.bodies[0].type == tt::BodyType::Flex);
    CHECK(spec.nodes.size() == 21);
    REQUIRE(spec.modes.size() == 3);
    // Clamped-free beam: f1 = (1.8751^2 / 2 pi) sqrt(EI / (m L^4)) (Euler-Bernoulli; e.g. Blevins,
    // Formulas for Natural Frequency and Mode Shape, table 8-1); lumped masses, 20 elements: within 1%.
    double f1 = 1.875104 * 1.875104 / (2 * std::numbers::pi) * std::sqrt(1e4 / (1.5 * 16));
    CHECK(spec.modes[0].freq == doctest::Approx(f1).epsilon(0.01));
    // Total mass of the nodes is m L.
    double mass = 0;
    for (const tt::NodeSpec& n : spec.nodes) mass += n.mass;
    CHECK(mass == doctest::Approx(3.0));
    // The frequencies are shown before the question whether to write them.
    CHECK(contains(ui.said, "  mode 1: "));
    CHECK(ui.asked[ui.asked.size() - 2].prompt.find("write the cards of these modes") != std::string::npos);
    CHECK(ui.asked.back().prompt.find("geometric stiffness (GSTIFF cards") != std::string::npos);
    // Comments with the inputs come right before the first NODE card.
    const std::vector<Item>& items = doc.items();
    REQUIRE(items.size() > 3);
    CHECK(items[0].name == "BODY");
    CHECK(items[1].kind == Item::Kind::Comment);
    CHECK(items[1].text.rfind("$ treeset beam: ", 0) == 0);
    // Everything is valid once it has a hinge and a TIME card.
    doc.add(makeCard("HINGE", {"1", "0", "0"}));
    doc.add(makeCard("TIME", {"", "1", "0.1"}));
    CHECK(doc.check().errorCount() == 0);
}

TEST_CASE("beam: no after the frequencies asks again, the answers given as defaults") {
    Document doc(tempDeck("again.dat"));
    Script ui{"1", "", "FLEX", "beam", "2", "1e4", "5e3", "1e7", "1.5", "", "", "", "2", "3", "", "", "", "", "", "", "",
              "no", "", "", "", "", "", "", "", "", "", "2", "", "", "", "", "", "", "", "yes", ""};
    Wizard(doc, ui).section(Section::Bodies);
    CHECK(ui.answers.empty());
    REQUIRE(ui.asked.size() > 23);
    CHECK(ui.asked[22].prompt.rfind("BODY 1 beam LENGTH", 0) == 0);
    CHECK(ui.asked[22].display() == "2");
    CHECK(doc.spec().modes.size() == 2);
}

TEST_CASE("USER block: USER, USERPAR and USERLIB; warnings for a missing library") {
    std::string path = tempDeck("user.dat");
    Document doc(path);
    // 1 block, USER, ID 1, NIN 2, NOUT 1, NSTATE 1, PERIOD, FEEDTHRU 1, 3 parameters, library, symbol.
    Script ui{"1", "user", "", "2", "", "1", "", "1", "3", "8 4 4", "no/such.so", "pd_user"};
    Wizard(doc, ui).section(Section::Controller);
    CHECK(ui.answers.empty());
    CHECK(doc.text() ==
          "USER    1           2           1           1                       1\n"
          "USERPAR 1           8.0         4.0         4.0\n"
          "USERLIB 1 no/such.so pd_user\n");
    CHECK(contains(ui.said, "warning: there is no file "));
    CHECK(ui.asked[2].prompt == "USER ID");
    CHECK(ui.asked.back().display() == "such");   // the default symbol: the library's name
    Context ctx{doc.spec()};
    CHECK(ctx.signals() == std::vector<std::string>{"U1.1"});
    CHECK(ctx.inputs() == std::vector<std::string>{"U1.1", "U1.2"});
}

TEST_CASE("check after each card: problems at the card shown at once, later sections' ones deferred") {
    // tt::validate's messages that the guided setup defers (Wizard::checkUnit's table).
    Document d0(tempDeck("deferred.dat"));
    d0.add(makeCard("BODY", {"1", "RIGID", "1", "", "", "", "1", "1", "1"}));
    d0.add(makeCard("NODE", {"1", "1", "1.0"}));
    d0.add(makeCard("NODE", {"1", "2", "2.0"}));
    d0.add(makeCard("ACTUATOR", {"1", "JET", "1", "1", "", "", "1"}));
    std::vector<std::string> msgs;
    tt::Diagnostics found = d0.checkNow();
    for (const tt::Diagnostic& g : found.all()) msgs.push_back(g.message);
    CHECK(contains(msgs, "has no HINGE card"));
    CHECK(contains(msgs, "no CONNECT feeds"));
    CHECK(contains(msgs, "is not used by any hinge"));

    // The editor's bodies wizard: a body with a broken triangle inequality is reported
    // at once, and so is the missing hinge (no hinges section follows).
    Document doc(tempDeck("check.dat"));
    Script ui{"1", "", "", "1", "", "", "", "1", "1", "3", "", "", ""};
    Wizard w(doc, ui);
    w.section(Section::Bodies);
    CHECK(ui.answers.empty());
    CHECK(contains(ui.problems, "check: error: BODY 1 field IXX: "));
    CHECK(contains(ui.problems, "has no HINGE card"));
    CHECK(doc.cardCount("BODY") == 1);   // the card is kept

    // The full guided setup leaves the missing hinge to the hinges section.
    Document doc2(tempDeck("check2.dat"));
    Script ui2{"", "1", "", "", "1", "", "", "", "1", "1", "3", "", "", ""};
    CHECK_THROWS_AS(Wizard(doc2, ui2).run(), EndOfInput);
    CHECK(contains(ui2.problems, "check: error: BODY 1 field IXX: "));
    CHECK_FALSE(contains(ui2.problems, "has no HINGE card"));

    // A gimbal with nearly parallel axes: the warning comes with the second HROT.
    Document doc3(tempDeck("check3.dat"));
    doc3.add(makeCard("BODY", {"1", "RIGID", "1", "", "", "", "1", "1", "1"}));
    Script ui3{"", "", "", "2", "x", "1 0.01 0", "", "", "", "", "", "", "no"};
    Wizard(doc3, ui3).section(Section::Hinges);
    CHECK(ui3.answers.empty());
    REQUIRE(ui3.problems.size() == 1);
    CHECK(ui3.problems[0].rfind("check: warning: HROT 1 field AX: ", 0) == 0);
}

TEST_CASE("document: the unit follows its cards through inserts and deletes") {
    Document doc(tempDeck("unit.dat"));
    doc.add(makeCard("TIME", {"", "1", "0.1"}));
    doc.beginUnit();
    int b = doc.add(makeCard("BODY", {"1", "RIGID", "1"}));
    CHECK(b == 0);
    CHECK(doc.unit() == std::vector<int>{0});
    doc.insert(0, makeComment("$ c"));
    CHECK(doc.unit() == std::vector<int>{1});
    doc.erase(0);
    CHECK(doc.unit() == std::vector<int>{0});
    doc.erase(0);
    CHECK(doc.unit().empty());
}

TEST_CASE("runner: treetops' progress bar and messages") {
    RunOutput o;
    o.feed("deck.dat:3:1: warning: something\n\r[####");
    CHECK(o.lines == std::vector<std::string>{"deck.dat:3:1: warning: something"});
    CHECK(o.fraction == -1);
    o.feed("                                    ]  10%\r[########                                ]  20%");
    CHECK(o.fraction == doctest::Approx(0.2));
    o.feed("treetops: simulation failed at t = 1: step size underflow\n");
    CHECK(o.lines.back() == "treetops: simulation failed at t = 1: step size underflow");
    // treetops' bar in 0.1 % steps (sim/treetops/main.cpp)
    o.feed("\r[#################                       ]  42.3%");
    CHECK(o.fraction == doctest::Approx(0.423));
    o.feed("\r[##########                              ]  25.x%");   // not a bar: a line
    CHECK(o.fraction == doctest::Approx(0.423));
    o.feed("\n");
    CHECK(o.lines.back() == "[##########                              ]  25.x%");
    o.lines.pop_back();
    o.feed("\r[########################################] 100.0%\ntreetops: wrote a.out");
    o.finish();
    CHECK(o.fraction == 1.0);
    CHECK(o.lines.back() == "treetops: wrote a.out");
    CHECK(o.lines.size() == 3);
}

TEST_CASE("runner: a run of treetops on an unsaved model, and a cancelled one") {
    std::string bin = treetops();
    if (!fs::exists(bin)) {
        MESSAGE("no treetops next to the unit tests: runner test skipped");
        return;
    }
    std::string path = tempDeck("run.dat");
    std::string prefix = path.substr(0, path.size() - 4);
    for (const char* e : {".out", ".csv"}) fs::remove(prefix + e);
    Document doc(path);
    doc.add(makeCard("BODY", {"1", "RIGID", "1", "", "-0.5", "", "0.1", "0.1", "0.01"}));
    doc.add(makeCard("HINGE", {"1", "0", "0"}));
    doc.add(makeCard("HROT", {"1", "0", "0", "1"}));
    doc.add(makeCard("HINIT", {"1", "1", "0.3"}));
    doc.add(makeCard("GRAVITY", {"0", "-9.81", "0"}));
    doc.add(makeCard("TIME", {"", "1", "0.01"}));
    Run run;
    std::string why;
    REQUIRE(run.start(doc, bin, why));
    auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (run.running() && std::chrono::steady_clock::now() < until) {
        run.poll();
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    REQUIRE(run.state() == Run::State::Done);
    CHECK(run.exitCode() == 0);
    CHECK(run.fraction() == 1.0);   // the progress bar was read through the pseudo-terminal
    std::vector<std::string> outputs = run.outputs();
    CHECK(outputs == std::vector<std::string>{prefix + ".out", prefix + ".csv"});
    CHECK(run.report()[0].find("(the model as edited, not saved yet): finished: exit 0") != std::string::npos);
    for (const auto& e : fs::directory_iterator(fs::path(path).parent_path()))
        CHECK(e.path().filename().string().rfind(".treeset-run", 0) != 0);

    // A long run, cancelled: it ends at once, and what it computed is kept,
    // marked incomplete (SIGTERM stops treetops after the current step).
    fs::remove(prefix + ".out");
    fs::remove(prefix + ".csv");
    doc.replace(static_cast<int>(doc.items().size()) - 1, makeCard("TIME", {"", "1e4", "1"}));
    doc.add(makeCard("INTEG", {"RK4", "1e-5"}));
    Run slow;
    REQUIRE(slow.start(doc, bin, why));
    until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (slow.fraction() < 0 && slow.running() && std::chrono::steady_clock::now() < until) {
        slow.poll();
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    CHECK(slow.running());
    slow.cancel();
    until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (slow.running() && std::chrono::steady_clock::now() < until) {
        slow.poll();
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    REQUIRE(slow.state() == Run::State::Done);
    CHECK(slow.cancelled());
    CHECK(slow.outputs() == std::vector<std::string>{prefix + ".out", prefix + ".csv"});
    CHECK(slow.status().rfind("cancelled after ", 0) == 0);
    std::ifstream csv(prefix + ".csv");
    std::string line, last;
    while (std::getline(csv, line)) last = line;
    CHECK(last.rfind("# incomplete: t=", 0) == 0);
    CHECK(last.find(": interrupted by SIGTERM at ") != std::string::npos);
}
