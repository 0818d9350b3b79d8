// treeset: the interactive setup program (../shared/design.md).
//   treeset [--plain] DECK        guided setup of a new deck, or edit an existing one
//   treeset --rewrite IN [OUT]    write a deck back in normal form (rewrite.cpp)
// The questions come from the UI-free core (setup/core); plain mode (plain.cpp)
// asks them line by line, and is used when stdin is not a terminal; on a
// terminal the full-screen interface (curses_ui.cpp) asks them.
#include <cstring>
#include <iostream>
#include <string>
#include <unistd.h>
#include "core/session.hpp"

int rewriteDeck(int argc, char** argv);
int plainMode(const std::string& path, tt::setup::RecoverMode mode);
int cursesMode(const std::string& path, tt::setup::RecoverMode mode);   // curses_ui.cpp
bool cursesCanDrive(std::string& why);                                   // term_check.cpp

namespace {

constexpr const char* kUsage =
    "usage: treeset [--plain] [--recover|--fresh] DECK   set up a new deck or edit DECK\n"
    "       treeset --rewrite IN [OUT]    write deck IN back in normal form (to OUT or stdout)\n"
    "  --recover  replay the answers of an unfinished session (DECK.journal) without asking\n"
    "  --fresh    start afresh, the unfinished session's journal kept as DECK.journal.old\n";

}  // namespace

int main(int argc, char** argv) {
    if (argc >= 2 && std::strcmp(argv[1], "--rewrite") == 0) return rewriteDeck(argc, argv);
    bool plain = false;
    tt::setup::RecoverMode mode = tt::setup::RecoverMode::Ask;
    std::string deck;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "--plain") plain = true;
        else if (a == "--recover" || a == "--fresh") {
            auto m = a == "--recover" ? tt::setup::RecoverMode::Recover : tt::setup::RecoverMode::Fresh;
            if (mode != tt::setup::RecoverMode::Ask && mode != m) {
                std::cerr << "treeset: error: --recover and --fresh exclude each other: give one\n" << kUsage;
                return 2;
            }
            mode = m;
        }
        else if (a == "--help" || a == "-h") { std::cout << kUsage; return 0; }
        else if (a.size() > 1 && a[0] == '-') { std::cerr << "treeset: error: unknown option " << a << "\n" << kUsage; return 2; }
        else if (deck.empty()) deck = a;
        else { std::cerr << kUsage; return 2; }
    }
    if (deck.empty()) {
        std::cerr << kUsage;
        return 2;
    }
    // The full-screen interface on a terminal; plain questions on a pipe or with --plain.
    if (!plain && isatty(STDIN_FILENO) && isatty(STDOUT_FILENO)) {
        std::string why;
        if (cursesCanDrive(why)) return cursesMode(deck, mode);
        std::cerr << "treeset: " << why << ": plain questions instead of the full screen (set TERM, e.g. "
                     "TERM=xterm, for the full screen; --plain asks for this mode)\n";
    }
    return plainMode(deck, mode);
}
