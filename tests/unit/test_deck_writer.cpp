// Writer tests (deck.md §1 "Writing never changes a value"): the expected
// normal form of hand-written decks, and on the hand-written decks of
// tests/decks/good: every value read back unchanged, write∘read idempotent.
#include <doctest/doctest.h>
#include <cstring>
#include "deck/cards.hpp"
#include "util/format.hpp"
#include "test_deck_util.hpp"

using namespace tt;
using namespace tt::testing;

namespace {

// Reads dir/name and writes its top file back.
std::string rewrite(const TempDir& dir, const std::string& name, Diagnostics& diags, DeckPtr* keep = nullptr) {
    std::string out;
    inDir(dir.path(), [&] {
        DeckPtr deck = readDeck(name, diags);
        buildSpec(*deck, diags);
        out = writeDeck(*deck);
        if (keep) *keep = std::move(deck);
    });
    return out;
}

// Every field of every card of `b` holds the same value as in `a`: integers
// equal, reals bit-for-bit equal, text equal up to case, blanks blank.
void checkSameValues(const Deck& a, const Deck& b) {
    REQUIRE(a.cards.size() == b.cards.size());
    for (size_t k = 0; k < a.cards.size(); ++k) {
        const Card& ca = a.cards[k];
        const Card& cb = b.cards[k];
        CAPTURE(ca.name);
        CAPTURE(ca.loc.line);
        REQUIRE(ca.name == cb.name);
        CHECK(ca.text == cb.text);
        REQUIRE(ca.fields.size() == cb.fields.size());
        const CardDef* def = findCardDef(ca.name);
        for (size_t i = 0; i < ca.fields.size(); ++i) {
            const std::string& ta = ca.fields[i].text;
            const std::string& tb = cb.fields[i].text;
            CAPTURE(i);
            CAPTURE(ta);
            CAPTURE(tb);
            CHECK(ta.empty() == tb.empty());
            if (ta.empty() || !def) continue;
            switch (fieldKind(*def, static_cast<int>(i))) {
            case FieldKind::Int: CHECK(parseInteger(ta) == parseInteger(tb)); break;
            case FieldKind::Real: {
                double va = 0, vb = 0;
                REQUIRE(parseReal(ta, va) == RealStatus::Ok);
                REQUIRE(parseReal(tb, vb) == RealStatus::Ok);
                CHECK(std::memcmp(&va, &vb, sizeof va) == 0);
                break;
            }
            case FieldKind::Text: {
                std::string ua = ta;
                for (char& ch : ua) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
                CHECK(ua == tb);
                break;
            }
            case FieldKind::Unused: CHECK(ta == tb); break;
            }
        }
    }
}

// Round trip of one hand-written deck of tests/decks/good (with its includes).
void roundTrip(const std::string& name) {
    CAPTURE(name);
    TempDir dir;
    for (const fs::directory_entry& e : fs::directory_iterator("tests/decks/good"))
        fs::copy_file(e.path(), dir.path() / e.path().filename());
    Diagnostics d1;
    DeckPtr original;
    std::string once = rewrite(dir, name, d1, &original);
    REQUIRE_MESSAGE(!d1.hasErrors(), (d1.all().empty() ? "" : d1.all()[0].format()));
    dir.write("written.dat", once);
    Diagnostics d2;
    DeckPtr reread;
    std::string twice = rewrite(dir, "written.dat", d2, &reread);
    REQUIRE(!d2.hasErrors());
    CHECK(twice == once);   // reading a written deck and writing it again gives the same bytes
    checkSameValues(*original, *reread);
    // Comments and blank lines are kept, line for line.
    REQUIRE(original->files[0].lines.size() == reread->files[0].lines.size());
    for (size_t i = 0; i < original->files[0].lines.size(); ++i)
        CHECK(original->files[0].lines[i].kind == reread->files[0].lines[i].kind);
}

}  // namespace

TEST_CASE("deck writer: formatReal gives the shortest round-trip form with '.' or exponent") {
    CHECK(formatReal(2500.0) == "2500.0");
    CHECK(formatReal(0.1) == "0.1");
    CHECK(formatReal(1e-8) == "1e-08");
    CHECK(formatReal(0.0) == "0.0");
    CHECK(formatReal(-0.5) == "-0.5");
    CHECK(formatReal(3.0) == "3.0");
    CHECK(formatReal(1e20) == "1e+20");
    CHECK(formatReal(0.1 + 0.2) == "0.30000000000000004");
    CHECK(formatReal(-9.80665) == "-9.80665");
    for (double x : {0.1 + 0.2, 1.0 / 3.0, 6.02214076e23, -1.602176634e-19, 5e-324, 1.7976931348623157e308}) {
        double back = 0;
        REQUIRE(parseReal(formatReal(x), back) == RealStatus::Ok);
        CHECK(back == x);
    }
}

