// Setup core and the extension cards (manual/deck-reference.md §9): their
// catalogue entries (help lines), the simulation's checks on each answer
// (Document::fieldErrors, Wizard::simCheck), the guided questions of sensor
// and jet extensions and the decks they build (expected decks written by hand
// from the deck reference), the beam's recorded data (beamAnswersOf) and its
// recomputation, the point-load nodes of geometric stiffness, and the check of
// a deck as opened (Session::openCheck).
#include <doctest/doctest.h>
#include <deque>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include "core/beam.hpp"
#include "core/catalogue.hpp"
#include "core/document.hpp"
#include "core/question.hpp"
#include "core/session.hpp"
#include "core/wizard.hpp"
#include "setup_fixture.hpp"
#include "flex/cards.hpp"

using namespace tt::setup;
namespace fs = std::filesystem;

namespace {

using Script = tt::test::ScriptAsker;

std::string tempDeck(const std::string& name) { return tt::test::scratchDeck("setup_ext", name); }

// A body on a hinge with one node, a rate gyro and a 2 N jet: what the
// extension cards refer to.
void plant(Document& doc) {
    doc.add(makeCard("BODY", {"1", "RIGID", "10", "", "", "", "1", "1", "1"}));
    doc.add(makeCard("NODE", {"1", "1", "0", "1", "0"}));
    doc.add(makeCard("HINGE", {"1", "0", "0"}));
    doc.add(makeCard("HROT", {"1", "0", "0", "1"}));
    doc.add(makeCard("SENSOR", {"1", "RGYRO", "1", "1", "", "", "0", "0", "1"}));
    doc.add(makeCard("SENSOR", {"2", "ACCEL", "1", "1", "", "", "1", "0", "0"}));
    doc.add(makeCard("ACTUATOR", {"1", "JET", "1", "1", "", "", "1", "0", "0", "", "2"}));
    doc.add(makeCard("ACTUATOR", {"2", "TMOTOR", "1", "1"}));
    doc.add(makeCard("CONNECT", {"S1", "A1", "100"}));
    doc.add(makeCard("CONNECT", {"S2", "A2", "1"}));
    doc.add(makeCard("TIME", {"", "1", "0.01"}));
}

}  // namespace

TEST_CASE("extension cards: catalogue entries with meaning, unit, default and range") {
    for (const char* name : {"GSTIFF", "GEOMSTIF", "SNOISE", "SQUANT", "SLAG", "JETLOGIC", "FREQRESP"}) {
        const CardInfo* c = cardInfo(name);
        REQUIRE(c);
        CHECK(c->extension);
    }
    CHECK(cardInfo("SNOISE")->section == Section::Sensors);
    CHECK(cardInfo("JETLOGIC")->section == Section::Actuators);
    CHECK(cardInfo("GSTIFF")->section == Section::Nodes);
    // deck reference §9: SIGMA >= 0 in output units, required; SEED default 0; DT > 0 s.
    CHECK(helpLine(*fieldInfo(*cardInfo("SNOISE"), 1)) == "SIGMA: standard deviation of the noise (output unit); required; >= 0.0");
    CHECK(helpLine(*fieldInfo(*cardInfo("SNOISE"), 2)) == "SEED: seed of the noise stream (reproducible); default 0; >= 0.0");
    CHECK(helpLine(*fieldInfo(*cardInfo("SNOISE"), 3)) == "DT: hold interval: a new value every DT (s); required; > 0.0");
    CHECK(helpLine(*fieldInfo(*cardInfo("SLAG"), 2)) ==
          "START: ZERO: the filter starts at 0; SETTLED: at the measurement at T0 (not ACCEL); default ZERO; one of ZERO SETTLED");
    CHECK(helpLine(*fieldInfo(*cardInfo("JETLOGIC"), 4)) == "PERIOD: sample interval of the logic (s); required; > 0.0");
    CHECK(helpLine(*fieldInfo(*cardInfo("GEOMSTIF"), 1)).find("; required; one of ON OFF") != std::string::npos);
    CHECK(fieldInfo(*cardInfo("GSTIFF"), 1)->choices.size() == 18);
    CHECK_FALSE(fieldInfo(*cardInfo("GSTIFF"), 2)->required());   // NODE: blank for inertia loads
    CHECK(fieldInfo(*cardInfo("FREQRESP"), 4)->dflt == std::string("50"));
}

