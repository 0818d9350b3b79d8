#include "campaign/summary.hpp"
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <iostream>
#include <map>
#include "campaign/campaign.hpp"
#include "campaign/runner.hpp"
#include "campaign/stats.hpp"
#include "util/format.hpp"
#include "util/files.hpp"

namespace fs = std::filesystem;

namespace tt::campaign {
namespace {

std::string upper(std::string s) {
    for (char& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    return s;
}

std::vector<std::string> splitLines(const std::string& text) {
    std::vector<std::string> lines;
    size_t pos = 0;
    while (pos < text.size()) {
        const size_t nl = text.find('\n', pos);
        lines.push_back(text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos));
        if (nl == std::string::npos) break;
        pos = nl + 1;
    }
    return lines;
}

std::vector<std::string> splitCommas(const std::string& line) {
    std::vector<std::string> out;
    size_t pos = 0;
    while (true) {
        const size_t c = line.find(',', pos);
        out.push_back(line.substr(pos, c == std::string::npos ? std::string::npos : c - pos));
        if (c == std::string::npos) return out;
        pos = c + 1;
    }
}

std::string num(double v) { return std::isnan(v) ? "" : fmt::format("{}", v); }

struct Manifest {
    std::vector<std::string> vars;
    std::vector<std::vector<std::string>> values;   // per run
};

std::string readManifest(const std::string& dir, Manifest& m) {
    std::string text;
    if (!readFile(dir + "/manifest.csv", text)) return dir + "/manifest.csv cannot be read; run treetops campaign generate first";
    const std::vector<std::string> lines = splitLines(text);
    if (lines.empty()) return dir + "/manifest.csv is empty; run treetops campaign generate again";
    std::vector<std::string> head = splitCommas(lines[0]);
    m.vars.assign(head.begin() + 1, head.end() - 1);
    for (size_t i = 1; i < lines.size(); ++i) {
        std::vector<std::string> row = splitCommas(lines[i]);
        if (row.size() != head.size()) return fmt::format("{}/manifest.csv line {}: {} fields, the header has {}; run treetops campaign generate again", dir, i + 1, row.size(), head.size());
        m.values.emplace_back(row.begin() + 1, row.end() - 1);
    }
    return "";
}

struct Options {
    std::string dir;
    std::vector<std::string> outputs;
    std::vector<Requirement> reqs;
    double confidence = 0.9;
    double target = 0;      // a probability to show: runs needed with zero failures
    int worst = 3;
    bool plot = false;
};

std::string parseOptions(const std::vector<std::string>& args, Options& o) {
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--plot") { o.plot = true; continue; }
        const bool valued = a == "--output" || a == "--require" || a == "--confidence" || a == "--target" || a == "--worst";
        if (valued && i + 1 >= args.size()) return a + " needs a value";
        if (!valued) {
            if (!a.empty() && a[0] == '-') return "unknown option " + a;
            if (!o.dir.empty()) return "more than one DIR given";
            o.dir = a;
            continue;
        }
        const std::string v = args[++i];
        double x = 0;
        const bool isNumber = parseReal(v, x) == RealStatus::Ok;
        if (a == "--output") o.outputs.push_back(upper(v));
        else if (a == "--require") {
            Requirement r;
            if (std::string why = parseRequirement(v, r); !why.empty()) return "--require " + v + ": " + why;
            o.reqs.push_back(r);
        } else if (!isNumber) return a + " needs a number, got " + v;
        else if (a == "--confidence" && (x <= 0 || x >= 1)) return "--confidence needs a number between 0 and 1 (0.9 for 90 %), got " + v;
        else if (a == "--target" && (x <= 0 || x >= 1)) return "--target needs a probability between 0 and 1, got " + v;
        else if (a == "--confidence") o.confidence = x;
        else if (a == "--target") o.target = x;
        else o.worst = std::max(0, static_cast<int>(x));
    }
    if (o.dir.empty()) return "no campaign folder given";
    return "";
}

struct RunRow {
    CaseStatus status;
    std::vector<double> metrics;   // per output, kMetrics each; NaN when not ok
};

// The metric columns of the summary, "NAME.MIN" ..., in order.
int metricColumn(const Options& o, const std::string& output, int metric) {
    for (size_t i = 0; i < o.outputs.size(); ++i)
        if (o.outputs[i] == output) return static_cast<int>(i) * kMetrics + metric;
    return -1;
}

void printStatistics(const Options& o, const std::vector<RunRow>& rows) {
    std::cout << fmt::format("{:<24} {:>6} {:>13} {:>13} {:>13} {:>13} {:>13} {:>13} {:>13}\n", "metric (ok runs)", "n",
                             "mean", "sigma", "min", "p5", "p50", "p95", "max");
    for (size_t k = 0; k < o.outputs.size() * kMetrics; ++k) {
        std::vector<double> v;
        for (const RunRow& r : rows)
            if (r.status.state == CaseState::Ok && !std::isnan(r.metrics[k])) v.push_back(r.metrics[k]);
        if (v.empty()) continue;
        const std::string name = o.outputs[k / kMetrics] + "." + metricName(static_cast<int>(k % kMetrics));
        std::cout << fmt::format("{:<24} {:>6} {:>13.6g} {:>13.6g} {:>13.6g} {:>13.6g} {:>13.6g} {:>13.6g} {:>13.6g}\n", name, v.size(),
                                 mean(v), stddev(v), percentile(v, 0), percentile(v, 5), percentile(v, 50), percentile(v, 95), percentile(v, 100));
    }
}

void printRequirement(const Options& o, const Requirement& r, const std::vector<RunRow>& rows) {
    const int col = metricColumn(o, r.output, r.metric);
    int complete = 0, met = 0;
    std::vector<std::pair<double, int>> margins;   // (margin, run): negative fails
    for (size_t i = 0; i < rows.size(); ++i) {
        const RunRow& row = rows[i];
        if (row.status.state == CaseState::Physics) {
            ++complete;   // a physics failure fails every requirement
            margins.push_back({-INFINITY, static_cast<int>(i)});
        } else if (row.status.state == CaseState::Ok) {
            ++complete;
            const double v = row.metrics[col];
            if (r.met(v)) ++met;
            margins.push_back({r.greater ? v - r.limit : r.limit - v, static_cast<int>(i)});
        }
    }
    const double lower = clopperPearsonLower(met, complete, o.confidence);
    std::cout << fmt::format("requirement {}: met in {} of {} complete runs (physics failures count as not met)\n", r.text, met, complete);
    std::cout << fmt::format("  P({}) >= {:.6g} at {:g} % confidence (one-sided Clopper-Pearson)\n", r.text, lower, o.confidence * 100);
    if (o.target > 0)
        std::cout << fmt::format("  P >= {:g} at {:g} % confidence needs {} runs with no failure\n", o.target, o.confidence * 100,
                                 runsNeeded(o.target, o.confidence));
    std::sort(margins.begin(), margins.end());
    for (int k = 0; k < o.worst && k < static_cast<int>(margins.size()); ++k) {
        const int run = margins[k].second;
        const std::string deck = runDir(o.dir, run) + "/deck.dat";
        std::cout << fmt::format("  worst {}: run {} ({}), margin {}: rerun alone with: treetops {}\n", k + 1, run,
                                 stateName(rows[run].status.state), num(margins[k].first), deck);
    }
}

std::string writeSummaryCsv(const Options& o, const Manifest& m, const std::vector<RunRow>& rows) {
    std::string text = "RUN";
    for (const std::string& v : m.vars) text += "," + v;
    text += ",STATUS";
    for (const std::string& out : o.outputs)
        for (int k = 0; k < kMetrics; ++k) text += "," + out + "." + metricName(k);
    text += "\n";
    for (size_t i = 0; i < rows.size(); ++i) {
        text += std::to_string(i);
        for (const std::string& v : m.values[i]) text += "," + v;
        const CaseState s = rows[i].status.state;
        text += std::string(",") + (s == CaseState::Ok ? "ok" : s == CaseState::Physics ? "physics" : s == CaseState::Infra ? "infra" : "missing");
        for (double x : rows[i].metrics) text += "," + num(x);
        text += "\n";
    }
    return writeFileAtomic(o.dir + "/summary.csv", text);
}

// Runs treeplot; says what it drew or that it failed.
void treeplotInto(const std::string& treeplot, std::vector<std::string> args, const std::string& png) {
    args.insert(args.begin(), treeplot);
    if (spawnAndWait(args) == 0) std::cerr << "treetops campaign: plotted " << png << "\n";
    else std::cerr << "treetops campaign: warning: treeplot could not draw " << png << "\n";
}

// Every run's history of one output in one .csv (TIME and RUNnnnnn columns), drawn by treeplot.
void plotOverlay(const Options& o, const std::string& output, const std::vector<Series>& series, const std::string& treeplot) {
    std::vector<const Series*> used;
    std::vector<int> runs, cols;
    for (size_t i = 0; i < series.size(); ++i) {
        const Series& s = series[i];
        const auto it = std::find(s.names.begin(), s.names.end(), output);
        if (s.rows.empty() || it == s.names.end()) continue;
        if (!used.empty() && s.rows.size() != used.front()->rows.size()) continue;   // another time grid
        used.push_back(&s);
        runs.push_back(static_cast<int>(i));
        cols.push_back(static_cast<int>(it - s.names.begin()));
    }
    if (used.empty()) return;
    std::string text = "TIME";
    for (int r : runs) text += fmt::format(",RUN{:05d}", r);
    text += "\n";
    for (size_t row = 0; row < used.front()->rows.size(); ++row) {
        text += num(used.front()->rows[row][0]);
        for (size_t k = 0; k < used.size(); ++k) text += "," + num(used[k]->rows[row][cols[k]]);
        text += "\n";
    }
    const std::string csv = o.dir + "/plots/" + output + ".csv", png = o.dir + "/plots/" + output + ".png";
    writeFileAtomic(csv, text);
    treeplotInto(treeplot, {csv, "ALL", "-o", png, "--overlay", "--ylabel", output, "--title", output + ", every run"}, png);
}

// A step outline of the histogram of `values` (Sturges' number of bins).
void plotHistogram(const Options& o, const std::string& name, const std::vector<double>& values, const std::string& treeplot) {
    if (values.empty()) return;
    const int bins = static_cast<int>(std::ceil(std::log2(static_cast<double>(values.size())))) + 1;
    double lo = *std::min_element(values.begin(), values.end()), hi = *std::max_element(values.begin(), values.end());
    if (hi == lo) {
        const double pad = lo == 0 ? 0.5 : 0.5 * std::abs(lo);
        lo -= pad;
        hi += pad;
    }
    std::vector<int> count(bins, 0);
    for (double v : values) ++count[std::min(bins - 1, static_cast<int>((v - lo) / (hi - lo) * bins))];
    std::string text = "TIME,RUNS\n" + num(lo) + ",0\n";
    for (int b = 0; b < bins; ++b) {
        const double left = lo + (hi - lo) * b / bins, right = lo + (hi - lo) * (b + 1) / bins;
        text += fmt::format("{},{}\n{},{}\n", num(left), count[b], num(right), count[b]);
    }
    text += num(hi) + ",0\n";
    const std::string base = o.dir + "/plots/" + name + ".hist";
    writeFileAtomic(base + ".csv", text);
    treeplotInto(treeplot, {base + ".csv", "RUNS", "-o", base + ".png", "--xlabel", name, "--ylabel", "runs",
                            "--title", fmt::format("{}: histogram of {} ok runs", name, values.size())}, base + ".png");
}

// One input against one metric, a point per ok run.
void plotScatter(const Options& o, const std::string& input, const std::string& metric,
                 std::vector<std::pair<double, double>> points, const std::string& treeplot) {
    if (points.empty()) return;
    std::sort(points.begin(), points.end());
    std::string text = "TIME," + metric + "\n";
    for (const auto& [x, y] : points) text += num(x) + "," + num(y) + "\n";
    const std::string base = o.dir + "/plots/" + metric + ".vs." + input;
    writeFileAtomic(base + ".csv", text);
    treeplotInto(treeplot, {base + ".csv", metric, "-o", base + ".png", "--points", "--xlabel", input, "--ylabel", metric,
                            "--title", metric + " against " + input}, base + ".png");
}

void plotAll(const Options& o, const Manifest& m, const std::vector<RunRow>& rows, const std::vector<Series>& series) {
    std::error_code ec;
    fs::create_directories(o.dir + "/plots", ec);
    const fs::path self = fs::read_symlink("/proc/self/exe", ec);
    const std::string treeplot = ec ? "treeplot" : (self.parent_path() / "treeplot").string();
    for (const std::string& out : o.outputs) plotOverlay(o, out, series, treeplot);
    for (const Requirement& r : o.reqs) {
        const int col = metricColumn(o, r.output, r.metric);
        const std::string name = r.output + "." + metricName(r.metric);
        std::vector<double> values;
        for (const RunRow& row : rows)
            if (row.status.state == CaseState::Ok) values.push_back(row.metrics[col]);
        plotHistogram(o, name, values, treeplot);
        for (size_t v = 0; v < m.vars.size(); ++v) {
            std::vector<std::pair<double, double>> points;
            for (size_t i = 0; i < rows.size(); ++i) {
                double x = 0;
                if (rows[i].status.state == CaseState::Ok && parseReal(m.values[i][v], x) == RealStatus::Ok)
                    points.push_back({x, rows[i].metrics[col]});
            }
            plotScatter(o, m.vars[v], name, points, treeplot);
        }
    }
}

}  // namespace

