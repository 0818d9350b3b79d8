// The plain terminal plot: a character grid per panel, the y axis labelled with
// the panel's maximum, middle and minimum, the time axis with its ends and
// middle, and a legend giving each curve's minimum and maximum and when.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include "plot.hpp"

namespace tp {

namespace {

constexpr int kWidth = 80;           // terminal columns
constexpr int kLines = 24;           // lines per panel
constexpr int kLabel = 10;           // y-label field
constexpr int kPlotW = kWidth - kLabel - 2;  // between the two '|' borders
constexpr char kSymbols[] = "*+ox#@";

struct Range {
    double lo = INFINITY, hi = -INFINITY;
    void add(double v) {
        if (!std::isfinite(v)) return;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
    }
    // An empty or zero-width range is widened so that the mapping is defined.
    void settle() {
        if (lo > hi) lo = -1, hi = 1;
        if (lo == hi) {
            const double pad = lo == 0 ? 1 : std::abs(lo) * 0.1;
            lo -= pad, hi += pad;
        }
    }
};

// The plot is ASCII: units lose their middle dot and superscript.
std::string asciiText(std::string s) {
    const std::pair<const char*, const char*> subs[] = {{"·", "*"}, {"²", "^2"}};
    for (const auto& [from, to] : subs)
        for (size_t p; (p = s.find(from)) != std::string::npos;) s.replace(p, std::strlen(from), to);
    return s;
}

// Axis labels to four digits of the axis span, so that a middle value of
// 1.9e-07 on a ±0.5 axis reads 0, and 1000000.5 on an axis 1 wide keeps its
// last digit (at most 8 digits, and never more than the 10 columns of the
// label field).
std::string axisNumber(double v, double span) {
    if (!(span > 0) || !std::isfinite(span) || !std::isfinite(v)) return fmt::format("{:.4g}", v);
    const int quantum = static_cast<int>(std::floor(std::log10(span))) - 3;
    const double q = std::pow(10.0, quantum);
    v = std::round(v / q) * q;
    if (v == 0) return "0";
    const int lead = static_cast<int>(std::floor(std::log10(std::abs(v))));
    // a short exponent, and fewer digits when the label would still not fit
    // its field, so that every row of the panel keeps its border in place
    std::string s;
    for (int digits = std::clamp(lead - quantum + 1, 1, 8); digits >= 1; --digits) {
        s = fmt::format("{:.{}g}", v, digits);
        // a one-digit exponent without its leading zero: e-05 → e-5
        if (const size_t e = s.find('e'); e != std::string::npos && e + 2 < s.size() && s[e + 2] == '0' && e + 3 < s.size())
            s.erase(e + 2, 1);
        if (static_cast<int>(s.size()) <= kLabel) break;
    }
    return s;
}

struct Grid {
    int rows;
    std::vector<std::string> cells;
    Grid(int h) : rows(h), cells(h, std::string(kPlotW, ' ')) {}
    void put(int r, int c, char ch) {
        if (r >= 0 && r < rows && c >= 0 && c < kPlotW) cells[r][c] = ch;
    }
};

int toCell(double v, const Range& r, int n, bool flip) {
    const double f = (v - r.lo) / (r.hi - r.lo);
    return static_cast<int>(std::lround((flip ? 1 - f : f) * (n - 1)));
}

// Consecutive samples are joined by the cells between them, so that a steep
// curve reads as one line.
void drawCurve(Grid& g, const std::vector<double>& t, const std::vector<double>& y, const Range& tr,
               const Range& yr, char sym) {
    int pc = 0, pr = 0;
    bool have = false;
    for (size_t i = 0; i < y.size(); ++i) {
        if (!std::isfinite(y[i]) || !std::isfinite(t[i])) {
            have = false;
            continue;
        }
        const int c = toCell(t[i], tr, kPlotW, false), r = toCell(y[i], yr, g.rows, true);
        const int steps = have ? std::max(std::abs(c - pc), std::abs(r - pr)) : 0;
        for (int s = 1; s <= steps; ++s)
            g.put(static_cast<int>(std::lround(pr + double(r - pr) * s / steps)),
                  static_cast<int>(std::lround(pc + double(c - pc) * s / steps)), sym);
        g.put(r, c, sym);
        pc = c, pr = r, have = true;
    }
}

std::string legendEntry(const Table& t, int col, char sym) {
    const std::vector<double>& y = t.columns[col];
    const std::vector<double>& time = t.columns[0];
    size_t imin = y.size(), imax = y.size();
    for (size_t i = 0; i < y.size(); ++i) {
        if (!std::isfinite(y[i])) continue;
        if (imin == y.size() || y[i] < y[imin]) imin = i;
        if (imax == y.size() || y[i] > y[imax]) imax = i;
    }
    std::string s = imin == y.size()
                        ? fmt::format("  {} {:<12} no finite values", sym, t.names[col])
                        : fmt::format("  {} {:<12} min {:.5g} (t={:.5g}) max {:.5g} (t={:.5g})", sym, t.names[col],
                                      y[imin], time[imin], y[imax], time[imax]);
    if (s.size() > kWidth) s.resize(kWidth);
    return s;
}

std::string timeAxis(const Range& tr, const std::string& label) {
    std::string line = fmt::format("{:>{}} ", label, kLabel);
    line.resize(kWidth, ' ');
    const double span = tr.hi - tr.lo;
    const std::string a = axisNumber(tr.lo, span), m = axisNumber(0.5 * (tr.lo + tr.hi), span),
                      b = axisNumber(tr.hi, span);
    const int left = kLabel + 1, right = kLabel + kPlotW;
    line.replace(left, a.size(), a);
    line.replace(left + kPlotW / 2 - static_cast<int>(m.size()) / 2, m.size(), m);
    line.replace(right - b.size() + 1, b.size(), b);
    line.resize(line.find_last_not_of(' ') + 1);
    return line;
}

void drawPanel(const Plot& plot, size_t index, std::ostream& os) {
    const Table& t = *plot.table;
    const Panel& p = plot.panels[index];
    Range tr, yr;
    for (double v : t.columns[0]) tr.add(v);
    tr.settle();
    const YRange y = panelRange(t, p);   // a flat panel gets a padded range, so its labels differ
    yr.lo = y.lo, yr.hi = y.hi;
    // title, axis, time labels and one legend line per curve around the grid
    // (an odd count puts the middle label exactly halfway)
    int rows = kLines - 3 - static_cast<int>(p.columns.size());
    if (rows % 2 == 0) --rows;
    Grid g(rows);
    if (yr.lo < 0 && yr.hi > 0) {
        const int zr = toCell(0, yr, rows, true);
        for (int c = 0; c < kPlotW; c += 2) g.put(zr, c, '.');
    }
    for (size_t i = 0; i < p.columns.size(); ++i)
        drawCurve(g, t.columns[0], t.columns[p.columns[i]], tr, yr, kSymbols[i % (sizeof kSymbols - 1)]);
    os << fmt::format("Panel {}/{}: {}\n", index + 1, plot.panels.size(), asciiText(axisLabel(p)));
    for (int r = 0; r < rows; ++r) {
        std::string label;
        const double span = yr.hi - yr.lo;
        if (r == 0) label = axisNumber(yr.hi, span);
        else if (r == rows - 1) label = axisNumber(yr.lo, span);
        else if (r == rows / 2) label = axisNumber(0.5 * (yr.hi + yr.lo), span);
        os << fmt::format("{:>{}}|{}|\n", label, kLabel, g.cells[r]);
    }
    os << std::string(kLabel, ' ') << '+' << std::string(kPlotW, '-') << "+\n";
    os << timeAxis(tr, plot.xlabel) << '\n';
    for (size_t i = 0; i < p.columns.size(); ++i)
        os << legendEntry(t, p.columns[i], kSymbols[i % (sizeof kSymbols - 1)]) << '\n';
}

}  // namespace

void drawAscii(const Plot& plot, std::ostream& os) {
    // long titles and notes are wrapped, not run past the 80 columns
    for (const std::string& line : wrapText(plot.title, kWidth)) os << line << '\n';
    if (!plot.note.empty())
        for (const std::string& line : wrapText("note: " + plot.note, kWidth)) os << line << '\n';
    for (size_t i = 0; i < plot.panels.size(); ++i) {
        os << '\n';
        drawPanel(plot, i, os);
    }
}

}  // namespace tp
