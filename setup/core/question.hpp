// Questions: what the setup program asks, UI-free. A Question has a prompt, a
// help line (meaning, unit, default, range), a default and a validator that
// returns an error message ("" when the answer is good). An Asker is the UI
// (plain mode on a pipe, later curses): it shows a question and returns the
// raw answer line. ask() applies the default, shows help on "?" and re-asks
// until the validator accepts. A question may also have a warning check: an
// answer it objects to is accepted, and the warning shown.
#pragma once
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>
#include "core/catalogue.hpp"
#include "model/spec.hpp"

namespace tt::setup {

using Validator = std::function<std::string(const std::string&)>;

struct Question {
    std::string prompt;                 // "BODY 1 MASS: mass of the body"
    std::string help;                   // one line: meaning, unit, default, range
    std::string dflt;                   // the answer when the line is empty
    std::vector<std::string> choices;   // what may be chosen (shown in the help)
    Validator check;                    // "" = good, else the error message
    std::string shown{};                // the default as shown ("0" for a blank field); "" = dflt
    Validator warn{};                   // "" = no warning, else shown but the answer is kept
    std::vector<std::string> choiceHelp{};   // one line per choice, what it means ("" = none)
    const std::string& display() const { return shown.empty() ? dflt : shown; }
};

// End of input before the question was answered (plain mode at EOF).
struct EndOfInput : std::runtime_error {
    EndOfInput() : std::runtime_error("end of input") {}
};

class Asker {
public:
    virtual ~Asker() = default;
    // Shows the question and returns one raw answer line (throws EndOfInput).
    virtual std::string line(const Question& q) = 0;
    virtual void say(const std::string& text) = 0;      // information
    virtual void error(const std::string& text) = 0;    // an answer was refused
    // A problem of the model found by the validation after a card was
    // completed (the cards are kept; the session goes on).
    virtual void problem(const std::string& text) { say(text); }
};

// Asks until the answer is valid; returns it trimmed, the default for "".
// "?" shows the help line and then each choice with its meaning.
std::string ask(Asker& ui, const Question& q);
bool askYesNo(Asker& ui, const std::string& prompt, bool dflt, const std::string& help = "");
int askCount(Asker& ui, const std::string& prompt, int dflt, int lo, int hi, const std::string& help = "");

// "RGYRO: rate gyro ..." for choice i of q, "" when it has no meaning given.
std::string choiceLine(const Question& q, size_t i);

// " (did you mean X?)" for the candidate nearest to `word` (case-insensitive
// edit distance, at most a third of its length, at least 1); "" when none is near.
std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates);

std::string trim(const std::string& s);
std::string upper(std::string s);

// --- validators (each returns "" or the error message) ---
std::string checkInteger(const std::string& text, std::optional<double> min = {}, std::optional<double> max = {});
std::string checkReal(const std::string& text, const FieldInfo* range = nullptr);
std::string checkKeyword(const std::string& text, const std::vector<std::string>& choices);

// An axis: "x", "y", "z", "-x", "-y", "-z" or three numbers, not all zero.
// Returns the three field values, or nullopt (and why) when it is no axis.
std::optional<std::vector<std::string>> parseAxis(const std::string& text, std::string* why = nullptr);

// What exists in the model, for reference fields and lists of choices.
struct Context {
    ModelSpec spec;
    std::vector<int> bodies() const;                 // body IDs (BODY cards)
    std::vector<int> nodes(int body) const;          // 0 and the NODE numbers of the body
    int dofCount(int hinge) const;                   // rotations + translations
    std::vector<int> funcs() const;
    std::vector<std::string> signals() const;        // S, F, C, U names
    std::vector<std::string> inputs() const;         // A, C, U inputs
    bool exists(Ref ref, int id, int owner) const;   // owner: body or hinge for Node/Dof/Mode
    std::string list(Ref ref, int owner) const;      // "0 1 2" of what may be chosen
};

// The validator of one field of a card: syntax by the deck layer's parsing,
// range, keyword choices and references to what exists (`owner` is the body
// or hinge of Node/Dof/Mode references). Blank answers are checked by ask().
std::string checkField(const Context& ctx, const FieldInfo& f, const std::string& text, int owner = 0);

}  // namespace tt::setup
