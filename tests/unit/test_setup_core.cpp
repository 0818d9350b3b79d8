// Setup core (setup/core): field validation messages, axis shortcuts, the
// questions a wizard asks (prompt, default), and the cards it builds, checked
// against decks written by hand from ../shared/spec/deck.md.
#include <doctest/doctest.h>
#include <deque>
#include <filesystem>
#include <fstream>
#include "core/catalogue.hpp"
#include "core/document.hpp"
#include "core/question.hpp"
#include "core/session.hpp"
#include "core/wizard.hpp"
#include "setup_fixture.hpp"

using namespace tt::setup;
namespace fs = std::filesystem;

namespace {

using tt::test::ScriptAsker;

std::string tempDeck(const std::string& name) { return tt::test::scratchDeck("setup", name); }

}  // namespace

TEST_CASE("field validation uses the deck's number syntax and ranges") {
    const FieldInfo& mass = *fieldInfo(*cardInfo("BODY"), 2);
    CHECK(checkReal("2.5D+03", &mass) == "");
    CHECK(checkReal("1.2.3", &mass) == "expected a real, got \"1.2.3\"");
    CHECK(checkReal("-1", &mass) == "expected a real >= 0.0, got -1");
    CHECK(checkReal("nan") == "expected a finite real, got \"nan\"");
    CHECK(checkInteger("1.0") == "expected an integer, got \"1.0\"");
    CHECK(checkInteger("0", 1) == "expected an integer >= 1, got 0");
    CHECK(checkKeyword("flex", {"RIGID", "FLEX"}) == "");
    CHECK(checkKeyword("soft", {"RIGID", "FLEX"}) == "expected one of RIGID, FLEX, got \"soft\"");
    const FieldInfo& printdt = *fieldInfo(*cardInfo("TIME"), 2);
    CHECK(checkReal("0", &printdt) == "expected a real > 0.0, got 0");
}

TEST_CASE("axis shortcuts and three numbers") {
    CHECK(*parseAxis("x") == std::vector<std::string>{"1.0", "0.0", "0.0"});
    CHECK(*parseAxis("-Z") == std::vector<std::string>{"0.0", "0.0", "-1.0"});
    CHECK(*parseAxis("1 1 0") == std::vector<std::string>{"1", "1", "0"});
    std::string why;
    CHECK_FALSE(parseAxis("0 0 0", &why));
    CHECK(why == "the axis must not be zero");
    CHECK_FALSE(parseAxis("w", &why));
    CHECK(why == "expected x, y, z, -x, -y, -z or three reals, got \"w\"");
}

TEST_CASE("help lines give meaning, unit, default and range") {
    CHECK(helpLine(*fieldInfo(*cardInfo("BODY"), 2)) == "MASS: mass of the body (blank for FLEX) (kg); required; >= 0.0");
    CHECK(helpLine(*fieldInfo(*cardInfo("HINGE"), 3)) == "TYPE: hinge type; default GIMBAL; one of GIMBAL SPHERE");
}

TEST_CASE("ask: empty answer is the default, '?' shows help, invalid answers are re-asked") {
    ScriptAsker ui{"?", "abc", "", "7"};
    Question q{"count", "a number", "3", {}, [](const std::string& a) { return checkInteger(a); }};
    CHECK(ask(ui, q) == "3");
    REQUIRE(ui.said.size() == 1);
    CHECK(ui.said[0] == "a number");
    REQUIRE(ui.errors.size() == 1);
    CHECK(ui.errors[0] == "expected an integer, got \"abc\"");
    CHECK(ask(ui, q) == "7");
}

TEST_CASE("references only to what exists") {
    Document doc(tempDeck("refs.dat"));
    doc.add(makeCard("BODY", {"1", "RIGID", "1.0"}));
    doc.add(makeCard("NODE", {"1", "2", "0.0", "1.0"}));
    Context ctx{doc.spec()};
    const FieldInfo& parent = *fieldInfo(*cardInfo("HINGE"), 1);
    const FieldInfo& pnode = *fieldInfo(*cardInfo("HINGE"), 2);
    CHECK(checkField(ctx, parent, "0") == "");
    CHECK(checkField(ctx, parent, "4") == "no body 4 (choose from: 0 1)");
    CHECK(checkField(ctx, pnode, "2", 1) == "");
    CHECK(checkField(ctx, pnode, "3", 1) == "no node 3 on body 1 (choose from: 0 2)");
    const FieldInfo& from = *fieldInfo(*cardInfo("CONNECT"), 0);
    CHECK(checkField(ctx, from, "S1") == "no signal S1 (choose from: none)");
    CHECK(checkField(ctx, from, "A1") == "expected a signal S<id>, F<id>, C<id>.<k> or U<id>.<k>, got \"A1\"");
}

TEST_CASE("the hinge wizard asks in order and builds the cards") {
    Document doc(tempDeck("hinge.dat"));
    doc.add(makeCard("BODY", {"1", "RIGID", "1.0", "", "", "", "1.0", "1.0", "1.0"}));
    // PARENT 1 is refused (itself), then 0; PNODE, TYPE defaults; 1 rotation about -y;
    // no translation, HFRAME, HPOINT; a spring K 4; HINIT Q0 0.3; no HPRESC; no gravity.
    ScriptAsker ui{"1", "", "", "", "", "-y", "", "no", "no", "yes", "", "4", "", "", "yes", "0.3", "", "no", "no"};
    Wizard(doc, ui).section(Section::Hinges);
    CHECK(ui.answers.empty());
    REQUIRE(ui.errors.size() == 1);
    CHECK(ui.errors[0] == "body 1 cannot hang from itself or its descendants");
    CHECK(ui.asked[0].prompt == "HINGE 1 PARENT: parent body (0 = inertial frame)");
    CHECK(ui.asked[0].display() == "0");
    CHECK(ui.asked[3].display() == "GIMBAL");
    CHECK(doc.text() ==
          "BODY    1           RIGID       1.0\n"
          "+       1.0         1.0         1.0\n"
          "HINGE   1           0           0\n"
          "HROT    1           0.0         -1.0        0.0\n"
          "HSPRING 1           1           4.0\n"
          "HINIT   1           1           0.3\n");
}