TEST_CASE("extension cards: each answer checked by the simulation's checks on the card") {
    Document doc(tempDeck("sim.dat"));
    plant(doc);
    REQUIRE(doc.check().errorCount() == 0);
    // JETLOGIC on a TMOTOR, HYST above THRESH; SLAG SETTLED on an ACCEL (deck reference §9 errors).
    CHECK(doc.fieldErrors(makeCard("JETLOGIC", {"2", "0.5", "", "", "0.01"}), 0) ==
          std::vector<std::string>{"JETLOGIC 2 field ID: ACTUATOR 2 is TMOTOR, not a JET"});
    CHECK(doc.fieldErrors(makeCard("JETLOGIC", {"1", "0.5", "0.6", "", "0.01"}), 2) ==
          std::vector<std::string>{"JETLOGIC 1 field HYST: expected a hysteresis no larger than THRESH, got 0.6"});
    CHECK(doc.fieldErrors(makeCard("JETLOGIC", {"1", "0.5", "0.4", "", "0.01"}), 2).empty());
    CHECK(doc.fieldErrors(makeCard("SLAG", {"2", "0.01", "SETTLED"}), 2).size() == 1);
    CHECK(doc.fieldErrors(makeCard("SLAG", {"1", "0.01", "SETTLED"}), 2).empty());
    // The errors of other fields are not this field's.
    CHECK(doc.fieldErrors(makeCard("SNOISE", {"1", "-1", "", "0"}), 0).empty());

    // The editor's add: answers refused with those messages, then the card.
    Script ui{"1", "0.5", "0.6", "0.1", "", "0.01"};
    Item j = Wizard(doc, ui).askCard("JETLOGIC");
    CHECK(ui.answers.empty());
    CHECK(ui.errors == std::vector<std::string>{"JETLOGIC 1 field HYST: expected a hysteresis no larger than THRESH, got 0.6"});
    CHECK(j.fields == std::vector<std::string>{"1", "0.5", "0.1", "", "0.01"});
    doc.add(j);
    // A second JETLOGIC for the same jet: its ID is refused (a duplicate).
    Script dup{"1", ""};
    CHECK_THROWS_AS(Wizard(doc, dup).askCard("JETLOGIC"), EndOfInput);
    REQUIRE(dup.errors.size() == 2);
    CHECK(dup.errors[0].rfind("JETLOGIC 1 field ID: duplicate JETLOGIC ID", 0) == 0);
    // Editing it: the old values are the defaults and the card checked in its place.
    int at = 0;
    while (at < static_cast<int>(doc.items().size()) && doc.items()[at].name != "JETLOGIC") ++at;
    REQUIRE(at < static_cast<int>(doc.items().size()));
    Script ed{"", "", "", "0.05", ""};
    Item e = Wizard(doc, ed).askCard("JETLOGIC", &doc.items()[at], at);
    CHECK(ed.errors.empty());
    CHECK(e.fields == std::vector<std::string>{"1", "0.5", "0.1", "0.05", "0.01"});
}

