// NASTRAN bulk-data lines to cards: sections, INCLUDE, the three field formats
// and continuations (NASTRAN Quick Reference Guide, "Bulk Data Entry format").
#include "nastran/lexer.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <fmt/format.h>

namespace tt::nastran {

BulkError::BulkError(const Loc& l, const std::string& message)
    : std::runtime_error(fmt::format("{}:{}:{}: error: {}", l.file, l.line, l.col, message)), loc(l) {}

namespace {

std::string upper(std::string s) {
    for (char& c : s) c = char(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

std::string trimmed(std::string_view s, size_t& lead) {
    const size_t b = s.find_first_not_of(' ');
    if (b == std::string_view::npos) { lead = 0; return ""; }
    const size_t e = s.find_last_not_of(' ');
    lead = b;
    return std::string(s.substr(b, e - b + 1));
}

// One physical line split into field 1, the data fields and field 10.
struct LineFields {
    RawField first, last;
    std::vector<RawField> data;
    bool large = false;   // 16-column (or '*' free-field) line: four data fields
};

RawField makeField(std::string_view raw, const Loc& lineLoc, int col0) {
    size_t lead = 0;
    RawField f;
    f.text = upper(trimmed(raw, lead));
    f.loc = lineLoc;
    f.loc.col = col0 + int(lead) + 1;
    f.spaced = f.text.find(' ') != std::string::npos;   // an error once the card is known (fields.hpp)
    return f;
}

bool largeName(const std::string& f1) { return !f1.empty() && f1.back() == '*' && f1 != "*"; }

LineFields splitFree(const std::string& line, const Loc& loc) {
    LineFields lf;
    std::vector<std::pair<std::string, int>> parts;   // text, start column
    size_t start = 0;
    for (size_t i = 0; i <= line.size(); ++i)
        if (i == line.size() || line[i] == ',') {
            parts.emplace_back(line.substr(start, i - start), int(start));
            start = i + 1;
        }
    lf.first = makeField(parts[0].first, loc, parts[0].second);
    lf.large = largeName(lf.first.text) || lf.first.text == "*" || (!lf.first.text.empty() && lf.first.text[0] == '*');
    const size_t per = lf.large ? 4 : 8;
    if (parts.size() > per + 2)
        throw BulkError({loc.file, loc.line, parts[per + 2].second + 1},
                        fmt::format("free-field line has {} fields, at most {} (name, {} values, continuation): go on "
                                    "with a continuation line", parts.size(), per + 2, per));
    for (size_t i = 1; i < parts.size() && i <= per; ++i) lf.data.push_back(makeField(parts[i].first, loc, parts[i].second));
    while (lf.data.size() < per) lf.data.push_back(RawField{"", {loc.file, loc.line, int(line.size()) + 1}});
    if (parts.size() == per + 2) lf.last = makeField(parts[per + 1].first, loc, parts[per + 1].second);
    return lf;
}

LineFields splitFixed(const std::string& line, const Loc& loc) {
    LineFields lf;
    if (line.size() > 80 && line.find_first_not_of(' ', 80) != std::string::npos)
        throw BulkError({loc.file, loc.line, 81}, "text beyond column 80 (fixed-field lines have 80 columns; use a "
                                                 "continuation line or free field)");
    const std::string padded = line + std::string(std::max<size_t>(0, 80 - std::min<size_t>(80, line.size())), ' ');
    lf.first = makeField(std::string_view(padded).substr(0, 8), loc, 0);
    lf.large = largeName(lf.first.text) || (!lf.first.text.empty() && lf.first.text[0] == '*');
    const int width = lf.large ? 16 : 8;
    for (int c = 8; c < 72; c += width) lf.data.push_back(makeField(std::string_view(padded).substr(c, width), loc, c));
    lf.last = makeField(std::string_view(padded).substr(72, 8), loc, 72);
    return lf;
}

bool isContinuationMark(const RawField& f) { return f.text.empty() || f.text[0] == '+' || f.text[0] == '*'; }

std::string markBody(const std::string& t) {
    return !t.empty() && (t[0] == '+' || t[0] == '*') ? t.substr(1) : t;
}

class Lexer {
public:
    explicit Lexer(std::vector<RawCard>& out, CaseControl& cc) : out_(out), cc_(cc) {}

    void readFile(const std::string& path, const Loc& from, bool topLevel) {
        std::ifstream in(path, std::ios::binary);
        if (!in) {
            if (from.file.empty()) throw BulkError({path, 1, 1}, "cannot read this file (check the name and its permissions)");
            throw BulkError(from, fmt::format("INCLUDE: cannot read \"{}\" (the name is relative to the folder of the "
                                              "including file)", path));
        }
        std::stringstream ss;
        ss << in.rdbuf();
        readText(ss.str(), path, topLevel);
    }

    void readText(const std::string& text, const std::string& name, bool topLevel) {
        if (++depth_ > 20)
            throw BulkError({name, 1, 1}, "INCLUDE nested more than 20 deep (does a file include itself?)");
        std::vector<std::string> lines;
        std::stringstream ss(text);
        for (std::string l; std::getline(ss, l);) {
            if (!l.empty() && l.back() == '\r') l.pop_back();
            lines.push_back(l);
        }
        size_t i = 0;
        if (topLevel) i = skipControl(lines, name);
        for (; i < lines.size(); ++i) {
            const Loc loc{name, int(i) + 1, 1};
            if (!bulkLine(lines[i], loc)) break;
        }
        flushPending();
        --depth_;
    }

private:
    // Executive and case control up to BEGIN BULK (none: all is bulk data).
    size_t skipControl(const std::vector<std::string>& lines, const std::string& name) {
        size_t begin = lines.size();
        for (size_t i = 0; i < lines.size(); ++i) {
            const std::string u = upper(lines[i]);
            size_t lead = 0;
            const std::string t = trimmed(u, lead);
            if (t.rfind("BEGIN", 0) == 0 && t.find("BULK") != std::string::npos) { begin = i; break; }
        }
        if (begin == lines.size()) return 0;
        bool afterCend = false;
        for (size_t i = 0; i < begin; ++i) {
            size_t lead = 0;
            std::string t = trimmed(upper(lines[i].substr(0, lines[i].find('$'))), lead);
            if (t == "CEND") { afterCend = true; continue; }
            if (afterCend) caseLine(t, {name, int(i) + 1, int(lead) + 1});
        }
        return begin + 1;
    }

    // Case control: SPC = n and METHOD = n (the first of each, as the global case).
    void caseLine(const std::string& t, const Loc& loc) {
        const size_t eq = t.find('=');
        if (eq == std::string::npos) return;
        size_t lead = 0;
        const std::string key = trimmed(t.substr(0, eq), lead);
        const std::string value = trimmed(t.substr(eq + 1), lead);
        std::optional<int>* slot = key == "SPC" ? &cc_.spc : key == "METHOD" ? &cc_.method : nullptr;
        if (!slot || *slot) return;
        const auto v = parseNastranInt(value);
        if (!v || *v <= 0)
            throw BulkError(loc, fmt::format("case control {} = \"{}\": expected a set number (a positive integer)", key, value));
        *slot = int(*v);
        (key == "SPC" ? cc_.spcLoc : cc_.methodLoc) = loc;
    }

    // One bulk-data line; false at ENDDATA.
    bool bulkLine(std::string line, const Loc& loc) {
        line = expandTabs(line);
        if (const size_t d = line.find('$'); d != std::string::npos) line.erase(d);
        if (line.find_first_not_of(' ') == std::string::npos) return true;
        for (size_t c = 0; c < line.size(); ++c)
            if (static_cast<unsigned char>(line[c]) < 32 || static_cast<unsigned char>(line[c]) > 126)
                throw BulkError({loc.file, loc.line, int(c) + 1}, "a character that is not printable ASCII (bulk data is "
                                                                "plain ASCII text)");
        size_t lead = 0;
        const std::string head = upper(trimmed(line, lead));
        if (head.rfind("ENDDATA", 0) == 0) return false;
        if (head.rfind("INCLUDE", 0) == 0 && lead == 0) { include(line, loc); return true; }
        if (head.rfind("BEGIN", 0) == 0 && lead == 0) return true;   // a second BEGIN BULK (super-element parts)
        const LineFields lf = line.find(',') != std::string::npos ? splitFree(line, loc) : splitFixed(line, loc);
        if (isContinuationMark(lf.first)) continueCard(lf);
        else startCard(lf);
        return true;
    }

    static std::string expandTabs(const std::string& s) {
        std::string out;
        for (char c : s) {
            if (c == '\t') out.append(8 - out.size() % 8, ' ');
            else out += c;
        }
        return out;
    }

    void include(const std::string& line, const Loc& loc) {
        const size_t q1 = line.find('\'');
        const size_t q2 = q1 == std::string::npos ? q1 : line.find('\'', q1 + 1);
        if (q2 == std::string::npos)
            throw BulkError({loc.file, loc.line, 9}, "INCLUDE: expected the file name in single quotes: INCLUDE 'part.blk'");
        flushPending();
        const std::string rel = line.substr(q1 + 1, q2 - q1 - 1);
        const std::filesystem::path p = std::filesystem::path(rel).is_absolute()
                                            ? std::filesystem::path(rel)
                                            : std::filesystem::path(loc.file).parent_path() / rel;
        readFile(p.string(), {loc.file, loc.line, int(q1) + 2}, false);
    }

    void startCard(const LineFields& lf) {
        flushPending();
        RawCard c;
        c.name = lf.first.text;
        if (!c.name.empty() && c.name.back() == '*') c.name.pop_back();
        c.loc = lf.first.loc;
        if (!std::isalpha(static_cast<unsigned char>(c.name[0])))
            throw BulkError(c.loc, fmt::format("\"{}\" is not a card name (a name starts with a letter; a continuation "
                                               "line starts with '+', '*' or a blank field 1)", lf.first.text));
        c.data = lf.data;
        pending_ = c;
        pendingMark_ = lf.last;
    }

    void continueCard(const LineFields& lf) {
        if (!pending_)
            throw BulkError(lf.first.loc, "continuation line with no card before it (field 1 blank or starting with '+' "
                                          "or '*' continues the card above)");
        if (!pendingMark_.text.empty() && !lf.first.text.empty() && markBody(pendingMark_.text) != markBody(lf.first.text))
            throw BulkError(lf.first.loc,
                            fmt::format("{}: continuation \"{}\" does not match \"{}\" in field 10 of the line above "
                                        "(at {}:{}); make them equal or leave both blank",
                                        pending_->name, lf.first.text, pendingMark_.text, pendingMark_.loc.line,
                                        pendingMark_.loc.col));
        pending_->data.insert(pending_->data.end(), lf.data.begin(), lf.data.end());
        pendingMark_ = lf.last;
    }

    void flushPending() {
        if (!pending_) return;
        // A large-field card made of an odd number of lines: pad to whole small lines.
        while (pending_->data.size() % 8) pending_->data.push_back(RawField{"", pendingMark_.loc});
        out_.push_back(*pending_);
        pending_.reset();
    }

    std::vector<RawCard>& out_;
    CaseControl& cc_;
    std::optional<RawCard> pending_;
    RawField pendingMark_;
    int depth_ = 0;
};

}  // namespace

std::optional<double> parseNastranReal(std::string_view t) {
    std::string s(t);
    if (s.empty()) return std::nullopt;
    size_t i = 0;
    if (s[i] == '+' || s[i] == '-') ++i;
    bool dot = false, digits = false;
    for (; i < s.size() && (std::isdigit(static_cast<unsigned char>(s[i])) || s[i] == '.'); ++i) {
        if (s[i] == '.') { if (dot) return std::nullopt; dot = true; }
        else digits = true;
    }
    if (!dot || !digits) return std::nullopt;
    std::string norm = s.substr(0, i);
    if (i < s.size()) {
        size_t e = i;
        if (s[e] == 'E' || s[e] == 'D') ++e;
        else if (s[e] != '+' && s[e] != '-') return std::nullopt;
        size_t k = e;
        if (k < s.size() && (s[k] == '+' || s[k] == '-')) ++k;
        if (k == s.size()) return std::nullopt;
        for (size_t m = k; m < s.size(); ++m)
            if (!std::isdigit(static_cast<unsigned char>(s[m]))) return std::nullopt;
        norm += "E" + s.substr(e);
    }
    char* end = nullptr;
    const double v = std::strtod(norm.c_str(), &end);
    if (end != norm.c_str() + norm.size() || !std::isfinite(v)) return std::nullopt;
    return v;
}

std::optional<long long> parseNastranInt(std::string_view t) {
    std::string s(t);
    if (s.empty() || s.size() > 18) return std::nullopt;
    size_t i = (s[0] == '+' || s[0] == '-') ? 1 : 0;
    if (i == s.size()) return std::nullopt;
    for (size_t k = i; k < s.size(); ++k)
        if (!std::isdigit(static_cast<unsigned char>(s[k]))) return std::nullopt;
    return std::stoll(s);
}

std::vector<RawCard> lexBulk(const std::string& text, const std::string& name, CaseControl& cc) {
    std::vector<RawCard> cards;
    Lexer lx(cards, cc);
    lx.readText(text, name, true);
    return cards;
}

std::vector<RawCard> lexBulkFile(const std::string& path, CaseControl& cc) {
    std::vector<RawCard> cards;
    Lexer lx(cards, cc);
    lx.readFile(path, Loc{}, true);
    return cards;
}

}  // namespace tt::nastran
