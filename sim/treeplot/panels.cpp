#include "panels.hpp"
#include <algorithm>
#include <cmath>
#include <sstream>
#include <fstream>
#include <regex>
#include "model/names.hpp"

namespace tp {

HingeRotations readHingeRotations(const std::string& listingPath) {
    HingeRotations h;
    std::ifstream in(listingPath);
    const std::regex tree(R"(body (\d+) (RIGID|FLEX) at node \d+ \((GIMBAL|SPHERE) (\d+)R (\d+)T)");
    std::string line;
    std::smatch m;
    while (std::getline(in, line))
        if (std::regex_search(line, m, tree)) h[std::stoi(m[1])] = std::stoi(m[4]);
    return h;
}

namespace {

// 1 rotation, 0 translation, -1 unknown (no listing).
int isRotation(const tt::OutputName& n, const HingeRotations& hinges) {
    const auto it = hinges.find(n.id);
    if (it == hinges.end()) return -1;
    return n.index <= it->second ? 1 : 0;
}

// Hinge DOF quantities: {rotation, translation, unknown}.
Quantity hingeQuantity(const tt::OutputName& n, const HingeRotations& hinges, const Quantity (&q)[3]) {
    const int r = isRotation(n, hinges);
    return r == 1 ? q[0] : r == 0 ? q[1] : q[2];
}

}  // namespace

Quantity classify(const std::string& name, const HingeRotations& hinges) {
    using tt::OutKind;
    const std::optional<tt::OutputName> parsed = tt::parseOutputName(name);
    if (!parsed) return {"Other", ""};
    const tt::OutputName& n = *parsed;
    switch (n.kind) {
        case OutKind::HingeQ:
            return hingeQuantity(n, hinges, {{"Angles", "rad"}, {"Positions", "m"}, {"Hinge coordinates", "rad or m"}});
        case OutKind::HingeU:
            return hingeQuantity(n, hinges,
                                 {{"Angular rates", "rad/s"}, {"Velocities", "m/s"}, {"Hinge rates", "rad/s or m/s"}});
        case OutKind::HingeUD:
            return hingeQuantity(n, hinges,
                                 {{"Angular accelerations", "rad/s²"}, {"Accelerations", "m/s²"},
                                  {"Hinge accelerations", "rad/s² or m/s²"}});
        case OutKind::HingeF:
            return hingeQuantity(n, hinges, {{"Torques", "N·m"}, {"Forces", "N"}, {"Driving forces", "N·m or N"}});
        case OutKind::HingeE:
        case OutKind::BodyE: return {"Euler parameters", "1"};
        case OutKind::ModalE: return {"Modal coordinates", "1"};
        case OutKind::ModalED: return {"Modal rates", "1/s"};
        case OutKind::ModalEDD: return {"Modal accelerations", "1/s²"};
        case OutKind::BodyPos:
        case OutKind::NodePos: return {"Positions", "m"};
        case OutKind::BodyW:
        case OutKind::WheelSpin: return {"Angular rates", "rad/s"};
        case OutKind::Signal: return {"Signals", ""};
        case OutKind::Energy:
        case OutKind::Work: return {"Energy and work", "J"};
        case OutKind::AngMom: return {"Angular momentum", "kg·m²/s"};
        case OutKind::LinMom: return {"Linear momentum", "kg·m/s"};
    }
    return {"Other", ""};
}

std::string axisLabel(const Panel& p) { return p.unit.empty() ? p.label : p.label + " [" + p.unit + "]"; }

std::vector<Panel> makePanels(const Table& t, const std::vector<int>& columns, const HingeRotations& hinges,
                              size_t perPanel) {
    std::vector<Panel> groups;
    for (int c : columns) {
        const Quantity q = classify(t.names[c], hinges);
        auto it = std::find_if(groups.begin(), groups.end(),
                               [&](const Panel& p) { return p.label == q.group && p.unit == q.unit; });
        if (it == groups.end()) groups.push_back({q.group, q.unit, {c}});
        else it->columns.push_back(c);
    }
    std::vector<Panel> panels;
    for (const Panel& g : groups)
        for (size_t i = 0; i < g.columns.size(); i += perPanel) {
            const size_t end = std::min(g.columns.size(), i + perPanel);
            panels.push_back({g.label, g.unit, {g.columns.begin() + i, g.columns.begin() + end}});
        }
    return panels;
}

YRange panelRange(const Table& t, const Panel& p) {
    double lo = INFINITY, hi = -INFINITY;
    for (int c : p.columns)
        for (double v : t.columns[c])
            if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
    YRange r;
    if (lo > hi) return r;
    const double mag = std::max(std::abs(lo), std::abs(hi));
    if (hi - lo > 1e-5 * mag) {
        r.lo = lo, r.hi = hi;
        return r;
    }
    const double c = 0.5 * (lo + hi);
    const double pad = c == 0 ? 1 : std::pow(10.0, std::floor(std::log10(std::abs(c))));
    r.lo = c - pad, r.hi = c + pad, r.flat = true;
    return r;
}

std::vector<std::string> wrapText(const std::string& text, size_t width) {
    std::vector<std::string> lines;
    std::stringstream paragraphs(text);
    std::string para;
    while (std::getline(paragraphs, para)) {
        std::stringstream words(para);
        std::string word, line;
        while (words >> word) {
            while (word.size() > width) {
                if (!line.empty()) lines.push_back(line), line.clear();
                lines.push_back(word.substr(0, width));
                word.erase(0, width);
            }
            if (word.empty()) continue;
            if (line.empty()) line = word;
            else if (line.size() + 1 + word.size() <= width) line += " " + word;
            else lines.push_back(line), line = word;
        }
        lines.push_back(line);
    }
    if (lines.empty()) lines.push_back("");
    return lines;
}

}  // namespace tp
