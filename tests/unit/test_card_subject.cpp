// The subject {card, key, field} of each diagnostic, so that tools find the
// field of an error without reading its message, and fieldOf(card, field),
// where a field stands on its card (deck.md §1: name in columns 1-8, six
// fields of 12 columns per line).
#include <doctest/doctest.h>
#include <filesystem>
#include "core/catalogue.hpp"
#include "core/document.hpp"
#include "deck/cards.hpp"
#include "model/validate.hpp"
#include "setup_fixture.hpp"
#include "test_deck_util.hpp"

using namespace tt;
using namespace tt::testing;

namespace {

const Diagnostic* firstError(const Diagnostics& d) {
    for (const Diagnostic& g : d.all())
        if (g.severity == Severity::Error) return &g;
    return nullptr;
}

}  // namespace

TEST_CASE("subject: a field error names its card, its key as written and the field") {
    Parsed p;
    parseInto(p, fixedLine("HINIT", {"2", "1", "1.2.3"}) + kTime);
    const Diagnostic* e = firstError(p.diags);
    REQUIRE(e != nullptr);
    CHECK(e->subject == Subject{"HINIT", "2 1", 2});
}

TEST_CASE("subject: an error about a whole card has no field") {
    Parsed p;
    parseInto(p, fixedLine("BODDY", {"1"}) + kTime);
    const Diagnostic* e = firstError(p.diags);
    REQUIRE(e != nullptr);
    CHECK(e->subject == Subject{"BODDY", "", -1});
}

TEST_CASE("subject: a duplicate key stands at column 1 and its subject is the last key field") {
    Parsed p;
    const std::string body = fixedLine("BODY", {"1", "RIGID", "1", "", "", "", "1", "1", "1"});
    parseInto(p, body + fixedLine("NODE", {"1", "2"}) + fixedLine("NODE", {"1", "2"}) + kTime);
    validate(p.spec, p.diags);
    const Diagnostic* dup = nullptr;
    for (const Diagnostic& g : p.diags.all())
        if (g.message.find("duplicate") != std::string::npos) dup = &g;
    REQUIRE(dup != nullptr);
    CHECK(dup->loc.column == 1);
    CHECK(dup->subject == Subject{"NODE", "1 2", 1});   // NODE's key is (BODY, NODE)
}

TEST_CASE("subject: a validator error at a field carries that field") {
    Parsed p;
    parseInto(p, fixedLine("HINGE", {"1", "0"}) + kTime);   // no BODY 1
    validate(p.spec, p.diags);
    bool found = false;
    for (const Diagnostic& g : p.diags.all())
        found = found || (g.severity == Severity::Error && g.subject.card == "HINGE" && g.subject.key == "1" &&
                          g.subject.field == 0 && g.message.rfind("HINGE 1 field ID: ", 0) == 0);
    CHECK(found);
}

TEST_CASE("subject: merging diagnostics keeps each subject") {
    Diagnostics a, b;
    b.error({"x.dat", 1, 21}, "m", {"SPRING", "4", 1});
    a.merge(b);
    REQUIRE(a.all().size() == 1);
    CHECK(a.all()[0].subject == Subject{"SPRING", "4", 1});
}

TEST_CASE("fieldOf: the position and columns of a named field") {
    std::optional<FieldPos> k = fieldOf("HSPRING", "K");   // ID DOF K: third field
    REQUIRE(k);
    CHECK(k->index == 2);
    CHECK(k->line == 0);
    CHECK(k->firstColumn == 33);
    CHECK(k->lastColumn == 44);
    std::optional<FieldPos> crz = fieldOf("BUSHING", "CRZ");   // field 18: the end of the second continuation line
    REQUIRE(crz);
    CHECK(crz->index == 17);
    CHECK(crz->line == 2);
    CHECK(crz->firstColumn == 69);
    CHECK(crz->lastColumn == 80);
    std::optional<FieldPos> id = fieldOf("BODY", "ID");
    REQUIRE(id);
    CHECK(id->firstColumn == 9);
    CHECK(id->lastColumn == 20);
    CHECK_FALSE(fieldOf("HSPRING", "KX"));
    CHECK_FALSE(fieldOf("NOSUCH", "K"));
    CHECK_FALSE(fieldOf("TITLE", "TEXT"));
}

