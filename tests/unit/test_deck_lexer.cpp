// Lexer/reader tests (deck.md §1 syntax): fixed and free field, continuations,
// comments, characters, text cards, INCLUDE. Expectations are written from the
// spec's column rules by hand.
#include <doctest/doctest.h>
#include "test_deck_util.hpp"

using namespace tt;
using namespace tt::testing;

namespace {

const Card* findCard(const Deck& d, const std::string& name) {
    for (const Card& c : d.cards)
        if (c.name == name) return &c;
    return nullptr;
}

}  // namespace

TEST_CASE("deck lexer: fixed format fields are sliced by 12-column fields") {
    Parsed p;
    // MASS right-justified at the end of its field (columns 33-44), CMX in the middle.
    std::string body = "BODY    1           RIGID              2.5     0.25\n"
                       "+       1.0         2.0         3.0\n";
    parseInto(p, body + kTime);
    REQUIRE(p.errors().empty());
    const Card* c = findCard(*p.deck, "BODY");
    REQUIRE(c);
    REQUIRE(c->fields.size() == 12);
    CHECK(c->fields[0].text == "1");
    CHECK(c->fields[1].text == "RIGID");
    CHECK(c->fields[2].text == "2.5");
    CHECK(c->fields[3].text == "0.25");
    CHECK(c->fields[4].text.empty());
    CHECK(c->fields[6].text == "1.0");
    CHECK(c->fields[8].text == "3.0");
    // Each field is located at its first column, blank ones too.
    CHECK(c->fields[0].loc.column == 9);
    CHECK(c->fields[2].loc.column == 33);
    CHECK(c->fields[5].loc.column == 69);
    CHECK(c->fields[6].loc.line == 2);
    CHECK(c->fields[7].loc.column == 21);
    CHECK(p.spec.bodies.at(0).mass == 2.5);
    CHECK(p.spec.bodies.at(0).cm[0] == 0.25);
}

TEST_CASE("deck lexer: blanks inside a value are an error at the field's first column") {
    Parsed p;
    parseInto(p, "BODY    3           RIGID       1.0 2\n" + kTime);
    CHECK(p.hasError("deck.dat:1:33: error: BODY 3 field MASS: blanks inside a value: \"1.0 2\""));
}

TEST_CASE("deck lexer: a fixed-format line longer than 80 columns is an error") {
    Parsed p;
    std::string line = fixedLine("GRAVITY", {"0.0", "0.0", "-9.81"});
    line.pop_back();
    line.resize(80, ' ');
    line += "X\n";
    parseInto(p, line + kTime);
    CHECK(p.hasError("deck.dat:1:81: error: GRAVITY card: line longer than 80 columns in fixed format "
                     "(use free-field form for wide values)"));
    // Trailing blanks count (spec §1: a line longer than 80 columns is an error);
    // a line of exactly 80 columns is not.
    Parsed q;
    std::string padded = fixedLine("GRAVITY", {"0.0", "0.0", "-9.81"});
    padded.pop_back();
    padded += std::string(90, ' ') + "\n";
    parseInto(q, padded + kTime);
    CHECK(q.hasError("deck.dat:1:81: error: GRAVITY card: line longer than 80 columns in fixed format "
                     "(blanks after column 80: remove them)"));
    Parsed r;
    std::string full = fixedLine("GRAVITY", {"0.0", "0.0", "-9.81"});
    full.pop_back();
    full.resize(80, ' ');
    parseInto(r, full + "\n" + kTime);
    CHECK(r.errors().empty());
}

TEST_CASE("deck lexer: continuations, with comments and blank lines between") {
    Parsed p;
    parseInto(p, "NODE    2           1           1.0\n"
                 "$ the inertia follows\n"
                 "\n"
                 "+CONT1  4.0         5.0         6.0\n" + kTime);
    REQUIRE(p.errors().empty());
    REQUIRE(p.spec.nodes.size() == 1);
    const NodeSpec& n = p.spec.nodes[0];
    CHECK(n.body == 2);
    CHECK(n.node == 1);
    CHECK(n.pos[0] == 1.0);
    CHECK(n.inertia.xx == 4.0);
    CHECK(n.inertia.yy == 5.0);
    CHECK(n.inertia.zz == 6.0);
    // IXX (field 6) sits on line 4, column 9.
    CHECK(n.src.at(6).line == 4);
    CHECK(n.src.at(6).column == 9);
    const DeckFile& f = p.deck->files[0];
    CHECK(f.lines[1].kind == LineKind::Comment);
    CHECK(f.lines[2].kind == LineKind::Blank);
    CHECK(f.lines[3].kind == LineKind::Continuation);
}