const char* metricName(int m) {
    static const char* names[] = {"MIN", "MAX", "FINAL", "TMIN", "TMAX"};
    return names[m];
}

std::string readSeries(const std::string& path, Series& s) {
    std::string text;
    if (!readFile(path, text)) return path + " cannot be read";
    const std::vector<std::string> lines = splitLines(text);
    if (lines.empty()) return path + " is empty";
    for (std::string& n : splitCommas(lines[0])) s.names.push_back(upper(n));
    for (size_t i = 1; i < lines.size(); ++i) {
        if (lines[i].rfind("#", 0) == 0) {
            s.incomplete = s.incomplete || lines[i].find("incomplete") != std::string::npos;
            continue;
        }
        std::vector<double> row;
        for (const std::string& f : splitCommas(lines[i])) {
            double v = 0;
            if (parseReal(f, v) != RealStatus::Ok) v = std::nan("");
            row.push_back(v);
        }
        if (row.size() != s.names.size()) return fmt::format("{} line {}: {} values, the header names {}", path, i + 1, row.size(), s.names.size());
        s.rows.push_back(std::move(row));
    }
    return "";
}

std::vector<double> metricsOf(const Series& s, int col) {
    std::vector<double> m(kMetrics, std::nan(""));
    for (const std::vector<double>& row : s.rows) {
        const double v = row[col];
        if (std::isnan(m[kMin]) || v < m[kMin]) { m[kMin] = v; m[kTmin] = row[0]; }
        if (std::isnan(m[kMax]) || v > m[kMax]) { m[kMax] = v; m[kTmax] = row[0]; }
        m[kFinal] = v;
    }
    return m;
}

