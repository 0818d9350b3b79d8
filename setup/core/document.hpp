// The deck being edited: the lines of its top file as items (comments, blank
// lines, cards with raw field text) in order. It builds an in-memory tt::Deck
// (INCLUDEd files read from disk, read-only) so that the deck layer's own
// buildSpec, validate and writeDeck are used: what is saved is exactly what
// `treeset --rewrite` writes.
#pragma once
#include <string>
#include <vector>
#include "core/catalogue.hpp"
#include "deck/deck.hpp"
#include "util/diagnostics.hpp"
#include "model/spec.hpp"

namespace tt::setup {

struct Item {
    enum class Kind { Blank, Comment, Card } kind = Kind::Card;
    std::string name;                 // Card: upper-case name
    std::string text;                 // Comment: the line; text card: its text
    std::vector<std::string> fields;  // field card: raw values, "" = blank
    bool isCard() const { return kind == Kind::Card; }
};

Item makeCard(std::string name, std::vector<std::string> fields);
Item makeTextCard(std::string name, std::string text);
Item makeComment(std::string text);

// One card for listing: where it is, whether it may be edited, one line of text.
struct CardEntry {
    int item = -1;            // index into Document::items(), -1 for an included card
    std::string file;         // file holding it
    std::string name;
    std::string summary;      // "BODY 1 RIGID 2.0 ..." (normal form)
    bool readOnly = false;    // from an INCLUDEd file
};

class Document {
public:
    explicit Document(std::string path = "deck.dat") : path_(std::move(path)) {}
    // Reads an existing deck; false (and the errors in diags) when it cannot be read.
    bool load(Diagnostics& diags);
    const std::string& path() const { return path_; }
    const std::vector<Item>& items() const { return items_; }
    bool modified() const { return modified_; }
    void markSaved() { modified_ = false; }
    // What the file held when it was loaded or last saved ("" and false: no file then).
    const std::string& diskText() const { return diskText_; }
    bool hadFile() const { return hadFile_; }
    void markSaved(std::string written) { modified_ = false; diskText_ = std::move(written); hadFile_ = true; }

    // Inserts a card at the end of its section (after the last card of this
    // or an earlier section); returns its index.
    int add(Item card);
    // Inserts an item at `index` (comments that belong with the cards after them).
    int insert(int index, Item item);
    void replace(int index, Item card);
    void erase(int index);
    int copy(int index);     // duplicate placed right after the original
    // Card `entry` of listing() (an INCLUDEd one too) added to the top file, at
    // the end of its section; returns its item index (-1: no such card).
    int copyIntoDeck(int entry);

    // The cards added, copied or replaced since beginUnit(): the card (or the
    // cards one group of questions made) whose problems are shown at once.
    void beginUnit() { unit_.clear(); }
    const std::vector<int>& unit() const { return unit_; }

    // The document as a deck (top file in memory, INCLUDEs read from disk).
    DeckPtr deck(Diagnostics& diags) const;
    ModelSpec spec() const;                       // buildSpec, diagnostics dropped
    // buildSpec and tt::validate: every problem of the whole model.
    Diagnostics check() const;
    // buildSpec and tt::validate of the model as it stands, also while it is
    // still incomplete (no TIME card yet: validate runs all the same).
    Diagnostics checkNow() const;
    // The diagnostics of checkNow() located at the given items (and, for an
    // INCLUDE item, in the files it reads).
    std::vector<Diagnostic> problemsAt(const std::vector<int>& items) const;
    // The errors of checkNow() located at field `field` of the card `card`,
    // were it at item `index` (replacing the item there) or, with index -1,
    // added to the deck: the simulation's own checks on one answer.
    std::vector<std::string> fieldErrors(const Item& card, int field, int index = -1) const;
    std::string text() const;                     // writeDeck of deck()
    std::vector<CardEntry> listing() const;       // every card, included ones read-only
    int cardCount(const std::string& name) const;

private:
    std::string path_;
    std::vector<Item> items_;
    bool modified_ = false;
    std::string diskText_;
    bool hadFile_ = false;
    std::vector<int> unit_;
    void shifted(int at, int by);   // unit_ indexes after an insert (+1) or erase (-1) at `at`
};

// Rank of a card's section, for insertion order.
int sectionRank(const std::string& cardName);

}  // namespace tt::setup
