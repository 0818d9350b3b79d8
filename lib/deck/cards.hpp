// The card schema of ../shared/spec/deck.md §3–7: the name and kind of every
// field of every card, shared by the spec builder (typing, labels, "too many
// fields") and the writer (integers as integers, reals as reals).
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tt {

enum class FieldKind {
    Int,      // integer
    Real,     // real
    Text,     // keyword or name, at most 12 characters, upper-cased on writing
    Unused,   // a slot the card does not use: must stay blank
};

// One allowed keyword of a field and what it means, in one line (treeset's help).
struct Choice {
    const char* name;
    const char* meaning;
};

struct FieldDef {
    const char* name;
    FieldKind kind;
    std::vector<Choice> choices = {};   // a keyword field's allowed values, in the order messages list them
};

struct CardDef {
    const char* name;
    std::vector<FieldDef> fields;   // in order, fields numbered from 0
    int nkey = 1;                   // leading fields that label the card in messages
    // Kind of fields past `fields` (TABLE points, coefficients, parameters);
    // Unused means the card has no more fields.
    FieldKind tail = FieldKind::Unused;
};

// The schema of a field card (upper-case name), or nullptr for text cards and
// unknown names.
const CardDef* findCardDef(std::string_view upperName);

// The cards of a campaign file (manual/deck-reference.md §10): read by
// `treetops campaign`, not by the simulation.
bool isCampaignCard(std::string_view upperName);

// The named field of a card (upper-case names), nullptr when unknown.
const FieldDef* findFieldDef(std::string_view card, std::string_view field);

// Kind of field i of a card, Unused past its last field.
FieldKind fieldKind(const CardDef& def, int i);

// Name of field i for messages: the schema's name, else its number "<i+1>".
std::string fieldName(const CardDef& def, int i);

// Where a field stands on a card in fixed format (deck.md §1): field `index`
// (0-based) on line `line` of the card (0 = its first line, 1 = the first
// continuation), columns `firstColumn`..`lastColumn` (1-based, inclusive).
struct FieldPos {
    int index = 0;
    int line = 0;
    int firstColumn = 0;
    int lastColumn = 0;
};

// Position of field i of any field card.
FieldPos fieldPos(int i);

// The named field of a card (upper-case card and field names: "HSPRING", "K"),
// for tools that rewrite one field; nullopt when the card or field is unknown.
std::optional<FieldPos> fieldOf(std::string_view card, std::string_view field);

}  // namespace tt
