// treeplot: time histories from a Treetops .csv file, one panel per kind of
// quantity (angles, rates, positions, energy and work, …), drawn by gnuplot
// into a .png or .svg file, or as a plain terminal plot.
// Exit 0 success, 1 plot failure, 2 usage error (bad option, missing file,
// unknown name).
#include <algorithm>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>
#include "util/guard.hpp"
#include "plot.hpp"
#include "util/files.hpp"

namespace {

const char* kUsage =
    "usage: treeplot CSV NAME... [-o FILE.png|FILE.svg|FILE.txt] [--title T] [--ascii]\n"
    "                [--overlay] [--points] [--xlabel X] [--ylabel Y]\n"
    "       treeplot --help | --version\n"
    "NAME is an output name of the .csv header (case-insensitive); ALL plots every column.\n"
    "Without -o, or with --ascii, the plot is drawn on the terminal.\n";

struct Options {
    std::string csv, out, title, xlabel, ylabel;
    std::vector<std::string> names;
    bool ascii = false, help = false, version = false, overlay = false, points = false;
};

int usageError(const std::string& what) {
    std::cerr << "treeplot: error: " << what << "\n" << kUsage;
    return 2;
}

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// "" or the usage problem.
std::string parseArgs(int argc, char** argv, Options& o) {
    bool optionsDone = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool takesValue = a == "-o" || a == "--title" || a == "--xlabel" || a == "--ylabel";
        if (!optionsDone && takesValue) {
            if (i + 1 >= argc) return fmt::format("option {} needs a value", a);
            (a == "-o" ? o.out : a == "--title" ? o.title : a == "--xlabel" ? o.xlabel : o.ylabel) = argv[++i];
        } else if (!optionsDone && a == "--ascii") o.ascii = true;
        else if (!optionsDone && a == "--overlay") o.overlay = true;
        else if (!optionsDone && a == "--points") o.points = true;
        else if (!optionsDone && (a == "-h" || a == "--help")) o.help = true;
        else if (!optionsDone && a == "--version") o.version = true;
        else if (!optionsDone && a == "--") optionsDone = true;
        else if (!optionsDone && a.size() > 1 && a[0] == '-') return fmt::format("unknown option \"{}\"", a);
        else if (o.csv.empty()) o.csv = a;
        else o.names.push_back(a);
    }
    if (o.help || o.version) return "";
    if (o.csv.empty()) return "no CSV file given";
    if (o.names.empty()) return "no NAME given (ALL plots every column)";
    if (!o.out.empty() && !endsWith(o.out, ".png") && !endsWith(o.out, ".svg") && !endsWith(o.out, ".txt"))
        return fmt::format("-o {}: the file name must end in .png, .svg or .txt", o.out);
    if (o.ascii && (endsWith(o.out, ".png") || endsWith(o.out, ".svg")))
        return fmt::format("--ascii draws text: -o {} must end in .txt", o.out);
    return "";
}

std::string availableNames(const tp::Table& t) {
    std::string s;
    for (size_t j = 1; j < t.names.size(); ++j) s += (j > 1 ? " " : "") + t.names[j];
    return s.empty() ? "(none)" : s;
}

// Column indices of the names, in order, ALL expanded, repeats dropped;
// "" or the first unknown name with the list of the available ones.
std::string selectColumns(const tp::Table& t, const Options& o, std::vector<int>& cols) {
    auto add = [&](int c) {
        if (std::find(cols.begin(), cols.end(), c) == cols.end()) cols.push_back(c);
    };
    for (const std::string& n : o.names) {
        if (tp::upper(n) == "ALL") {
            for (size_t j = 1; j < t.names.size(); ++j) add(static_cast<int>(j));
            continue;
        }
        const int c = tp::findColumn(t, n);
        if (c == 0) return fmt::format("TIME is the horizontal axis, not a curve");
        if (c < 0) return fmt::format("no column \"{}\" in {}; available: {}", n, o.csv, availableNames(t));
        add(c);
    }
    if (cols.empty()) return fmt::format("{} has no columns besides TIME", o.csv);
    return "";
}

