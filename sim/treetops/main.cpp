// treetops: reads a deck, checks it, simulates it and writes the outputs of
// ../shared/spec/deck.md §8. Exit 0 success, 1 simulation failure, 2 deck/usage error.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <unistd.h>
#include "deck/deck.hpp"
#include "deck/document.hpp"
#include "dyn/model.hpp"
#include "model/validate.hpp"
#include "lin/linearize.hpp"
#include "sim/report.hpp"
#include "sim/simulate.hpp"
#include "util/files.hpp"
#include "campaign.hpp"

namespace {

const char* kUsage =
    "usage: treetops DECK [-o PREFIX]   simulate DECK, write PREFIX.out/.csv (.lin/.m with LINEAR)\n"
    "       treetops --check DECK       validate DECK and print a model summary\n"
    "       treetops --plot DECK [-o P]  simulate, then plot every output into P.png (treeplot)\n"
    "       treetops campaign SUBCOMMAND ...  parameter sweeps and Monte Carlo (treetops campaign --help)\n"
    "       treetops --help | --version\n"
    "PREFIX defaults to the deck's path without its extension.\n";

int usageError(const std::string& what) {
    std::cerr << "treetops: error: " << what << "\n" << kUsage;
    return 2;
}

std::string defaultPrefix(const std::string& deck) {
    const size_t slash = deck.find_last_of('/');
    const size_t dot = deck.find_last_of('.');
    if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) return deck.substr(0, dot);
    return deck;
}

// A text progress bar on stderr, only when it is a terminal: redrawn at every
// 0.1 % of the run ("\r[#####     ]  12.5%"; treeset's F3 reads it, setup/core/runner).
struct Progress {
    bool on = ::isatty(2);
    int last = -1;
    void operator()(double f) {
        if (!on) return;
        const int permille = std::clamp(static_cast<int>(f * 1000), 0, 1000);
        if (permille == last) return;
        last = permille;
        const int w = 40, filled = permille * w / 1000;
        std::fprintf(stderr, "\r[%s%s] %3d.%d%%", std::string(filled, '#').c_str(),
                     std::string(w - filled, ' ').c_str(), permille / 10, permille % 10);
        if (permille >= 1000) std::fprintf(stderr, "\n");
    }
};

}  // namespace

