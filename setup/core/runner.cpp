#include "core/runner.hpp"
#include "util/files.hpp"
#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <deque>
#include <fcntl.h>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <optional>
#include <sys/wait.h>
#include <termios.h>
#include <unistd.h>
#include "util/format.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace tt::setup {

namespace {

// "[####      ]  42.3%" (or "  42%") at the start of `s`: the percentage, or -1.
double progressBar(const std::string& s) {
    if (s.size() < 4 || s[0] != '[' || s.back() != '%') return -1;
    size_t close = s.find(']');
    if (close == std::string::npos) return -1;
    for (size_t i = 1; i < close; ++i)
        if (s[i] != '#' && s[i] != ' ') return -1;
    std::string num = s.substr(close + 1, s.size() - close - 2);
    size_t b = num.find_first_not_of(' ');
    if (b == std::string::npos) return -1;
    num = num.substr(b);
    size_t dot = num.find('.');
    std::string whole = num.substr(0, dot), tenths = dot == std::string::npos ? "" : num.substr(dot + 1);
    auto digits = [](const std::string& d) { return std::all_of(d.begin(), d.end(), [](char c) { return c >= '0' && c <= '9'; }); };
    if (whole.empty() || whole.size() > 3 || !digits(whole) || (dot != std::string::npos && (tenths.empty() || tenths.size() > 3 || !digits(tenths))))
        return -1;
    return std::atof(num.c_str());
}

// A file's modification time, nullopt when it does not exist.
std::optional<long long> mtime(const fs::path& p) {
    std::error_code ec;
    auto t = fs::last_write_time(p, ec);
    if (ec) return std::nullopt;
    return static_cast<long long>(t.time_since_epoch().count());
}

const char* kOutputs[][2] = {{".out", "listing"}, {".csv", "time histories"}, {".lin", "linear model tables"},
                             {".m", "linear model, Octave/MATLAB script"}};

}  // namespace

void RunOutput::feed(const std::string& bytes) {
    for (char c : bytes) {
        if (c == '\n' || c == '\r') {
            if (!partial.empty()) lines.push_back(partial);
            partial.clear();
            continue;
        }
        partial += c;
        if (c == '%' && partial[0] == '[') {
            double pct = progressBar(partial);
            if (pct >= 0) {
                fraction = std::min(100.0, pct) / 100.0;
                partial.clear();
            }
        }
    }
}

void RunOutput::finish() {
    if (!partial.empty()) lines.push_back(partial);
    partial.clear();
}

std::string treetopsNextToMe() {
    std::error_code ec;
    fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    return ec ? std::string("treetops") : (exe.parent_path() / "treetops").string();
}

Run::~Run() {
    if (state_ == State::Running) {
        ::kill(-pid_, SIGKILL);
        ::kill(pid_, SIGKILL);
        int st = 0;
        ::waitpid(pid_, &st, 0);
        if (fd_ >= 0) ::close(fd_);
        cleanup();
    }
}

