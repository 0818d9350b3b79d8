// Typed field accessors and the number grammar of deck.md §1: integers
// `12`, `-3`; reals `1`, `1.`, `-.5`, `2.5E+03`, `2.5e3`, `2.5D+03`; NaN/Inf
// errors; text at most 12 characters; signal names of §6.
#include <doctest/doctest.h>
#include <cmath>
#include "deck/fields.hpp"
#include "util/format.hpp"
#include "test_deck_util.hpp"

using namespace tt;

namespace {

// A BODY card with the given field texts on one line at the fixed columns.
Card bodyCard(const std::vector<std::string>& texts) {
    Card c;
    c.name = "BODY";
    c.loc = {"deck.dat", 3, 1};
    for (size_t i = 0; i < texts.size(); ++i)
        c.fields.push_back({texts[i], {"deck.dat", 3 + static_cast<int>(i / 6), 9 + 12 * static_cast<int>(i % 6)}});
    return c;
}

std::string only(const Diagnostics& d) {
    REQUIRE(d.all().size() == 1);
    return d.all()[0].format();
}

}  // namespace

TEST_CASE("deck accessors: integers of the spec") {
    CHECK(parseInteger("12") == 12);
    CHECK(parseInteger("-3") == -3);
    CHECK(parseInteger("+7") == 7);
    CHECK(parseInteger("0") == 0);
    CHECK_FALSE(parseInteger("1.0"));
    CHECK_FALSE(parseInteger("1."));
    CHECK_FALSE(parseInteger("1e3"));
    CHECK_FALSE(parseInteger(""));
    CHECK_FALSE(parseInteger("-"));
    CHECK_FALSE(parseInteger("12a"));
    CHECK_FALSE(parseInteger("99999999999"));
}

TEST_CASE("deck accessors: reals of the spec, Fortran D exponent, no NaN or Inf") {
    double v = 0;
    CHECK(parseReal("1", v) == RealStatus::Ok);
    CHECK(v == 1.0);
    CHECK(parseReal("1.", v) == RealStatus::Ok);
    CHECK(v == 1.0);
    CHECK(parseReal("-.5", v) == RealStatus::Ok);
    CHECK(v == -0.5);
    CHECK(parseReal("2.5E+03", v) == RealStatus::Ok);
    CHECK(v == 2500.0);
    CHECK(parseReal("2.5e3", v) == RealStatus::Ok);
    CHECK(v == 2500.0);
    CHECK(parseReal("2.5D+03", v) == RealStatus::Ok);
    CHECK(v == 2500.0);
    CHECK(parseReal("2.5d-3", v) == RealStatus::Ok);
    CHECK(v == 0.0025);
    CHECK(parseReal("0.1", v) == RealStatus::Ok);
    CHECK(v == 0.1);
    CHECK(parseReal("1.2.3", v) == RealStatus::Syntax);
    CHECK(parseReal(".", v) == RealStatus::Syntax);
    CHECK(parseReal("1e", v) == RealStatus::Syntax);
    CHECK(parseReal("1.0-3", v) == RealStatus::Syntax);
    CHECK(parseReal("0x10", v) == RealStatus::Syntax);
    CHECK(parseReal("abc", v) == RealStatus::Syntax);
    CHECK(parseReal("NaN", v) == RealStatus::NonFinite);
    CHECK(parseReal("-inf", v) == RealStatus::NonFinite);
    CHECK(parseReal("Infinity", v) == RealStatus::NonFinite);
    CHECK(parseReal("1e999", v) == RealStatus::NonFinite);
}

TEST_CASE("deck accessors: errors name card, ID, field and what was expected, at the field's column") {
    Diagnostics d;
    Card card = bodyCard({"3", "RIGID", "1.2.3"});
    CardFields c(card, findCardDef("BODY"), d);
    CHECK(c.label() == "BODY 3");
    CHECK(real(c, 2, "MASS") == 0.0);
    CHECK(only(d) == "deck.dat:3:33: error: BODY 3 field MASS: expected a real, got \"1.2.3\"");
}

TEST_CASE("deck accessors: required, blank and default fields") {
    Diagnostics d;
    Card card = bodyCard({"3", "", "", "", "", ""});
    CardFields c(card, findCardDef("BODY"), d);
    CHECK(realOrBlank(c, 3, "CMX") == 0.0);
    CHECK(realOrBlank(c, 3, "CMX", 1.0) == 1.0);
    CHECK_FALSE(realOrNone(c, 3, "CMX"));
    CHECK(integerOrBlank(c, 4, "X", 9) == 9);
    CHECK(d.all().empty());
    real(c, 2, "MASS");
    CHECK(only(d) == "deck.dat:3:33: error: BODY 3 field MASS: expected a real, got a blank field");
    Diagnostics d2;
    CardFields c2(card, findCardDef("BODY"), d2);
    keyword(c2, 1, "TYPE", {"RIGID", "FLEX"});
    CHECK(only(d2) == "deck.dat:3:21: error: BODY 3 field TYPE: expected RIGID or FLEX, got a blank field");
    // Past the card's last field counts as blank, located at the card.
    Diagnostics d3;
    CardFields c3(card, findCardDef("BODY"), d3);
    integer(c3, 20, "Q");
    CHECK(only(d3) == "deck.dat:3:1: error: BODY 3 field Q: expected an integer, got a blank field");
}