TEST_CASE("deck lexer: continuation errors") {
    SUBCASE("without a card") {
        Parsed p;
        parseInto(p, "$ nothing yet\n+       1.0\n" + kTime);
        CHECK(p.hasError("deck.dat:2:1: error: continuation line without a card above it"));
    }
    SUBCASE("after a text card") {
        Parsed p;
        parseInto(p, "TITLE   run\n+       1.0\n" + kTime);
        CHECK(p.hasError("deck.dat:2:1: error: continuation line after a TITLE card: text cards have no continuation"));
    }
    SUBCASE("never across an INCLUDE") {
        Parsed p;
        parseInto(p, "NODE    1           1\nINCLUDE inc.dat\n+       1.0\n" + kTime, {{"inc.dat", "$ empty\n"}});
        CHECK(p.hasError("deck.dat:3:1: error: continuation line after an INCLUDE: a card cannot continue across an INCLUDE"));
        Parsed q;
        parseInto(q, "NODE    1           1\nINCLUDE inc.dat\n" + kTime, {{"inc.dat", "+       1.0\n"}});
        CHECK(q.hasError("inc.dat:1:1: error: continuation line without a card above it"));
    }
    SUBCASE("a comma in columns 2-8 of a fixed continuation") {
        Parsed p;
        parseInto(p, "NODE    1           1\n+ ,1.0\n" + kTime);
        CHECK(p.hasError("deck.dat:2:3: error: NODE card: a free-field continuation line starts with \"+,\""));
    }
}

TEST_CASE("deck lexer: free field, blanks around values, empty fields, +, continuations") {
    Parsed p;
    parseInto(p, "NODE, 2 ,1,,  -2.5 ,3.0,0.5\n+,1.0,2.0,3.0\n" + kTime);
    REQUIRE(p.errors().empty());
    const NodeSpec& n = p.spec.nodes.at(0);
    CHECK(n.body == 2);
    CHECK(n.node == 1);
    CHECK(n.pos == Vec3{0.0, -2.5, 3.0});
    CHECK(n.mass == 0.5);
    CHECK(n.inertia.zz == 3.0);
    // Columns: "NODE," is 1-5, " 2 " starts at 6 with the value at 7.
    CHECK(n.src.at(0).column == 7);
    CHECK(n.src.at(1).column == 10);
    CHECK(n.src.at(2).column == 12);   // the empty field, just after its comma
    CHECK(n.src.at(3).column == 15);
    CHECK(n.src.at(7).line == 2);
    CHECK(n.src.at(7).column == 7);
    CHECK(p.deck->files[0].lines[0].freeField);
}

TEST_CASE("deck lexer: free field has no width limit and at most six fields a line") {
    Parsed p;
    std::string wide = "GRAVITY,0.000000000000000000000000001,0.0,-9.8100000000000000000000000000000000000000000000000000000000000000000000001\n";
    parseInto(p, wide + kTime);
    CHECK(p.errors().empty());
    CHECK(p.spec.gravity->g[0] == 1e-27);
    Parsed q;
    parseInto(q, "NODE,1,2,0,0,0,0,7.0\n" + kTime);
    CHECK(q.hasError("deck.dat:1:18: error: NODE card: more than six fields on a free-field line (continue with a \"+,\" line)"));
}

