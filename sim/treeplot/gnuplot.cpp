// The gnuplot back end: the selected columns go to a plain data file and a
// script drawing one panel per group (multiplot, one above the other) goes
// next to it, both in a private temporary folder; gnuplot writes the picture
// under a temporary name that is renamed when it succeeds, so a failed run
// never leaves a half-written file under the final name.
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include "plot.hpp"
#include "util/files.hpp"

extern char** environ;

namespace tp {

namespace {

// A gnuplot string expression that gnuplot takes literally: single-quoted
// parts (no backquote command substitution, no @ macros, no escapes; a quote
// is doubled) joined by "\n" where the text has line breaks. Other control
// characters become spaces: a line break inside a quote would end the command.
std::string quoted(const std::string& s) {
    std::string q = "'";
    for (char c : s) {
        if (c == '\n') q += "'.\"\\n\".'";
        else if (c == '\'') q += "''";
        else if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) q += ' ';
        else q += c;
    }
    return q + "'";
}

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// The columns of every panel after TIME, in panel order; NaN marks a gap.
std::string dataText(const Plot& plot) {
    const Table& t = *plot.table;
    std::string out;
    for (size_t r = 0; r < t.rows(); ++r) {
        out += fmt::format("{}", t.columns[0][r]);
        for (const Panel& p : plot.panels)
            for (int c : p.columns) {
                const double v = t.columns[c][r];
                out += std::isfinite(v) ? fmt::format(" {}", v) : std::string(" NaN");
            }
        out += '\n';
    }
    return out;
}

std::string terminalLines(const std::string& out, int height) {
    if (endsWith(out, ".svg"))
        return fmt::format("set terminal svg size 1000,{} dynamic noenhanced font \"sans,11\"\n", height);
    // pngcairo draws smoother lines and the units' · and ²; plain png is the fallback
    return fmt::format(
        "if (strstrt(GPVAL_TERMINALS, \"pngcairo\") > 0) {{\n"
        "    set terminal pngcairo size 1000,{0} noenhanced font \"sans,10\"\n"
        "}} else {{\n"
        "    set terminal png size 1000,{0} noenhanced\n"
        "}}\n",
        height);
}

// Characters of the title per line: about 7 px each at the 10-point font,
// within the 1000 px width.
constexpr size_t kTitleWidth = 120;

std::string scriptText(const Plot& plot, const std::string& data, const std::string& target,
                       const std::string& out) {
    const Table& t = *plot.table;
    const int n = static_cast<int>(plot.panels.size());
    // the title and the note wrapped, so that a long one is not cut off at the edges
    std::vector<std::string> lines = wrapText(plot.title, kTitleWidth);
    if (!plot.note.empty())
        for (const std::string& l : wrapText(plot.note, kTitleWidth)) lines.push_back(l);
    std::string title;
    for (size_t i = 0; i < lines.size(); ++i) title += (i ? "\n" : "") + lines[i];
    // Fixed margins and spacing (pixels, as fractions of the picture) make every
    // panel the same size, with its plot area's left and right edges aligned
    // whatever the width of its tick labels.
    const int nl = static_cast<int>(lines.size());
    const int top = 20 + 18 * nl, bottom = 55, gap = 45, panelH = 240;
    const int height = top + bottom + n * panelH + (n - 1) * gap;
    const auto frac = [height](int px) { return static_cast<double>(px) / height; };
    std::string s = "set encoding utf8\n" + terminalLines(out, height);
    s += "set output " + quoted(target) + "\n";
    s += "set datafile missing \"NaN\"\nset grid\nset key right top opaque box\n";
    // one row (a run that failed after T0) still gets a time axis and a visible point
    const double t0 = t.columns[0].front(), t1 = t.columns[0].back();
    s += t1 > t0 ? fmt::format("set xrange [{}:{}]\n", t0, t1) : fmt::format("set xrange [{}:{}]\n", t0 - 0.5, t0 + 0.5);
    const char* style = plot.points ? "points pt 7 ps 0.8" : t.rows() > 1 ? "lines lw 1.5" : "linespoints pt 7";
    s += fmt::format("set multiplot layout {},1 title {} margins 0.1,0.97,{:.6f},{:.6f} spacing 0,{:.6f}\n", n,
                     quoted(title), frac(bottom), 1 - frac(top), frac(gap));
    int col = 2;
    for (int i = 0; i < n; ++i) {
        const Panel& p = plot.panels[i];
        s += "set ylabel " + quoted(axisLabel(p)) + "\n";
        s += i == n - 1 ? "set xlabel " + quoted(plot.xlabel) + "\n" : "unset xlabel\n";
        // an overlay of many runs: a legend of them all would hide the curves
        s += p.columns.size() > kCurvesPerPanel ? "unset key\n" : "set key right top opaque box\n";
        // a flat curve gets a range of its own instead of one with equal tick labels
        const YRange yr = panelRange(t, p);
        s += yr.flat ? fmt::format("set yrange [{}:{}]\n", yr.lo, yr.hi) : std::string("set autoscale y\n");
        // a narrow range far from 0 needs more than gnuplot's six digits to
        // tell its tick labels apart: about two more than the ratio's decades
        const double mag = std::max(std::abs(yr.lo), std::abs(yr.hi)), span = yr.hi - yr.lo;
        const int digits = !yr.flat && span > 0 && mag / span > 1e3
                               ? std::min(12, static_cast<int>(std::ceil(std::log10(mag / span))) + 2)
                               : 0;
        s += digits ? fmt::format("set format y \"%.{}g\"\n", digits) : std::string("set format y \"% h\"\n");
        s += "plot ";
        for (size_t k = 0; k < p.columns.size(); ++k, ++col)
            s += fmt::format("{}{} using 1:{} with {} title {}", k ? ", \\\n     " : "",
                             k ? std::string("''") : quoted(data), col, style, quoted(t.names[p.columns[k]]));
        s += "\n";
    }
    return s + "unset multiplot\nset output\n";
}

bool writeText(const std::string& path, const std::string& text) {
    std::ofstream f(path);
    f << text;
    return static_cast<bool>(f.flush());
}

// Runs `gnuplot script`, its output and errors going to `log`; exit status or -1.
int runGnuplot(const std::string& gnuplot, const std::string& script, const std::string& log) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&fa, 1, 2);
    std::string a0 = gnuplot, a1 = script;
    char* argv[] = {a0.data(), a1.data(), nullptr};
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, gnuplot.c_str(), &fa, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) return -1;
    int status = 0;
    if (waitpid(pid, &status, 0) < 0) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string firstLines(const std::string& path, int n) {
    std::ifstream in(path);
    std::string line, out;
    for (int i = 0; i < n && std::getline(in, line); ++i) out += "\n  " + line;
    return out;
}