std::string parseRequirement(const std::string& text, Requirement& r) {
    const size_t op = text.find_first_of("<>");
    if (op == std::string::npos) return "expected NAME.METRIC>LIMIT or NAME.METRIC<LIMIT";
    const std::string lhs = upper(text.substr(0, op));
    const size_t dot = lhs.find_last_of('.');
    if (dot == std::string::npos) return "expected NAME.METRIC (METRIC one of MIN MAX FINAL TMIN TMAX) before the comparison";
    r.output = lhs.substr(0, dot);
    r.metric = -1;
    for (int m = 0; m < kMetrics; ++m)
        if (lhs.substr(dot + 1) == metricName(m)) r.metric = m;
    if (r.metric < 0) return "the METRIC after the last '.' must be MIN, MAX, FINAL, TMIN or TMAX";
    r.greater = text[op] == '>';
    if (parseReal(text.substr(op + 1), r.limit) != RealStatus::Ok) return "the LIMIT after the comparison must be a number";
    r.text = r.output + "." + metricName(r.metric) + (r.greater ? " > " : " < ") + text.substr(op + 1);
    return "";
}

int summaryMain(const std::vector<std::string>& args) {
    Options o;
    if (std::string why = parseOptions(args, o); !why.empty()) {
        std::cerr << "treetops campaign summary: error: " << why << "\n"
                  << "usage: treetops campaign summary DIR [--output NAME]... [--require NAME.METRIC>LIMIT]... [--confidence C] [--target P] [--worst N] [--plot]\n";
        return 2;
    }
    Manifest m;
    if (std::string why = readManifest(o.dir, m); !why.empty()) {
        std::cerr << "treetops campaign summary: error: " << why << "\n";
        return 2;
    }
    const int runs = static_cast<int>(m.values.size());
    std::vector<Series> series(runs);
    std::vector<RunRow> rows(runs);
    for (int i = 0; i < runs; ++i) {
        rows[i].status = caseStatus(o.dir, i);
        if (rows[i].status.state != CaseState::Ok && rows[i].status.state != CaseState::Physics) continue;
        if (std::string why = readSeries(runDir(o.dir, i) + "/out/case.csv", series[i]); !why.empty()) {
            std::cerr << "treetops campaign summary: error: run " << i << ": " << why << "; rerun the case\n";
            return 1;
        }
        if (o.outputs.empty()) o.outputs.assign(series[i].names.begin() + 1, series[i].names.end());
    }
    for (const Requirement& r : o.reqs)
        if (std::find(o.outputs.begin(), o.outputs.end(), r.output) == o.outputs.end()) o.outputs.push_back(r.output);
    for (int i = 0; i < runs; ++i) {
        rows[i].metrics.assign(o.outputs.size() * kMetrics, std::nan(""));
        if (rows[i].status.state != CaseState::Ok) continue;   // a failed run's partial history is no metric
        for (size_t k = 0; k < o.outputs.size(); ++k) {
            const auto it = std::find(series[i].names.begin(), series[i].names.end(), o.outputs[k]);
            if (it == series[i].names.end()) {
                std::cerr << "treetops campaign summary: error: run " << i << " has no output " << o.outputs[k]
                          << " (its OUTPUT card names the columns of its .csv)\n";
                return 2;
            }
            const std::vector<double> mk = metricsOf(series[i], static_cast<int>(it - series[i].names.begin()));
            std::copy(mk.begin(), mk.end(), rows[i].metrics.begin() + static_cast<long>(k) * kMetrics);
        }
    }
    if (std::string err = writeSummaryCsv(o, m, rows); !err.empty()) {
        std::cerr << "treetops campaign summary: error: " << err << "\n";
        return 1;
    }
    int counts[4] = {0, 0, 0, 0};
    for (const RunRow& r : rows) ++counts[static_cast<int>(r.status.state)];
    std::cout << fmt::format("{}: {} runs: {} ok, {} physics failures, {} infrastructure failures, {} missing\n", o.dir, runs,
                             counts[1], counts[2], counts[3], counts[0]);
    printStatistics(o, rows);
    for (const Requirement& r : o.reqs) printRequirement(o, r, rows);
    if (o.plot) plotAll(o, m, rows, series);
    std::cerr << "treetops campaign: wrote " << o.dir << "/summary.csv\n";
    return counts[0] + counts[3] > 0 ? 1 : 0;
}

}  // namespace tt::campaign
