// libFuzzer target for the deck layer (../../shared/spec/deck.md §1) and past it:
//   readDeck -> buildSpec -> validate (when no errors so far) -> writeDeck,
// and, for a deck without syntax errors (readDeck + buildSpec clean), the
// round-trip rule "reading a written deck and writing it again gives the same
// bytes": write(read(write(x))) == write(x). A violation aborts. A deck that
// also validates clean goes on: buildModel, the controller build (checkController,
// USER blocks through the fixture library userctl/pd_user.so), and a short
// simulation (at most 20 print rows and kSimBudget integrator steps, models of
// at most 30 speeds) with its linearization when the deck asks for one.
//
// Input layout: the bytes before the first NUL are the top deck (deck.dat);
// the bytes after it, if any, are written to part.dat, which the top deck may
// INCLUDE. Both live in a private temporary folder (unique per process) that
// is also the working directory, pre-filled with the sample decks and the
// include helpers of tests/bad (inc/...), so INCLUDE cards have real targets.
// An input whose INCLUDE card names an absolute path or contains ".." is
// skipped — except the special files the reader must refuse without reading
// them: /dev/zero, /dev/urandom, /dev/null and the FIFO "pipe" in the folder.
// A USERLIB card must name the fixture userctl/pd_user.so and its entry pd_user
// (any other library would run its code, which is not under test here).
//
// Build and run: tests/fuzz/run.sh SECONDS. To replay inputs, give absolute
// paths (the working directory changes before libFuzzer reads its arguments):
//   TT_FUZZ_VERBOSE=1 build-fuzz/deck_fuzzer $PWD/tests/fuzz/crashes/crash-...
// prints each input's diagnostics and written deck.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <unistd.h>
#include <sys/stat.h>
#include "deck/deck.hpp"
#include "dyn/model.hpp"
#include "lin/linearize.hpp"
#include "model/validate.hpp"
#include "sim/simulate.hpp"

#ifndef TT_FUZZ_ROOT
#define TT_FUZZ_ROOT "."
#endif

namespace fs = std::filesystem;

namespace {

std::string gDir;   // the private folder (also the cwd)

void removeDir() {
    if (gDir.empty()) return;
    std::error_code ec;
    fs::remove_all(gDir, ec);
}

void copyInto(const fs::path& from, const fs::path& to) {
    std::error_code ec;
    if (!fs::exists(from, ec)) return;
    fs::copy(from, to, fs::copy_options::recursive | fs::copy_options::skip_existing, ec);
}

bool writeFile(const std::string& path, std::string_view content) {
    FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return false;
    bool ok = std::fwrite(content.data(), 1, content.size(), f) == content.size();
    ok = std::fclose(f) == 0 && ok;
    return ok;
}

// True when some line is an INCLUDE card whose path could leave the folder.
// Mirrors the reader: card name from column 1 (case-insensitive), optional
// free-field comma, text after the leading blanks. Conservative: any ".." on
// such a line, or a path starting with '/', rejects the input.
bool unsafeInclude(std::string_view text) {
    size_t start = 0;
    while (start <= text.size()) {
        size_t nl = text.find('\n', start);
        size_t end = nl == std::string_view::npos ? text.size() : nl;
        std::string_view line = text.substr(start, end - start);
        if (line.size() >= 7) {
            bool inc = true;
            static const char kName[] = "INCLUDE";
            for (int k = 0; k < 7; ++k)
                if ((line[k] & ~0x20) != kName[k]) { inc = false; break; }
            if (inc) {
                std::string_view path = line.substr(7);
                while (!path.empty() && (path.front() == ' ' || path.front() == ',')) path.remove_prefix(1);
                while (!path.empty() && path.back() == ' ') path.remove_suffix(1);
                if (path == "/dev/zero" || path == "/dev/urandom" || path == "/dev/null" || path == "pipe") {
                    if (nl == std::string_view::npos) break;
                    start = nl + 1;
                    continue;   // special files the reader must refuse quickly
                }
                if (line.find("..") != std::string_view::npos) return true;
                size_t p = 7;
                while (p < line.size() && (line[p] == ' ' || line[p] == ',')) ++p;
                if (p < line.size() && (line[p] == '/' || line[p] == '~')) return true;
                // Any other byte may follow the name in column 8 (e.g. "INCLUDEX/...");
                // reject a '/' anywhere before the first blank-free path character too.
                if (line.find("/dev") != std::string_view::npos ||
                    line.find("/proc") != std::string_view::npos ||
                    line.find("/sys") != std::string_view::npos) return true;
            }
        }
        if (nl == std::string_view::npos) break;
        start = nl + 1;
    }
    return false;
}

// True when a USERLIB line names anything but the fixture library and entry.
bool unsafeUserLib(std::string_view text) {
    size_t start = 0;
    while (start <= text.size()) {
        size_t nl = text.find('\n', start);
        size_t end = nl == std::string_view::npos ? text.size() : nl;
        std::string_view line = text.substr(start, end - start);
        bool lib = line.size() >= 7;
        static const char kName[] = "USERLIB";
        for (int k = 0; lib && k < 7; ++k)
            if ((line[k] & ~0x20) != kName[k]) lib = false;
        if (lib) {
            const size_t at = line.find("userctl/pd_user.so");
            if (at == std::string_view::npos || line.find("..") != std::string_view::npos) return true;
            std::string_view rest = line.substr(at + 18);
            while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
            while (!rest.empty() && rest.back() == ' ') rest.remove_suffix(1);
            if (rest != "pd_user") return true;
            if (line.substr(0, at).find('/') != std::string_view::npos) return true;
        }
        if (nl == std::string_view::npos) break;
        start = nl + 1;
    }
    return false;
}

// Thrown from the progress callback when a simulation exceeds its step budget
// (thrown between integrator steps, never through GSL).
struct Budget {};
constexpr long kSimBudget = 2000;

// Builds the model and controller of a clean deck and runs it briefly.
void runModel(tt::ModelSpec spec) {
    tt::Diagnostics d;
    tt::Model model = tt::buildModel(spec, d);
    if (d.hasErrors()) return;
    tt::checkController(spec, model, d);
    if (d.hasErrors() || model.ns > 30 || !spec.time) return;
    tt::TimeSpec& t = *spec.time;
    t.tf = std::min(t.tf, t.t0 + 20 * t.printdt);   // at most 20 rows
    if (spec.linear) spec.linear->tlin = std::min(std::max(spec.linear->tlin, t.t0), t.tf);
    long calls = 0;
    tt::StateHook hook;
    if (spec.linear) {
        hook.at = spec.linear->tlin;
        hook.call = [&](tt::Plant& plant, double at, const std::vector<double>& y) {
            tt::LinearModel lm = tt::linearize(plant, at, y);
            (void)tt::linText(lm, spec.title, tt::frequencyResponses(spec, lm));
        };
    }
    try {
        (void)tt::simulate(spec, model, [&](double) { if (++calls > kSimBudget) throw Budget{}; }, hook);
    } catch (const Budget&) {
    }
}

[[noreturn]] void fail(const char* what, const std::string& a, const std::string& b) {
    std::fprintf(stderr, "deck_fuzzer: %s\n--- first ---\n%s\n--- second ---\n%s\n--- end ---\n",
                 what, a.c_str(), b.c_str());
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    std::string root = TT_FUZZ_ROOT;
    if (const char* r = std::getenv("TT_FUZZ_ROOT")) root = r;
    root = fs::absolute(root).string();
    std::string tmpl = (fs::temp_directory_path() / "tt-deck-fuzz-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) {
        std::perror("deck_fuzzer: mkdtemp");
        std::exit(1);
    }
    gDir = tmpl;
    std::atexit(removeDir);
    // Include targets: tests/bad (with inc/, whose files include ../*.dat),
    // the hand-written good decks, the sample decks.
    copyInto(fs::path(root) / "tests/bad", gDir);
    copyInto(fs::path(root) / "tests/decks/good", gDir);
    copyInto(fs::path(root) / "data/userctl", fs::path(gDir) / "userctl");   // the fixture USER library
    (void)::mkfifo((fs::path(gDir) / "pipe").c_str(), 0600);                 // INCLUDE pipe must not block
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(fs::path(root) / "data", ec))
        if (e.path().extension() == ".dat") copyInto(e.path(), fs::path(gDir) / e.path().filename());
    if (chdir(gDir.c_str()) != 0) {
        std::perror("deck_fuzzer: chdir");
        std::exit(1);
    }
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    std::string_view in(reinterpret_cast<const char*>(data), size);
    size_t nul = in.find('\0');
    std::string_view top = in.substr(0, nul);
    std::string_view part = nul == std::string_view::npos ? std::string_view() : in.substr(nul + 1);
    if (unsafeInclude(top) || unsafeInclude(part) || unsafeUserLib(top) || unsafeUserLib(part))
        return -1;   // not kept in the corpus

