// treeset's plain question-and-answer mode: the core's questions line by line
// on stdin/stdout (each with its default in brackets, help on "?"), so that a
// model can be set up from a file of answers. Every answer is journalled; at
// EOF the deck is saved only if the user reached the save step.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <unistd.h>
#include "core/document.hpp"
#include "core/question.hpp"
#include "core/runner.hpp"
#include "core/session.hpp"

namespace fs = std::filesystem;
using namespace tt::setup;

namespace {

class PlainAsker : public Asker {
public:
    std::string line(const Question& q) override {
        std::cout << q.prompt << " [" << q.display() << "]: " << std::flush;
        std::string l;
        if (!std::getline(std::cin, l)) {
            std::cout << "\n";
            throw EndOfInput();
        }
        if (echo_) std::cout << l << "\n";
        return l;
    }
    void say(const std::string& t) override { std::cout << t << "\n"; }
    void error(const std::string& t) override { std::cout << "error: " << t << "\n"; }
private:
    bool echo_ = !isatty(STDIN_FILENO);   // a transcript when the answers come from a file
};

}  // namespace

int plainMode(const std::string& path, RecoverMode mode) {
    PlainAsker plain;
    Document doc(path);
    std::error_code ec;
    bool fresh = !fs::exists(path, ec);
    if (!fresh) {
        tt::Diagnostics diags;
        if (!doc.load(diags)) {
            diags.print(std::cerr);
            std::cerr << "treeset: error: cannot edit " << path << "\n";
            return 2;
        }
    }
    removeStaleRunCopies(path);
    Journal journal(path);
    try {
        // On a terminal the question is asked; on a pipe only --recover or --fresh decide.
        if (mode == RecoverMode::Ask && !isatty(STDIN_FILENO)) mode = RecoverMode::Keep;
        std::string note;
        std::vector<std::string> replay = recoverJournal(plain, journal, mode, note);
        if (!note.empty()) std::cerr << "treeset: " << note << "\n";
        journal.armCrashMarker();
        ReplayAsker replayer(plain, replay);
        JournalAsker ui(replayer, journal, replay.size());
        JournalNotice notice(ui, journal);
        Session session(doc, notice, &journal);
        if (!fresh) session.openCheck();
        Outcome o = fresh ? session.guided() : session.menu();
        if (o == Outcome::Quit && doc.modified()) std::cout << "quit without saving\n";
        journal.clear();
        return 0;
    } catch (const EndOfInput&) {
        if (!doc.modified() && fs::exists(path, ec)) {
            journal.clear();
            return 0;
        }
        std::cerr << "treeset: end of input before the save step: " << path << " not saved; ";
        if (journal.disabled() || !journal.ok())
            std::cerr << "this session's answers were not journalled (give them again)\n";
        else
            std::cerr << "answers kept in " << journal.path() << " (run treeset --recover to replay them)\n";
        return 1;
    }
}
