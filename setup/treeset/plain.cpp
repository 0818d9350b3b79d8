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

// Offers to replay a journal left by a killed session; the lines to replay.
std::vector<std::string> recovery(Asker& ui, Journal& journal) {
    if (!journal.recoverable()) {
        journal.clear();
        return {};
    }
    std::vector<std::string> lines = journal.lines();
    bool yes = askYesNo(ui, journal.path() + " holds " + std::to_string(lines.size()) +
                                " answers of an unfinished session; recover them?", true);
    journal.clear();
    return yes ? lines : std::vector<std::string>{};
}

}  // namespace

int plainMode(const std::string& path) {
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
    Journal journal(path);
    try {
        std::vector<std::string> replay = recovery(plain, journal);
        ReplayAsker replayer(plain, replay);
        JournalAsker ui(replayer, journal);
        Session session(doc, ui, &journal);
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
        std::cerr << "treeset: end of input before the save step: " << path << " not saved; answers kept in "
                  << journal.path() << " (run treeset again to recover them)\n";
        return 1;
    }
}
