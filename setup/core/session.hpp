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
// A crash (SIGSEGV, SIGABRT ...) appends a marker line naming the answer being
// handled, so that recovery can leave that answer out.
class Journal {
public:
    explicit Journal(std::string deckPath);
    const std::string& path() const { return path_; }
    void append(const std::string& line);
    void clear();                               // after a save
    std::vector<std::string> lines() const;     // the answers (crash markers left out)
    // A non-empty journal newer than the deck (or the deck does not exist).
    bool recoverable() const;
    // A journal with answers, whatever its age.
    bool pending() const;
    // The deck was written after the journal's last answer.
    bool deckNewer() const;
    // The number of the answer (1-based) treeset was handling when it
    // crashed, from the last crash marker; 0 when it did not crash.
    int crashedAt() const;
    // The journal becomes exactly these answers (atomically).
    bool reset(const std::vector<std::string>& answers);
    // Renamed to NAME.journal.old (NAME.journal.old.2 ... when taken); the new name.
    std::string keepAside();
    // No journal for this session (an old one is kept unread).
    void disable() { disabled_ = true; }
    bool disabled() const { return disabled_; }
    // false once an answer could not be written (a read-only folder).
    bool ok() const { return ok_; }
    // Crash markers: from now on a fatal signal appends one to this journal.
    void armCrashMarker();
private:
    std::string path_, deck_;
    bool disabled_ = false;
    bool ok_ = true;
};

// Counts the answers handed out (replayed or typed), for the crash marker.
void noteAnswer();
// Called by the crash handler before its message (the full screen gives the
// terminal back, so that the message is readable and the shell usable).
void setCrashCleanup(void (*cleanup)());

// How the answers of an unfinished session are treated at start.
enum class RecoverMode {
    Ask,       // a terminal: ask (all, all but the last, no)
    Recover,   // --recover: replay them (without the one that crashed)
    Fresh,     // --fresh: start afresh, the journal kept as NAME.journal.old
    Keep,      // not a terminal and neither option: keep the journal, do not recover
};

// The answers to replay from a journal left by an unfinished session; the
// journal is reset to them (or kept aside, or disabled for Keep). `note` is
// what to tell on stderr (Recover, Fresh, Keep); Ask asks through `ui`.
std::vector<std::string> recoverJournal(Asker& ui, Journal& journal, RecoverMode mode, std::string& note);

// Records every line the inner Asker returns in the journal.
class JournalAsker : public Asker {
public:
    // The first `held` answers are already in the journal (a recovery replays them).
    JournalAsker(Asker& inner, Journal& journal, size_t held = 0) : inner_(inner), journal_(journal), held_(held) {}
    std::string line(const Question& q) override;
    void say(const std::string& t) override { inner_.say(t); }
    void error(const std::string& t) override { inner_.error(t); }
    void problem(const std::string& t) override { inner_.problem(t); }
private:
    Asker& inner_;
    Journal& journal_;
    size_t held_;
};

// Says once, as soon as an answer could not be journalled, that the answers
// of this session are not kept (a read-only folder); never claims a journal.
class JournalNotice : public Asker {
public:
    JournalNotice(Asker& inner, const Journal& journal) : inner_(inner), journal_(journal) {}
    std::string line(const Question& q) override;
    void say(const std::string& t) override { inner_.say(t); }
    void error(const std::string& t) override { inner_.error(t); }
    void problem(const std::string& t) override { inner_.problem(t); }
private:
    Asker& inner_;
    const Journal& journal_;
    bool told_ = false;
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
// Refuses a read-only deck (its mode is kept); the new file keeps the old one's mode.
bool saveDeck(Document& doc, std::string& why);

// The file on disk is not what treeset loaded or last saved (changed by another program).
bool changedOnDisk(const Document& doc);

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

// Why a card cannot be added yet: its first field refers to something the
// model has none of (USERPAR without a USER block, SNOISE without a sensor);
// "" when it can.
std::string nothingToRefer(const CardInfo& card, const Document& doc);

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