TEST_CASE("deck lexer: fixed and free field mix, also within one card") {
    Parsed p;
    parseInto(p, "SENSOR,4,rgyro,1,2\n"
                 "+       0.0         0.0         1.0         2.0         0.5\n"
                 "ACTUATOR5           JET         1           2\n"
                 "+,1,0,0,3,10\n" + kTime);
    REQUIRE(p.errors().empty());
    const SensorSpec& s = p.spec.sensors.at(0);
    CHECK(s.id == 4);
    CHECK(s.type == SensorType::RGyro);
    CHECK(s.body == 1);
    CHECK(s.node == 2);
    CHECK(s.axis == Vec3{0, 0, 1});
    CHECK(s.gain == 2.0);
    CHECK(s.bias == 0.5);
    // ACTUATOR fills columns 1-8, so its ID starts in column 9 right after the name.
    const ActuatorSpec& a = p.spec.actuators.at(0);
    CHECK(a.id == 5);
    CHECK(a.type == ActuatorType::Jet);
    CHECK(a.axis == Vec3{1, 0, 0});
    CHECK(a.gain == 3.0);
    CHECK(a.limit == 10.0);
}

TEST_CASE("deck lexer: comments, blank lines and case-insensitive names") {
    Parsed p;
    parseInto(p, "$ comment\n\n   \ngravity 0.0         0.0         -9.81\ntime,0,2,0.5\n");
    REQUIRE(p.errors().empty());
    CHECK(p.spec.gravity->g[2] == -9.81);
    CHECK(p.spec.time->tf == 2.0);
    CHECK(p.deck->cards.at(0).name == "GRAVITY");
}

TEST_CASE("deck lexer: TABs, control characters and non-ASCII bytes are errors at their column") {
    Parsed p;
    parseInto(p, "GRAVITY\t0.0\n$ caf\xC3\xA9\nTIME    0\x01\n" + kTime);
    CHECK(p.hasError("deck.dat:1:8: error: TAB character (the deck takes blanks only)"));
    CHECK(p.hasError("deck.dat:2:6: error: non-ASCII byte 0xC3 in the deck"));
    CHECK(p.hasError("deck.dat:3:10: error: control character 0x01 in the deck"));
    Parsed q;
    parseInto(q, "TIME    0.0         1.0         0.1\r\n");
    CHECK(q.hasError("deck.dat:1:36: error: carriage return (DOS line ending) in the deck"));
    // The TIME card is there, refused for its line ending only: no "missing TIME"
    // on top (and no second TIME card when a second one follows).
    CHECK(q.errors().size() == 1);
    Parsed r;
    parseInto(r, "TIME    0.0         1.0         0.1\r\nTIME    0.0         abc         0.1\n");
    CHECK(r.hasError("deck.dat:2:1: error: second TIME card: TIME appears at most once (the first is at deck.dat:1)"));
    // the second card's own fields are checked too (spec §1: every error)
    CHECK(r.hasError("deck.dat:2:21: error: TIME field TF: expected a real, got \"abc\""));
}

TEST_CASE("deck lexer: a card name takes columns 1-8; stray text there is an error") {
    Parsed p;
    parseInto(p, "BODY 1 RIGID 1.0\n" + kTime);
    REQUIRE(!p.errors().empty());
    CHECK(p.errors()[0].rfind("deck.dat:1:6: error: BODY card: unexpected \"1\" in column 6", 0) == 0);
    Parsed q;
    parseInto(q, "  BODY  1\n" + kTime);
    CHECK(q.hasError("deck.dat:1:1: error: expected a card name in column 1, a '$' comment or a '+' continuation, got \"  BODY  1\""));
}

TEST_CASE("deck lexer: text cards take the rest of the line, trimmed, without width limit") {
    Parsed p;
    std::string title(100, 'x');
    title[50] = ' ';
    parseInto(p, "TITLE     " + title + "   \n" + kTime);
    REQUIRE(p.errors().empty());
    CHECK(p.spec.title == title);
    CHECK(p.spec.titleLoc.line == 1);
    Parsed q;
    parseInto(q, "title,  Free field title\n" + kTime);
    CHECK(q.spec.title == "Free field title");
}