TEST_CASE("treeset: a duplicate key's error is found at the key field from its subject, not at others") {
    setup::Document doc(tt::test::scratchDeck("card_subject", "dup.dat"));
    doc.add(setup::makeCard("BODY", {"1", "RIGID", "10", "", "", "", "1", "1", "1"}));
    doc.add(setup::makeCard("NODE", {"1", "2", "0", "1", "0"}));
    const setup::Item again = setup::makeCard("NODE", {"1", "2", "0", "0", "1"});
    std::vector<std::string> atNode = doc.fieldErrors(again, 1);
    REQUIRE(atNode.size() == 1);
    CHECK(atNode[0].rfind("NODE 1 2 field NODE: duplicate key (BODY, NODE)", 0) == 0);
    CHECK(doc.fieldErrors(again, 0).empty());
    CHECK(doc.fieldErrors(again, 2).empty());
}

TEST_CASE("subject: on every bad deck of tests/bad, an error's subject field is the field its message names") {
    int checked = 0;
    for (const auto& entry : std::filesystem::directory_iterator("tests/bad")) {
        if (entry.path().extension() != ".dat") continue;
        Diagnostics diags;
        DeckPtr deck = readDeck(entry.path().string(), diags);
        ModelSpec spec = buildSpec(*deck, diags);
        validate(spec, diags);
        for (const Diagnostic& g : diags.all()) {
            const CardDef* def = findCardDef(g.subject.card);
            if (!def || g.subject.field < 0) continue;
            // "CARD KEY field NAME: …" (the validator writes the key as parsed, the reader as written);
            // "CARD KEY: …" names no field or a field by number ("too many fields … in field 5").
            const std::string head = g.message.substr(0, g.message.find(": "));
            INFO(g.format());
            CHECK(head.rfind(g.subject.card + " ", 0) == 0);
            const size_t named = head.find(" field ");
            // FUNC's P1..P4 and the repeated tail are named by what they mean for the TYPE (WIDTH, T(3)).
            const bool byType = g.subject.field >= static_cast<int>(def->fields.size()) ||
                                (g.subject.card == "FUNC" && g.subject.field >= 2);
            if (named != std::string::npos && !byType)
                CHECK(head.substr(named + 7) == fieldName(*def, g.subject.field));
            ++checked;
        }
    }
    CHECK(checked > 100);
}

TEST_CASE("one card table: treeset's keyword choices and their meanings are the deck reader's") {
    // The sensor types as deck.md §5 lists them, in its order.
    const std::vector<std::string> sensors{"RGYRO", "IGYRO", "ACCEL", "POS", "VEL", "TACH", "POT"};
    CHECK(setup::fieldInfo(*setup::cardInfo("SENSOR"), 1)->choices == sensors);
    for (const setup::CardInfo& card : setup::catalogue())
        for (const setup::FieldInfo& f : card.fields) {
            if (f.kind != setup::Kind::Keyword) continue;
            const FieldDef* def = findFieldDef(card.name, f.name);
            REQUIRE(def != nullptr);
            REQUIRE(def->choices.size() == f.choices.size());
            for (size_t k = 0; k < f.choices.size(); ++k) CHECK(f.choices[k] == def->choices[k].name);
        }
    CHECK(setup::choiceMeaning("SENSOR", "TYPE", "TACH") == findFieldDef("SENSOR", "TYPE")->choices[5].meaning);
    CHECK(setup::choiceMeaning("SENSOR", "TYPE", "NOPE").empty());
    Parsed p;
    parseInto(p, fixedLine("SENSOR", {"1", "GYRO"}) + kTime);
    CHECK(p.hasError("deck.dat:1:21: error: SENSOR 1 field TYPE: expected one of RGYRO, IGYRO, ACCEL, POS, VEL, TACH, "
                     "POT, got \"GYRO\""));
}
