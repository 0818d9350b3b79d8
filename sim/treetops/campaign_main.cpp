// treetops campaign: the subcommands of manual/campaigns.md. Exit 0 success,
// 1 a case or an executor failed, 2 a bad campaign or usage.
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <string>
#include <unistd.h>
#include <vector>
#include "campaign.hpp"
#include "campaign/campaign.hpp"
#include "campaign/runner.hpp"
#include "campaign/summary.hpp"
#include "util/files.hpp"

namespace fs = std::filesystem;
using namespace tt::campaign;

namespace {

const char* kUsage =
    "usage: treetops campaign generate CAMPAIGN [-o DIR]   write DIR/runs/NNNNN/deck.dat and DIR/manifest.csv\n"
    "       treetops campaign run DIR --case N... [--timeout S] [--quiet]   run cases into DIR/runs/NNNNN/out\n"
    "       treetops campaign run DIR --jobs K [--retries R] [--timeout S] [--batch B] [--sshlogin L]... [--sshloginfile F]\n"
    "                                                      every failed or missing case through GNU parallel\n"
    "       treetops campaign status DIR                   done / failed / missing cases\n"
    "       treetops campaign slurm DIR [--partition P] [--time T] [--max-parallel K] [--submit]\n"
    "                                                      write DIR/slurm.sh, a job array (sbatch it with --submit)\n"
    "       treetops campaign summary DIR [--output NAME]... [--require NAME.METRIC<LIMIT]... [--confidence C]\n"
    "                                                      per-run metrics into DIR/summary.csv and statistics\n"
    "DIR defaults to the campaign's path without its extension.\n";

int usageError(const std::string& what) {
    std::cerr << "treetops campaign: error: " << what << "\n" << kUsage;
    return 2;
}

std::string selfDir() {
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string(".") : self.parent_path().string();
}

std::string absolute(const std::string& p) {
    std::error_code ec;
    return fs::absolute(p, ec).lexically_normal().string();
}

bool number(const std::string& text, double& v) {
    char* end = nullptr;
    v = std::strtod(text.c_str(), &end);
    return !text.empty() && *end == '\0';
}

std::string withoutExtension(const std::string& path) {
    const fs::path p(path);
    return (p.parent_path() / p.stem()).string();
}

int generateMain(const std::vector<std::string>& args) {
    std::string file, dir;
    for (size_t i = 0; i < args.size(); ++i) {
        if (args[i] == "-o") {
            if (i + 1 >= args.size()) return usageError("-o needs a DIR");
            dir = args[++i];
        } else if (!args[i].empty() && args[i][0] == '-') return usageError("unknown option " + args[i]);
        else if (!file.empty()) return usageError("more than one campaign given");
        else file = args[i];
    }
    if (file.empty()) return usageError("no campaign file given");
    if (dir.empty()) dir = withoutExtension(file);
    tt::Diagnostics diags;
    Campaign c = readCampaign(file, diags);
    if (!diags.hasErrors()) generate(c, dir, diags);
    diags.print(std::cerr);
    if (diags.hasErrors()) return 2;
    std::cerr << fmt::format("treetops campaign: wrote {} run decks into {}/runs and {}/manifest.csv\n", c.runCount(), dir, dir);
    return 0;
}

struct Counts { int ok = 0, physics = 0, infra = 0, missing = 0; std::vector<int> infraRuns, missingRuns; };

Counts countCases(const std::string& dir, int runs) {
    Counts n;
    for (int r = 0; r < runs; ++r) {
        switch (caseStatus(dir, r).state) {
        case CaseState::Ok: ++n.ok; break;
        case CaseState::Physics: ++n.physics; break;
        case CaseState::Infra: ++n.infra; n.infraRuns.push_back(r); break;
        case CaseState::Missing: ++n.missing; n.missingRuns.push_back(r); break;
        }
    }
    return n;
}

std::string runList(const std::vector<int>& runs) {
    std::string s;
    for (size_t i = 0; i < runs.size() && i < 20; ++i) s += (i ? " " : "") + std::to_string(runs[i]);
    if (runs.size() > 20) s += fmt::format(" ... ({} in all)", runs.size());
    return s;
}

void printCounts(const std::string& dir, int runs, const Counts& n) {
    std::cout << fmt::format("{}: {} runs: {} ok, {} physics failures, {} infrastructure failures, {} missing\n",
                             dir, runs, n.ok, n.physics, n.infra, n.missing);
    if (!n.infraRuns.empty()) std::cout << "infrastructure failures (rerun them): " << runList(n.infraRuns) << "\n";
    if (!n.missingRuns.empty()) std::cout << "missing: " << runList(n.missingRuns) << "\n";
}

int requireManifest(const std::string& dir) {
    const int runs = manifestRuns(dir);
    if (runs < 0) std::cerr << "treetops campaign: error: " << dir << "/manifest.csv cannot be read; run treetops campaign generate first\n";
    return runs;
}

int statusMain(const std::vector<std::string>& args) {
    if (args.size() != 1) return usageError("status takes one DIR");
    const int runs = requireManifest(args[0]);
    if (runs < 0) return 2;
    for (int r = 0; r < runs; ++r) {
        const CaseStatus s = caseStatus(args[0], r);
        if (s.state == CaseState::Physics || s.state == CaseState::Infra)
            std::cout << fmt::format("run {}: {}: {}\n", r, stateName(s.state), s.why);
    }
    printCounts(args[0], runs, countCases(args[0], runs));
    return 0;
}

int runCases(const std::string& dir, const std::vector<int>& cases, double timeout, bool quiet) {
    const int runs = requireManifest(dir);
    if (runs < 0) return 2;
    for (int run : cases)
        if (run < 0 || run >= runs) {
            std::cerr << fmt::format("treetops campaign: error: --case {}: {} has runs 0 to {}\n", run, dir, runs - 1);
            return 2;
        }
    for (int run : cases)
        if (!fs::exists(runDir(dir, run) + "/deck.dat")) {
            std::cerr << fmt::format("treetops campaign: error: {}/deck.dat is missing; run treetops campaign generate again\n", runDir(dir, run));
            return 2;
        }
    // Each case's files are renamed into place without an fsync of their own
    // (treetops --no-sync); the batch is flushed to disk once, here, at its end.
    // A case lost to a power cut before that reads as missing and runs again.
    tt::setDurableWrites(false);
    bool infra = false;
    for (int run : cases) {
        bool done = false;
        const CaseStatus s = runCase(dir, run, selfDir() + "/treetops", timeout, done);
        infra = infra || s.state == CaseState::Infra;
        if (!quiet || s.state != CaseState::Ok)
            std::cerr << fmt::format("treetops campaign: run {}: {}{}{}\n", run, done ? "already complete: " : "",
                                     stateName(s.state), s.why.empty() ? "" : ": " + s.why);
    }
    if (const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); fd >= 0) {
        if (::syncfs(fd) != 0) {
            std::cerr << fmt::format("treetops campaign: error: cannot flush {} to disk: {}\n", dir, std::strerror(errno));
            infra = true;
        }
        ::close(fd);
    }
    return infra ? 1 : 0;
}