bool Run::start(const Document& doc, const std::string& program, std::string& why) {
    if (state_ == State::Running) {
        why = "treetops is running already";
        return false;
    }
    std::error_code ec;
    if (!fs::exists(program, ec)) {
        why = "cannot find treetops (" + program + ")";
        return false;
    }
    fs::path deck = fs::absolute(doc.path(), ec);
    fs::path dir = deck.parent_path();
    deckName_ = doc.path();
    prefix_ = tt::outputPrefix(deck.lexically_normal().string());
    copyName_ = ".treeset-run-" + std::to_string(::getpid()) + ".dat";
    copy_ = (dir / copyName_).string();
    // a new file through a private temporary name: a link planted at the name is replaced, never followed
    if (const std::string err = writeFileAtomic(copy_, doc.text()); !err.empty()) {
        why = "cannot write the copy " + copy_ + ": " + err;
        return false;
    }
    ModelSpec spec = doc.spec();
    t0_ = spec.time ? spec.time->t0 : 0;
    tf_ = spec.time ? spec.time->tf : 0;
    modified_ = doc.modified();
    before_.clear();
    for (const auto& o : kOutputs) before_.push_back({prefix_ + o[0], mtime(prefix_ + o[0])});
    out_ = RunOutput{};
    cancelled_ = false;
    killPending_ = false;
    exit_ = -1;

    // A pseudo-terminal for the child's stdout and stderr (treetops draws its
    // progress bar only on a terminal); a pipe when no pty can be had.
    int master = ::posix_openpt(O_RDWR | O_NOCTTY);
    std::string slave;
    if (master >= 0 && (::grantpt(master) != 0 || ::unlockpt(master) != 0 || !::ptsname(master))) {
        ::close(master);
        master = -1;
    }
    if (master >= 0) slave = ::ptsname(master);
    int pipeFds[2] = {-1, -1};
    if (master < 0 && ::pipe(pipeFds) != 0) {
        why = "cannot create a pipe for treetops";
        fs::remove(copy_, ec);
        return false;
    }
    std::string dirText = dir.string();
    pid_t pid = ::fork();
    if (pid < 0) {
        why = "cannot start treetops (fork failed)";
        if (master >= 0) ::close(master);
        if (pipeFds[0] >= 0) { ::close(pipeFds[0]); ::close(pipeFds[1]); }
        fs::remove(copy_, ec);
        return false;
    }
    if (pid == 0) {
        ::setsid();   // its own session and process group: cancel kills the group
        int outFd = -1;
        if (master >= 0) {
            ::close(master);
            outFd = ::open(slave.c_str(), O_RDWR);   // becomes the controlling terminal
            if (outFd >= 0) {
                termios t{};
                if (::tcgetattr(outFd, &t) == 0) {
                    ::cfmakeraw(&t);   // no "\n" -> "\r\n"
                    ::tcsetattr(outFd, TCSANOW, &t);
                }
            }
        } else {
            ::close(pipeFds[0]);
            outFd = pipeFds[1];
        }
        int nul = ::open("/dev/null", O_RDONLY);
        if (nul >= 0) ::dup2(nul, 0);
        if (outFd >= 0) { ::dup2(outFd, 1); ::dup2(outFd, 2); }
        if (::chdir(dirText.c_str()) != 0) _exit(127);
        ::execl(program.c_str(), "treetops", copyName_.c_str(), "-o", prefix_.c_str(), static_cast<char*>(nullptr));
        _exit(127);
    }
    if (master >= 0) fd_ = master;
    else {
        ::close(pipeFds[1]);
        fd_ = pipeFds[0];
    }
    ::fcntl(fd_, F_SETFL, ::fcntl(fd_, F_GETFL) | O_NONBLOCK);
    pid_ = pid;
    started_ = Clock::now();
    state_ = State::Running;
    return true;
}

bool Run::poll() {
    if (state_ != State::Running) return false;
    bool changed = false;
    auto drain = [&] {
        char buf[4096];
        for (;;) {
            ssize_t n = ::read(fd_, buf, sizeof buf);
            if (n > 0) {
                double f = out_.fraction;
                size_t lines = out_.lines.size();
                out_.feed(std::string(buf, static_cast<size_t>(n)));
                changed = changed || f != out_.fraction || lines != out_.lines.size();
                continue;
            }
            if (n < 0 && errno == EINTR) continue;
            return;   // EAGAIN: nothing more now; 0 or EIO: the child closed its side
        }
    };
    drain();
    if (killPending_ && Clock::now() >= killAt_) {
        ::kill(-pid_, SIGKILL);
        ::kill(pid_, SIGKILL);
        killPending_ = false;
    }
    int st = 0;
    pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
        drain();
        ended(st);
        return true;
    }
    return changed;
}

void Run::cancel() {
    if (state_ != State::Running || cancelled_) return;
    cancelled_ = true;
    ::kill(-pid_, SIGTERM);
    ::kill(pid_, SIGTERM);   // in case it has not made its process group yet
    killPending_ = true;
    killAt_ = Clock::now() + std::chrono::seconds(1);
}

void Run::ended(int st) {
    exit_ = WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 128 + WTERMSIG(st) : -1;
    finished_ = Clock::now();
    state_ = State::Done;
    out_.finish();
    // The messages name the copy: name the deck instead (the lines are the same).
    std::string name = fs::path(deckName_).filename().string();
    for (std::string& l : out_.lines)
        for (size_t p; (p = l.find(copyName_)) != std::string::npos;) l.replace(p, copyName_.size(), name);
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    cleanup();
}

void Run::cleanup() {
    std::error_code ec;
    if (!copy_.empty()) fs::remove(copy_, ec);
}

double Run::elapsed() const {
    if (state_ == State::Idle) return 0;
    auto end = state_ == State::Done ? finished_ : Clock::now();
    return std::chrono::duration<double>(end - started_).count();
}

std::string Run::progress() const {
    std::string e = fmt::format("{:.1f} s elapsed", elapsed());
    if (out_.fraction < 0 || !(tf_ > t0_)) return e;
    double t = t0_ + out_.fraction * (tf_ - t0_);
    return fmt::format("t = {:.6g} of {:.6g} s ({:.1f}%), {}", t, tf_, out_.fraction * 100, e);
}

