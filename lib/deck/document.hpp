// The deck as a document: every file read, every line of it (comments and
// blank lines included), and the cards sliced into raw fields. The reader
// (deck/reader.cpp) builds it, the spec builder types it, the writer
// (deck/writer.cpp) prints its top file back. See ../shared/spec/deck.md §1.
#pragma once
#include <string>
#include <vector>
#include "deck/deck.hpp"
#include "util/diagnostics.hpp"

namespace tt {

// Six fields per line, each 12 columns wide in fixed format (§1).
inline constexpr int kFieldsPerLine = 6;
inline constexpr int kFieldWidth = 12;
inline constexpr int kNameWidth = 8;
inline constexpr int kFixedWidth = kNameWidth + kFieldsPerLine * kFieldWidth;  // 80

// Size limits (manual/limits.md §8, deck reference): checked before anything is
// allocated or counted from them.
inline constexpr int kMaxSSSize = 1000;          // SS NX, NU, NY
inline constexpr int kMaxTFDegree = 100;         // TF/ZTF NNUM, NDEN
inline constexpr int kMaxUserSize = 1000;        // USER NIN, NOUT, NSTATE
// The reader's limits: one line, one file, the whole deck with its INCLUDEs.
inline constexpr long kMaxLineBytes = 4096;
inline constexpr long kMaxFileBytes = 64L << 20;
inline constexpr long kMaxDeckBytes = 256L << 20;
inline constexpr long kMaxDeckLines = 4000000;
inline constexpr int kMaxIncludedFiles = 1000;   // INCLUDEs read, a file read twice counting twice

enum class LineKind {
    Blank,         // empty or only blanks
    Comment,       // '$' in column 1
    Card,          // first line of a card (field or text card)
    Continuation,  // '+' in column 1
    Bad,           // a line the reader could not use (an error was reported)
};

struct Line {
    LineKind kind = LineKind::Blank;
    std::string text;   // raw text without the line ending
    int number = 0;     // 1-based line number in its file
    int card = -1;      // index into Deck::cards for Card/Continuation lines
    int part = 0;       // 0 for the card's first line, k for its k-th continuation
    bool freeField = false;  // the line was written in free-field form
};

struct DeckFile {
    std::string path;        // as given / as composed from the including file
    std::string canonical;   // canonical path (empty when unreadable)
    int depth = 0;           // 0 for the top file
    std::vector<Line> lines;
};

// One field slot: its raw text with surrounding blanks removed ("" = blank).
struct Field {
    std::string text;
    SourceLoc loc;           // first column of the field
};

struct Card {
    std::string name;        // upper case
    SourceLoc loc;           // column 1 of the card's first line
    int file = 0;            // index into Deck::files
    bool isText = false;     // TITLE, INCLUDE, USERLIB
    std::string text;        // text of a text card (trimmed)
    SourceLoc textLoc;       // first column of that text
    std::vector<Field> fields;   // kFieldsPerLine per line, blanks padded
    int lineCount = 1;       // first line + continuations
    bool bad = false;        // a line of it had a syntax error (already reported)
    int included = -1;       // INCLUDE: index of the file it read, -1 if none
};

struct Deck {
    std::vector<DeckFile> files;   // files[0] is the top file
    std::vector<Card> cards;       // in reading order, INCLUDEs expanded in place
};

// True for the cards whose content is free text (no fields, no continuation).
bool isTextCard(const std::string& upperName);

}  // namespace tt