TEST_CASE("guided sensor and jet extensions build the cards of the deck reference") {
    Document doc(tempDeck("guided.dat"));
    doc.add(makeCard("BODY", {"1", "RIGID", "10", "", "", "", "1", "1", "1"}));
    doc.add(makeCard("NODE", {"1", "1", "0", "1", "0"}));
    // One RGYRO at node 1 about z with noise (refused SIGMA -1), no quantization, a settled lag.
    Script ui{"1", "", "RGYRO", "1", "1", "z", "", "", "yes", "yes", "-1", "1e-4", "7", "0.001", "no", "yes", "0.01", "SETTLED"};
    Wizard(doc, ui).section(Section::Sensors);
    CHECK(ui.answers.empty());
    CHECK(ui.errors == std::vector<std::string>{"expected a real >= 0.0, got -1"});
    // One JET with LIMIT 2 and on/off logic; a JET without LIMIT is not asked about it.
    Script ua{"2", "", "JET", "1", "1", "x", "", "2", "yes", "0.5", "0.1", "0.04", "0.01",
              "", "JET", "1", "1", "-x", "", ""};
    Wizard(doc, ua).section(Section::Actuators);
    CHECK(ua.answers.empty());
    CHECK(ua.errors.empty());
    // deck reference §9 (SNOISE ID SIGMA SEED DT, SLAG ID TAU START, JETLOGIC ID THRESH HYST MINON PERIOD)
    CHECK(doc.text() ==
          "BODY    1           RIGID       10.0\n"
          "+       1.0         1.0         1.0\n"
          "NODE    1           1           0.0         1.0         0.0\n"
          "SENSOR  1           RGYRO       1           1\n"
          "+       0.0         0.0         1.0\n"
          "SNOISE  1           0.0001      7           0.001\n"
          "SLAG    1           0.01        SETTLED\n"
          "ACTUATOR1           JET         1           1\n"
          "+       1.0         0.0         0.0                     2.0\n"
          "JETLOGIC1           0.5         0.1         0.04        0.01\n"
          "ACTUATOR2           JET         1           1\n"
          "+       -1.0        0.0         0.0\n");
    bool askedForJet2 = false;
    for (const Question& q : ua.asked) askedForJet2 = askedForJet2 || q.prompt.rfind("ACTUATOR 2: on/off", 0) == 0;
    CHECK_FALSE(askedForJet2);
}

TEST_CASE("beam: the recorded data give the answers back (flex::beamHeader)") {
    tt::flex::BeamSpec s;
    s.length = 2;
    s.EIy = 1e4;
    s.EIz = 4e4;
    s.GJ = 5e3;
    s.EA = 1e7;
    s.massPerLength = 1.5;
    s.rotaryPolar = 0.02;
    s.rotaryY = 0.01;
    s.rotaryZ = 0.01;
    s.elements = 4;
    s.modes = 3;
    s.bc = tt::flex::RootBC::Pinned;
    s.keepRigid = true;
    s.axis = {0, 1, 0};
    s.yref = {0, 0, 1};
    s.origin = {0.5, 0, 0};
    s.firstNode = 21;
    s.tipMass = 0.5;
    s.tipInertia << 1, 0, 0, 0, 2, 0, 0, 0, 3;
    tt::flex::BeamModel model = tt::flex::buildBeam(s);
    std::vector<std::string> lines;
    std::istringstream in(tt::flex::beamHeader(s, model, 3, 0.02));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    lines.push_back("$ treeflx: geometric stiffness (GSTIFF): inertia loads; unit forces at node(s): 23 25");
    std::optional<BeamAnswers> a = beamAnswersOf(lines);
    REQUIRE(a);
    // In the order of beamQuestions(), as one would type them.
    CHECK(a->answers == std::vector<std::string>{"2.0", "10000.0 40000.0", "5000.0", "10000000.0", "1.5", "0.02 0.01 0.01",
                                                 "0.5", "1.0 2.0 3.0 0.0 0.0 0.0", "4", "3", "PINNED", "0.0 1.0 0.0",
                                                 "0.5 0.0 0.0", "0.02", "0.0 0.0 1.0", "yes", "21"});
    CHECK(a->geometric);
    CHECK(a->loadNodes == "23 25");
    double zeta = 0;
    tt::flex::BeamSpec back = beamOf(a->answers, &zeta);
    CHECK(zeta == 0.02);
    CHECK(back.EIz == 4e4);
    CHECK(back.firstNode == 21);
    CHECK(back.keepRigid);
    CHECK(back.yref == Eigen::Vector3d(0, 0, 1));
    CHECK(back.tipInertia == s.tipInertia);
    // An automatic yref is "auto"; a header without its lines is none.
    s.yref = Eigen::Vector3d::Zero();
    lines.clear();
    std::istringstream in2(tt::flex::beamHeader(s, model, 3, 0));
    for (std::string l; std::getline(in2, l);) lines.push_back(l);
    CHECK(beamAnswersOf(lines)->answers[14] == "auto");
    CHECK_FALSE(beamAnswersOf(lines)->geometric);
    lines.erase(lines.begin() + 2);
    CHECK_FALSE(beamAnswersOf(lines));
}