std::string Run::status() const {
    switch (state_) {
    case State::Idle: return "not run";
    case State::Running: return cancelled_ ? "cancelling ..." : "running: " + progress();
    case State::Done: break;
    }
    double s = elapsed();
    if (cancelled_) return fmt::format("cancelled after {:.1f} s (exit {})", s, exit_);
    switch (exit_) {
    case 0: return fmt::format("finished: exit 0, {:.1f} s", s);
    case 1: return fmt::format("failed: exit 1 (the run stopped part-way; the files hold what was computed), {:.1f} s", s);
    case 2: return "failed: exit 2 (an error in the deck or its use: nothing was written)";
    case 127: return "failed: exit 127 (treetops could not be started)";
    default: break;
    }
    if (exit_ > 128) return fmt::format("failed: killed by signal {} after {:.1f} s", exit_ - 128, s);
    return fmt::format("failed: exit {}", exit_);
}

std::vector<std::string> Run::outputs() const {
    std::vector<std::string> v;
    for (const auto& [path, before] : before_) {
        std::optional<long long> now = mtime(path);
        if (now && now != before) v.push_back(path);
    }
    return v;
}

std::vector<std::string> Run::report() const {
    std::vector<std::string> v{fmt::format("treetops on {}{}: {}", deckName_,
                                           modified_ ? " (the model as edited, not saved yet)" : "", status())};
    std::vector<std::string> errors;
    for (const std::string& l : out_.lines)
        if (l.find("error") != std::string::npos || l.find("failed") != std::string::npos) errors.push_back(l);
    if (!errors.empty()) {
        v.push_back("");
        v.push_back("First error lines:");
        for (size_t i = 0; i < errors.size() && i < 8; ++i) v.push_back("  " + errors[i]);
        if (errors.size() > 8) v.push_back(fmt::format("  ... {} more below", errors.size() - 8));
    }
    v.push_back("");
    std::vector<std::string> files = outputs();
    if (files.empty()) v.push_back("Output files: none written by this run");
    else {
        v.push_back("Output files:");
        for (const std::string& f : files) {
            const char* what = "";
            for (const auto& o : kOutputs)
                if (f.size() > std::string(o[0]).size() && f.compare(f.size() - std::string(o[0]).size(), std::string::npos, o[0]) == 0) what = o[1];
            v.push_back(fmt::format("  {}  ({})", f, what));
        }
    }
    if (!out_.lines.empty()) {
        v.push_back("");
        v.push_back("Messages of treetops:");
        for (const std::string& l : out_.lines) v.push_back("  " + l);
    }
    return v;
}

// .treeset-run-<pid>.dat left in the deck's folder by a treeset that was killed
// during a run (kill -9): removed when that pid is no longer alive.
int removeStaleRunCopies(const std::string& deckPath) {
    std::error_code ec;
    fs::path dir = fs::absolute(deckPath, ec).parent_path();
    const std::string head = ".treeset-run-", tail = ".dat";
    int removed = 0;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.size() <= head.size() + tail.size() || name.compare(0, head.size(), head) != 0 ||
            name.compare(name.size() - tail.size(), tail.size(), tail) != 0)
            continue;
        std::optional<int> pid = parseInteger(name.substr(head.size(), name.size() - head.size() - tail.size()));
        if (!pid || *pid <= 0 || *pid == ::getpid()) continue;
        if (::kill(*pid, 0) == 0 || errno != ESRCH) continue;   // alive (or not ours to judge)
        std::error_code rm;
        if (fs::remove(it->path(), rm)) ++removed;
    }
    return removed;
}

std::vector<std::string> listingTail(const std::string& path, size_t n) {
    std::ifstream in(path);
    std::deque<std::string> q;
    std::string header;
    bool headerDropped = false;
    for (std::string l; std::getline(in, l);) {
        size_t b = l.find_first_not_of(' ');
        // The table's header: indented, "TIME" then the column names (not the "TIME HISTORIES" title).
        if (b != std::string::npos && b > 0 && l.compare(b, 5, "TIME ") == 0) {
            header = l;
            headerDropped = false;
        }
        q.push_back(l);
        if (q.size() > n) {
            if (!header.empty() && q.front() == header) headerDropped = true;
            q.pop_front();
        }
    }
    std::vector<std::string> v;
    if (headerDropped) v = {header, "   ..."};
    v.insert(v.end(), q.begin(), q.end());
    return v;
}

}  // namespace tt::setup
