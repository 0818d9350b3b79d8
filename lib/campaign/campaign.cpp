#include "campaign/campaign.hpp"
#include <cctype>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <map>
#include "campaign/draws.hpp"
#include "deck/cards.hpp"
#include "deck/document.hpp"
#include "util/format.hpp"
#include "dyn/model.hpp"
#include "model/validate.hpp"
#include "sim/simulate.hpp"
#include "util/files.hpp"

namespace fs = std::filesystem;

namespace tt::campaign {
namespace {

constexpr int kMaxRuns = 100000;   // five-digit run folders

std::string upper(std::string s) {
    for (char& ch : s) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    return s;
}

// Parses the VARY/CAMPAIGN/CORREL cards; one instance per campaign file.
class Parser {
public:
    Parser(Campaign& c, Diagnostics& d) : c_(c), diags_(d) {}
    void run();

private:
    void campaignCard(const Card& card);
    void varyCard(const Card& card);
    void correlCard(const Card& card);
    void deriveCard(const Card& card);
    void rowsCard(const Card& card);
    bool rowsVariable(const Card& card, Variable& v);
    bool newVariable(const Card& card, Variable& v);
    bool number(const Card& card, int i, const char* field, double& v);
    bool findTarget(const Card& card, Variable& v);
    void checkParams(const Card& card, Variable& v);
    void buildCorrelation();