// Every case not yet complete, through GNU parallel, which calls `run --case`.
int runParallel(const std::string& dir, const std::vector<std::string>& parallelOptions, double timeout, int batch) {
    const int runs = requireManifest(dir);
    if (runs < 0) return 2;
    std::string list;
    for (int r = 0; r < runs; ++r) list += std::to_string(r) + "\n";
    if (const std::string err = tt::writeFileAtomic(dir + "/cases.txt", list); !err.empty()) {
        std::cerr << "treetops campaign: error: " << err << "\n";
        return 1;
    }
    const std::string absDir = absolute(dir);
    std::vector<std::string> argv = {"parallel", "--will-cite", "--joblog", absDir + "/joblog.txt", "--resume-failed", "-q"};
    argv.insert(argv.end(), parallelOptions.begin(), parallelOptions.end());
    if (::isatty(2)) argv.push_back("--bar");
    // several cases per job (-X -N) spare GNU parallel's per-job cost on short runs
    argv.insert(argv.end(), {"-X", "-N", std::to_string(batch)});
    argv.insert(argv.end(), {"-a", absDir + "/cases.txt", selfDir() + "/treetops", "campaign", "run", absDir, "--case", "{}", "--quiet"});
    if (timeout > 0) argv.insert(argv.end(), {"--timeout", fmt::format("{}", timeout)});
    const int rc = spawnAndWait(argv);
    if (rc < 0) {
        std::cerr << "treetops campaign: error: cannot start GNU parallel (install the Debian package parallel)\n";
        return 1;
    }
    const Counts n = countCases(dir, runs);
    printCounts(dir, runs, n);
    if (n.infra + n.missing > 0) {
        std::cerr << "treetops campaign: some cases did not complete; run the same command again to rerun only those\n";
        return 1;
    }
    return 0;
}