struct TempDir {
    std::string path;
    TempDir() {
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/treeplot.XXXXXX";
        if (::mkdtemp(pattern.data())) path = pattern;
    }
    ~TempDir() {
        if (path.empty()) return;
        for (const char* f : {"/data.txt", "/plot.gp", "/gnuplot.log", "/picture"}) std::remove((path + f).c_str());
        ::rmdir(path.c_str());
    }
};

std::string render(const Plot& plot, const std::string& gnuplot, const std::string& out, const TempDir& dir,
                   const std::string& target) {
    const std::string data = dir.path + "/data.txt", script = dir.path + "/plot.gp", log = dir.path + "/gnuplot.log";
    if (!writeText(data, dataText(plot)) || !writeText(script, scriptText(plot, data, target, out)))
        return fmt::format("cannot write the gnuplot files in {}", dir.path);
    const int rc = runGnuplot(gnuplot, script, log);
    if (rc != 0)
        return fmt::format("gnuplot ({}) failed{}{}", gnuplot, rc < 0 ? "" : fmt::format(" with status {}", rc),
                           firstLines(log, 6));
    struct stat st {};
    if (::stat(target.c_str(), &st) != 0 || st.st_size == 0)
        return fmt::format("gnuplot wrote no picture to {}{}", out, firstLines(log, 6));
    return "";
}

}  // namespace

std::string findGnuplot() {
    const char* path = std::getenv("PATH");
    std::stringstream ss(path ? path : "");
    std::string dir;
    while (std::getline(ss, dir, ':')) {
        const std::string p = (dir.empty() ? std::string(".") : dir) + "/gnuplot";
        if (::access(p.c_str(), X_OK) == 0) return p;
    }
    return "";
}

std::string drawGnuplot(const Plot& plot, const std::string& gnuplot, const std::string& out) {
    TempDir dir;
    if (dir.path.empty()) return fmt::format("cannot make a temporary folder: {}", std::strerror(errno));
    // gnuplot draws into the private folder; the picture then reaches `out`
    // through tt::writeFileAtomic (never by opening a name in the output folder)
    const std::string picture = dir.path + "/picture";
    if (std::string err = render(plot, gnuplot, out, dir, picture); !err.empty()) return err;
    std::string bytes;
    if (!tt::readFile(picture, bytes)) return fmt::format("cannot read the picture gnuplot drew in {}", dir.path);
    return tt::writeFileAtomic(out, bytes);
}

}  // namespace tp
