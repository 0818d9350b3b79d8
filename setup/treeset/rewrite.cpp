// treeset --rewrite IN [OUT]: reads a deck and writes its top file back in
// normal form (../shared/spec/deck.md §1 "Writing never changes a value").
// Exit 0 on success, 2 for a deck or usage error (then nothing is written).
#include <filesystem>
#include <iostream>
#include <string>
#include "deck/deck.hpp"
#include "util/files.hpp"

namespace fs = std::filesystem;

namespace {

std::string canonicalOf(const std::string& path) {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
    return ec ? path : p.string();
}

}  // namespace

int rewriteDeck(int argc, char** argv) {
    // argv[0] is the program, argv[1] "--rewrite".
    if (argc < 3 || argc > 4) {
        std::cerr << "usage: treeset --rewrite IN [OUT]   write deck IN back in normal form (to OUT or stdout)\n";
        return 2;
    }
    std::string in = argv[2];
    tt::Diagnostics diags;
    tt::DeckPtr deck = tt::readDeck(in, diags);
    tt::buildSpec(*deck, diags);
    if (diags.hasErrors()) {
        diags.print(std::cerr);
        return 2;
    }
    std::string text = tt::writeDeck(*deck);
    if (argc == 3) {
        diags.print(std::cerr);
        std::cout << text;
        return std::cout.good() ? 0 : 2;
    }
    std::string out = argv[3];
    std::string outCanonical = canonicalOf(out);
    for (const std::string& f : tt::deckFiles(*deck)) {
        if (f == outCanonical) {
            std::cerr << "treeset: error: " << out << " would overwrite the deck or a file it includes\n";
            return 2;
        }
    }
    diags.print(std::cerr);
    // Atomically: the final name never holds a half-written deck.
    std::string why = tt::writeFileAtomic(out, text);
    if (!why.empty()) {
        std::cerr << "treeset: error: " << out << " not written: " << why << "\n";
        return 2;
    }
    return 0;
}