TEST_CASE("cards go to the end of their section; edit keeps the old values as defaults") {
    Document doc(tempDeck("order.dat"));
    doc.add(makeComment("$ a comment"));
    doc.add(makeCard("TIME", {"", "1", "0.1"}));
    doc.add(makeCard("BODY", {"1", "RIGID", "1"}));
    doc.add(makeTextCard("TITLE", "t"));
    CHECK(doc.text() == "$ a comment\nTITLE   t\nBODY    1           RIGID       1.0\nTIME                1.0         0.1\n");
    // IXX, IYY, IZZ of a RIGID body are required (deck.md §1): the old card lacks them.
    ScriptAsker ui{"", "", "2", "", "", "", "0.1", "0.1", "0.1", "", "", ""};
    Wizard w(doc, ui);
    Item edited = w.askCard("BODY", &doc.items()[2]);
    CHECK(ui.asked[2].display() == "1");
    doc.replace(2, edited);
    CHECK(doc.text() == "$ a comment\nTITLE   t\nBODY    1           RIGID       2.0\n+       0.1         0.1         0.1\n"
                        "TIME                1.0         0.1\n");
    doc.copy(2);
    doc.erase(2);
    CHECK(doc.cardCount("BODY") == 1);
}

TEST_CASE("a card of an INCLUDEd file is listed read-only and can be copied into the deck") {
    const std::string deck = tempDeck("withinc.dat");
    const std::string inc = (fs::path(deck).parent_path() / "part.dat").string();
    std::ofstream(inc) << "NODE    1           2           0.0         0.5         0.0\n";
    std::ofstream(deck) << "TITLE   t\nBODY    1           RIGID       1.0\n+       0.1         0.1         0.1\n"
                           "INCLUDE part.dat\nTIME                1.0         0.1\n";
    Document doc(deck);
    tt::Diagnostics d;
    REQUIRE(doc.load(d));
    std::vector<CardEntry> l = doc.listing();
    REQUIRE(l.size() == 5);   // TITLE, BODY, INCLUDE, the included NODE, TIME
    CHECK(l[3].readOnly);
    CHECK(l[3].name == "NODE");
    // edit refuses it, copy puts it in the deck (at the end of its section)
    ScriptAsker ui{};
    Session s(doc, ui);
    s.command("edit 4");
    REQUIRE(ui.errors.size() == 1);
    CHECK(ui.errors[0].find("read-only") != std::string::npos);
    s.command("copy 4");
    // (the INCLUDE stands with the body cards, so the copy follows it)
    CHECK(doc.text() == "TITLE   t\nBODY    1           RIGID       1.0\n+       0.1         0.1         0.1\n"
                        "INCLUDE part.dat\nNODE    1           2           0.0         0.5         0.0\n"
                        "TIME                1.0         0.1\n");
    // the included file is never written; the copy repeats its key until one goes
    std::ifstream in(inc);
    std::string line;
    std::getline(in, line);
    CHECK(line == "NODE    1           2           0.0         0.5         0.0");
    CHECK(doc.listing().size() == 6);
}

TEST_CASE("save is atomic, keeps a .bak, and review lists the whole model's problems") {
    std::string path = tempDeck("save.dat");
    fs::remove(path);
    fs::remove(path + ".bak");
    Document doc(path);
    doc.add(makeCard("BODY", {"1", "RIGID", "1", "", "", "", "1", "1", "1"}));
    int errors = 0;
    std::vector<std::string> p = problems(doc, &errors);
    CHECK(errors > 0);   // no hinge for body 1, no TIME card
    std::string why;
    REQUIRE(saveDeck(doc, why));
    CHECK_FALSE(doc.modified());
    CHECK_FALSE(fs::exists(path + ".bak"));
    doc.add(makeCard("TIME", {"", "1", "0.1"}));
    REQUIRE(saveDeck(doc, why));
    std::ifstream bak(path + ".bak");
    std::string first;
    std::getline(bak, first);
    CHECK(first == "BODY    1           RIGID       1.0");
    Document again(path);
    tt::Diagnostics d;
    CHECK(again.load(d));
    CHECK(again.text() == doc.text());
}

TEST_CASE("journal: lines appended, replayed first, recoverable when newer than the deck") {
    std::string path = tempDeck("journal.dat");
    fs::remove(path);
    Journal j(path);
    j.clear();
    CHECK_FALSE(j.recoverable());
    ScriptAsker inner{"b"};
    ReplayAsker replay(inner, {"a"});
    JournalAsker ui(replay, j);
    Question q{"q", "", "", {}, {}};
    CHECK(ui.line(q) == "a");
    CHECK(ui.line(q) == "b");
    CHECK(j.lines() == std::vector<std::string>{"a", "b"});
    CHECK(j.recoverable());
    j.clear();
}