TEST_CASE("beam: point-load nodes of the geometric stiffness") {
    std::string why;
    CHECK(*loadNodesOf("", 1, 5) == std::vector<int>{5});   // the tip
    CHECK(loadNodesOf("none", 1, 5)->empty());
    CHECK(*loadNodesOf("3 5", 1, 5) == std::vector<int>{3, 5});
    CHECK_FALSE(loadNodesOf("6", 1, 5, &why));
    CHECK(why == "node 6 is not a node of the beam (1 to 5)");
    CHECK_FALSE(loadNodesOf("3 3", 1, 5, &why));
    CHECK(why == "node 3 is given twice");
    CHECK_FALSE(loadNodesOf("tip", 1, 5, &why));
}

TEST_CASE("beam: geometric stiffness in the guided beam, then recomputed from the recorded data") {
    Document doc(tempDeck("gbeam.dat"));
    // L 1, EI 1e2, GJ 1e2, EA 1e6, m 1, 2 elements, 1 mode; FIRST NODE 0 refused, then 5; GSTIFF at node 6; OFF.
    Script ui{"1", "", "FLEX", "", "1", "1e2", "1e2", "1e6", "1", "", "", "", "2", "1", "", "", "", "", "", "", "0", "5",
              "", "yes", "9", "6", "OFF"};
    Wizard(doc, ui).section(Section::Bodies);
    CHECK(ui.answers.empty());
    CHECK(ui.errors == std::vector<std::string>{"the first node: must be at least 1 (node 0 is the body origin), got 0",
                                                "node 9 is not a node of the beam (5 to 7)"});
    tt::ModelSpec spec = doc.spec();
    REQUIRE(spec.nodes.size() == 3);
    CHECK(spec.nodes[0].node == 5);
    // One mode: its entries for the 12 inertia loads that load the beam axially, and FX at node 6.
    bool fx6 = false;
    for (const tt::GStiffSpec& g : spec.gstiff) fx6 = fx6 || (g.load == tt::GsLoad::FX && g.node == 6);
    CHECK(fx6);
    REQUIRE(spec.geomstif.size() == 1);
    CHECK_FALSE(spec.geomstif[0].on);
    // The same cards as flex's own for this beam (treeflx --geometric --gstiff-nodes 6).
    tt::flex::BeamSpec b = beamOf({"1", "1e2", "1e2", "1e6", "1", "", "", "", "2", "1", "", "", "", "", "", "", "5"});
    tt::flex::BeamModel m = tt::flex::buildBeam(b);
    tt::ModelSpec ref;
    tt::flex::addGeometricStiffnessToSpec(tt::flex::beamGeometricStiffness(m, {6}), 1, ref);
    REQUIRE(ref.gstiff.size() == spec.gstiff.size());
    for (size_t k = 0; k < ref.gstiff.size(); ++k) CHECK(ref.gstiff[k].value == spec.gstiff[k].value);

    // Recompute: the recorded answers are the defaults; 3 elements, GSTIFF no.
    Wizard w(doc, ui);
    std::optional<BeamAnswers> rec = w.beamOfBody(1);
    REQUIRE(rec);
    CHECK(rec->answers[16] == "5");
    CHECK(rec->loadNodes == "6");
    Script re{"", "", "", "", "", "", "", "", "3", "", "", "", "", "", "", "", "", "", "no"};
    Wizard w2(doc, re);
    REQUIRE(w2.recomputeBeam(1));
    CHECK(re.answers.empty());
    CHECK(re.asked[0].display() == "1.0");
    CHECK(re.asked[16].display() == "5");
    tt::ModelSpec after = doc.spec();
    CHECK(after.nodes.size() == 4);
    CHECK(after.nodes.back().node == 8);
    CHECK(after.gstiff.empty());
    CHECK(after.geomstif.empty());
    CHECK(after.bodies.size() == 1);
    // Exactly one header, before the first NODE card.
    int headers = 0;
    for (const Item& it : doc.items()) headers += it.kind == Item::Kind::Comment && it.text.find(" body 1 length ") != std::string::npos;
    CHECK(headers == 1);
    CHECK(w2.beamOfBody(1)->answers[8] == "3");
}

