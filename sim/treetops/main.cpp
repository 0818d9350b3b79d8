// treetops: reads a deck, checks it, simulates it and writes the outputs of
// ../shared/spec/deck.md §8. Exit 0 success, 1 simulation or write failure, 2 deck/usage
// error, 128 + N when stopped by signal N (SIGINT 130, SIGTERM 143, SIGHUP 129).
#include <algorithm>
#include <chrono>
#include <csignal>
#include <ctime>
#include <fstream>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <cerrno>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>
#include "util/guard.hpp"
#include "deck/deck.hpp"
#include "deck/document.hpp"
#include "dyn/model.hpp"
#include "model/validate.hpp"
#include "lin/linearize.hpp"
#include "sim/report.hpp"
#include "sim/simulate.hpp"
#include "util/files.hpp"
#include "campaign.hpp"

extern char** environ;

namespace {

const char* kUsage =
    "usage: treetops DECK [-o PREFIX]   simulate DECK, write PREFIX.out/.csv (.lin/.m with LINEAR)\n"
    "       treetops --check DECK       validate DECK and print a model summary\n"
    "       treetops --plot DECK [-o P]  simulate, then plot every output into P.png (treeplot)\n"
    "       --progress: progress lines on stderr every second even when it is not a terminal;\n"
    "       --quiet: no progress at all\n"
    "       --no-sync: outputs renamed into place but not flushed to disk first (campaign cases)\n"
    "       treetops campaign SUBCOMMAND ...  parameter sweeps and Monte Carlo (treetops campaign --help)\n"
    "       treetops --help | --version\n"
    "PREFIX defaults to the deck's path without its extension.\n";

int usageError(const std::string& what) {
    std::cerr << "treetops: error: " << what << "\n" << kUsage;
    return 2;
}

// Progress on stderr. On a terminal a bar redrawn at every 0.1 % of the run
// ("\r[#####     ]  12.5%"; treeset's F3 reads it, setup/core/runner); on
// anything else a line now and then ("treetops: 12.5% done, t = 1.25 s"):
// every 10 s by default, every second with --progress; nothing with --quiet.
enum class ProgressMode { Auto, Lines, Quiet };

struct Progress {
    using Clock = std::chrono::steady_clock;
    ProgressMode mode = ProgressMode::Auto;
    bool terminal = ::isatty(2);
    double t0 = 0, tf = 0;
    int last = -1;
    Clock::time_point lastLine = Clock::now();
    void operator()(double f) {
        if (mode == ProgressMode::Quiet) return;
        const int permille = std::clamp(static_cast<int>(f * 1000), 0, 1000);
        if (permille == last) return;
        last = permille;
        if (terminal) return bar(permille);
        const auto every = std::chrono::seconds(mode == ProgressMode::Lines ? 1 : 10);
        const bool done = permille >= 1000 && mode == ProgressMode::Lines;
        if (!done && Clock::now() - lastLine < every) return;
        lastLine = Clock::now();
        std::fprintf(stderr, "treetops: %d.%d%% done, t = %g s of %g\n", permille / 10, permille % 10,
                     t0 + f * (tf - t0), tf);
    }
    void bar(int permille) const {
        const int w = 40, filled = permille * w / 1000;
        std::fprintf(stderr, "\r[%s%s] %3d.%d%%", std::string(filled, '#').c_str(),
                     std::string(w - filled, ' ').c_str(), permille / 10, permille % 10);
        if (permille >= 1000) std::fprintf(stderr, "\n");
    }
};

// SIGINT/SIGTERM/SIGHUP end the run after the current step (the outputs are
// written, marked incomplete); the exit status is then 128 + the signal.
volatile std::sig_atomic_t stopSignal = 0;
extern "C" void onStopSignal(int sig) { stopSignal = sig; }

void installSignalHandlers() {
    struct sigaction sa {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESTART;
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
        // a signal ignored on entry stays ignored (nohup, a background job's SIGINT)
        struct sigaction old {};
        if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
        ::sigaction(sig, &sa, nullptr);
    }
    // a file-size limit (ulimit -f) then shows as a write error naming the file
    std::signal(SIGXFSZ, SIG_IGN);
}

std::string signalName(int sig) {
    switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    }
    return "signal " + std::to_string(sig);
}

