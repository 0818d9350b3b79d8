#include "core/document.hpp"
#include "util/files.hpp"
#include <algorithm>
#include <filesystem>
#include <fmt/format.h>
#include "deck/cards.hpp"
#include "deck/document.hpp"
#include "model/validate.hpp"

namespace fs = std::filesystem;

namespace tt::setup {
namespace {

// A Card of the in-memory top file: fields padded to whole lines of six.
Card toCard(const Item& item, const std::string& path, int line) {
    Card c;
    c.name = item.name;
    c.loc = {path, line, 1};
    c.isText = isTextCard(item.name);
    c.text = item.text;
    c.textLoc = {path, line, kNameWidth + 1};
    size_t n = item.fields.size();
    size_t lines = c.isText ? 1 : std::max<size_t>(1, (n + kFieldsPerLine - 1) / kFieldsPerLine);
    if (!c.isText) {
        for (size_t i = 0; i < lines * kFieldsPerLine; ++i) {
            int col = kNameWidth + 1 + static_cast<int>(i % kFieldsPerLine) * kFieldWidth;
            int ln = line + static_cast<int>(i / kFieldsPerLine);
            c.fields.push_back({i < n ? item.fields[i] : "", {path, ln, col}});
        }
    }
    c.lineCount = static_cast<int>(lines);
    return c;
}

// Appends the files and cards of an included deck, re-indexed.
void splice(Deck& top, Deck& sub) {
    int fileBase = static_cast<int>(top.files.size());
    int cardBase = static_cast<int>(top.cards.size());
    for (DeckFile& f : sub.files) {
        f.depth += 1;
        for (Line& l : f.lines)
            if (l.card >= 0) l.card += cardBase;
        top.files.push_back(std::move(f));
    }
    for (Card& c : sub.cards) {
        c.file += fileBase;
        if (c.included >= 0) c.included += fileBase;
        top.cards.push_back(std::move(c));
    }
}

std::string trimmedFields(const Card& card, std::vector<std::string>& out) {
    for (const Field& f : card.fields) out.push_back(f.text);
    while (!out.empty() && out.back().empty()) out.pop_back();
    return card.name;
}

}  // namespace

Item makeCard(std::string name, std::vector<std::string> fields) {
    while (!fields.empty() && fields.back().empty()) fields.pop_back();
    return {Item::Kind::Card, std::move(name), "", std::move(fields)};
}
Item makeTextCard(std::string name, std::string text) { return {Item::Kind::Card, std::move(name), std::move(text), {}}; }
Item makeComment(std::string text) { return {Item::Kind::Comment, "", std::move(text), {}}; }

int sectionRank(const std::string& name) {
    const CardInfo* info = cardInfo(name);
    return info ? static_cast<int>(info->section) : static_cast<int>(Section::Linear) + 1;
}

bool Document::load(Diagnostics& diags) {
    DeckPtr d = readDeck(path_, diags);
    if (d->files.empty() || d->files[0].canonical.empty()) return false;
    items_.clear();
    for (const Line& line : d->files[0].lines) {
        if (line.kind == LineKind::Blank) items_.push_back({Item::Kind::Blank, "", "", {}});
        else if (line.kind == LineKind::Comment || line.kind == LineKind::Bad) items_.push_back(makeComment(line.text));
        else if (line.kind == LineKind::Card) {
            const Card& card = d->cards[line.card];
            Item it;
            it.name = trimmedFields(card, it.fields);
            it.text = card.text;
            items_.push_back(std::move(it));
        }
    }
    modified_ = false;
    hadFile_ = readFile(path_, diskText_);
    return !diags.hasErrors();
}

int Document::add(Item card) {
    int rank = sectionRank(card.name);
    int at = 0;
    for (int i = 0; i < static_cast<int>(items_.size()); ++i)
        if (items_[i].isCard() && sectionRank(items_[i].name) <= rank) at = i + 1;
    // A deck without earlier cards: after its leading comments.
    if (at == 0)
        while (at < static_cast<int>(items_.size()) && !items_[at].isCard()) ++at;
    return insert(at, std::move(card));
}

void Document::shifted(int at, int by) {
    std::vector<int> kept;
    for (int u : unit_) {
        if (by < 0 && u == at) continue;
        kept.push_back(u >= at + (by < 0 ? 1 : 0) ? u + by : u);
    }
    unit_ = kept;
}

int Document::insert(int index, Item item) {
    index = std::max(0, std::min(index, static_cast<int>(items_.size())));
    bool card = item.isCard();
    items_.insert(items_.begin() + index, std::move(item));
    shifted(index, 1);
    if (card) unit_.push_back(index);
    modified_ = true;
    return index;
}

void Document::replace(int index, Item card) {
    items_.at(index) = std::move(card);
    if (std::find(unit_.begin(), unit_.end(), index) == unit_.end()) unit_.push_back(index);
    modified_ = true;
}

void Document::erase(int index) {
    items_.erase(items_.begin() + index);
    shifted(index, -1);
    modified_ = true;
}

int Document::copy(int index) {
    return insert(index + 1, items_.at(index));
}

int Document::copyIntoDeck(int entry) {
    Diagnostics ignored;
    DeckPtr d = deck(ignored);
    if (entry < 0 || entry >= static_cast<int>(d->cards.size())) return -1;
    const Card& c = d->cards[entry];
    if (c.isText) return add(makeTextCard(c.name, c.text));
    std::vector<std::string> f;
    trimmedFields(c, f);
    return add(makeCard(c.name, f));
}

DeckPtr Document::deck(Diagnostics& diags) const {
    DeckPtr d(new Deck);
    std::error_code ec;
    fs::path canon = fs::weakly_canonical(fs::absolute(path_, ec), ec);
    d->files.push_back({path_, canon.string(), 0, {}});
    int lineNo = 1;
    for (const Item& item : items_) {
        if (!item.isCard()) {
            LineKind k = item.kind == Item::Kind::Blank ? LineKind::Blank : LineKind::Comment;
            d->files[0].lines.push_back({k, item.text, lineNo++, -1, 0, false});
            continue;
        }
        int ci = static_cast<int>(d->cards.size());
        d->cards.push_back(toCard(item, path_, lineNo));
        for (int part = 0; part < d->cards[ci].lineCount; ++part)
            d->files[0].lines.push_back({part ? LineKind::Continuation : LineKind::Card, "", lineNo++, ci, part, false});
        if (item.name != "INCLUDE" || item.text.empty()) continue;
        fs::path target = fs::path(item.text).is_relative() ? fs::path(path_).parent_path() / item.text : fs::path(item.text);
        DeckPtr sub = readDeck(target.lexically_normal().string(), diags);
        if (sub->files.empty() || sub->files[0].canonical.empty()) continue;
        d->cards[ci].included = static_cast<int>(d->files.size());
        splice(*d, *sub);
    }
    return d;
}

ModelSpec Document::spec() const {
    Diagnostics ignored;
    DeckPtr d = deck(ignored);
    return buildSpec(*d, ignored);
}

Diagnostics Document::check() const {
    Diagnostics diags;
    DeckPtr d = deck(diags);
    ModelSpec spec = buildSpec(*d, diags);
    validateBuilt(spec, diags);
    return diags;
}

Diagnostics Document::checkNow() const {
    Diagnostics diags;
    DeckPtr d = deck(diags);
    ModelSpec spec = buildSpec(*d, diags);
    validate(spec, diags);
    return diags;
}

std::vector<Diagnostic> Document::problemsAt(const std::vector<int>& items) const {
    Diagnostics diags = checkNow();
    Diagnostics ignored;
    DeckPtr d = deck(ignored);
    // Line ranges of the items in the top file, and the files their INCLUDEs read.
    std::vector<std::pair<int, int>> lines;
    std::vector<std::string> files;
    int item = 0;
    for (const Card& c : d->cards) {
        if (c.file != 0) continue;
        while (item < static_cast<int>(items_.size()) && !items_[item].isCard()) ++item;
        if (std::find(items.begin(), items.end(), item) != items.end()) {
            lines.push_back({c.loc.line, c.loc.line + c.lineCount});
            if (c.included >= 0) {
                // splice() appends an include's files contiguously, the file itself first.
                for (size_t f = c.included; f < d->files.size() && (f == static_cast<size_t>(c.included) || d->files[f].depth > 1); ++f)
                    files.push_back(d->files[f].path);
            }
        }
        ++item;
    }
    // What is missing from the whole deck (no TIME card yet) is reported at line
    // 1, column 1, where a card may stand too: the same check with a comment
    // line first tells the two apart (its deck-wide problems stay at line 1).
    std::vector<std::string> deckWide;
    bool lineOne = std::any_of(lines.begin(), lines.end(), [](const std::pair<int, int>& r) { return r.first == 1; });
    if (lineOne) {
        Document probe(*this);
        probe.items_.insert(probe.items_.begin(), makeComment("$"));
        Diagnostics shifted = probe.checkNow();
        for (const Diagnostic& g : shifted.all())
            if (g.loc.file == path_ && g.loc.line == 1) deckWide.push_back(g.message);
    }
    std::vector<Diagnostic> out;
    for (const Diagnostic& g : diags.all()) {
        bool here = g.loc.file == path_ && std::any_of(lines.begin(), lines.end(), [&](const std::pair<int, int>& r) {
            return g.loc.line >= r.first && g.loc.line < r.second;
        });
        if (here && g.loc.line == 1 && g.loc.column == 1 &&
            std::find(deckWide.begin(), deckWide.end(), g.message) != deckWide.end())
            here = false;
        if (here || std::find(files.begin(), files.end(), g.loc.file) != files.end()) out.push_back(g);
    }
    return out;
}

std::vector<std::string> Document::fieldErrors(const Item& card, int field, int index) const {
    Document probe(*this);
    Item c = card;
    if (static_cast<int>(c.fields.size()) <= field) c.fields.resize(field + 1);
    int at = index >= 0 && index < static_cast<int>(items_.size()) ? index : probe.add(c);
    if (index >= 0) probe.items_[at] = c;
    // (What is missing from the whole deck is reported at line 1, column 1: never at a field.)
    Diagnostics ignored;
    DeckPtr d = probe.deck(ignored);
    int item = 0;
    SourceLoc loc, cardLoc;
    bool found = false;
    for (const Card& k : d->cards) {
        if (k.file != 0) continue;
        while (item < static_cast<int>(probe.items_.size()) && !probe.items_[item].isCard()) ++item;
        if (item == at && field < static_cast<int>(k.fields.size())) {
            loc = k.fields[field].loc;
            cardLoc = k.loc;
            found = true;
            break;
        }
        ++item;
    }
    std::vector<std::string> out;
    if (!found) return out;
    // An error about the whole card (a duplicate key) stands at its column 1;
    // its subject names the field.
    Diagnostics diags = probe.checkNow();
    for (const Diagnostic& g : diags.all()) {
        if (g.severity != Severity::Error || g.loc.file != loc.file) continue;
        const bool atField = g.loc.line == loc.line && g.loc.column == loc.column;
        const bool wholeCard = g.loc.line == cardLoc.line && g.subject.card == c.name && g.subject.field == field;
        if (atField || wholeCard) out.push_back(g.message);
    }
    return out;
}

std::string Document::text() const {
    Diagnostics ignored;
    return writeDeck(*deck(ignored));
}

std::vector<CardEntry> Document::listing() const {
    Diagnostics ignored;
    DeckPtr d = deck(ignored);
    std::vector<CardEntry> out;
    int item = 0;
    for (const Card& c : d->cards) {
        CardEntry e{-1, d->files[c.file].path, c.name, c.name, c.file != 0};
        if (c.file == 0) {
            while (item < static_cast<int>(items_.size()) && !items_[item].isCard()) ++item;
            e.item = item++;
        }
        if (c.isText) e.summary += " " + c.text;
        std::vector<std::string> f;
        trimmedFields(c, f);
        for (const std::string& v : f) e.summary += " " + (v.empty() ? std::string("_") : v);
        out.push_back(std::move(e));
    }
    return out;
}

int Document::cardCount(const std::string& name) const {
    int n = 0;
    for (const Item& it : items_) n += it.isCard() && it.name == name;
    return n;
}

}  // namespace tt::setup