    Campaign& c_;
    Diagnostics& diags_;
    bool seen_ = false;
    struct Correl { int a, b; double rho; SourceLoc loc; };
    std::vector<Correl> correls_;
};

bool Parser::number(const Card& card, int i, const char* field, double& v) {
    const Field& f = card.fields[i];
    if (f.text.empty()) {
        diags_.error(f.loc, fmt::format("{} field {}: a number is required", card.name, field));
        return false;
    }
    if (parseReal(f.text, v) != RealStatus::Ok) {
        diags_.error(f.loc, fmt::format("{} field {}: expected a number, got \"{}\"", card.name, field, f.text));
        return false;
    }
    return true;
}

void Parser::campaignCard(const Card& card) {
    if (seen_) diags_.error(card.loc, "CAMPAIGN card given twice: keep one");
    seen_ = true;
    const Field& seed = card.fields[0];
    const Field& runs = card.fields[1];
    if (!seed.text.empty()) {
        char* end = nullptr;
        const unsigned long long s = std::strtoull(seed.text.c_str(), &end, 10);
        if (*end || seed.text[0] == '-') diags_.error(seed.loc, fmt::format("CAMPAIGN field SEED: expected a non-negative integer, got \"{}\"", seed.text));
        c_.seed = s;
    }
    if (!runs.text.empty()) {
        std::optional<int> n = parseInteger(runs.text);
        if (!n || *n < 1 || *n > kMaxRuns) diags_.error(runs.loc, fmt::format("CAMPAIGN field RUNS: expected an integer from 1 to {}, got \"{}\"", kMaxRuns, runs.text));
        else c_.repeats = *n;
    }
    for (size_t i = 2; i < card.fields.size(); ++i)
        if (!card.fields[i].text.empty()) diags_.error(card.fields[i].loc, "CAMPAIGN card: only SEED and RUNS are fields; remove the rest");
}

// The key of a card as VARY names it: its key fields joined by '/', integers normalized.
std::string cardKey(const Card& card) {
    const CardDef* def = findCardDef(card.name);
    std::string key;
    for (int i = 0; def && i < def->nkey && i < static_cast<int>(card.fields.size()); ++i) {
        std::string t = upper(card.fields[i].text);
        if (std::optional<int> n = parseInteger(t)) t = std::to_string(*n);
        key += (i ? "/" : "") + t;
    }
    return key;
}

std::string normalKey(const std::string& text) {
    std::string key, part;
    size_t from = 0;
    while (true) {
        const size_t slash = text.find('/', from);
        part = upper(text.substr(from, slash == std::string::npos ? std::string::npos : slash - from));
        if (std::optional<int> n = parseInteger(part)) part = std::to_string(*n);
        key += (from ? "/" : "") + part;
        if (slash == std::string::npos) return key;
        from = slash + 1;
    }
}

bool Parser::findTarget(const Card& card, Variable& v) {
    const std::string name = upper(card.fields[1].text);
    const std::string key = normalKey(card.fields[2].text);
    const std::string field = upper(card.fields[3].text);
    const CardDef* def = findCardDef(name);
    if (!def) {
        diags_.error(card.fields[1].loc, fmt::format("{} field CARD: \"{}\" is not a card with fields (manual/deck-reference.md names them)", card.name, card.fields[1].text));
        return false;
    }
    int found = 0;
    for (int i = 0; i < static_cast<int>(c_.deck->cards.size()); ++i) {
        const Card& k = c_.deck->cards[i];
        if (k.name != name || c_.campaignCard[i] || k.bad || cardKey(k) != key) continue;
        v.card = i;
        ++found;
    }
    if (found != 1) {
        diags_.error(card.fields[2].loc, found == 0
            ? fmt::format("{} {}: the deck has no {} card with key \"{}\" (the key is the card's key fields joined by '/', e.g. 1/2 for HINIT 1 DOF 2)", card.name, v.name, name, key)
            : fmt::format("{} {}: the deck has {} {} cards with key \"{}\"; a varied card must be unique", card.name, v.name, found, name, key));
        return false;
    }
    v.field = -1;
    for (int i = 0; i < static_cast<int>(def->fields.size()); ++i)
        if (field == def->fields[i].name) v.field = i;
    if (v.field < 0) {
        std::optional<int> n = parseInteger(field);
        if (n && *n >= 1) v.field = *n - 1;
    }
    const FieldKind kind = v.field < 0 ? FieldKind::Unused : fieldKind(*def, v.field);
    if (v.field < 0 || kind == FieldKind::Unused) {
        diags_.error(card.fields[3].loc, fmt::format("{} {}: {} has no field \"{}\" (give a field name of the deck reference or its number)", card.name, v.name, name, card.fields[3].text));
        return false;
    }
    if (kind == FieldKind::Text) {
        diags_.error(card.fields[3].loc, fmt::format("{} {}: {} field {} is a keyword; only numeric fields vary", card.name, v.name, name, field));
        return false;
    }
    if (v.field >= static_cast<int>(c_.deck->cards[v.card].fields.size())) {
        diags_.error(card.fields[3].loc, fmt::format("{} {}: the {} {} card has no line for field {}; write the card with a value there first", card.name, v.name, name, key, field));
        return false;
    }
    v.integer = kind == FieldKind::Int;
    return true;
}

void Parser::checkParams(const Card& card, Variable& v) {
    const size_t np = v.params.size();
    auto need = [&](size_t n, const char* what) {
        if (np == n) return true;
        diags_.error(card.fields[4].loc, fmt::format("VARY {}: {} takes {} ({} given)", v.name, card.fields[4].text, what, np));
        return false;
    };
    auto bad = [&](const std::string& what) { diags_.error(card.fields[4].loc, fmt::format("VARY {}: {}", v.name, what)); };
    switch (v.how) {
    case How::List:
        if (np == 0) bad("LIST needs at least one value after it");
        break;
    case How::Lin:
    case How::Log:
        if (!need(3, "FROM, TO and the number of points N")) break;
        if (v.params[2] < 1 || v.params[2] != std::floor(v.params[2])) bad("the number of points N must be a positive integer");
        if (v.how == How::Log && !(v.params[0] > 0 && v.params[1] > 0)) bad("LOG needs positive FROM and TO");
        break;
    case How::Uniform:
        if (need(2, "LOWER and UPPER") && !(v.params[0] < v.params[1])) bad("UNIFORM needs LOWER < UPPER");
        break;
    case How::Normal:
    case How::LogNormal:
        if (need(2, "MEAN and SIGMA (of the logarithm for LOGNORM)") && !(v.params[1] > 0)) bad("SIGMA must be positive");
        break;
    case How::TNormal:
        if (!need(4, "MEAN, SIGMA, LOWER and UPPER")) break;
        if (!(v.params[1] > 0) || !(v.params[2] < v.params[3])) bad("TNORMAL needs SIGMA > 0 and LOWER < UPPER");
        else if (normalMass(v.params[0], v.params[1], v.params[2], v.params[3]) < 1e-3)
            bad("TNORMAL: less than 0.1 % of the normal lies between LOWER and UPPER; widen them (draws are resampled, not clamped)");
        break;
    case How::Derived:
    case How::Rows: break;
    case How::Discrete: {
        if (np == 0 || np % 2) { bad("DISCRETE takes pairs VALUE WEIGHT"); break; }
        std::vector<double> values;
        double total = 0;
        for (size_t i = 0; i < np; i += 2) {
            values.push_back(v.params[i]);
            v.weights.push_back(v.params[i + 1]);
            if (v.params[i + 1] < 0) bad("DISCRETE weights must not be negative");
            total += v.params[i + 1];
        }
        if (!(total > 0)) bad("DISCRETE weights must have a positive sum");
        v.params = values;
        break;
    }
    }
    const bool listed = v.how == How::List || v.how == How::Discrete;
    if (v.integer && !listed) bad("an integer field takes LIST or DISCRETE values only");
    if (v.integer)
        for (double x : v.params)
            if (x != std::floor(x)) bad(fmt::format("{} is not an integer, and the field is an integer field", formatReal(x)));
}

void Parser::varyCard(const Card& card) {
    static const std::map<std::string, How> hows = {
        {"LIST", How::List}, {"LIN", How::Lin}, {"LOG", How::Log}, {"UNIFORM", How::Uniform},
        {"NORMAL", How::Normal}, {"TNORMAL", How::TNormal}, {"LOGNORM", How::LogNormal}, {"DISCRETE", How::Discrete},
        {"ROWS", How::Rows}};
    Variable v;
    v.name = upper(card.fields[0].text);
    const auto how = hows.find(upper(card.fields[4].text));
    if (how == hows.end()) {
        diags_.error(card.fields[4].loc, fmt::format("VARY field HOW: expected LIST, LIN, LOG, UNIFORM, NORMAL, TNORMAL, LOGNORM, DISCRETE or ROWS, got \"{}\"", card.fields[4].text));
        return;
    }
    v.how = how->second;
    if (!newVariable(card, v)) return;
    if (v.how == How::Rows) {
        if (rowsVariable(card, v)) c_.vars.push_back(v);
        return;
    }
    int last = static_cast<int>(card.fields.size()) - 1;
    while (last >= 5 && card.fields[last].text.empty()) --last;
    for (int i = 5; i <= last; ++i) {
        double x = 0;
        if (!number(card, i, std::to_string(i + 1).c_str(), x)) return;
        v.params.push_back(x);
    }
    const int before = diags_.errorCount();
    checkParams(card, v);
    if (diags_.errorCount() == before) c_.vars.push_back(v);
}

// VARY NAME ... ROWS TABLE: the column headed NAME of a ROWS table above.
bool Parser::rowsVariable(const Card& card, Variable& v) {
    const std::string table = upper(card.fields[5].text);
    for (int t = 0; t < static_cast<int>(c_.tables.size()); ++t)
        if (c_.tables[t].name == table) v.table = t;
    if (v.table < 0) {
        diags_.error(card.fields[5].loc, fmt::format("VARY {}: ROWS needs the name of a ROWS table above, got \"{}\"", v.name, card.fields[5].text));
        return false;
    }
    const RowTable& t = c_.tables[v.table];
    for (int k = 0; k < static_cast<int>(t.columns.size()); ++k)
        if (t.columns[k] == v.name) v.column = k;
    if (v.column < 0) {
        diags_.error(card.fields[0].loc, fmt::format("VARY {}: the ROWS table {} has no column headed {} (the variable's NAME picks the column)", v.name, t.name, v.name));
        return false;
    }
    for (const std::vector<double>& row : t.rows)
        if (v.integer && row[v.column] != std::floor(row[v.column])) {
            diags_.error(card.fields[3].loc, fmt::format("VARY {}: the field is an integer field and column {} of {} holds {}", v.name, v.name, t.name, formatReal(row[v.column])));
            return false;
        }
    return true;
}

// ROWS NAME FILE: a table file (a header of names, then rows of numbers, '#' comments).
void Parser::rowsCard(const Card& card) {
    RowTable t;
    t.name = upper(card.fields[0].text);
    const std::string file = card.fields[1].text;
    if (t.name.empty() || file.empty()) {
        diags_.error(card.loc, "ROWS card: expected a table NAME and its FILE");
        return;
    }
    fs::path path(file);
    if (path.is_relative()) path = fs::path(c_.deck->files[card.file].path).parent_path() / path;   // as an INCLUDE
    std::string text;
    if (!readFile(path.string(), text)) {
        diags_.error(card.fields[1].loc, fmt::format("ROWS {}: cannot read the table file \"{}\"", t.name, path.string()));
        return;
    }
    int lineNo = 0;
    size_t pos = 0;
    while (pos < text.size()) {
        const size_t nl = text.find('\n', pos);
        std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
        pos = nl == std::string::npos ? text.size() : nl + 1;
        ++lineNo;
        if (line.find_first_not_of(" \r") == std::string::npos || line[0] == '#') continue;
        std::vector<std::string> cells;
        for (size_t from = 0;;) {
            const size_t comma = line.find(',', from);
            std::string cell = line.substr(from, comma == std::string::npos ? std::string::npos : comma - from);
            const size_t b = cell.find_first_not_of(" \r"), e = cell.find_last_not_of(" \r");
            cells.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
            if (comma == std::string::npos) break;
            from = comma + 1;
        }
        const SourceLoc at{path.string(), lineNo, 1};
        if (t.columns.empty()) {
            for (const std::string& c : cells) t.columns.push_back(upper(c));
            continue;
        }
        if (cells.size() != t.columns.size()) {
            diags_.error(at, fmt::format("ROWS {}: {} values on this line, the header names {}", t.name, cells.size(), t.columns.size()));
            return;
        }
        std::vector<double> row;
        for (const std::string& c : cells) {
            double x = 0;
            if (parseReal(c, x) != RealStatus::Ok) {
                diags_.error(at, fmt::format("ROWS {}: \"{}\" is not a number", t.name, c));
                return;
            }
            row.push_back(x);
        }
        t.rows.push_back(std::move(row));
    }
    if (t.rows.empty()) {
        diags_.error(card.fields[1].loc, fmt::format("ROWS {}: the table file has no rows (a header line of names, then rows of numbers)", t.name));
        return;
    }
    c_.tables.push_back(std::move(t));
}

// Name, target card and field of a VARY or DERIVE card, checked against the others.
bool Parser::newVariable(const Card& card, Variable& v) {
    v.loc = card.loc;
    v.name = upper(card.fields[0].text);
    if (v.name.empty()) {
        diags_.error(card.fields[0].loc, fmt::format("{} field NAME: a variable name is required (it heads its manifest column)", card.name));
        return false;
    }
    for (const Variable& o : c_.vars)
        if (o.name == v.name) {
            diags_.error(card.fields[0].loc, fmt::format("{} {}: the name is used twice; each variable needs its own", card.name, v.name));
            return false;
        }
    if (!findTarget(card, v)) return false;
    for (const Variable& o : c_.vars)
        if (o.card == v.card && o.field == v.field) {
            diags_.error(card.fields[3].loc, fmt::format("{} {}: that field is already varied by {}", card.name, v.name, o.name));
            return false;
        }
    return true;
}

void Parser::deriveCard(const Card& card) {
    Variable v;
    v.how = How::Derived;
    if (!newVariable(card, v)) return;
    if (v.integer) {
        diags_.error(card.fields[3].loc, fmt::format("DERIVE {}: an integer field cannot take a computed value", v.name));
        return;
    }
    // the expression: every field from EXPR on, joined (blanks do not matter in it)
    for (size_t i = 4; i < card.fields.size(); ++i) v.exprText += card.fields[i].text;
    std::vector<std::string> names;
    for (const Variable& o : c_.vars) names.push_back(o.name);
    int column = 0;
    if (v.exprText.empty()) {
        diags_.error(card.fields[4].loc, fmt::format("DERIVE {}: the expression is missing (field EXPR and on)", v.name));
        return;
    }
    if (const std::string why = compileExpr(v.exprText, names, v.expr, column); !why.empty()) {
        diags_.error(card.fields[4].loc, fmt::format("DERIVE {}: in \"{}\" at character {}: {}", v.name, v.exprText, column + 1, why));
        return;
    }
    c_.vars.push_back(std::move(v));
}

void Parser::correlCard(const Card& card) {
    Correl k{-1, -1, 0, card.loc};
    for (int f = 0; f < 2; ++f) {
        const std::string name = upper(card.fields[f].text);
        int* slot = f ? &k.b : &k.a;
        for (int i = 0; i < static_cast<int>(c_.vars.size()); ++i)
            if (c_.vars[i].name == name) *slot = i;
        if (*slot < 0 || (c_.vars[*slot].how != How::Normal && c_.vars[*slot].how != How::LogNormal)) {
            diags_.error(card.fields[f].loc, fmt::format("CORREL: \"{}\" is not a NORMAL or LOGNORM variable declared above", card.fields[f].text));
            return;
        }
    }
    if (k.a == k.b) {
        diags_.error(card.fields[1].loc, "CORREL: a variable with itself; name two different variables");
        return;
    }
    if (!number(card, 2, "RHO", k.rho)) return;
    if (!(k.rho > -1 && k.rho < 1)) {
        diags_.error(card.fields[2].loc, "CORREL field RHO: a correlation must lie strictly between -1 and 1");
        return;
    }
    correls_.push_back(k);
}

void Parser::buildCorrelation() {
    for (int i = 0; i < static_cast<int>(c_.vars.size()); ++i)
        if (c_.vars[i].how == How::Normal || c_.vars[i].how == How::LogNormal) c_.normals.push_back(i);
    const int n = static_cast<int>(c_.normals.size());
    std::vector<double> r(static_cast<size_t>(n) * n, 0.0);
    for (int i = 0; i < n; ++i) r[i * n + i] = 1.0;
    auto pos = [&](int var) {
        for (int i = 0; i < n; ++i)
            if (c_.normals[i] == var) return i;
        return -1;
    };
    for (const Correl& k : correls_) {
        const int a = pos(k.a), b = pos(k.b);
        r[a * n + b] = r[b * n + a] = k.rho;
    }
    if (!choleskyLower(r, n, c_.cholesky) && !correls_.empty())
        diags_.error(correls_.back().loc, "CORREL: the correlations together are not positive definite (no joint normal has them); reduce them");
}

void Parser::run() {
    const Deck& deck = *c_.deck;
    c_.campaignCard.assign(deck.cards.size(), 0);
    for (size_t i = 0; i < deck.cards.size(); ++i) c_.campaignCard[i] = isCampaignCard(deck.cards[i].name);
    for (size_t i = 0; i < deck.cards.size(); ++i) {
        const Card& card = deck.cards[i];
        if (!c_.campaignCard[i] || card.bad) continue;
        if (card.name == "CAMPAIGN") campaignCard(card);
        else if (card.name == "VARY") varyCard(card);
        else if (card.name == "DERIVE") deriveCard(card);
        else if (card.name == "ROWS") rowsCard(card);
        else correlCard(card);
    }
    if (!seen_) diags_.error({c_.path, 0, 0}, "no CAMPAIGN card: a campaign file needs one (CAMPAIGN SEED RUNS)");
    if (std::none_of(c_.vars.begin(), c_.vars.end(), [](const Variable& v) { return v.how != How::Derived; }) && seen_)
        diags_.error({c_.path, 0, 0}, "no VARY card: a campaign varies at least one field");
    buildCorrelation();
    long long runs = 1;
    for (const Variable& v : c_.vars)
        if (v.grid()) runs *= v.points();
    runs *= c_.repeats;
    if (runs > kMaxRuns) diags_.error({c_.path, 0, 0}, fmt::format("the campaign has {} runs, more than {}; split it", runs, kMaxRuns));
}

// Text of `x` for a 12-column field: shortest round-trip form when it fits,
// else the most significant digits that fit.
std::string fieldText(double x, bool integer) {
    if (integer) return fmt::format("{}", static_cast<long long>(std::llround(x)));
    std::string s = formatReal(x);
    for (int digits = 10; s.size() > static_cast<size_t>(kFieldWidth) && digits > 1; --digits)
        s = fmt::format("{:.{}g}", x, digits);
    return s;
}

std::string rtrimmed(std::string s) {
    while (!s.empty() && s.back() == ' ') s.pop_back();
    return s;
}

// Puts `value` into field slot `slot` (0-5) of one deck line.
std::string rewriteField(const Line& line, int slot, const std::string& value) {
    std::string text = rtrimmed(line.text);
    if (!line.freeField) {
        const size_t from = static_cast<size_t>(kNameWidth + slot * kFieldWidth);
        if (text.size() < from + kFieldWidth) text.resize(from + kFieldWidth, ' ');
        text.replace(from, kFieldWidth, fmt::format("{:<12}", value));
        return rtrimmed(text);
    }
    // free field: the slot-th comma-separated piece after the name or '+'
    std::vector<std::string> pieces;
    size_t pos = 0;
    while (true) {
        const size_t comma = text.find(',', pos);
        pieces.push_back(text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
        if (comma == std::string::npos) break;
        pos = comma + 1;
    }
    while (static_cast<int>(pieces.size()) < slot + 2) pieces.push_back("");
    pieces[slot + 1] = value;
    std::string out = pieces[0];
    for (size_t i = 1; i < pieces.size(); ++i) out += "," + pieces[i];
    return out;
}

// USERLIB "ID path symbol": a relative path made absolute, as the run deck lives elsewhere.
std::string absoluteUserlib(const Card& card, const std::string& file) {
    const size_t b = card.text.find_first_not_of(' ', card.text.find(' '));
    if (card.text.find(' ') == std::string::npos || b == std::string::npos) return "USERLIB " + card.text;
    const size_t e = card.text.find(' ', b);
    const std::string path = card.text.substr(b, e == std::string::npos ? std::string::npos : e - b);
    if (fs::path(path).is_absolute()) return "USERLIB " + card.text;
    std::error_code ec;
    const std::string abs = fs::absolute(fs::path(file).parent_path() / path, ec).lexically_normal().string();
    return "USERLIB " + card.text.substr(0, b) + abs + (e == std::string::npos ? "" : card.text.substr(e));
}

void emitFile(const Campaign& c, int fileIndex, const std::vector<std::string>& values, std::string& out) {
    const Deck& deck = *c.deck;
    const DeckFile& file = deck.files[fileIndex];
    for (const Line& line : file.lines) {
        if (line.kind != LineKind::Card && line.kind != LineKind::Continuation) {
            out += line.text + "\n";
            continue;
        }
        const Card& card = deck.cards[line.card];
        if (c.campaignCard[line.card]) continue;
        if (card.name == "INCLUDE" && card.included >= 0) {
            out += "$ ---- INCLUDE " + card.text + " (inlined by treetops campaign) ----\n";
            emitFile(c, card.included, values, out);
            out += "$ ---- end of " + card.text + " ----\n";
            continue;
        }
        if (card.name == "USERLIB" && line.kind == LineKind::Card) {
            out += absoluteUserlib(card, file.path) + "\n";
            continue;
        }
        std::string text = line.text;
        bool changed = false;
        for (size_t v = 0; v < c.vars.size(); ++v) {
            const Variable& var = c.vars[v];
            if (var.card != line.card || var.field / kFieldsPerLine != line.part) continue;
            Line edited = line;
            edited.text = text;
            text = rewriteField(edited, var.field % kFieldsPerLine, values[v]);
            changed = true;
        }
        out += (changed ? text : line.text) + "\n";
    }
}

}  // namespace

int Variable::points() const {
    if (how == How::List) return static_cast<int>(params.size());
    if (how == How::Lin || how == How::Log) return static_cast<int>(params[2]);
    return 1;
}

int Campaign::gridCount() const {
    int n = 1;
    for (const Variable& v : vars)
        if (v.grid()) n *= v.points();
    return n;
}

Campaign readCampaign(const std::string& path, Diagnostics& diags) {
    Campaign c;
    c.path = path;
    c.deck = readDeck(path, diags);
    Parser(c, diags).run();
    return c;
}

std::vector<std::string> runValues(const Campaign& c, int run) {
    // grid point run / repeats; the last grid variable varies fastest
    int point = run / c.repeats;
    std::vector<double> x(c.vars.size(), 0.0);
    for (int i = static_cast<int>(c.vars.size()) - 1; i >= 0; --i) {
        const Variable& v = c.vars[i];
        if (!v.grid()) continue;
        const int n = v.points(), k = point % n;
        point /= n;
        const double f = n > 1 ? static_cast<double>(k) / (n - 1) : 0.0;
        if (v.how == How::List) x[i] = v.params[k];
        else if (v.how == How::Lin) x[i] = v.params[0] + f * (v.params[1] - v.params[0]);
        else x[i] = v.params[0] * std::pow(v.params[1] / v.params[0], f);
    }
    const std::uint64_t r = static_cast<std::uint64_t>(run);
    // correlated standard normals: L times independent ones drawn by name
    const int nn = static_cast<int>(c.normals.size());
    std::vector<double> z(nn), zc(nn, 0.0);
    for (int i = 0; i < nn; ++i) z[i] = standardNormal(c.seed, r, c.vars[c.normals[i]].name);
    for (int i = 0; i < nn; ++i)
        for (int j = 0; j <= i; ++j) zc[i] += c.cholesky[i * nn + j] * z[j];
    for (int i = 0; i < nn; ++i) {
        const Variable& v = c.vars[c.normals[i]];
        const double g = v.params[0] + v.params[1] * zc[i];
        x[c.normals[i]] = v.how == How::LogNormal ? std::exp(g) : g;
    }
    for (size_t i = 0; i < c.vars.size(); ++i) {
        const Variable& v = c.vars[i];
        if (v.how == How::Uniform) x[i] = v.params[0] + (v.params[1] - v.params[0]) * uniform01(c.seed, r, v.name);
        else if (v.how == How::TNormal) x[i] = truncatedNormal(c.seed, r, v.name, v.params[0], v.params[1], v.params[2], v.params[3]);
        else if (v.how == How::Discrete) x[i] = v.params[discreteIndex(uniform01(c.seed, r, v.name), v.weights)];
        else if (v.how == How::Rows) {
            // one row per run and table, shared by all its variables: drawn by the table's name
            const RowTable& t = c.tables[v.table];
            const size_t n = t.rows.size();
            const size_t row = std::min(n - 1, static_cast<size_t>(uniform01(c.seed, r, "ROWS " + t.name) * static_cast<double>(n)));
            x[i] = t.rows[row][v.column];
        }
    }
    // derived values from the values as written, in card order
    std::vector<std::string> text(c.vars.size());
    for (size_t i = 0; i < c.vars.size(); ++i) {
        const Variable& v = c.vars[i];
        if (v.how == How::Derived) x[i] = evalExpr(v.expr, x);
        text[i] = fieldText(x[i], v.integer);
        if (parseReal(text[i], x[i]) != RealStatus::Ok) x[i] = std::nan("");
    }
    return text;
}

std::string runDeckText(const Campaign& c, const std::vector<std::string>& values) {
    std::string out;
    if (!c.deck->files.empty()) emitFile(c, 0, values, out);
    return out;
}

std::string hashText(const std::string& text) {
    std::uint64_t h = 0xcbf29ce484222325ULL;
    for (unsigned char ch : text) h = (h ^ ch) * 0x100000001b3ULL;
    return fmt::format("{:016x}", h);
}

std::string runDir(const std::string& dir, int run) { return fmt::format("{}/runs/{:05d}", dir, run); }

void checkDeckFile(const std::string& path, Diagnostics& diags) {
    DeckPtr deck = readDeck(path, diags);
    ModelSpec spec = buildSpec(*deck, diags);
    validateBuilt(spec, diags);
    Model model;
    if (!diags.hasErrors()) model = buildModel(spec, diags);
    if (!diags.hasErrors()) checkController(spec, model, diags);
}

// Run folders of an earlier, larger campaign: not runs of this one.
void removeRunsFrom(const std::string& dir, int runs) {
    std::error_code ec;
    for (const fs::directory_entry& e : fs::directory_iterator(dir + "/runs", ec)) {
        const std::string n = e.path().filename().string();
        if (n.size() == 5 && n.find_first_not_of("0123456789") == std::string::npos && std::stoi(n) >= runs)
            fs::remove_all(e.path(), ec);
    }
}

// The errors of a run deck checked under `scratch`, told at the run deck's own path.
void reportRun(const Campaign& c, const Diagnostics& check, const std::string& scratch, const std::string& deckPath,
               int run, const std::vector<std::string>& values, Diagnostics& diags) {
    for (const Diagnostic& d : check.all()) {
        if (d.severity != Severity::Error) continue;
        SourceLoc loc = d.loc;
        if (loc.file == scratch) loc.file = deckPath;
        diags.error(loc, d.message);
    }
    std::string which;
    for (size_t i = 0; i < c.vars.size(); ++i) which += fmt::format("{}{}={}", i ? ", " : "", c.vars[i].name, values[i]);
    diags.note(c.vars.front().loc, fmt::format("run {} of the campaign ({}) fails the deck checks; narrow the VARY ranges "
                                               "(nothing was written)", run, which));
}

bool generate(const Campaign& c, const std::string& dir, Diagnostics& diags) {
    std::error_code ec;
    std::string manifest = "RUN";
    for (const Variable& v : c.vars) manifest += "," + v.name;
    manifest += ",DECK_HASH\n";
    // every run deck is checked in a scratch folder first, so that a failing campaign writes nothing
    std::string scratchDir = (fs::temp_directory_path(ec) / "tt_campaign.XXXXXX").string();
    if (!::mkdtemp(scratchDir.data())) {
        diags.error({c.path, 0, 0}, "cannot make a scratch folder to check the run decks in (is TMPDIR writable?)");
        return false;
    }
    const std::string scratch = scratchDir + "/deck.dat";
    std::vector<std::string> texts;
    bool ok = true;
    for (int run = 0; run < c.runCount() && ok; ++run) {
        const std::vector<std::string> values = runValues(c, run);
        texts.push_back(runDeckText(c, values));
        Diagnostics check;
        if (const std::string err = writeFileAtomic(scratch, texts.back()); !err.empty()) check.error({scratch, 0, 0}, err);
        else checkDeckFile(scratch, check);
        if (check.hasErrors()) {
            reportRun(c, check, scratch, runDir(dir, run) + "/deck.dat", run, values, diags);
            ok = false;
        }
        manifest += std::to_string(run);
        for (const std::string& v : values) manifest += "," + v;
        manifest += "," + hashText(texts.back()) + "\n";
    }
    fs::remove_all(scratchDir, ec);
    if (!ok) return false;
    for (int run = 0; run < c.runCount(); ++run) {
        const std::string folder = runDir(dir, run), deckPath = folder + "/deck.dat";
        std::string old;
        if (readFile(deckPath, old) && old == texts[run]) continue;   // unchanged: its results stay
        fs::remove_all(folder + "/out", ec);   // results of another deck are stale
        fs::remove(folder + "/infra.txt", ec);
        fs::create_directories(folder, ec);
        if (const std::string err = writeFileAtomic(deckPath, texts[run]); !err.empty()) {
            diags.error({deckPath, 0, 0}, "cannot write the run deck: " + err);
            return false;
        }
    }
    if (const std::string err = writeFileAtomic(dir + "/manifest.csv", manifest); !err.empty()) {
        diags.error({dir + "/manifest.csv", 0, 0}, "cannot write the manifest: " + err);
        return false;
    }
    removeRunsFrom(dir, c.runCount());
    return true;
}

}  // namespace tt::campaign