std::string utcNow() {
    const std::time_t now = std::time(nullptr);
    std::tm tm {};
    ::gmtime_r(&now, &tm);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return text;
}

// An earlier run's linear model, recognised by its first line.
bool isTreetopsLinearModel(const std::string& path) {
    std::ifstream in(path);
    std::string first;
    if (!std::getline(in, first)) return false;
    return first.rfind("TREETOPS linear model", 0) == 0 || first.rfind("% TREETOPS linear model", 0) == 0;
}

// An earlier run's .lin/.m that this run does not replace would pass for its
// own: remove them (only files Treetops wrote).
void removeStale(const std::vector<std::string>& paths) {
    for (const std::string& p : paths)
        if (isTreetopsLinearModel(p) && std::remove(p.c_str()) == 0)
            std::cerr << "treetops: removed " << p << " of an earlier run (this run writes none)\n";
}

// The outputs of a run: each written to a private temporary file (the .csv
// row by row as the rows are computed), all renamed together at the end, so
// the files of PREFIX are all of one run, or none is written.
struct RunOutputs {
    std::string csvPath, outPath, linPath, mPath;
    tt::AtomicFile csv, out, lin, m;

    std::string open(bool linear) {
        std::string err = csv.open(csvPath);
        if (err.empty()) err = out.open(outPath);
        if (err.empty() && linear) err = lin.open(linPath);
        if (err.empty() && linear) err = m.open(mPath);
        return err;
    }

    // Streams the rows to the .csv: memory stays bounded; stops on a signal.
    tt::Recorder recorder() {
        tt::Recorder r;
        r.keepRows = false;
        r.begin = [this](const std::vector<std::string>& names) { return csv.write(tt::csvHeader(names)); };
        r.row = [this](double t, const std::vector<double>& row) { return csv.write(tt::csvRow(t, row)); };
        r.stop = &stopSignal;
        r.stopCause = [] { return signalName(stopSignal) + " at " + utcNow(); };
        return r;
    }

    // The .out, whose tables are read back from the .csv one table at a time.
    std::string writeListing(const tt::History& hist, const std::string& head) {
        out.write(head);
        if (!tt::writeTables(hist, tt::csvRows(csv.temporary(), hist.names.size()),
                             [this](std::string_view text) { out.write(text); }))
            return "cannot read back " + csv.temporary() + " for the listing";
        return out.flush();
    }

    // Completes and renames every file; "" or the error, already reported.
    std::string finish(const tt::History& hist, const std::string& listingHead, const tt::LinearModel* lm,
                       const tt::ModelSpec& spec, const std::string& prefix) {
        csv.write(tt::csvIncomplete(hist));
        std::string err = csv.flush();
        if (err.empty()) err = writeListing(hist, listingHead);
        if (err.empty() && lm) err = lin.write(tt::linText(*lm, spec.title, tt::frequencyResponses(spec, *lm)));
        if (err.empty() && lm && lm->failure.empty()) err = m.write(tt::mText(*lm, spec.title));
        if (lm && !lm->failure.empty()) m.discard();   // a failed linearization has no .m
        std::vector<std::string> renamed;
        for (tt::AtomicFile* f : {&csv, &out, &lin, &m}) {
            if (!err.empty() || !f->isOpen()) continue;
            err = f->commit();
            if (err.empty()) renamed.push_back(f->target());
        }
        if (err.empty()) {
            // an earlier run's linear model must not pass for this run's
            if (!lm) removeStale({linPath, mPath});
            else if (!lm->failure.empty()) removeStale({mPath});
            return "";
        }
        std::cerr << "treetops: error: " << err << "\n";
        if (renamed.empty())
            std::cerr << "treetops: none of the run's outputs was written (free some space, or raise the file size "
                         "limit); the files of " << prefix << " from an earlier run are unchanged\n";
        else
            for (const std::string& f : renamed) std::cerr << "treetops: only " << f << " is of this run\n";
        return err;
    }
};

