// Every field table of manual/deck-reference.md ("| Field | Columns | Type |
// Unit | Default | Req. |" under a "### CARD" heading) agrees with the card
// table: the same field names in the same order, at the columns fieldPos
// gives, and (where the manual gives them) the catalogue's defaults and units.
#include <doctest/doctest.h>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>
#include "core/catalogue.hpp"
#include "deck/cards.hpp"

using namespace tt;

namespace {

std::string trim(const std::string& s) {
    size_t a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
    return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

// The cells of a table row; "\|" inside a cell is a literal bar.
std::vector<std::string> cells(const std::string& row) {
    std::vector<std::string> out;
    std::string cur;
    for (size_t i = 1; i < row.size(); ++i) {
        if (row[i] == '|' && row[i - 1] != '\\') {
            out.push_back(trim(cur));
            cur.clear();
        } else {
            cur += row[i];
        }
    }
    return out;
}

std::vector<std::string> split(const std::string& s, const std::string& sep) {
    std::vector<std::string> out;
    size_t at = 0;
    for (size_t k; (k = s.find(sep, at)) != std::string::npos; at = k + sep.size()) out.push_back(trim(s.substr(at, k - at)));
    out.push_back(trim(s.substr(at)));
    return out;
}

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
    for (size_t k = 0; (k = s.find(from, k)) != std::string::npos; k += to.size()) s.replace(k, from.size(), to);
    return s;
}

struct Range { int line, first, last; };

// "L2 9–20, 21–32" (one range per name) or "L2 9–20 … 69–80" (consecutive fields).
std::vector<Range> ranges(const std::string& columns, size_t names) {
    std::vector<Range> out;
    if (columns.size() < 3 || columns[0] != 'L') return out;
    const int line = std::stoi(columns.substr(1)) - 1;
    const std::string rest = columns.substr(columns.find(' ') + 1);
    const bool ellipsis = rest.find("…") != std::string::npos;
    for (const std::string& r : split(replaceAll(rest, " … ", ", "), ", ")) {
        const size_t dash = r.find("–");
        if (dash == std::string::npos) return {};
        out.push_back({line, std::stoi(r.substr(0, dash)), std::stoi(r.substr(dash + 3))});
    }
    if (ellipsis && out.size() == 2)
        for (size_t k = 1; out.size() < names; ++k) out.insert(out.end() - 1, {line, out[0].first + 12 * int(k), out[0].last + 12 * int(k)});
    return out;
}

// The manual's way of writing a unit, in the catalogue's ASCII spelling.
std::string asciiUnit(std::string u) {
    u = replaceAll(replaceAll(u, "·", "*"), "²", "^2");
    return u == "—" ? "" : u;
}

bool plain(const std::string& cell) { return cell.find_first_of(" (;:") == std::string::npos; }

struct Checked { int tables = 0, fields = 0; };

void checkTable(const std::string& card, const std::vector<std::vector<std::string>>& rows, Checked& n) {
    const CardDef* def = findCardDef(card);
    if (!def) return;   // a text card (TITLE, INCLUDE, USERLIB)
    const setup::CardInfo* info = setup::cardInfo(card);
    ++n.tables;
    size_t next = 0;   // the table field the manual's next name must be
    for (std::vector<std::string> row : rows) {
        REQUIRE(row.size() >= 6);
        // "name 1 … name 6" (OUTPUT) names NAME1 … NAME6.
        std::smatch m;
        if (std::regex_match(row[0], m, std::regex("([a-z]+) 1 … ([a-z]+) ([0-9])")) && m[1] == m[2]) {
            std::string list, stem = m[1];
            for (char& ch : stem) ch = char(std::toupper(ch));
            for (int k = 1; k <= std::stoi(m[3]); ++k) list += (k > 1 ? ", " : "") + stem + std::to_string(k);
            row[0] = list;
        }
        if (row[0].find("…") != std::string::npos || row[0] != [&] { std::string u = row[0]; for (char& ch : u) ch = char(std::toupper(ch)); return u; }())
            continue;   // the repeated tail (coefficients, points): not named fields
        if (row[1].find("onwards") != std::string::npos) continue;   // SS A, B, C, D: the tail
        const std::vector<std::string> names = split(row[0], ", ");
        const std::vector<Range> cols = ranges(row[1], names.size());
        INFO(card, " row \"", row[0], "\"");
        REQUIRE(cols.size() == names.size());
        for (size_t k = 0; k < names.size(); ++k) {
            while (next < def->fields.size() && def->fields[next].kind == FieldKind::Unused) ++next;
            REQUIRE(next < def->fields.size());
            CHECK(names[k] == std::string(def->fields[next].name));
            const FieldPos at = fieldPos(static_cast<int>(next));
            CHECK(cols[k].line == at.line);
            CHECK(cols[k].first == at.firstColumn);
            CHECK(cols[k].last == at.lastColumn);
            ++n.fields;
            // The catalogue's fixed fields (its OUTPUT has only a repeated NAME).
            const setup::FieldInfo* f = info && next < info->fields.size() ? &info->fields[next] : nullptr;
            if (!f) { ++next; continue; }
            CHECK(names[k] == std::string(f->name));
            // Units and defaults written as one plain value; prose ("0 (no limit)") is the manual's own.
            if (plain(row[3]) && row[3] != "—" && f->unit[0]) CHECK(asciiUnit(row[3]) == std::string(f->unit));
            const std::string dflt = replaceAll(row[4], "`", "");
            // (A field required for one TYPE only, "RIGID: yes", is asked as required by the wizard.)
            if (dflt == "—") CHECK((row[5].rfind("yes", 0) != 0 || f->required()));
            else if (plain(dflt) && !f->required()) CHECK(dflt == std::string(f->dflt));
            ++next;
        }
    }
    while (next < def->fields.size() && def->fields[next].kind == FieldKind::Unused) ++next;
    INFO(card, ": fields the manual's table leaves out");
    CHECK(next == def->fields.size());
}

}  // namespace

TEST_CASE("manual: the field tables of deck-reference.md agree with the card table") {
    std::ifstream in("manual/deck-reference.md");
    REQUIRE(in);
    std::string line, card;
    Checked n;
    std::vector<std::vector<std::string>> rows;
    bool inTable = false;
    while (std::getline(in, line)) {
        if (line.rfind("### ", 0) == 0) card = split(line.substr(4), " ")[0];
        if (line.rfind("| Field | Columns |", 0) == 0) { inTable = true; rows.clear(); continue; }
        if (!inTable) continue;
        if (line.rfind("|---", 0) == 0) continue;
        if (line.rfind("|", 0) == 0) { rows.push_back(cells(line)); continue; }
        inTable = false;
        checkTable(card, rows, n);
    }
    if (inTable) checkTable(card, rows, n);
    // Every field card of the table has a table in the manual.
    CHECK(n.tables >= 40);
    CHECK(n.fields >= 150);
}