TEST_CASE("deck writer: the normal form of a hand-written deck") {
    TempDir dir;
    dir.write("deck.dat",
              "$ comment kept   \n"
              "body,1,rigid,2.5e3,,1\n"
              "\n"
              "+,  .5, 1D-8 ,+3\n"
              "hinge         1           0              0\n"
              "connect s1,a2\n"     // not a free-field card: stray text in columns 9+ only
              "CONNECT,s1,a2\n"
              "GRAVITY,0.1,0.30000000000000004,-9.81\n"
              "TITLE    Some Title  \n"
              "time    0           1           1E-2\n");
    Diagnostics d;
    std::string out = rewrite(dir, "deck.dat", d);
    // "connect s1,a2" puts "s1,a2" into one field: an error, so leave it out.
    REQUIRE(d.hasErrors());
    dir.write("deck.dat",
              "$ comment kept   \n"
              "body,1,rigid,2.5e3,,1\n"
              "\n"
              "+,  .5, 1D-8 ,+3\n"
              "hinge         1           0              0\n"
              "CONNECT,s1,a2\n"
              "GRAVITY,0.1,0.30000000000000004,-9.81\n"
              "TITLE    Some Title  \n"
              "time    0           1           1E-2\n");
    Diagnostics d2;
    out = rewrite(dir, "deck.dat", d2);
    REQUIRE(!d2.hasErrors());
    // Names upper case in columns 1-8, values left-justified in 12 columns,
    // blank fields blank, trailing blanks of cards trimmed (comments are kept as
    // written, blanks too); GRAVITY needs 19 columns for one value, so that card
    // is written in free-field form.
    CHECK(out ==
          "$ comment kept   \n"
          "BODY    1           RIGID       2500.0                  1.0\n"
          "\n"
          "+       0.5         1e-08       3.0\n"
          "HINGE   1           0           0\n"
          "CONNECT S1          A2\n"
          "GRAVITY,0.1,0.30000000000000004,-9.81\n"
          "TITLE   Some Title\n"
          "TIME    0.0         1.0         0.01\n");
}

TEST_CASE("deck writer: a card too wide for 12 columns is written in free-field form, continuations as +,") {
    TempDir dir;
    dir.write("deck.dat",
              "NODE    1           1           0.1\n"
              "+,1.2345678901234567,0,0\n"
              "TIME    0           1           0.1\n");
    Diagnostics d;
    std::string out = rewrite(dir, "deck.dat", d);
    REQUIRE(!d.hasErrors());
    CHECK(out == "NODE,1,1,0.1\n+,1.2345678901234567,0.0,0.0\nTIME    0.0         1.0         0.1\n");
}

TEST_CASE("deck writer: INCLUDE cards are kept and included files never rewritten") {
    TempDir dir;
    dir.write("deck.dat", "include   parts/inc.dat  \nTIME    0           1           0.1\n");
    dir.write("parts/inc.dat", "SUM     1\n");
    Diagnostics d;
    DeckPtr deck;
    std::string out = rewrite(dir, "deck.dat", d, &deck);
    REQUIRE(!d.hasErrors());
    CHECK(out == "INCLUDE parts/inc.dat\nTIME    0.0         1.0         0.1\n");
    CHECK(dir.read("parts/inc.dat") == "SUM     1\n");
    std::vector<std::string> files = deckFiles(*deck);
    REQUIRE(files.size() == 2);
    CHECK(files[1] == fs::weakly_canonical(dir.path() / "parts/inc.dat").string());
}

TEST_CASE("deck writer: hand-written fixed-format deck round trip") { roundTrip("fixed.dat"); }
TEST_CASE("deck writer: hand-written free-field deck round trip") { roundTrip("free.dat"); }
TEST_CASE("deck writer: hand-written mixed deck with an include round trip") { roundTrip("mixed.dat"); }
TEST_CASE("deck writer: hand-written deck with the realism extensions round trip") { roundTrip("realism.dat"); }