int runMain(const std::vector<std::string>& args) {
    std::string dir;
    std::vector<int> cases;
    double timeout = 0, batch = 0, jobCount = 0;
    std::vector<std::string> popts;
    bool jobs = false, quiet = false;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        const bool hasValue = i + 1 < args.size();
        if (a == "--quiet") {
            quiet = true;
            continue;
        }
        if (a == "--case") {
            double x = 0;
            while (i + 1 < args.size() && number(args[i + 1], x) && x >= 0 && x == static_cast<int>(x)) {
                cases.push_back(static_cast<int>(x));
                ++i;
            }
            if (cases.empty()) return usageError("--case needs a case number");
            continue;
        }
        if (a == "--batch" || a == "--jobs" || a == "--retries" || a == "--timeout" || a == "--sshlogin" || a == "--sshloginfile") {
            if (!hasValue) return usageError(a + " needs a value");
            const std::string v = args[++i];
            double x = 0;
            if (a != "--sshlogin" && a != "--sshloginfile" && (!number(v, x) || x < 0))
                return usageError(a + " needs a non-negative number, got " + v);
            if (a == "--timeout") timeout = x;
            else if (a == "--batch") batch = x;
            else {
                if (a == "--jobs") jobCount = x;
                jobs = jobs || a == "--jobs";
                popts.insert(popts.end(), {a, v});
            }
        } else if (!a.empty() && a[0] == '-') return usageError("unknown option " + a);
        else if (!dir.empty()) return usageError("more than one DIR given");
        else dir = a;
    }
    if (dir.empty()) return usageError("no campaign folder given");
    if (!cases.empty() && !popts.empty()) return usageError("--case runs given cases; --jobs and the ssh options are for the whole campaign");
    if (!cases.empty()) return runCases(dir, cases, timeout, quiet);
    if (!jobs) popts.insert(popts.begin(), {"--jobs", "100%"});
    if (batch < 1) {
        // about 20 jobs per job slot, so that the slots stay busy to the end
        const int runs = std::max(manifestRuns(dir), 1);
        const double slots = jobCount >= 1 ? jobCount : static_cast<double>(std::max(1L, ::sysconf(_SC_NPROCESSORS_ONLN)));
        batch = std::max(1.0, std::floor(runs / (20 * slots)));
    }
    return runParallel(dir, popts, timeout, static_cast<int>(batch));
}

// A shell word in single quotes, for the sbatch script only.
std::string quoted(const std::string& s) {
    std::string q = "'";
    for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
    return q + "'";
}

int slurmMain(const std::vector<std::string>& args) {
    std::string dir, partition, time;
    int maxParallel = 0;
    bool submit = false;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--submit") submit = true;
        else if (a == "--partition" || a == "--time" || a == "--max-parallel") {
            if (i + 1 >= args.size()) return usageError(a + " needs a value");
            const std::string v = args[++i];
            double x = 0;
            if (a == "--partition") partition = v;
            else if (a == "--time") time = v;
            else if (!number(v, x) || x < 1) return usageError("--max-parallel needs a positive integer, got " + v);
            else maxParallel = static_cast<int>(x);
        } else if (!a.empty() && a[0] == '-') return usageError("unknown option " + a);
        else if (!dir.empty()) return usageError("more than one DIR given");
        else dir = a;
    }
    if (dir.empty()) return usageError("no campaign folder given");
    const int runs = requireManifest(dir);
    if (runs < 0) return 2;
    const std::string absDir = absolute(dir);
    std::error_code ec;
    fs::create_directories(absDir + "/logs", ec);
    std::string script = "#!/bin/sh\n#SBATCH --job-name=treetops-campaign\n";
    script += fmt::format("#SBATCH --array=0-{}{}\n", runs - 1, maxParallel ? fmt::format("%{}", maxParallel) : "");
    script += fmt::format("#SBATCH --output={}/logs/%A_%a.out\n", absDir);
    if (!partition.empty()) script += "#SBATCH --partition=" + partition + "\n";
    if (!time.empty()) script += "#SBATCH --time=" + time + "\n";
    script += fmt::format("exec {} campaign run {} --case \"$SLURM_ARRAY_TASK_ID\"\n", quoted(selfDir() + "/treetops"), quoted(absDir));
    if (const std::string err = tt::writeFileAtomic(absDir + "/slurm.sh", script); !err.empty()) {
        std::cerr << "treetops campaign: error: " << err << "\n";
        return 1;
    }
    std::cerr << "treetops campaign: wrote " << absDir << "/slurm.sh (" << runs << " array tasks)\n";
    if (!submit) return 0;
    const int rc = spawnAndWait({"sbatch", absDir + "/slurm.sh"});
    if (rc != 0) {
        std::cerr << "treetops campaign: error: sbatch " << absDir << "/slurm.sh " << (rc < 0 ? "could not start (is Slurm installed?)" : fmt::format("exited with status {}", rc)) << "\n";
        return 1;
    }
    return 0;
}

}  // namespace

int campaignMain(int argc, char** argv) {
    if (argc < 3) return usageError("no subcommand given");
    const std::string sub = argv[2];
    const std::vector<std::string> args(argv + 3, argv + argc);
    if (sub == "--help" || sub == "-h") {
        std::cout << kUsage;
        return 0;
    }
    if (sub == "generate") return generateMain(args);
    if (sub == "run") return runMain(args);
    if (sub == "status") return statusMain(args);
    if (sub == "slurm") return slurmMain(args);
    if (sub == "summary") return summaryMain(args);
    return usageError("unknown subcommand " + sub);
}