// Runs a program with an argument vector (never through a shell, so no name
// is ever interpreted); its exit status, or -1 when it could not run.
int runProgram(const std::vector<std::string>& args) {
    std::vector<std::string> copy = args;
    std::vector<char*> argv;
    for (std::string& a : copy) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

static int programMain(int argc, char** argv) {
    if (argc > 1 && std::string(argv[1]) == "campaign") return campaignMain(argc, argv);   // manual/campaigns.md
    std::string deckPath, prefix;
    bool check = false, plot = false;
    ProgressMode progressMode = ProgressMode::Auto;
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
        if (a == "--no-sync") {   // outputs renamed atomically but not fsynced (campaign cases)
            tt::setDurableWrites(false);
            continue;
        }
        if (a == "--progress" || a == "--quiet") {
            progressMode = a == "--quiet" ? ProgressMode::Quiet : ProgressMode::Lines;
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
    // --check runs nothing of the deck's USER libraries: it inspects them
    if (!diags.hasErrors())
        tt::checkController(spec, model, diags, check ? tt::UserLoading::InspectOnly : tt::UserLoading::Run);
    diags.print(std::cerr);
    if (diags.hasErrors()) return 2;
    std::string warnings;   // repeated in the listing
    for (const tt::Diagnostic& d : diags.all())
        if (d.severity == tt::Severity::Warning) warnings += d.format() + "\n";
    if (check) {
        tt::printSummary(spec, std::cout);
        return 0;
    }

    if (prefix.empty()) prefix = tt::outputPrefix(deckPath);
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
    progress.mode = progressMode;
    const tt::RunSettings settings = tt::runSettings(spec);
    progress.t0 = settings.t0;
    progress.tf = settings.tf;
    // LINEAR: linearize when the integration reaches TLIN (spec §7)
    tt::LinearModel lin;
    bool linDone = false;
    tt::StateHook hook;
    if (spec.linear) {
        hook.at = spec.linear->tlin;
        hook.call = [&](tt::Plant& plant, double t, const std::vector<double>& y) {
            lin = tt::linearize(plant, t, y);
            linDone = true;
        };
    }
    RunOutputs files;
    files.csvPath = csvPath;
    files.outPath = outPath;
    files.linPath = linPath;
    files.mPath = mPath;
    if (const std::string err = files.open(spec.linear.has_value()); !err.empty()) {
        std::cerr << "treetops: error: " << err << "\n";
        return 1;
    }
    installSignalHandlers();
    const tt::History hist = tt::simulate(spec, model, [&](double f) { progress(f); }, hook, files.recorder());
    if (spec.linear && !linDone) {
        lin.tlin = spec.linear->tlin;
        lin.failure = "the simulation stopped before TLIN";
    }
    const std::string listingHead = tt::listingHead(*deck, spec, model, hist.controllerListing, "", warnings);
    if (const std::string err = files.finish(hist, listingHead, spec.linear ? &lin : nullptr, spec, prefix); !err.empty())
        return 1;
    if (spec.linear && !lin.failure.empty())
        std::cerr << "treetops: linearization failed: " << lin.failure << "\n";
    // (a signal after the last row leaves a complete run: it is reported as such)
    if (stopSignal != 0 && !hist.complete) {
        std::cerr << "treetops: " << hist.failCause << ": stopped at t = " << hist.failTime << "\n"
                  << "treetops: the rows computed so far are in " << csvPath << " and " << outPath
                  << " (marked incomplete)\n";
        return 128 + stopSignal;
    }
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
        // "--": a PREFIX starting with '-' is a file name, not an option
        const std::vector<std::string> args{treeplot, "-o", prefix + ".png", "--", csvPath, "ALL"};
        if (runProgram(args) != 0) std::cerr << "treetops: warning: the plot failed: " << treeplot << " " << csvPath << " ALL -o " << prefix << ".png\n";
        else std::cerr << "treetops: plotted " << prefix << ".png\n";
    }
    std::cerr << "treetops: wrote " << outPath << " and " << csvPath
              << (spec.linear && lin.failure.empty() ? " and " + linPath + " and " + mPath : std::string()) << "\n";
    if (spec.linear && !lin.failure.empty()) return 1;
    return 0;
}

// Whatever is thrown ends the program with a message and a documented status.
int main(int argc, char** argv) {
    return tt::guardedMain("treetops", [&] { return programMain(argc, argv); });
}