std::string stem(const std::string& csv) {
    return endsWith(csv, ".csv") ? csv.substr(0, csv.size() - 4) : csv;
}

// The run title from the listing's banner ("TREETOPS  <title>"), or "".
std::string runTitle(const std::string& listing) {
    std::ifstream in(listing);
    std::string line;
    for (int i = 0; i < 3 && std::getline(in, line); ++i)
        if (line.rfind("TREETOPS  ", 0) == 0) return line.substr(10);
    return "";
}

tp::Plot makePlot(const tp::Table& t, const Options& o, const std::vector<int>& cols) {
    const std::string listing = stem(o.csv) + ".out";
    tp::Plot p;
    p.table = &t;
    const tp::HingeRotations hinges = tp::readHingeRotations(listing);
    if (o.overlay) {
        // every curve in one panel, labelled as the first one's kind
        const tp::Quantity q = tp::classify(t.names[cols.front()], hinges);
        p.panels = {tp::Panel{q.group, q.unit, cols}};
    } else p.panels = tp::makePanels(t, cols, hinges, tp::kCurvesPerPanel);
    if (!o.ylabel.empty())
        for (tp::Panel& panel : p.panels) panel = tp::Panel{o.ylabel, "", panel.columns};
    if (!o.xlabel.empty()) p.xlabel = o.xlabel;
    p.points = o.points;
    p.title = o.title;
    if (p.title.empty()) p.title = runTitle(listing);
    if (p.title.empty()) p.title = o.csv;
    if (!t.incomplete.empty()) p.note = "run incomplete: " + t.incomplete;
    return p;
}

int drawText(const tp::Plot& p, const std::string& out) {
    if (out.empty()) {
        tp::drawAscii(p, std::cout);
        return 0;
    }
    std::ostringstream text;
    tp::drawAscii(p, text);
    if (const std::string err = tt::writeFileAtomic(out, text.str()); !err.empty()) {
        std::cerr << "treeplot: error: " << err << "\n";
        return 1;
    }
    return 0;
}

int draw(const tp::Plot& p, const Options& o) {
    if (o.ascii || o.out.empty() || endsWith(o.out, ".txt")) return drawText(p, o.out);
    const std::string gnuplot = tp::findGnuplot();
    if (gnuplot.empty()) {
        // a picture cannot be made: show the data all the same, and say so
        std::cerr << "treeplot: error: gnuplot is not installed (Debian package gnuplot-nox), so " << o.out
                  << " was not written; the plot follows as text\n";
        tp::drawAscii(p, std::cout);
        return 1;
    }
    const std::string err = tp::drawGnuplot(p, gnuplot, o.out);
    if (!err.empty()) {
        std::cerr << "treeplot: error: " << err << "\n";
        return 1;
    }
    std::cerr << "treeplot: wrote " << o.out << "\n";
    return 0;
}

}  // namespace

static int programMain(int argc, char** argv) {
    Options o;
    if (const std::string err = parseArgs(argc, argv, o); !err.empty()) return usageError(err);
    if (o.help) {
        std::cout << kUsage;
        return 0;
    }
    if (o.version) {
        std::cout << "treeplot (Treetops) 0.1\n";
        return 0;
    }
    tp::Table t;
    if (const std::string err = tp::readTable(o.csv, t); !err.empty()) {
        std::cerr << "treeplot: error: " << err << "\n";
        return 2;
    }
    std::vector<int> cols;
    if (const std::string err = selectColumns(t, o, cols); !err.empty()) {
        std::cerr << "treeplot: error: " << err << "\n";
        return 2;
    }
    if (t.rows() == 0) {
        std::cerr << "treeplot: error: " << o.csv << " has no data rows"
                  << (t.incomplete.empty() ? "" : " (run incomplete: " + t.incomplete + ")") << "\n";
        return 1;
    }
    return draw(makePlot(t, o, cols), o);
}

// Whatever is thrown ends the program with a message and a documented status.
int main(int argc, char** argv) {
    return tt::guardedMain("treeplot", [&] { return programMain(argc, argv); });
}