TEST_CASE("a deck as opened: every problem of the simulation's checks, with its card") {
    std::string path = tempDeck("opened.dat");
    {
        std::ofstream out(path);
        out << "BODY    1           RIGID       1x\n"
               "+       1.0         1.0         1.0\n"
               "HINGE   1           0           0\n"
               "TIME                1.0         0.01\n";
    }
    Document doc(path);
    tt::Diagnostics d;
    REQUIRE(doc.load(d));   // readable: the field error is the checks' business
    Script ui{};
    Session s(doc, ui);
    CHECK(s.openCheck() == 1);
    REQUIRE(ui.said.size() == 3);
    CHECK(ui.said[0] == "--- " + path + " as opened: 1 error(s), 0 warning(s) ---");
    CHECK(ui.said[1] == "card 1: " + path + ":1:33: error: BODY 1 field MASS: expected a real, got \"1x\"");
    CHECK(ui.said[2].rfind("edit N corrects card N", 0) == 0);
    std::vector<ProblemEntry> p = problemEntries(doc);
    REQUIRE(p.size() == 1);
    CHECK(p[0].card == 1);
    // A valid deck opens quietly.
    doc.replace(0, makeCard("BODY", {"1", "RIGID", "1", "", "", "", "1", "1", "1"}));
    Script quiet{};
    CHECK(Session(doc, quiet).openCheck() == 0);
    CHECK(quiet.said.empty());
}

TEST_CASE("the check after a card: messages name the deck's own lines; deck-wide ones are at no card") {
    Document doc(tempDeck("lines.dat"));
    doc.add(makeCard("BODY", {"1", "RIGID", "1", "", "", "", "1", "1", "1"}));   // lines 1-2
    doc.add(makeCard("HINGE", {"1", "0", "0"}));                                 // line 3
    doc.beginUnit();
    int second = doc.add(makeCard("HINGE", {"1", "0", "0"}));                    // line 4
    std::vector<std::string> msgs;
    for (const tt::Diagnostic& g : doc.problemsAt({second})) msgs.push_back(g.message);
    REQUIRE(msgs.size() == 1);
    CHECK(msgs[0] == "HINGE 1 field ID: duplicate HINGE ID, first given at line 3");
    // No TIME card: reported at line 1, column 1, where the BODY card is; not the BODY card's problem.
    bool time = false;
    tt::Diagnostics all = doc.checkNow();
    for (const tt::Diagnostic& g : all.all())
        if (g.message.find("TIME card") != std::string::npos) {
            time = true;
            CHECK(g.loc.line == 1);
            CHECK(g.loc.column == 1);
        }
    CHECK(time);
    for (const tt::Diagnostic& g : doc.problemsAt({0})) CHECK(g.message.find("TIME card") == std::string::npos);
}
