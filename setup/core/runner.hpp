// Running treetops on the model from inside treeset, without waiting for it:
// the model as it stands (saved or not) is written to a copy in the deck's
// folder (so that INCLUDE and USERLIB paths still hold), treetops runs on the
// copy as a child process with its output files at the deck's own prefix
// (DECK.out, DECK.csv, and DECK.lin, DECK.m with LINEAR: what `treetops DECK`
// writes), and the copy is removed when the run ends. The child's stderr is a
// pseudo-terminal, so treetops prints its progress bar (sim/treetops/main.cpp:
// "\r[####    ]  42.3%", redrawn at every 0.1 % of the run, also between
// print times), which poll() reads. UI-free: the curses screen polls it
// between keys, plain mode waits for it.
#pragma once
#include <chrono>
#include <optional>
#include <string>
#include <sys/types.h>
#include <vector>
#include "core/document.hpp"

namespace tt::setup {

// What treetops printed, split into message lines, and the last progress
// fraction seen (-1 when none). `partial` keeps an unfinished line between calls.
struct RunOutput {
    std::vector<std::string> lines;
    double fraction = -1;
    std::string partial;
    // Adds raw bytes of the child's output: progress bars (a "\r[###  ] NN.N%"
    // segment) update `fraction`, the rest becomes lines.
    void feed(const std::string& bytes);
    void finish();   // the last line without its newline
};

// The treetops next to the running program (/proc/self/exe).
std::string treetopsNextToMe();

class Run {
public:
    enum class State { Idle, Running, Done };
    Run() = default;
    ~Run();   // a run still going is cancelled (killed) and its copy removed
    Run(const Run&) = delete;
    Run& operator=(const Run&) = delete;

    // Starts `program` on the document; false and `why` when it cannot start.
    bool start(const Document& doc, const std::string& program, std::string& why);
    // Reads what the child printed and reaps it when it has ended; true when
    // anything changed (new output, a new progress value, the end).
    bool poll();
    // Stops the run: SIGTERM to its process group, SIGKILL a second later.
    void cancel();
    State state() const { return state_; }
    bool running() const { return state_ == State::Running; }

    double elapsed() const;                 // seconds since start (until the end when done)
    double fraction() const { return out_.fraction; }
    double t0() const { return t0_; }
    double tf() const { return tf_; }
    // "t = 0.846 of 2 s (42.3%), 1.4 s elapsed" (no t before the first progress bar).
    std::string progress() const;
    int exitCode() const { return exit_; }   // 0, 1, 2 as treetops; 128+signal; -1 not started
    bool cancelled() const { return cancelled_; }
    const std::vector<std::string>& messages() const { return out_.lines; }
    // One line: "finished: exit 0 (ok), 1.3 s" / "failed: exit 1 ..." / "cancelled after 2 s".
    std::string status() const;
    // The result: status, the first error lines, where the output files are.
    std::vector<std::string> report() const;
    // The output files this run wrote (absolute paths).
    std::vector<std::string> outputs() const;
    const std::string& deckName() const { return deckName_; }
    const std::string& prefix() const { return prefix_; }

private:
    void ended(int status);
    void cleanup();

    State state_ = State::Idle;
    pid_t pid_ = -1;
    int fd_ = -1;
    int exit_ = -1;
    bool cancelled_ = false;
    bool modified_ = false;   // the model had unsaved changes when the run started
    std::chrono::steady_clock::time_point started_, finished_, killAt_;
    bool killPending_ = false;
    RunOutput out_;
    double t0_ = 0, tf_ = 0;
    std::string copy_, copyName_, deckName_, prefix_;
    std::vector<std::pair<std::string, std::optional<long long>>> before_;   // output files and their times before the run
};

// Removes the run copies (.treeset-run-<pid>.dat) in the deck's folder whose
// treeset is no longer alive; the number removed.
int removeStaleRunCopies(const std::string& deckPath);

// The last n lines of a treetops listing; when the time-history table's
// header row ("TIME  H1.Q1 ...") has scrolled out of them, it comes first,
// then "   ...", so that the columns keep their names.
std::vector<std::string> listingTail(const std::string& path, size_t n);

}  // namespace tt::setup
