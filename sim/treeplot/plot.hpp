// What is plotted: the table, the panels, the title and the note of an
// incomplete run; and the two ways of drawing it.
#pragma once
#include <ostream>
#include <string>
#include <vector>
#include "panels.hpp"
#include "table.hpp"

namespace tp {

struct Plot {
    const Table* table = nullptr;
    std::vector<Panel> panels;
    std::string title;  // --title, or the run title, or the file name
    std::string note;   // "run incomplete: t=…: cause", or ""
    std::string xlabel = "TIME [s]";   // --xlabel: a campaign plot's first column is no time
    bool points = false;               // --points: marks without lines (a scatter plot)
};

// Curves per panel: six keeps an ASCII panel's legend within 24 lines.
constexpr size_t kCurvesPerPanel = 6;

// Terminal plot, each panel within 80 columns × 24 lines.
void drawAscii(const Plot& plot, std::ostream& os);

// Writes `out` (.png or .svg) through gnuplot; "" or the reason it failed.
std::string drawGnuplot(const Plot& plot, const std::string& gnuplot, const std::string& out);

// Path of the gnuplot program on PATH, or "" when it is not installed.
std::string findGnuplot();

}  // namespace tp
