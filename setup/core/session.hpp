// A setup session, UI-free: the journal of answers (so a killed session can
// be replayed), atomic saving with a .bak of the previous version, the review
// before saving, and the editor's menu (list, add, edit, delete, copy, run a
// section's wizard, check, run treetops, save, quit).
#pragma once
#include <deque>
#include <string>
#include <vector>
#include "core/document.hpp"
#include "core/question.hpp"

namespace tt::setup {

// NAME.journal: every answer line of the session, appended and flushed as typed.
class Journal {
public:
    explicit Journal(std::string deckPath);
    const std::string& path() const { return path_; }
    void append(const std::string& line);
    void clear();                               // after a save
    std::vector<std::string> lines() const;
    // A non-empty journal newer than the deck (or the deck does not exist).
    bool recoverable() const;
private:
    std::string path_, deck_;
};

// Records every line the inner Asker returns in the journal.
class JournalAsker : public Asker {
public:
    JournalAsker(Asker& inner, Journal& journal) : inner_(inner), journal_(journal) {}
    std::string line(const Question& q) override;
    void say(const std::string& t) override { inner_.say(t); }
    void error(const std::string& t) override { inner_.error(t); }
    void problem(const std::string& t) override { inner_.problem(t); }
private:
    Asker& inner_;
    Journal& journal_;
};

// Answers from a list first (a recovered journal), then from the inner Asker.
class ReplayAsker : public Asker {
public:
    ReplayAsker(Asker& inner, std::vector<std::string> lines) : inner_(inner), lines_(lines.begin(), lines.end()) {}
    std::string line(const Question& q) override;
    void say(const std::string& t) override { inner_.say(t); }
    void error(const std::string& t) override { inner_.error(t); }
    void problem(const std::string& t) override { inner_.problem(t); }
private:
    Asker& inner_;
    std::deque<std::string> lines_;
};

// Writes the document to a temporary file next to it and renames it over the
// deck, keeping the previous version as NAME.bak. Refuses to overwrite a file
// the deck includes. false and `why` on failure (the deck is then unchanged).
bool saveDeck(Document& doc, std::string& why);

// Every diagnostic of the whole model (buildSpec + validate), one per line.
std::vector<std::string> problems(const Document& doc, int* errors = nullptr);

// One diagnostic of the whole model and the card it points at (its number in
// Document::listing(), 1-based; 0 when it points at no card): what the check
// screens list, so that Enter (or "edit N") jumps to the card.
struct ProblemEntry {
    std::string text;
    int card = 0;
    bool readOnly = false;   // the card is in an INCLUDEd file
};
std::vector<ProblemEntry> problemEntries(const Document& doc, int* errors = nullptr, int* warnings = nullptr);

enum class Outcome { Saved, Quit };

class Session {
public:
    Session(Document& doc, Asker& ui, Journal* journal = nullptr) : doc_(doc), ui_(ui), journal_(journal) {}
    // A new deck: the guided setup, then review and save (or the menu).
    Outcome guided();
    // The editor's menu until save-and-quit or quit.
    Outcome menu();
    bool saved() const { return saved_; }
    // Review: list the problems, then offer to save; true when saved.
    bool review();
    // One menu command ("list", "add BODY", "edit 3" ...); false for quit.
    bool command(const std::string& cmd);
    // An existing deck just opened: the simulation's checks on the whole
    // model (buildSpec and validate, as treetops does), every problem with the
    // number of its card ("edit N" corrects it); nothing when it is valid.
    // Returns the number of errors.
    int openCheck();

private:
    void list();
    void runAndWait();
    bool save();
    int itemOf(const std::string& arg, bool forEdit);
    bool isIncluded(const std::string& arg) const;

    Document& doc_;
    Asker& ui_;
    Journal* journal_;
    bool saved_ = false;
};

}  // namespace tt::setup
