// Typed access to the fields of one card, pyNastran style
// (`integerOrBlank(card, i, "NODE")`): each accessor turns the raw text of
// field i into a value, or reports an error naming card, field and what was
// expected, at the field's first column (../shared/spec/deck.md §1 "Errors").
#pragma once
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include "deck/cards.hpp"
#include "util/diagnostics.hpp"
#include "deck/document.hpp"
#include "model/names.hpp"   // parseSignalName
#include "model/spec.hpp"

namespace tt {

// One card being typed: the card, its schema, the label used in messages
// ("BODY 3", "HINIT 2 1") and where errors go.
class CardFields {
public:
    CardFields(const Card& card, const CardDef* def, Diagnostics& diags);

    const Card& card() const { return card_; }
    const CardDef* def() const { return def_; }
    const std::string& label() const { return label_; }
    int size() const { return static_cast<int>(card_.fields.size()); }
    bool blank(int i) const;
    std::string_view raw(int i) const;
    SourceLoc loc(int i) const;
    Origin origin() const;
    // Index of the last non-blank field, -1 when all are blank.
    int lastNonBlank() const;
    // What a diagnostic about field i (-1: the whole card) is about.
    Subject subject(int i) const { return {card_.name, key_, i}; }

    void fieldError(int i, std::string_view field, std::string_view what);
    void cardError(std::string_view what);
    int errors() const { return errors_; }
    Diagnostics& diags() { return diags_; }

private:
    const Card& card_;
    const CardDef* def_;
    Diagnostics& diags_;
    std::string label_;
    std::string key_;   // the key fields as written, upper-cased: "2 1"
    int errors_ = 0;
};

// Required fields: a blank field is an error (the return value is then 0).
int integer(CardFields& c, int i, std::string_view field);
double real(CardFields& c, int i, std::string_view field);

// Optional fields: blank gives the default.
int integerOrBlank(CardFields& c, int i, std::string_view field, int dflt = 0);
double realOrBlank(CardFields& c, int i, std::string_view field, double dflt = 0);
std::optional<double> realOrNone(CardFields& c, int i, std::string_view field);

// A keyword from `choices` (case-insensitive): its index, -1 on error or
// (keywordOrBlank) `dflt` when blank.
int keyword(CardFields& c, int i, std::string_view field, std::initializer_list<std::string_view> choices);
int keywordOrBlank(CardFields& c, int i, std::string_view field,
                   std::initializer_list<std::string_view> choices, int dflt);

// The same with the choices of field i in the card table (deck/cards.hpp).
int keyword(CardFields& c, int i);
int keywordOrBlank(CardFields& c, int i, int dflt);

// A text value (at most 12 characters), upper-cased; nullopt when blank or bad.
std::optional<std::string> textOrBlank(CardFields& c, int i, std::string_view field);

// A signal name S<id>, F<id>, C<id>[.<k>], U<id>[.<k>], A<id> (§6) whose kind
// is one of `kinds`; `role` ("FROM", "TO") is used in messages. Required.
std::optional<SignalName> signal(CardFields& c, int i, std::string_view field, std::string_view kinds);

// Field i must be blank (`why` says why: "not used by TACH").
void mustBeBlank(CardFields& c, int i, std::string_view field, std::string_view why);

}  // namespace tt