TEST_CASE("deck accessors: a real in an integer field is an error") {
    Diagnostics d;
    Card card = bodyCard({"3.0"});
    CardFields c(card, findCardDef("BODY"), d);
    integer(c, 0, "ID");
    CHECK(only(d) == "deck.dat:3:9: error: BODY 3.0 field ID: expected an integer, got \"3.0\"");
    Diagnostics d2;
    Card big = bodyCard({"12345678901"});
    CardFields c2(big, findCardDef("BODY"), d2);
    integer(c2, 0, "ID");
    CHECK(only(d2) == "deck.dat:3:9: error: BODY 12345678901 field ID: expected an integer, got \"12345678901\" (out of range)");
}

TEST_CASE("deck accessors: NaN and Inf are errors") {
    Diagnostics d;
    Card card = bodyCard({"3", "RIGID", "NaN", "inf"});
    CardFields c(card, findCardDef("BODY"), d);
    realOrBlank(c, 2, "MASS");
    realOrBlank(c, 3, "CMX");
    REQUIRE(d.all().size() == 2);
    CHECK(d.all()[0].format() == "deck.dat:3:33: error: BODY 3 field MASS: expected a finite real, got \"NaN\"");
    CHECK(d.all()[1].format() == "deck.dat:3:45: error: BODY 3 field CMX: expected a finite real, got \"inf\"");
}

TEST_CASE("deck accessors: keywords are case-insensitive, text at most 12 characters") {
    Diagnostics d;
    Card card = bodyCard({"1", "flex", "Rigid", "ABCDEFGHIJKLM", "rk8pd", "x"});
    CardFields c(card, findCardDef("BODY"), d);
    CHECK(keyword(c, 1, "TYPE", {"RIGID", "FLEX"}) == 1);
    CHECK(keyword(c, 2, "TYPE", {"RIGID", "FLEX"}) == 0);
    CHECK(keyword(c, 4, "METHOD", {"RK4", "RKF45", "RK8PD", "MSBDF"}) == 2);
    CHECK(d.all().empty());
    CHECK(keyword(c, 5, "METHOD", {"RK4", "RKF45", "RK8PD", "MSBDF"}) == -1);
    CHECK(only(d) == "deck.dat:3:69: error: BODY 1 field METHOD: expected one of RK4, RKF45, RK8PD, MSBDF, got \"x\"");
    Diagnostics d2;
    CardFields c2(card, findCardDef("BODY"), d2);
    CHECK_FALSE(textOrBlank(c2, 3, "NAME"));
    CHECK(only(d2) == "deck.dat:3:45: error: BODY 1 field NAME: expected at most 12 characters, got \"ABCDEFGHIJKLM\"");
    CHECK(textOrBlank(c2, 1, "NAME") == "FLEX");
}

TEST_CASE("deck accessors: signal names of section 6") {
    std::optional<SignalName> s = parseSignalName("s12");
    REQUIRE(s);
    CHECK(s->kind == 'S');
    CHECK(s->id == 12);
    CHECK(s->index == 0);
    CHECK(s->text == "S12");
    s = parseSignalName("C4.2");
    REQUIRE(s);
    CHECK(s->kind == 'C');
    CHECK(s->id == 4);
    CHECK(s->index == 2);
    s = parseSignalName("u1.3");
    REQUIRE(s);
    CHECK(s->kind == 'U');
    CHECK(s->index == 3);
    CHECK(parseSignalName("A5")->kind == 'A');
    CHECK(parseSignalName("F2")->kind == 'F');
    CHECK_FALSE(parseSignalName("C4.0"));     // k from 1
    CHECK_FALSE(parseSignalName("S3.1"));     // only C and U have .k
    CHECK_FALSE(parseSignalName("X3"));
    CHECK_FALSE(parseSignalName("S"));
    CHECK_FALSE(parseSignalName("S-1"));
    CHECK_FALSE(parseSignalName("C4."));

    Diagnostics d;
    Card card;
    card.name = "CONNECT";
    card.loc = {"deck.dat", 5, 1};
    card.fields = {{"A1", {"deck.dat", 5, 9}}, {"F2", {"deck.dat", 5, 21}}, {"Q9", {"deck.dat", 5, 33}}};
    CardFields c(card, findCardDef("CONNECT"), d);
    CHECK(c.label() == "CONNECT A1 F2");
    CHECK_FALSE(signal(c, 0, "FROM", "SFCU"));
    CHECK_FALSE(signal(c, 1, "TO", "ACU"));
    CHECK_FALSE(signal(c, 2, "TO", "ACU"));
    REQUIRE(d.all().size() == 3);
    CHECK(d.all()[0].format() == "deck.dat:5:9: error: CONNECT A1 F2 field FROM: A1 cannot be a FROM: an actuator command is an input, not a signal to read");
    CHECK(d.all()[1].format() == "deck.dat:5:21: error: CONNECT A1 F2 field TO: F2 cannot be a TO: sensor and function outputs cannot be inputs");
    CHECK(d.all()[2].format() == "deck.dat:5:33: error: CONNECT A1 F2 field TO: expected a signal name (S<id>, F<id>, C<id>.<k>, U<id>.<k>, A<id>), got \"Q9\"");
}

TEST_CASE("deck accessors: the label names the card by its key fields") {
    Diagnostics d;
    Card card;
    card.name = "HINIT";
    card.fields = {{"2", {}}, {"1", {}}, {"0.5", {}}};
    CardFields c(card, findCardDef("HINIT"), d);
    CHECK(c.label() == "HINIT 2 1");
    Card t;
    t.name = "TIME";
    t.fields = {{"0", {}}};
    CardFields ct(t, findCardDef("TIME"), d);
    CHECK(ct.label() == "TIME");
}
