#include "deck/fields.hpp"
#include <cctype>
#include <fmt/format.h>
#include "util/format.hpp"

namespace tt {
namespace {

std::string upper(std::string_view s) {
    std::string u(s);
    for (char& ch : u) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    return u;
}

// §1: blanks inside a value are an error (free field trims only the ends).
bool checkNoInnerBlank(CardFields& c, int i, std::string_view field) {
    std::string_view t = c.raw(i);
    if (t.find(' ') == std::string_view::npos) return true;
    c.fieldError(i, field, fmt::format("blanks inside a value: \"{}\"", t));
    return false;
}

template <class Choices>
std::string choiceList(const Choices& choices) {
    std::string s;
    size_t k = 0, n = choices.size();
    for (std::string_view ch : choices) {
        if (k > 0) s += (n == 2) ? " or " : ", ";
        s += ch;
        ++k;
    }
    return n > 2 ? "one of " + s : s;
}

}  // namespace

CardFields::CardFields(const Card& card, const CardDef* def, Diagnostics& diags)
    : card_(card), def_(def), diags_(diags), label_(card.name) {
    // The label names the card by its key fields as written (§1 "Keys").
    int nkey = def ? def->nkey : 0;
    for (int i = 0; i < nkey && i < size(); ++i)
        if (!blank(i)) key_ += (key_.empty() ? "" : " ") + upper(raw(i));
    if (!key_.empty()) label_ += " " + key_;
}

bool CardFields::blank(int i) const { return i < 0 || i >= size() || card_.fields[i].text.empty(); }

std::string_view CardFields::raw(int i) const {
    if (i < 0 || i >= size()) return {};
    return card_.fields[i].text;
}

SourceLoc CardFields::loc(int i) const {
    if (i < 0 || i >= size()) return card_.loc;
    return card_.fields[i].loc;
}

Origin CardFields::origin() const {
    Origin o;
    o.card = card_.loc;
    for (const Field& f : card_.fields) o.fields.push_back(f.loc);
    o.cardName = card_.name;
    o.key = key_;
    o.keyField = def_ && def_->nkey > 0 ? def_->nkey - 1 : 0;
    return o;
}

int CardFields::lastNonBlank() const {
    for (int i = size() - 1; i >= 0; --i)
        if (!blank(i)) return i;
    return -1;
}

void CardFields::fieldError(int i, std::string_view field, std::string_view what) {
    ++errors_;
    diags_.error(loc(i), fmt::format("{} field {}: {}", label_, field, what), {card_.name, key_, i});
}

void CardFields::cardError(std::string_view what) {
    ++errors_;
    diags_.error(card_.loc, fmt::format("{}: {}", label_, what), {card_.name, key_, -1});
}

int integerOrBlank(CardFields& c, int i, std::string_view field, int dflt) {
    if (c.blank(i)) return dflt;
    if (!checkNoInnerBlank(c, i, field)) return dflt;
    std::optional<int> v = parseInteger(c.raw(i));
    if (v) return *v;
    double ignored = 0;
    bool numeric = parseReal(c.raw(i), ignored) == RealStatus::Ok;
    std::string_view digits = c.raw(i);
    bool allDigits = digits.find_first_not_of("+-0123456789") == std::string_view::npos;
    c.fieldError(i, field, fmt::format("expected an integer, got \"{}\"{}", c.raw(i),
                                       allDigits && numeric ? " (out of range)" : ""));
    return dflt;
}

int integer(CardFields& c, int i, std::string_view field) {
    if (c.blank(i)) {
        c.fieldError(i, field, "expected an integer, got a blank field");
        return 0;
    }
    return integerOrBlank(c, i, field, 0);
}

std::optional<double> realOrNone(CardFields& c, int i, std::string_view field) {
    if (c.blank(i)) return std::nullopt;
    if (!checkNoInnerBlank(c, i, field)) return std::nullopt;
    double v = 0;
    switch (parseReal(c.raw(i), v)) {
    case RealStatus::Ok: return v;
    case RealStatus::NonFinite:
        c.fieldError(i, field, fmt::format("expected a finite real, got \"{}\"", c.raw(i)));
        return std::nullopt;
    case RealStatus::Syntax: break;
    }
    c.fieldError(i, field, fmt::format("expected a real, got \"{}\"", c.raw(i)));
    return std::nullopt;
}

double realOrBlank(CardFields& c, int i, std::string_view field, double dflt) {
    return realOrNone(c, i, field).value_or(dflt);
}

double real(CardFields& c, int i, std::string_view field) {
    if (c.blank(i)) {
        c.fieldError(i, field, "expected a real, got a blank field");
        return 0;
    }
    return realOrBlank(c, i, field, 0);
}

std::optional<std::string> textOrBlank(CardFields& c, int i, std::string_view field) {
    if (c.blank(i)) return std::nullopt;
    if (!checkNoInnerBlank(c, i, field)) return std::nullopt;
    if (c.raw(i).size() > 12) {
        c.fieldError(i, field, fmt::format("expected at most 12 characters, got \"{}\"", c.raw(i)));
        return std::nullopt;
    }
    return upper(c.raw(i));
}

namespace {

// The index of field i's keyword among `choices`, `dflt` when blank, -1 on error.
template <class Choices>
int keywordAmong(CardFields& c, int i, std::string_view field, const Choices& choices, int dflt) {
    if (c.blank(i)) return dflt;
    if (!checkNoInnerBlank(c, i, field)) return -1;
    std::string u = upper(c.raw(i));
    int k = 0;
    for (std::string_view ch : choices) {
        if (u == ch) return k;
        ++k;
    }
    c.fieldError(i, field, fmt::format("expected {}, got \"{}\"", choiceList(choices), c.raw(i)));
    return -1;
}

template <class Choices>
int requiredKeyword(CardFields& c, int i, std::string_view field, const Choices& choices) {
    if (c.blank(i)) {
        c.fieldError(i, field, fmt::format("expected {}, got a blank field", choiceList(choices)));
        return -1;
    }
    return keywordAmong(c, i, field, choices, -1);
}

// The names of field i's choices in the card table.
std::vector<std::string_view> tableChoices(const CardFields& c, int i) {
    std::vector<std::string_view> names;
    if (c.def() && i >= 0 && i < static_cast<int>(c.def()->fields.size()))
        for (const Choice& ch : c.def()->fields[i].choices) names.push_back(ch.name);
    return names;
}

}  // namespace

int keywordOrBlank(CardFields& c, int i, std::string_view field,
                   std::initializer_list<std::string_view> choices, int dflt) {
    return keywordAmong(c, i, field, choices, dflt);
}

int keyword(CardFields& c, int i, std::string_view field, std::initializer_list<std::string_view> choices) {
    return requiredKeyword(c, i, field, choices);
}

int keyword(CardFields& c, int i) { return requiredKeyword(c, i, fieldName(*c.def(), i), tableChoices(c, i)); }

int keywordOrBlank(CardFields& c, int i, int dflt) {
    return keywordAmong(c, i, fieldName(*c.def(), i), tableChoices(c, i), dflt);
}

std::optional<SignalName> signal(CardFields& c, int i, std::string_view field, std::string_view kinds) {
    if (c.blank(i)) {
        c.fieldError(i, field, "expected a signal name, got a blank field");
        return std::nullopt;
    }
    std::optional<std::string> t = textOrBlank(c, i, field);
    if (!t) return std::nullopt;
    std::optional<SignalName> s = parseSignalName(*t);
    if (!s) {
        c.fieldError(i, field, fmt::format(
            "expected a signal name (S<id>, F<id>, C<id>.<k>, U<id>.<k>, A<id>), got \"{}\"", c.raw(i)));
        return std::nullopt;
    }
    if (kinds.find(s->kind) == std::string_view::npos) {
        // §6: A<id> is an input only; S and F are outputs only.
        const char* why = s->kind == 'A' ? "an actuator command is an input, not a signal to read"
                                         : "sensor and function outputs cannot be inputs";
        c.fieldError(i, field, fmt::format("{} cannot be a {}: {}", s->text, field, why));
        return std::nullopt;
    }
    return s;
}

void mustBeBlank(CardFields& c, int i, std::string_view field, std::string_view why) {
    if (c.blank(i)) return;
    c.fieldError(i, field, fmt::format("{}, expected a blank field, got \"{}\"", why, c.raw(i)));
}

}  // namespace tt
