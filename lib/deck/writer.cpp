// writeDeck: the reader's inverse for the top file (../shared/spec/deck.md §1
// "Writing never changes a value"), and deckFiles.
#include <algorithm>
#include <cctype>
#include <fmt/format.h>
#include "deck/cards.hpp"
#include "deck/deck.hpp"
#include "deck/document.hpp"
#include "util/format.hpp"

namespace tt {
namespace {

std::string rtrimmed(const std::string& s) {
    size_t e = s.find_last_not_of(' ');
    return e == std::string::npos ? std::string() : s.substr(0, e + 1);
}

std::string upper(std::string s) {
    for (char& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    return s;
}

// One field in its normal form: integers as integers, reals shortest
// round-trip with '.' or exponent, text upper case, blank stays blank.
std::string normalValue(const CardDef* def, int i, const std::string& raw) {
    if (raw.empty() || !def) return raw;
    switch (fieldKind(*def, i)) {
    case FieldKind::Int:
        if (std::optional<int> v = parseInteger(raw)) return std::to_string(*v);
        return raw;
    case FieldKind::Real: {
        double v = 0;
        if (parseReal(raw, v) == RealStatus::Ok) return formatReal(v);
        return raw;
    }
    case FieldKind::Text: return upper(raw);
    case FieldKind::Unused: return raw;
    }
    return raw;
}

std::vector<std::string> normalValues(const Card& card) {
    const CardDef* def = findCardDef(card.name);
    std::vector<std::string> values;
    for (int i = 0; i < static_cast<int>(card.fields.size()); ++i)
        values.push_back(normalValue(def, i, card.fields[i].text));
    return values;
}

// Line `part` of a card: fixed format unless some value is wider than a field.
std::string cardLine(const Card& card, const std::vector<std::string>& values, bool freeField, int part) {
    if (card.isText) return card.text.empty() ? card.name : fmt::format("{:<8}{}", card.name, card.text);
    std::string head = part == 0 ? card.name : "+";
    size_t from = static_cast<size_t>(part) * kFieldsPerLine;
    size_t to = std::min(values.size(), from + kFieldsPerLine);
    while (to > from && values[to - 1].empty()) --to;
    std::string out;
    if (freeField) {
        out = head + ",";
        for (size_t i = from; i < to; ++i) out += (i > from ? "," : "") + values[i];
        return out;
    }
    out = fmt::format("{:<8}", head);
    for (size_t i = from; i < to; ++i) out += i + 1 < to ? fmt::format("{:<12}", values[i]) : values[i];
    return rtrimmed(out);
}

}  // namespace

std::string writeDeck(const Deck& deck) {
    std::string out;
    if (deck.files.empty()) return out;
    // Normal values and form of each card, computed once per card.
    std::vector<std::vector<std::string>> values(deck.cards.size());
    std::vector<char> freeField(deck.cards.size(), 0);
    std::vector<char> done(deck.cards.size(), 0);
    for (const Line& line : deck.files[0].lines) {
        switch (line.kind) {
        case LineKind::Blank: out += "\n"; continue;
        case LineKind::Comment: out += line.text + "\n"; continue;   // kept as written, blanks too
        case LineKind::Bad: out += rtrimmed(line.text) + "\n"; continue;
        case LineKind::Card:
        case LineKind::Continuation: break;
        }
        const Card& card = deck.cards[line.card];
        if (card.bad) {
            out += rtrimmed(line.text) + "\n";
            continue;
        }
        if (!done[line.card]) {
            values[line.card] = normalValues(card);
            const std::vector<std::string>& v = values[line.card];
            freeField[line.card] = std::any_of(v.begin(), v.end(), [](const std::string& s) {
                return static_cast<int>(s.size()) > kFieldWidth; });
            done[line.card] = 1;
        }
        out += cardLine(card, values[line.card], freeField[line.card], line.part) + "\n";
    }
    return out;
}

std::vector<std::string> deckFiles(const Deck& deck) {
    std::vector<std::string> files;
    for (const DeckFile& f : deck.files) {
        const std::string& p = f.canonical.empty() ? f.path : f.canonical;
        if (std::find(files.begin(), files.end(), p) == files.end()) files.push_back(p);
    }
    return files;
}

}  // namespace tt