int main(int argc, char** argv) {
    if (argc > 1 && std::string(argv[1]) == "campaign") return campaignMain(argc, argv);   // manual/campaigns.md
    std::string deckPath, prefix;
    bool check = false, plot = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--help" || a == "-h") {
            std::cout << kUsage;
            return 0;
        }
        if (a == "--version") {
            std::cout << "treetops 0.1\n";
            return 0;
        }
        if (a == "--check") {
            check = true;
            continue;
        }
        if (a == "--plot") {
            plot = true;
            continue;
        }
        if (a == "-o") {
            if (i + 1 >= argc) return usageError("-o needs a PREFIX");
            prefix = argv[++i];
            continue;
        }
        if (!a.empty() && a[0] == '-') return usageError("unknown option " + a);
        if (!deckPath.empty()) return usageError("more than one deck given");
        deckPath = a;
    }
    if (deckPath.empty()) return usageError("no deck given");

    tt::Diagnostics diags;
    tt::DeckPtr deck = tt::readDeck(deckPath, diags);
    tt::ModelSpec spec = tt::buildSpec(*deck, diags);
    tt::validateBuilt(spec, diags);
    tt::Model model;
    if (!diags.hasErrors()) model = tt::buildModel(spec, diags);
    if (!diags.hasErrors()) tt::checkController(spec, model, diags);
    diags.print(std::cerr);
    if (diags.hasErrors()) return 2;
    std::string warnings;   // repeated in the listing
    for (const tt::Diagnostic& d : diags.all())
        if (d.severity == tt::Severity::Warning) warnings += d.format() + "\n";
    if (check) {
        tt::printSummary(spec, std::cout);
        return 0;
    }

    if (prefix.empty()) prefix = defaultPrefix(deckPath);
    const std::string outPath = prefix + ".out", csvPath = prefix + ".csv";
    const std::string linPath = prefix + ".lin", mPath = prefix + ".m";
    // The folder of the outputs must exist and be writable: say so before a long run.
    {
        namespace fs = std::filesystem;
        const fs::path dir = fs::path(outPath).parent_path().empty() ? fs::path(".") : fs::path(outPath).parent_path();
        std::error_code ec;
        std::string why;
        if (!fs::is_directory(dir, ec)) why = "there is no folder " + dir.string() + " (create it, or choose another PREFIX with -o)";
        else if (::access(dir.c_str(), W_OK) != 0) why = "the folder " + dir.string() + " is not writable (choose another PREFIX with -o)";
        if (!why.empty()) {
            std::cerr << "treetops: error: cannot write " << outPath << ": " << why << "\n";
            return 2;
        }
    }
    std::vector<std::string> targets{outPath, csvPath};
    if (spec.linear) targets.insert(targets.end(), {linPath, mPath});   // written only for a LINEAR card
    for (const std::string& target : targets)
        for (const std::string& in : tt::deckFiles(*deck))
            if (tt::canonicalTarget(target) == in) {
                std::cerr << "treetops: error: output file " << target << " would overwrite the deck file " << in
                          << "; choose another PREFIX with -o\n";
                return 2;
            }

    Progress progress;
    // LINEAR: linearize when the integration reaches TLIN (spec §7)
    tt::LinearModel lin;
    bool linDone = false;
    tt::StateHook hook;
    if (spec.linear) {
        hook.at = spec.linear->tlin;
        hook.call = [&](tt::Plant& plant, double t, const std::vector<double>& y) {
            lin = tt::linearize(spec, plant, t, y);
            linDone = true;
        };
    }
    const tt::History hist = tt::simulate(spec, model, [&](double f) { progress(f); }, hook);
    if (spec.linear && !linDone) {
        lin.tlin = spec.linear->tlin;
        lin.failure = "the simulation stopped before TLIN";
    }
    std::string err = tt::writeFileAtomic(csvPath, tt::csvText(hist));
    if (err.empty()) err = tt::writeFileAtomic(outPath, tt::listingText(*deck, spec, model, hist, "", warnings));
    if (err.empty() && spec.linear) {
        err = tt::writeFileAtomic(linPath, tt::linText(lin, spec.title, tt::frequencyResponses(spec, lin)));
        if (err.empty() && lin.failure.empty()) err = tt::writeFileAtomic(mPath, tt::mText(lin, spec.title));
    }
    if (!err.empty()) {
        std::cerr << "treetops: error: " << err << "\n";
        return 1;
    }
    if (spec.linear && !lin.failure.empty())
        std::cerr << "treetops: linearization failed: " << lin.failure << "\n";
    if (!hist.complete) {
        std::cerr << "treetops: simulation failed at t = " << hist.failTime << ": " << hist.failCause << "\n"
                  << "treetops: the rows computed so far are in " << csvPath << " and " << outPath << "\n";
        return 1;
    }
    if (plot) {
        // the standard plots of a run: every output, grouped in panels, by treeplot
        std::error_code ec;
        const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
        const std::string treeplot = ec ? std::string("treeplot") : (self.parent_path() / "treeplot").string();
        const std::string cmd = "'" + treeplot + "' '" + csvPath + "' ALL -o '" + prefix + ".png'";
        if (std::system(cmd.c_str()) != 0) std::cerr << "treetops: warning: the plot failed: " << cmd << "\n";
        else std::cerr << "treetops: plotted " << prefix << ".png\n";
    }
    std::cerr << "treetops: wrote " << outPath << " and " << csvPath
              << (spec.linear && lin.failure.empty() ? " and " + linPath + " and " + mPath : std::string()) << "\n";
    if (spec.linear && !lin.failure.empty()) return 1;
    return 0;
}