TEST_CASE("deck lexer: INCLUDE paths are relative to the including file") {
    Parsed p;
    parseInto(p, "INCLUDE sub/a.dat\n" + kTime,
              {{"sub/a.dat", "GRAVITY 0.0         0.0         -1.0\nINCLUDE b.dat\n"},
               {"sub/b.dat", "SUM     7\n"}});
    REQUIRE(p.errors().empty());
    REQUIRE(p.deck->files.size() == 3);
    CHECK(p.deck->files[1].path == "sub/a.dat");
    CHECK(p.deck->files[2].path == "sub/b.dat");
    REQUIRE(p.spec.sums.size() == 1);
    // The card keeps the file it came from.
    CHECK(p.spec.sums[0].src.card.file == "sub/b.dat");
    CHECK(p.spec.sums[0].src.card.line == 1);
    CHECK(p.spec.gravity->src.card.file == "sub/a.dat");
    // Cards are in reading order: INCLUDE expanded in place.
    CHECK(p.deck->cards[0].name == "INCLUDE");
    CHECK(p.deck->cards[1].name == "GRAVITY");
    CHECK(p.deck->cards[3].name == "SUM");
    CHECK(p.deck->cards[4].name == "TIME");
    std::vector<std::string> files = deckFiles(*p.deck);
    REQUIRE(files.size() == 3);
    CHECK(files[0] == fs::weakly_canonical(p.dir.path() / "deck.dat").string());
}

TEST_CASE("deck lexer: INCLUDE cycles, depth limit and unreadable files") {
    SUBCASE("cycle names the cycle") {
        Parsed p;
        parseInto(p, "INCLUDE a.dat\n" + kTime, {{"a.dat", "INCLUDE b.dat\n"}, {"b.dat", "INCLUDE a.dat\n"}});
        CHECK(p.hasError("b.dat:1:9: error: INCLUDE cycle: a.dat -> b.dat -> a.dat"));
        Parsed q;
        parseInto(q, "INCLUDE deck.dat\n" + kTime);
        CHECK(q.hasError("deck.dat:1:9: error: INCLUDE cycle: deck.dat -> deck.dat"));
    }
    SUBCASE("16 nested files are fine, 17 are not") {
        std::vector<std::pair<std::string, std::string>> chain;
        for (int k = 1; k <= 16; ++k)
            chain.push_back({"f" + std::to_string(k) + ".dat", k < 16 ? "INCLUDE f" + std::to_string(k + 1) + ".dat\n" : "SUM,1\n"});
        Parsed p;
        parseInto(p, "INCLUDE f1.dat\n" + kTime, chain);
        CHECK(p.errors().empty());
        CHECK(p.deck->files.size() == 17);
        chain.back().second = "INCLUDE f17.dat\n";
        chain.push_back({"f17.dat", "SUM,1\n"});
        Parsed q;
        parseInto(q, "INCLUDE f1.dat\n" + kTime, chain);
        CHECK(q.hasError("f16.dat:1:9: error: INCLUDE nested deeper than 16 files: \"f17.dat\""));
    }
    SUBCASE("unreadable files") {
        Parsed p;
        parseInto(p, "INCLUDE missing.dat\n" + kTime);
        CHECK(p.hasError("deck.dat:1:9: error: cannot read INCLUDE file \"missing.dat\": No such file or directory"));
        Diagnostics d;
        DeckPtr deck = readDeck("/nonexistent/deck.dat", d);
        REQUIRE(d.errorCount() == 1);
        CHECK(d.all()[0].format() == "error: cannot read deck \"/nonexistent/deck.dat\": No such file or directory");
        ModelSpec s = buildSpec(*deck, d);
        CHECK(d.errorCount() == 1);   // no "missing TIME" on top of it
    }
}

TEST_CASE("deck lexer: the document keeps every line and its file") {
    Parsed p;
    parseInto(p, "$ c1\nSUM     1\n\n$ c2\n" + kTime);
    const DeckFile& f = p.deck->files.at(0);
    REQUIRE(f.lines.size() == 5);
    CHECK(f.lines[0].text == "$ c1");
    CHECK(f.lines[1].kind == LineKind::Card);
    CHECK(f.lines[1].card == 0);
    CHECK(f.lines[2].kind == LineKind::Blank);
    CHECK(f.lines[4].number == 5);
    CHECK(f.path == "deck.dat");
}
