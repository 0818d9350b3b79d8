// Campaign summaries: per-run metrics of chosen outputs from each case's .csv
// (manual/outputs.md), requirements on them, and the summary subcommand.
#pragma once
#include <string>
#include <vector>

namespace tt::campaign {

// A run's time histories: header names (names[0] is TIME) and rows.
struct Series {
    std::vector<std::string> names;
    std::vector<std::vector<double>> rows;
    bool incomplete = false;   // the `# incomplete: ...` line of a failed run
};

// Reads a treetops .csv; "" or why it cannot.
std::string readSeries(const std::string& path, Series& s);

enum Metric { kMin, kMax, kFinal, kTmin, kTmax, kMetrics };
const char* metricName(int m);   // "MIN", "MAX", "FINAL", "TMIN", "TMAX"

// MIN, MAX, FINAL and the times of the (first) minimum and maximum of column `col`.
std::vector<double> metricsOf(const Series& s, int col);

// A limit on one metric of one output: "CLEAR.MIN>0.1" or "H1.Q1.MAX<0.5".
struct Requirement {
    std::string output;   // upper case
    int metric = kMin;
    bool greater = true;  // the requirement is metric > limit
    double limit = 0;
    std::string text;
    bool met(double v) const { return greater ? v > limit : v < limit; }
};

// "" or why the text is not a requirement.
std::string parseRequirement(const std::string& text, Requirement& r);

// `treetops campaign summary DIR ...`; the exit status.
int summaryMain(const std::vector<std::string>& args);

}  // namespace tt::campaign
