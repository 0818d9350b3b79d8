// Which panel a column goes to and what its axis says: the kind of quantity and
// its unit are guessed from the output name (deck spec §7). A rotation and a
// translation of a hinge share the names H<k>.Q<i>, so the listing next to the
// .csv (PREFIX.out), when there is one, tells how many rotations each hinge has.
#pragma once
#include <map>
#include <string>
#include <vector>
#include "table.hpp"

namespace tp {

// Hinge ID → number of rotations (DOFs 1…NR rotate, the rest translate).
using HingeRotations = std::map<int, int>;

// From the "Tree:" lines of a Treetops listing ("body 2 RIGID at node 1 (GIMBAL 1R 2T)").
HingeRotations readHingeRotations(const std::string& listingPath);

struct Quantity {
    std::string group;  // panel label, e.g. "Angles"
    std::string unit;   // e.g. "rad", "" when unknown
};

Quantity classify(const std::string& name, const HingeRotations& hinges);

struct Panel {
    std::string label, unit;
    std::vector<int> columns;  // indices into Table::columns
};

// Axis label "Angles [rad]" (or just the label when the unit is unknown).
std::string axisLabel(const Panel& p);

// The y range a panel is drawn with: the data's minimum and maximum, except for
// a flat panel (every value equal, or the spread below 1e-5 of the magnitude,
// where axis labels of six or so digits would all read the same), which is
// drawn centred on its value ± a round pad (the power of ten at or below the
// value, or ±1 about 0). `flat` says which it was. No finite value: −1…1.
struct YRange {
    double lo = -1, hi = 1;
    bool flat = false;
};
YRange panelRange(const Table& t, const Panel& p);

// Splits text into lines of at most `width` characters at blanks (a word
// longer than the width is cut); existing line breaks are kept.
std::vector<std::string> wrapText(const std::string& text, size_t width);

// Columns grouped by kind, groups in order of first appearance, at most
// `perPanel` curves in one panel (a larger group fills several).
std::vector<Panel> makePanels(const Table& t, const std::vector<int>& columns, const HingeRotations& hinges,
                              size_t perPanel);

}  // namespace tp