    std::remove("w1.dat");
    std::remove("part.dat");
    if (!writeFile("deck.dat", top)) std::abort();
    if (nul != std::string_view::npos && !writeFile("part.dat", part)) std::abort();

    tt::Diagnostics diags;
    tt::DeckPtr deck = tt::readDeck("deck.dat", diags);
    if (!deck) std::abort();
    tt::ModelSpec spec = tt::buildSpec(*deck, diags);
    bool syntaxClean = !diags.hasErrors();
    if (syntaxClean) tt::validate(spec, diags);
    std::string once = tt::writeDeck(*deck);
    (void)tt::deckFiles(*deck);
    std::string listing;
    for (const tt::Diagnostic& d : diags.all()) listing += d.format();   // exercise formatting

    static const bool verbose = std::getenv("TT_FUZZ_VERBOSE") != nullptr;
    if (verbose) {
        for (const tt::Diagnostic& d : diags.all()) std::fprintf(stderr, "%s\n", d.format().c_str());
        std::fprintf(stderr, "deck_fuzzer: %s; written:\n%s", syntaxClean ? "syntax clean, round trip checked"
                     : "syntax errors, no round trip", once.c_str());
    }
    if (!syntaxClean) return 0;

    // Round trip: the written deck reads without syntax errors, validates the
    // same way (values unchanged), and writes back to the same bytes.
    if (!writeFile("w1.dat", once)) std::abort();
    tt::Diagnostics diags2;
    tt::DeckPtr deck2 = tt::readDeck("w1.dat", diags2);
    tt::ModelSpec spec2 = tt::buildSpec(*deck2, diags2);
    if (diags2.hasErrors()) {
        std::string why;
        for (const tt::Diagnostic& d : diags2.all()) why += d.format() + "\n";
        fail("the written deck of a deck without syntax errors has errors", once, why);
    }
    tt::validate(spec2, diags2);
    if (diags2.errorCount() != diags.errorCount() || diags2.warningCount() != diags.warningCount()) {
        std::string a, b;
        for (const tt::Diagnostic& d : diags.all()) a += d.format() + "\n";
        for (const tt::Diagnostic& d : diags2.all()) b += d.format() + "\n";
        fail("validate judges the written deck differently from the original", a + "\n" + once, b);
    }
    std::string twice = tt::writeDeck(*deck2);
    if (twice != once) fail("write(read(write(x))) != write(x)", once, twice);
    if (diags.errorCount() == 0) runModel(std::move(spec));
    return 0;
}
