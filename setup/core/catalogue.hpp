// The setup program's catalogue of every card and field of the deck
// (../shared/spec/deck.md §3–7): meaning, unit, default, allowed range, kind,
// and what a reference field refers to. UI-free; the wizards and the editor
// turn these entries into questions.
#pragma once
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace tt::setup {

enum class Kind { Int, Real, Keyword, Ref, Text };

// What a reference field names; `refField` on the FieldInfo says which field
// of the same card holds the body or hinge it belongs to.
enum class Ref { None, Body, BodyOrZero, FlexBody, Node, Hinge, Dof, Func, Mode, Signal, Input, Actuator, Block, User, Sensor };

struct FieldInfo {
    const char* name = "";
    const char* meaning = "";
    const char* unit = "";
    Kind kind = Kind::Real;
    std::vector<std::string> choices = {};   // Keyword
    const char* dflt = "0";                  // what a blank means ("" = required)
    std::optional<double> min = {};
    std::optional<double> max = {};
    bool minOpen = false;                    // min excluded (> rather than >=)
    Ref ref = Ref::None;
    int refField = -1;                       // Node/Dof/Mode: field holding the body or hinge
    bool required() const { return dflt[0] == 0; }
};

enum class Section {
    Title, Bodies, Nodes, Hinges, Connections, Functions, Sensors, Actuators, Controller, Links, Run, Outputs, Linear
};

struct CardInfo {
    const char* name;
    const char* meaning;
    Section section;
    std::vector<FieldInfo> fields;   // fixed fields; longer cards repeat `tail`
    std::optional<FieldInfo> tail = {};
    bool isText = false;             // TITLE, INCLUDE, USERLIB
    // An extension card (manual/deck-reference.md §9): each answer is also
    // checked by the simulation's own checks on the card (Wizard::simCheck).
    bool extension = false;
};

const std::vector<CardInfo>& catalogue();
// The entry of an (upper-case) card name, nullptr when unknown.
const CardInfo* cardInfo(std::string_view name);
// Field i of a card (the tail past the fixed fields), nullptr past the end.
const FieldInfo* fieldInfo(const CardInfo& card, int i);
const char* sectionName(Section s);
// Every section in the order of the guided setup.
const std::vector<Section>& sections();

// One line saying what choice `choice` of a keyword field means (deck
// reference manual/deck-reference.md, ../shared/spec/deck.md); "" when none.
std::string choiceMeaning(std::string_view card, std::string_view field, std::string_view choice);

// One help line for a field: "MASS: mass of the body (kg); default: required; range >= 0".
// `required`: the field is required where it is asked (a RIGID body's IXX), whatever its catalogue default.
std::string helpLine(const FieldInfo& f, bool required = false);

}  // namespace tt::setup
