// The deck layer's public interface: read a deck (with INCLUDEs) into cards,
// type the cards into a ModelSpec, and write a deck back. The deck layer is the
// only code that knows columns and card names (../shared/spec/deck.md §1).
#pragma once
#include <memory>
#include <string>
#include <vector>
#include "util/diagnostics.hpp"
#include "model/spec.hpp"

namespace tt {

struct Deck;   // defined in deck/document.hpp: files, lines, comments, cards

struct DeckDeleter { void operator()(Deck*) const; };
using DeckPtr = std::unique_ptr<Deck, DeckDeleter>;

// Reads `path` and every INCLUDEd file. Syntax errors (bad characters, long
// lines, card names outside columns 1-8, more than six free fields on a line,
// continuation without a card or across an INCLUDE, include cycles or depth,
// unreadable files) go to `diags`. Blanks inside a value are reported by
// buildSpec, which knows the card and field. Always returns a deck (possibly partial).
DeckPtr readDeck(const std::string& path, Diagnostics& diags);

// Types every card into a ModelSpec: unknown cards, field syntax (integer, real,
// keyword, signal name), required and unused fields, too many fields, text-card
// syntax. Cross-card checks are model/validate's job.
ModelSpec buildSpec(const Deck& deck, Diagnostics& diags);

// The top file written back normalized (§1 "Writing never changes a value").
// Included files are never rewritten; INCLUDE cards stay as they were.
std::string writeDeck(const Deck& deck);

// Every file the deck read (the top file first), as canonical paths, so that
// the programs refuse to overwrite any of them.
std::vector<std::string> deckFiles(const Deck& deck);

}  // namespace tt