TEST_CASE("deck writer: the realism extension cards read as written by hand") {
    Diagnostics d;
    DeckPtr deck = readDeck("tests/decks/good/realism.dat", d);
    ModelSpec s = buildSpec(*deck, d);
    REQUIRE(!d.hasErrors());
    REQUIRE(s.snoise.size() == 2);
    CHECK(s.snoise[0].sensor == 1);
    CHECK(s.snoise[0].sigma == 1.0e-3);
    CHECK(s.snoise[0].seed == 42);
    CHECK(s.snoise[0].dt == 0.01);
    CHECK(s.snoise[1].seed == 0);   // blank
    REQUIRE(s.squant.size() == 1);
    CHECK(s.squant[0].step == 1.0e-3);
    REQUIRE(s.slag.size() == 3);
    CHECK(s.slag[0].tau == 0.02);
    CHECK_FALSE(s.slag[0].settled);
    CHECK_FALSE(s.slag[1].settled);
    CHECK(s.slag[2].settled);
    REQUIRE(s.jetlogic.size() == 2);
    CHECK(s.jetlogic[0].thresh == 0.05);
    CHECK(s.jetlogic[0].hyst == 0.01);
    CHECK(s.jetlogic[0].minon == 0.0);   // blank
    CHECK(s.jetlogic[0].period == 0.01);
    CHECK(s.jetlogic[1].actuator == 2);
    CHECK(s.jetlogic[1].minon == 0.03);
}

TEST_CASE("deck writer: the good decks are error-free and their specs survive the round trip") {
    for (const char* name : {"fixed.dat", "free.dat", "mixed.dat", "realism.dat"}) {
        CAPTURE(name);
        TempDir dir;
        for (const fs::directory_entry& e : fs::directory_iterator("tests/decks/good"))
            fs::copy_file(e.path(), dir.path() / e.path().filename());
        Diagnostics d;
        ModelSpec a, b;
        std::string out;
        inDir(dir.path(), [&] {
            DeckPtr deck = readDeck(name, d);
            a = buildSpec(*deck, d);
            out = writeDeck(*deck);
        });
        REQUIRE(!d.hasErrors());
        dir.write("w.dat", out);
        inDir(dir.path(), [&] {
            DeckPtr deck = readDeck("w.dat", d);
            b = buildSpec(*deck, d);
        });
        REQUIRE(!d.hasErrors());
        // Spot checks of typed values against the hand-written text.
        CHECK(a.title == b.title);
        CHECK(a.bodies.size() == b.bodies.size());
        for (size_t k = 0; k < a.bodies.size(); ++k) {
            CHECK(a.bodies[k].mass == b.bodies[k].mass);
            CHECK(a.bodies[k].inertia.zz == b.bodies[k].inertia.zz);
        }
        CHECK(a.funcs.size() == b.funcs.size());
        for (size_t k = 0; k < a.funcs.size(); ++k) CHECK(a.funcs[k].tableT == b.funcs[k].tableT);
        CHECK(a.outputs.size() == b.outputs.size());
    }
}

TEST_CASE("deck writer: the fixed good deck reads as written by hand") {
    Diagnostics d;
    DeckPtr deck = readDeck("tests/decks/good/fixed.dat", d);
    ModelSpec s = buildSpec(*deck, d);
    REQUIRE(!d.hasErrors());
    REQUIRE(s.bodies.size() == 2);
    CHECK(s.bodies[0].mass == 2.5);
    CHECK(s.bodies[0].cm == Vec3{0.0, -0.5, 0.0});
    CHECK(s.bodies[0].inertia.yy == 0.06);
    CHECK(s.bodies[0].inertia.zz == 0.05);
    CHECK(s.bodies[1].inertia.xx == 1.0);
    CHECK(s.hframe.at(0).phi[2] == 3.1415926536);
    CHECK(s.hspring.at(0).k == 1000.0);
    CHECK(s.springs.at(0).c == 2.0);
    CHECK_FALSE(s.springs.at(0).l0);
    CHECK(s.actuators.at(0).gain == 2.0);
    CHECK(s.actuators.at(0).limit == 50.0);
    CHECK(s.tfs.at(0).den == std::vector<double>{1.0, 1.4, 1.0});
    CHECK(s.integ->step == std::nullopt);
    CHECK(s.integ->reltol == 1e-9);
    CHECK(s.linear->delta == 1e-6);
    CHECK(s.outputs.at(1).name == "H1.U1");
}
