#include "campaign/runner.hpp"
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>
#include "campaign/campaign.hpp"
#include "util/files.hpp"

extern char** environ;
namespace fs = std::filesystem;

namespace tt::campaign {
namespace {

void onAlarm(int) {}   // only interrupts waitpid

std::vector<char*> argvOf(const std::vector<std::string>& args) {
    std::vector<char*> v;
    for (const std::string& a : args) v.push_back(const_cast<char*>(a.c_str()));
    v.push_back(nullptr);
    return v;
}

struct Child {
    int status = 0;
    bool timedOut = false;
    std::string startError;
};

// Starts treetops on the deck, its output into `log`, and waits (SIGKILL after `timeout`).
Child runChild(const std::vector<std::string>& args, const std::string& log, double timeout) {
    Child c;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    pid_t pid = 0;
    std::vector<char*> argv = argvOf(args);
    const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) {
        c.startError = fmt::format("cannot start {}: {}", args[0], std::strerror(rc));
        return c;
    }
    struct sigaction sa{}, old{};
    sa.sa_handler = onAlarm;   // no SA_RESTART: waitpid returns EINTR
    sigaction(SIGALRM, &sa, &old);
    if (timeout > 0) {
        itimerval t{};
        t.it_value.tv_sec = static_cast<time_t>(timeout);
        t.it_value.tv_usec = static_cast<suseconds_t>((timeout - static_cast<double>(t.it_value.tv_sec)) * 1e6);
        setitimer(ITIMER_REAL, &t, nullptr);
    }
    while (waitpid(pid, &c.status, 0) < 0) {
        if (errno != EINTR) break;
        c.timedOut = true;
        ::kill(pid, SIGKILL);
    }
    itimerval off{};
    setitimer(ITIMER_REAL, &off, nullptr);
    sigaction(SIGALRM, &old, nullptr);
    return c;
}

// The last "treetops: ..." line of the log that says why the run failed.
std::string failureLine(const std::string& log) {
    std::string text, why;
    if (!readFile(log, text)) return "";
    size_t pos = 0;
    while (pos < text.size()) {
        size_t nl = text.find('\n', pos);
        const std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
        if (line.find("failed") != std::string::npos || line.find("error") != std::string::npos) {
            if (why.empty()) why = line;
        }
        if (nl == std::string::npos) break;
        pos = nl + 1;
    }
    return why;
}

std::string firstLine(const std::string& path) {
    std::string text;
    if (!readFile(path, text)) return "";
    return text.substr(0, text.find('\n'));
}

}  // namespace

const char* stateName(CaseState s) {
    switch (s) {
    case CaseState::Missing: return "missing";
    case CaseState::Ok: return "ok";
    case CaseState::Physics: return "physics failure";
    case CaseState::Infra: return "infrastructure failure";
    }
    return "?";
}

CaseStatus caseStatus(const std::string& dir, int run) {
    const std::string folder = runDir(dir, run);
    CaseStatus s;
    std::error_code ec;
    if (fs::exists(folder + "/out/status.txt", ec)) {
        const std::string line = firstLine(folder + "/out/status.txt");
        // empty: the case's files never reached the disk (a power cut before the
        // batch's sync, runCases): the case is missing, to run again
        if (line.empty()) return s;
        if (line == "ok") s.state = CaseState::Ok;
        else {
            s.state = CaseState::Physics;
            s.why = line.rfind("physics: ", 0) == 0 ? line.substr(9) : line;
        }
    } else if (fs::exists(folder + "/infra.txt", ec)) {
        s.state = CaseState::Infra;
        s.why = firstLine(folder + "/infra.txt");
    }
    return s;
}

CaseStatus runCase(const std::string& dir, int run, const std::string& treetops, double timeout, bool& alreadyDone) {
    const std::string folder = runDir(dir, run);
    CaseStatus s = caseStatus(dir, run);
    alreadyDone = s.state == CaseState::Ok || s.state == CaseState::Physics;
    if (alreadyDone) return s;
    std::error_code ec;
    // leftovers of a killed attempt are never results
    for (const fs::directory_entry& e : fs::directory_iterator(folder, ec))
        if (e.path().filename().string().rfind("out.tmp.", 0) == 0) fs::remove_all(e.path(), ec);
    const std::string tmp = fmt::format("{}/out.tmp.{}", folder, ::getpid());
    fs::create_directories(tmp, ec);
    const auto start = std::chrono::steady_clock::now();
    const Child child = runChild({treetops, "--quiet", "--no-sync", folder + "/deck.dat", "-o", tmp + "/case"}, tmp + "/log.txt", timeout);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const int st = child.status;
    if (child.startError.empty() && WIFEXITED(st) && (WEXITSTATUS(st) == 0 || WEXITSTATUS(st) == 1)) {
        const bool ok = WEXITSTATUS(st) == 0;
        s.state = ok ? CaseState::Ok : CaseState::Physics;
        s.why = ok ? "" : failureLine(tmp + "/log.txt");
        std::string err = writeFileAtomic(tmp + "/status.txt", (ok ? std::string("ok") : "physics: " + s.why) +
                                          fmt::format("\nexit={}\nseconds={:.3f}\n", WEXITSTATUS(st), seconds));
        fs::remove_all(folder + "/out", ec);
        if (err.empty()) fs::rename(tmp, folder + "/out", ec);
        if (err.empty() && !ec) {
            fs::remove(folder + "/infra.txt", ec);
            return s;
        }
        s.why = err.empty() ? "cannot rename the case folder: " + ec.message() : err;
    } else if (!child.startError.empty()) s.why = child.startError;
    else if (child.timedOut) s.why = fmt::format("timed out after {} s and killed", timeout);
    else if (WIFSIGNALED(st)) s.why = fmt::format("treetops was killed by signal {} ({})", WTERMSIG(st), strsignal(WTERMSIG(st)));
    else s.why = fmt::format("treetops exited with status {}: {}", WEXITSTATUS(st), failureLine(tmp + "/log.txt"));
    s.state = CaseState::Infra;
    fs::remove_all(tmp, ec);
    writeFileAtomic(folder + "/infra.txt", s.why + fmt::format("\nseconds={:.3f}\n", seconds));
    return s;
}

int manifestRuns(const std::string& dir) {
    std::string text;
    if (!readFile(dir + "/manifest.csv", text)) return -1;
    int lines = 0;
    for (char ch : text) lines += ch == '\n';
    return lines - 1;
}

int spawnAndWait(const std::vector<std::string>& args) {
    pid_t pid = 0;
    std::vector<char*> argv = argvOf(args);
    if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
    int st = 0;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR) return -1;
    return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
}

}  // namespace tt::campaign
