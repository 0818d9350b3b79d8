#include "core/wizard.hpp"
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fmt/format.h>
#include <memory>
#include <sstream>
#include "deck/document.hpp"
#include "deck/fields.hpp"
#include "util/format.hpp"
#include "ctrl/user_lib.hpp"
#include "model/names.hpp"

namespace fs = std::filesystem;

namespace tt::setup {
namespace {

std::string str(int i) { return std::to_string(i); }

int toInt(const std::string& s) { return parseInteger(s).value_or(0); }

std::vector<int> allBlockIds(const ModelSpec& spec) {
    std::vector<int> ids;
    for (const TFSpec& t : spec.tfs) ids.push_back(t.id);
    for (const SSSpec& s : spec.ss) ids.push_back(s.id);
    for (const SumSpec& s : spec.sums) ids.push_back(s.id);
    for (const LimitSpec& s : spec.limits) ids.push_back(s.id);
    return ids;
}

template <class T>
std::vector<int> ids(const std::vector<T>& v) {
    std::vector<int> out;
    for (const T& x : v) out.push_back(x.id);
    return out;
}

// True when `candidate` is `body` or one of its descendants (a cycle as parent).
bool descends(const ModelSpec& spec, int candidate, int body) {
    for (int guard = 0; candidate != 0 && guard < 1000; ++guard) {
        if (candidate == body) return true;
        const HingeSpec* h = findHinge(spec, candidate);
        if (!h) return false;
        candidate = h->parent;
    }
    return false;
}

// Function parameters by type: name, required, meaning (P1.. in order).
struct Param { const char* name; bool required; const char* meaning; };
const std::vector<Param>& funcParams(const std::string& type) {
    static const std::vector<std::pair<std::string, std::vector<Param>>> table = {
        {"CONST", {{"VALUE", true, "value for all t"}}},
        {"STEP", {{"T0", false, "step time (s)"}, {"AMP", true, "amplitude"}}},
        {"RAMP", {{"T0", false, "start time (s)"}, {"SLOPE", true, "slope (1/s)"}}},
        {"SINE", {{"AMP", true, "amplitude"}, {"FREQ", true, "frequency (Hz)"}, {"PHASE", false, "phase (rad)"},
                  {"T0", false, "start time (s)"}}},
        {"PULSE", {{"T0", false, "start time (s)"}, {"WIDTH", true, "width (s)"}, {"AMP", true, "amplitude"}}},
        {"CYCLOID", {{"T0", false, "start time (s)"}, {"DURATION", true, "rise time (s)"}, {"AMP", true, "final value"}}},
        {"TABLE", {}},
    };
    for (const auto& [t, p] : table)
        if (t == type) return p;
    return table.back().second;
}

// An axis as the user gives it: x, -y, ... or (ax, ay, az).
std::string axisName(const Vec3& a) {
    for (int k = 0; k < 3; ++k) {
        bool alone = a[(k + 1) % 3] == 0 && a[(k + 2) % 3] == 0 && a[k] != 0;
        if (alone) return std::string(a[k] < 0 ? "-" : "") + "xyz"[k];
    }
    return fmt::format("({}, {}, {})", formatReal(a[0]), formatReal(a[1]), formatReal(a[2]));
}

}  // namespace

// What DOF `dof` of hinge `hinge` is (deck.md §3: rotations first, then translations).
std::string dofMeaning(const ModelSpec& spec, int hinge, int dof) {
    const HingeSpec* h = findHinge(spec, hinge);
    if (!h || dof < 1) return "";
    const int nrot = hingeNRot(spec, *h);
    if (dof <= nrot) {
        if (h->type == HingeType::Sphere)
            return fmt::format("SPHERE rotation, rate about the body's {} axis (no angle: Euler parameters)", "xyz"[dof - 1]);
        int k = 0;
        for (const AxisSpec& a : spec.hrot)
            if (a.hinge == hinge && ++k == dof) return "rotation about " + axisName(a.axis);
        return "";
    }
    int k = nrot;
    for (const AxisSpec& a : spec.htran)
        if (a.hinge == hinge && ++k == dof) return "translation along " + axisName(a.axis);
    return "";
}

Question Wizard::fieldQuestion(const std::string& label, const std::string& card, int i, int owner,
                               std::optional<std::string> dflt, bool required) const {
    const FieldInfo& f = *fieldInfo(*cardInfo(card), i);
    auto ctx = std::make_shared<Context>(context());
    Question q;
    q.prompt = fmt::format("{} {}: {}{}", label, f.name, f.meaning, f.unit[0] ? fmt::format(" ({})", f.unit) : "");
    bool req = required || (f.required() && !dflt);
    q.help = helpLine(f, required);
    if (f.kind == Kind::Ref) q.help += "; choose from: " + ctx->list(f.ref, owner);
    q.dflt = dflt.value_or("");
    q.shown = dflt ? "" : (req ? "" : f.dflt);
    q.choices = f.choices;
    for (const std::string& c : f.choices) q.choiceHelp.push_back(choiceMeaning(card, f.name, c));
    // A hinge's DOFs: each named by its axis.
    if (f.kind == Kind::Ref && f.ref == Ref::Dof && owner > 0)
        for (int d = 1; d <= ctx->dofCount(owner); ++d) {
            q.choices.push_back(str(d));
            q.choiceHelp.push_back(dofMeaning(ctx->spec, owner, d));
        }
    std::string what = fmt::format("{} {}", label, f.name);
    q.check = [ctx, f, owner, req, what](const std::string& a) -> std::string {
        if (a.empty()) return req ? what + " is required" : "";
        return checkField(*ctx, f, a, owner);
    };
    return q;
}

std::string Wizard::field(const std::string& label, const std::string& card, int i, int owner,
                          std::optional<std::string> dflt, bool required, Validator extra) {
    Question q = fieldQuestion(label, card, i, owner, std::move(dflt), required);
    if (extra) {
        Validator base = q.check;
        q.check = [base, extra](const std::string& a) {
            std::string why = base(a);
            return why.empty() && !a.empty() ? extra(a) : why;
        };
    }
    return ask(ui_, q);
}

namespace {

// The simulation's checks after a question's own (syntax, range, references).
void alsoCheck(Question& q, Validator sim) {
    Validator base = q.check;
    q.check = [base, sim](const std::string& a) {
        std::string why = base(a);
        return why.empty() ? sim(a) : why;
    };
}

}  // namespace

Validator Wizard::simCheck(const std::string& name, const std::vector<std::string>& sofar, int i,
                           const std::vector<std::string>& rest, int index) const {
    const Document* doc = &doc_;
    return [doc, name, sofar, i, rest, index](const std::string& a) -> std::string {
        Item card{Item::Kind::Card, name, "", sofar};
        card.fields.resize(i);
        card.fields.push_back(a);
        card.fields.insert(card.fields.end(), rest.begin(), rest.end());
        std::vector<std::string> why = doc->fieldErrors(card, i, index);
        return why.empty() ? "" : why.front();
    };
}

std::string Wizard::extField(const std::string& label, const std::string& card, int i, const std::vector<std::string>& sofar,
                             std::optional<std::string> dflt) {
    Question q = fieldQuestion(label, card, i, i > 0 && !sofar.empty() ? toInt(sofar[0]) : 0, std::move(dflt));
    alsoCheck(q, simCheck(card, sofar, i));
    return ask(ui_, q);
}

namespace {

// First-line fields a card leaves blank before its repeated fields start on
// the continuation lines (deck.md §5, §6: TF, ZTF, SS coefficients; FUNC TABLE
// points): never asked.
bool layoutBlank(const std::string& name, int i) {
    if (name == "TF") return i >= 3 && i < 6;
    if (name == "ZTF") return i >= 4 && i < 6;
    if (name == "SS") return i == 5;
    return false;
}

// Field i is one the card's TYPE (field 1, answered as v[1]) does not use
// (deck.md §3, §5: "Which fields each type uses"): left blank, not asked.
bool unusedByType(const std::string& name, const std::vector<std::string>& v, int i) {
    if (v.size() < 2 || i < 2) return false;
    const std::string type = upper(v[1]);
    if (name == "BODY") return type == "FLEX";
    const bool hingeDof = type == "TACH" || type == "POT" || type == "TMOTOR";
    if (name == "SENSOR") {
        if (i == 4 || i == 5) return type != "POS" && type != "VEL";
        return hingeDof && i >= 6 && i <= 8;
    }
    if (name == "ACTUATOR") {
        if (i == 4 || i == 5) return type != "HYDR";
        if (i >= 6 && i <= 8) return hingeDof || type == "HYDR";
        if (i == 11) return type != "HYDR" && type != "WHEEL";
    }
    if (name == "FUNC" && i < 6) return type == "TABLE" || i >= 2 + static_cast<int>(funcParams(type).size());
    return false;
}

// Field i must be given for the card's TYPE (deck.md §1 Defaults: MASS and IXX-IZZ of a RIGID body).
bool requiredByType(const std::string& name, const std::vector<std::string>& v, int i) {
    return name == "BODY" && v.size() >= 2 && upper(v[1]) == "RIGID" && (i == 2 || (i >= 6 && i <= 8));
}

// The label of field i: the card name and its key fields answered so far
// (fieldInfo, not fields[k]: a card of repeated fields has no fixed ones).
std::string fieldLabel(const std::string& name, const CardInfo& info, const std::vector<std::string>& v, int i) {
    std::string label = name;
    for (int k = 0; k < i && k < 2; ++k) {
        const FieldInfo* f = fieldInfo(info, k);
        if (f && !v[k].empty() && f->kind != Kind::Keyword) label += " " + v[k];
    }
    return label;
}

}  // namespace

Item Wizard::askCard(const std::string& name, const Item* old, int index) {
    const CardInfo* info = cardInfo(name);
    if (info->isText) {
        Question q{fmt::format("{}: {}", name, info->meaning), info->meaning, old ? old->text : "", {},
                   [](const std::string&) { return std::string(); }};
        return makeTextCard(name, ask(ui_, q));
    }
    // A new card of repeated fields: asked as the guided setup asks it, so the
    // count of its repeated fields follows from its other fields.
    if (!old && info->tail) return newRepeatedCard(name);
    std::vector<std::string> v;
    int n = static_cast<int>(info->fields.size());
    if (old) n = std::max(n, static_cast<int>(old->fields.size()));
    for (int i = 0; i < n; ++i) {
        const FieldInfo* f = fieldInfo(*info, i);
        const std::string oldValue = old && i < static_cast<int>(old->fields.size()) ? old->fields[i] : "";
        if (!f || std::string(f->name) == "6" || layoutBlank(name, i)) { v.push_back(oldValue); continue; }
        if (unusedByType(name, v, i)) { v.push_back(""); continue; }
        std::string label = fieldLabel(name, *info, v, i);
        // An axis as the guided setup asks it: x, -y ... or three numbers.
        const FieldInfo* next = fieldInfo(*info, i + 2);
        if (std::string(f->name) == "AX" && next && std::string(next->name) == "AZ") {
            std::vector<std::string> a = axis(label + ": axis", oldAxis(old, i));
            v.insert(v.end(), a.begin(), a.end());
            i += 2;
            continue;
        }
        std::optional<std::string> d;
        if (old) d = oldValue;
        Question q = cardField(name, v, i, label, d, old, index);
        v.push_back(ask(ui_, q));
    }
    return makeCard(name, v);
}

// The old axis of fields i..i+2 (a blank component is 0); a new card's default is x.
std::string Wizard::oldAxis(const Item* old, int i) {
    if (!old || i >= static_cast<int>(old->fields.size())) return "x";
    auto comp = [&](int k) {
        return k < static_cast<int>(old->fields.size()) && !old->fields[k].empty() ? old->fields[k] : std::string("0");
    };
    return fmt::format("{} {} {}", comp(i), comp(i + 1), comp(i + 2));
}

// The question of field i of card `name` in the editor (v: the answers so far).
Question Wizard::cardField(const std::string& name, const std::vector<std::string>& v, int i, const std::string& label,
                           const std::optional<std::string>& d, const Item* old, int index) const {
    const FieldInfo* f = fieldInfo(*cardInfo(name), i);
    int owner = f->refField >= 0 && f->refField < i ? toInt(v[f->refField]) : 0;
    Question q = fieldQuestion(label, name, i, owner, d, requiredByType(name, v, i));
    // TACH, POT, TMOTOR: BODY is a hinge and NODE one of its DOFs, asked as the guided setup asks them.
    const bool onHinge = (name == "SENSOR" || name == "ACTUATOR") && v.size() >= 2 &&
                         (upper(v[1]) == "TACH" || upper(v[1]) == "POT" || upper(v[1]) == "TMOTOR");
    if (onHinge && i == 2) {
        q = fieldQuestion(label, "HINGE", 0, 0, d);
        q.prompt = label + (name == "SENSOR" ? " BODY: the hinge whose DOF is measured" : " BODY: the hinge whose DOF is driven");
    } else if (onHinge && i == 3) {
        q = fieldQuestion(label, "HSPRING", 1, toInt(v[2]), d);
        q.prompt = fmt::format("{} NODE: the DOF of hinge {}", label, v[2]);
    }
    // A hinge's DOF measured or driven: the simulation's checks (POT on a SPHERE rotation).
    if ((name == "SENSOR" || name == "ACTUATOR") && i == 3) alsoCheck(q, simCheck(name, v, i, {}, old ? index : -1));
    // The cards of one DOF: the simulation's checks too (HSPRING, HPRESC, HINIT Q0 on a SPHERE rotation).
    const bool oneDof = name == "HSPRING" || name == "HINIT" || name == "HPRESC";
    if (cardInfo(name)->extension || oneDof) {
        // The simulation's checks on the card: the answers so far, the old values after.
        std::vector<std::string> rest;
        if (old && i + 1 < static_cast<int>(old->fields.size())) rest.assign(old->fields.begin() + i + 1, old->fields.end());
        alsoCheck(q, simCheck(name, v, i, rest, old ? index : -1));
    }
    return q;
}

// OUTPUT, FUNC, TF, ZTF, SS and USERPAR added in the editor: the questions of
// the guided setup, which know how many repeated fields the card needs.
Item Wizard::newRepeatedCard(const std::string& name) {
    if (name == "OUTPUT") return makeCard("OUTPUT", askOutputNames(6));
    if (name == "FUNC") return funcCard(newId("FUNC", context().funcs()));
    if (name == "USERPAR") {
        std::string id = field("USERPAR", "USERPAR", 0);
        int np = askCount(ui_, "USERPAR " + id + ": number of real parameters", 1, 1, 600,
                          "an integer from 1 to 600; the library reads them as p[0] ... (see treetops_user.h)");
        std::vector<std::string> p = reals(fmt::format("USERPAR {}: the {} parameters P1 ... P{}", id, np, np), np,
                                           "reals separated by blanks, in order");
        p.insert(p.begin(), id);
        return makeCard("USERPAR", p);
    }
    return blockCard(name, newId(name, allBlockIds(context().spec)));
}

std::vector<std::string> Wizard::axis(const std::string& prompt, const std::string& dflt) {
    Question q{prompt, "x, y, z, -x, -y, -z or three numbers (need not be a unit vector, not zero)", dflt, {},
               [](const std::string& a) { std::string why; parseAxis(a, &why); return why; }};
    return *parseAxis(ask(ui_, q));
}

std::vector<std::string> Wizard::reals(const std::string& prompt, int count, const std::string& help) {
    Question q{prompt, help, "", {}, [count](const std::string& a) -> std::string {
        std::istringstream in(a);
        std::string w;
        int n = 0;
        while (in >> w) {
            std::string why = checkReal(w);
            if (!why.empty()) return why;
            ++n;
        }
        return n == count ? "" : fmt::format("expected {} reals, got {}", count, n);
    }};
    std::istringstream in(ask(ui_, q));
    std::vector<std::string> v;
    for (std::string w; in >> w;) v.push_back(w);
    return v;
}

// An ID not yet used: the next free one by default.
int Wizard::newId(const std::string& label, const std::vector<int>& used) {
    int next = 1;
    while (std::find(used.begin(), used.end(), next) != used.end()) ++next;
    Question q{label + " ID", "a positive integer not used yet", str(next), {}, [used](const std::string& a) -> std::string {
        std::string why = checkInteger(a, 1);
        if (!why.empty()) return why;
        int v = toInt(a);
        return std::find(used.begin(), used.end(), v) == used.end() ? "" : fmt::format("ID {} is already used", v);
    }};
    return toInt(ask(ui_, q));
}

void Wizard::run() {
    guided_ = true;
    for (Section s : sections()) section(s);
    guided_ = false;
}

int Wizard::add(Item card) {
    int at = doc_.add(std::move(card));
    checkUnit();
    return at;
}

namespace {

// Problems of an unfinished model that a later section of the guided setup
// settles (matched on tt::validate's messages; test_setup_guided pins them).
struct Deferred { const char* text; Section settledBy; };
const Deferred kDeferred[] = {
    {"has no HINGE card", Section::Hinges},
    {"no CONNECT feeds", Section::Links},
    {"is not used by any hinge", Section::Outputs},
};

}  // namespace

int Wizard::checkUnit() {
    std::vector<int> unit = doc_.unit();
    doc_.beginUnit();
    if (unit.empty()) return 0;
    std::vector<std::string> shown;
    for (const Diagnostic& g : doc_.problemsAt(unit)) {
        bool later = false;
        for (const Deferred& d : kDeferred)
            later = later || (guided_ && current_ <= d.settledBy && g.message.find(d.text) != std::string::npos);
        if (later) continue;
        const char* sev = g.severity == Severity::Error ? "error" : g.severity == Severity::Warning ? "warning" : "note";
        shown.push_back(fmt::format("check: {}: {}", sev, g.message));
    }
    const size_t kMax = 6;
    for (size_t i = 0; i < shown.size() && i < kMax; ++i) ui_.problem(shown[i]);
    if (shown.size() > kMax)
        ui_.problem(fmt::format("check: ... and {} more (the check lists every problem)", shown.size() - kMax));
    return static_cast<int>(shown.size());
}

void Wizard::section(Section s) {
    current_ = s;
    doc_.beginUnit();
    ui_.say(fmt::format("--- {} ---", sectionName(s)));
    switch (s) {
    case Section::Title: title(); break;
    case Section::Bodies: bodies(); break;
    case Section::Nodes: nodes(); break;
    case Section::Hinges: hinges(); break;
    case Section::Connections: connections(); break;
    case Section::Functions: functions(); break;
    case Section::Sensors: sensors(); break;
    case Section::Actuators: actuators(); break;
    case Section::Controller: controller(); break;
    case Section::Links: links(); break;
    case Section::Run: run_(); break;
    case Section::Outputs: outputs(); break;
    case Section::Linear: linear(); break;
    }
}

void Wizard::title() {
    Question q{"TITLE: run title, printed on every output", "free text; blank for none", "", {},
               [](const std::string&) { return std::string(); }};
    std::string t = ask(ui_, q);
    if (!t.empty()) add(makeTextCard("TITLE", t));
}

void Wizard::bodies() {
    int n = askCount(ui_, "Number of bodies to add", doc_.cardCount("BODY") ? 0 : 1, 0, 999);
    for (int k = 0; k < n; ++k) {
        int id = newId("BODY", context().bodies());
        std::string label = "BODY " + str(id);
        std::string type = upper(field(label, "BODY", 1, 0, std::string("RIGID")));
        if (type == "FLEX") {
            Question q{label + ": flexible data: beam (a uniform beam, computed now) or include (a file of "
                               "NODE, MODE and SHAPE cards, e.g. made by treeflx)",
                       "beam: the beam's length, stiffnesses and mass are asked and its modes computed here (the "
                       "same computation as treeflx), the cards written into the deck; include: an INCLUDE card "
                       "reads an existing file",
                       "beam", {"beam", "include"}, [](const std::string& a) {
                           std::string u = upper(a);
                           return u == "BEAM" || u == "INCLUDE" ? "" : "expected beam or include, got \"" + a + "\"";
                       }};
            if (upper(ask(ui_, q)) == "BEAM") flexBeam(id);
            else flexInclude(id);
            continue;
        }
        std::vector<std::string> v{str(id), type};
        for (int i = 2; i < 12; ++i) v.push_back(field(label, "BODY", i, 0, {}, i == 2 || (i >= 6 && i <= 8)));
        add(makeCard("BODY", v));
    }
}

void Wizard::flexInclude(int id) {
    std::string label = "BODY " + str(id);
    std::string dir = fs::path(doc_.path()).parent_path().string();
    bool hasBody = false;
    Question q{label + " INCLUDE: file with the NODE, MODE and SHAPE cards of the body (treeflx output)",
               "path relative to the deck's folder", "", {}, [&](const std::string& a) -> std::string {
        if (a.empty()) return "a file is required";
        fs::path p = fs::path(a).is_relative() ? fs::path(dir) / a : fs::path(a);
        Diagnostics d;
        DeckPtr sub = readDeck(p.lexically_normal().string(), d);
        ModelSpec s = buildSpec(*sub, d);
        for (const Diagnostic& e : d.all())
            if (e.severity == Severity::Error && e.message.find("missing TIME") == std::string::npos) return e.format();
        if (sub->files.empty() || sub->files[0].canonical.empty()) return "cannot read " + p.string();
        bool nodes = std::any_of(s.nodes.begin(), s.nodes.end(), [id](const NodeSpec& x) { return x.body == id; });
        if (!nodes) return fmt::format("{} has no NODE cards of body {}", a, id);
        hasBody = findBody(s, id) != nullptr;
        return "";
    }};
    std::string path = ask(ui_, q);
    if (!hasBody) doc_.add(makeCard("BODY", {str(id), "FLEX"}));
    doc_.add(makeTextCard("INCLUDE", path));
    // GSTIFF cards in the file (treeflx --geometric): on, or off for comparison.
    ModelSpec s = doc_.spec();
    if (std::any_of(s.gstiff.begin(), s.gstiff.end(), [id](const GStiffSpec& g) { return g.body == id; }) &&
        std::none_of(s.geomstif.begin(), s.geomstif.end(), [id](const GeomStiffSpec& g) { return g.body == id; })) {
        Question on = fieldQuestion("GEOMSTIF " + str(id), "GEOMSTIF", 1, 0, std::string("ON"));
        on.prompt = fmt::format("GEOMSTIF {}: the file has GSTIFF cards: geometric stiffness ON, or OFF (the "
                                "conventional model, the cards kept)", id);
        if (upper(ask(ui_, on)) == "OFF") doc_.add(makeCard("GEOMSTIF", {str(id), "OFF"}));
    }
    checkUnit();
}

void Wizard::nodes() {
    std::vector<int> bodies{0};
    for (const BodySpec& b : context().spec.bodies)
        if (b.type == BodyType::Rigid) bodies.push_back(b.id);
    std::sort(bodies.begin(), bodies.end());
    for (int b : bodies) {
        std::string what = b == 0 ? "fixed points of body 0 (the inertial frame)" : fmt::format("nodes of body {} (node 0 is its origin)", b);
        int n = askCount(ui_, "Number of " + what + " to add", 0, 0, 999);
        for (int k = 0; k < n; ++k) {
            std::vector<int> used = context().nodes(b);
            int next = *std::max_element(used.begin(), used.end()) + 1;
            std::string label = fmt::format("NODE {}", b);
            std::string node = field(label, "NODE", 1, 0, str(next), false, [used](const std::string& a) {
                return std::find(used.begin(), used.end(), toInt(a)) == used.end() ? "" : "that node exists already";
            });
            label += " " + node;
            std::vector<std::string> v{str(b), node};
            for (int i = 2; i < 5; ++i) v.push_back(field(label, "NODE", i));
            add(makeCard("NODE", v));
        }
    }
}

void Wizard::hinges() {
    std::vector<int> bodies = context().bodies();
    std::sort(bodies.begin(), bodies.end());
    for (int b : bodies)
        if (!findHinge(context().spec, b)) hinge(b);
    gravityAndModes();
}

void Wizard::hinge(int body) {
    std::string label = "HINGE " + str(body);
    ModelSpec spec = context().spec;
    std::string parent = field(label, "HINGE", 1, 0, std::string("0"), false, [spec, body](const std::string& a) {
        return descends(spec, toInt(a), body) ? fmt::format("body {} cannot hang from itself or its descendants", body) : "";
    });
    std::string pnode = field(label, "HINGE", 2, toInt(parent), std::string("0"));
    std::string type = field(label, "HINGE", 3);
    add(makeCard("HINGE", {str(body), parent, pnode, type}));
    bool sphere = upper(type) == "SPHERE";
    int nrot = sphere ? 3 : askCount(ui_, label + ": number of rotational DOFs (HROT cards)", 1, 0, 3);
    for (int i = 1; !sphere && i <= nrot; ++i) {
        std::vector<std::string> a = axis(fmt::format("HROT {}: axis of rotation {}", body, i), std::string(1, "xyz"[i - 1]));
        add(makeCard("HROT", {str(body), a[0], a[1], a[2]}));
    }
    int ntran = askCount(ui_, label + ": number of translational DOFs (HTRAN cards)", 0, 0, 3);
    for (int i = 1; i <= ntran; ++i) {
        std::vector<std::string> a = axis(fmt::format("HTRAN {}: axis of translation {}", body, i), std::string(1, "xyz"[i - 1]));
        add(makeCard("HTRAN", {str(body), a[0], a[1], a[2]}));
    }
    if (askYesNo(ui_, label + ": turn the hinge frame relative to the parent node (HFRAME)?", false)) {
        std::vector<std::string> v{str(body)};
        for (int i = 1; i < 4; ++i) v.push_back(field("HFRAME " + str(body), "HFRAME", i));
        add(makeCard("HFRAME", v));
    }
    if (parent == "0" && toInt(pnode) == 0 &&
        askYesNo(ui_, label + ": hinge point away from the origin of N (HPOINT)?", false)) {
        std::vector<std::string> v{str(body)};
        for (int i = 1; i < 4; ++i) v.push_back(field("HPOINT " + str(body), "HPOINT", i));
        add(makeCard("HPOINT", v));
    }
    if (sphere && askYesNo(ui_, label + ": initial orientation other than identity (HQUAT)?", false)) {
        std::vector<std::string> v{str(body)};
        for (int i = 1; i < 5; ++i) v.push_back(field("HQUAT " + str(body), "HQUAT", i, 0, {}, true));
        add(makeCard("HQUAT", v));
    }
    hingeDofs(body, sphere, nrot, ntran);
}

void Wizard::hingeDofs(int body, bool sphere, int nrot, int ntran) {
    int n = nrot + ntran;
    if (n == 0) return;
    std::string label = "HINGE " + str(body);
    auto rotOfSphere = [&](int dof) { return sphere && dof <= nrot; };
    if (askYesNo(ui_, label + ": springs or dampers on its DOFs (HSPRING)?", false)) {
        for (int d = 1; d <= n; ++d) {
            if (rotOfSphere(d) || !askYesNo(ui_, fmt::format("HSPRING {} {}: spring on DOF {} ({})?", body, d, d, dofMeaning(context().spec, body, d)), true)) continue;
            std::vector<std::string> v{str(body), str(d)};
            for (int i = 2; i < 5; ++i) v.push_back(field(fmt::format("HSPRING {} {}", body, d), "HSPRING", i));
            add(makeCard("HSPRING", v));
        }
    }
    std::vector<std::pair<bool, bool>> given(n + 1, {false, false});   // Q0, U0 given
    if (askYesNo(ui_, label + ": initial conditions other than zero (HINIT)?", false)) {
        for (int d = 1; d <= n; ++d) {
            std::string l = fmt::format("HINIT {} {}", body, d);
            ui_.say(fmt::format("{}: DOF {} is the {}", l, d, dofMeaning(context().spec, body, d)));
            std::string q0 = rotOfSphere(d) ? "" : field(l, "HINIT", 2);
            std::string u0 = field(l, "HINIT", 3);
            given[d] = {!q0.empty(), !u0.empty()};
            if (!q0.empty() || !u0.empty()) add(makeCard("HINIT", {str(body), str(d), q0, u0}));
        }
    }
    if (!askYesNo(ui_, label + ": prescribed motion (HPRESC)?", false)) return;
    for (int d = 1; d <= n; ++d) {
        if (rotOfSphere(d) || !askYesNo(ui_, fmt::format("HPRESC {} {}: prescribe DOF {} ({})?", body, d, d, dofMeaning(context().spec, body, d)), true)) continue;
        std::string l = fmt::format("HPRESC {} {}", body, d);
        auto g = given[d];
        std::string mode = field(l, "HPRESC", 2, 0, {}, false, [g](const std::string& a) -> std::string {
            if (upper(a) == "POS" && g.first) return "this DOF has an initial coordinate (HINIT Q0): use RATE";
            if (upper(a) == "POS" && g.second) return "this DOF has an initial rate (HINIT U0): POS gives both";
            if (upper(a) == "RATE" && g.second) return "this DOF has an initial rate (HINIT U0): RATE gives it";
            return "";
        });
        std::vector<int> funcs = context().funcs();
        int next = 1;
        while (std::find(funcs.begin(), funcs.end(), next) != funcs.end()) ++next;
        Question q{l + " FUNC: function generator (an existing ID, or a new ID to define it now)",
                   "existing: " + context().list(Ref::Func, 0), str(next), {},
                   [](const std::string& a) { return checkInteger(a, 1); }};
        int f = toInt(ask(ui_, q));
        if (std::find(funcs.begin(), funcs.end(), f) == funcs.end()) askFunc(f);
        add(makeCard("HPRESC", {str(body), str(d), mode, str(f)}));
    }
}

void Wizard::gravityAndModes() {
    for (const BodySpec& b : context().spec.bodies) {
        int nm = modeCount(context().spec, b.id);
        if (b.type != BodyType::Flex || nm == 0) continue;
        if (!askYesNo(ui_, fmt::format("BODY {}: initial modal coordinates (MINIT)?", b.id), false)) continue;
        for (int m = 1; m <= nm; ++m) {
            std::string l = fmt::format("MINIT {} {}", b.id, m);
            std::string e = field(l, "MINIT", 2), ed = field(l, "MINIT", 3);
            if (!e.empty() || !ed.empty()) add(makeCard("MINIT", {str(b.id), str(m), e, ed}));
        }
    }
    if (context().spec.gravity || !askYesNo(ui_, "Uniform gravity (GRAVITY)?", false)) return;
    std::vector<std::string> v;
    for (int i = 0; i < 3; ++i) v.push_back(field("GRAVITY", "GRAVITY", i));
    add(makeCard("GRAVITY", v));
}

void Wizard::connections() {
    int n = askCount(ui_, "Number of point-to-point springs (SPRING) to add", 0, 0, 999);
    for (int k = 0; k < n; ++k) {
        int id = newId("SPRING", ids(context().spec.springs));
        std::string l = "SPRING " + str(id);
        std::vector<std::string> v{str(id)};
        for (int i = 1; i < 8; ++i) {
            int owner = (i == 2 || i == 4) ? toInt(v[i - 1]) : 0;
            v.push_back(field(l, "SPRING", i, owner, i == 1 || i == 3 ? std::optional<std::string>() : std::nullopt));
        }
        add(makeCard("SPRING", v));
    }
    n = askCount(ui_, "Number of bushings (BUSHING) to add", 0, 0, 999);
    for (int k = 0; k < n; ++k) {
        int id = newId("BUSHING", ids(context().spec.bushings));
        std::string l = "BUSHING " + str(id);
        std::vector<std::string> v{str(id)};
        for (int i = 1; i < 18; ++i) {
            if (i == 5) { v.push_back(""); continue; }
            int owner = (i == 2 || i == 4) ? toInt(v[i - 1]) : 0;
            v.push_back(field(l, "BUSHING", i, owner));
        }
        add(makeCard("BUSHING", v));
    }
}

void Wizard::askFunc(int id) { add(funcCard(id)); }

Item Wizard::funcCard(int id) {
    std::string l = "FUNC " + str(id);
    std::string type = upper(field(l, "FUNC", 1));
    std::vector<std::string> v{str(id), type};
    const FieldInfo* p = fieldInfo(*cardInfo("FUNC"), 2);
    auto ctx = std::make_shared<Context>(context());
    for (const Param& prm : funcParams(type)) {
        bool req = prm.required;
        FieldInfo f = *p;
        Question q{fmt::format("{} {}: {}", l, prm.name, prm.meaning), fmt::format("{}; {}", prm.meaning, req ? "required" : "default 0"),
                   "", {}, [ctx, f, req](const std::string& a) -> std::string {
                       if (a.empty()) return req ? "this parameter is required" : "";
                       return checkField(*ctx, f, a);
                   }, req ? "" : "0"};
        v.push_back(ask(ui_, q));
    }
    if (type == "TABLE") {
        v.resize(6);
        int n = askCount(ui_, l + ": number of table points (t, v)", 2, 2, 9999);
        double last = 0;
        for (int i = 1; i <= n; ++i) {
            Question q{fmt::format("{} point {}: t v", l, i), "time (s) and value; times strictly increasing", "", {},
                       [i, &last](const std::string& a) -> std::string {
                           std::istringstream in(a);
                           std::string t, x, extra;
                           if (!(in >> t >> x) || (in >> extra)) return "expected two reals: t v";
                           double tv = 0;
                           std::string why = checkReal(t);
                           if (why.empty()) why = checkReal(x);
                           if (!why.empty()) return why;
                           parseReal(t, tv);
                           return i > 1 && tv <= last ? "times must increase strictly" : "";
                       }};
            std::istringstream in(ask(ui_, q));
            std::string t, x;
            in >> t >> x;
            parseReal(t, last);
            v.push_back(t);
            v.push_back(x);
        }
    }
    return makeCard("FUNC", v);
}

void Wizard::functions() {
    int n = askCount(ui_, "Number of function generators (FUNC) to add", 0, 0, 999);
    for (int k = 0; k < n; ++k) askFunc(newId("FUNC", context().funcs()));
}

void Wizard::sensors() {
    int n = askCount(ui_, "Number of sensors (SENSOR) to add", 0, 0, 999);
    for (int k = 0; k < n; ++k) {
        int id = newId("SENSOR", ids(context().spec.sensors));
        std::string l = "SENSOR " + str(id);
        std::string type = upper(field(l, "SENSOR", 1));
        std::vector<std::string> v(11);
        v[0] = str(id);
        v[1] = type;
        if (type == "TACH" || type == "POT") {
            Question h = fieldQuestion(l, "HINGE", 0);
            h.prompt = l + " BODY: the hinge whose DOF is measured";
            v[2] = ask(ui_, h);
            Question dof = fieldQuestion(l, "HSPRING", 1, toInt(v[2]));
            dof.prompt = fmt::format("{} NODE: the DOF of hinge {} measured", l, v[2]);
            alsoCheck(dof, simCheck("SENSOR", {v[0], v[1], v[2]}, 3));   // POT: not a SPHERE rotation
            v[3] = ask(ui_, dof);
        } else {
            v[2] = field(l, "SENSOR", 2, 0, {}, true);
            v[3] = field(l, "SENSOR", 3, toInt(v[2]), std::string("0"));
            if (type == "POS" || type == "VEL") {
                v[4] = field(l, "SENSOR", 4, 0, {}, true);
                v[5] = field(l, "SENSOR", 5, toInt(v[4]), std::string("0"));
            }
            std::vector<std::string> a = axis(l + ": measuring axis", "x");
            std::copy(a.begin(), a.end(), v.begin() + 6);
        }
        v[9] = field(l, "SENSOR", 9);
        v[10] = field(l, "SENSOR", 10);
        add(makeCard("SENSOR", v));
        sensorExtensions(id);
    }
}

// Noise, quantization and bandwidth of a sensor (deck reference §9): each a
// card of its own, asked field by field and checked by the simulation's checks.
void Wizard::sensorExtensions(int id) {
    std::string l = "SENSOR " + str(id);
    if (!askYesNo(ui_, l + ": noise, quantization or a lag (SNOISE, SQUANT, SLAG)?", false,
                  "yes: asks for each of them (deck reference section 9); no: an ideal sensor, S = GAIN*measurement + BIAS"))
        return;
    struct Ext { const char* card; const char* question; const char* help; int nfields; };
    const Ext exts[] = {
        {"SNOISE", "white noise on the output, drawn every DT and held (SNOISE)?",
         "SNOISE: S gains SIGMA*n_k, n_k Gaussian, a new value every DT, reproducible from SEED", 4},
        {"SQUANT", "output quantized to multiples of STEP (SQUANT)?",
         "SQUANT: S = STEP*round(v/STEP), the last stage after GAIN, BIAS and noise", 2},
        {"SLAG", "first-order lag of the measurement, time constant TAU (SLAG)?",
         "SLAG: TAU*x' = m - x before GAIN and BIAS; one more state S<id>.L", 3},
    };
    for (const Ext& e : exts) {
        if (!askYesNo(ui_, fmt::format("{} {}: {}", e.card, id, e.question), false, e.help)) continue;
        std::vector<std::string> v{str(id)};
        std::string label = fmt::format("{} {}", e.card, id);
        for (int i = 1; i < e.nfields; ++i) v.push_back(extField(label, e.card, i, v));
        add(makeCard(e.card, v));
    }
}

// On/off logic of a JET with a thrust (LIMIT > 0): one JETLOGIC card.
void Wizard::jetLogic(int id) {
    std::string l = "ACTUATOR " + str(id);
    if (!askYesNo(ui_, l + ": on/off jet logic, fires +-LIMIT above a threshold (JETLOGIC)?", false,
                  "yes: the JET becomes an on/off thruster sampled every PERIOD (deck reference section 9); "
                  "no: a proportional jet, clamp(GAIN*command, +-LIMIT)"))
        return;
    std::vector<std::string> v{str(id)};
    std::string label = "JETLOGIC " + str(id);
    for (int i = 1; i < 5; ++i) v.push_back(extField(label, "JETLOGIC", i, v));
    add(makeCard("JETLOGIC", v));
}

void Wizard::actuators() {
    int n = askCount(ui_, "Number of actuators (ACTUATOR) to add", 0, 0, 999);
    for (int k = 0; k < n; ++k) {
        int id = newId("ACTUATOR", ids(context().spec.actuators));
        std::string l = "ACTUATOR " + str(id);
        std::string type = upper(field(l, "ACTUATOR", 1));
        std::vector<std::string> v(12);
        v[0] = str(id);
        v[1] = type;
        if (type == "TMOTOR") {
            Question h = fieldQuestion(l, "HINGE", 0);
            h.prompt = l + " BODY: the hinge whose DOF is driven";
            v[2] = ask(ui_, h);
            Question dof = fieldQuestion(l, "HSPRING", 1, toInt(v[2]));
            dof.prompt = fmt::format("{} NODE: the DOF of hinge {} driven", l, v[2]);
            v[3] = ask(ui_, dof);
        } else {
            v[2] = field(l, "ACTUATOR", 2, 0, {}, true);
            v[3] = field(l, "ACTUATOR", 3, toInt(v[2]), std::string("0"));
            if (type == "HYDR") {
                v[4] = field(l, "ACTUATOR", 4, 0, {}, true);
                v[5] = field(l, "ACTUATOR", 5, toInt(v[4]), std::string("0"));
            } else {
                std::vector<std::string> a = axis(l + ": axis", "x");
                std::copy(a.begin(), a.end(), v.begin() + 6);
            }
        }
        v[9] = field(l, "ACTUATOR", 9);
        v[10] = field(l, "ACTUATOR", 10);
        if (type == "HYDR" || type == "WHEEL") v[11] = field(l, "ACTUATOR", 11, 0, {}, type == "WHEEL");
        add(makeCard("ACTUATOR", v));
        double limit = 0;
        if (type == "JET" && parseReal(v[10], limit) == RealStatus::Ok && limit > 0) jetLogic(id);
        if (type == "WHEEL" && askYesNo(ui_, l + ": initial spin rate (WINIT)?", false))
            add(makeCard("WINIT", {str(id), field("WINIT " + str(id), "WINIT", 1, 0, {}, true)}));
    }
}

void Wizard::controller() {
    int n = askCount(ui_, "Number of controller blocks (TF, ZTF, SS, SUM, LIMIT, USER) to add", 0, 0, 999);
    for (int k = 0; k < n; ++k) {
        const std::vector<std::string> kinds{"TF", "ZTF", "SS", "SUM", "LIMIT", "USER"};
        Question t{fmt::format("Controller block {} of {}: card", k + 1, n),
                   "TF continuous transfer function, ZTF discrete transfer function, SS state space, SUM summing "
                   "junction, LIMIT saturation (output C<id>); USER a controller of your own in a shared library "
                   "(outputs U<id>.<k>)",
                   "", kinds, [kinds](const std::string& a) { return checkKeyword(a, kinds); }};
        std::string card = upper(ask(ui_, t));
        if (card == "USER") {
            userBlock();
            continue;
        }
        add(blockCard(card, newId(card, allBlockIds(context().spec))));
    }
}

// The most coefficients of one block treeset asks for (typed on one line each matrix).
constexpr long long kMaxTypedCoefficients = 10000;

// A TF, ZTF, SS, SUM or LIMIT block: its sizes, then as many coefficients as they call for.
Item Wizard::blockCard(const std::string& card, int id) {
    std::string l = card + " " + str(id);
    std::vector<std::string> v{str(id)};
    if (card == "TF" || card == "ZTF") {
        std::string nn = field(l, card, 1);
        std::string nd = field(l, card, 2, 0, {}, false, [nn](const std::string& a) -> std::string {
            if (toInt(a) < toInt(nn)) return "NDEN must be at least NNUM";
            const long long n = static_cast<long long>(toInt(nn)) + toInt(a) + 2;
            return n <= kMaxTypedCoefficients ? "" : fmt::format("NNUM {} and NDEN {} make {} coefficients, more than the {} "
                                                                 "treeset asks for: write this card in an editor",
                                                                 nn, a, n, kMaxTypedCoefficients);
        });
        v.push_back(nn);
        v.push_back(nd);
        v.push_back(card == "ZTF" ? field(l, card, 3) : "");
        v.resize(6);
        std::vector<std::string> num = reals(l + ": numerator coefficients, highest power first", toInt(nn) + 1, "reals separated by blanks");
        std::vector<std::string> den;
        for (;;) {
            den = reals(l + ": denominator coefficients, highest power first", toInt(nd) + 1, "the first must not be 0");
            double lead = 0;
            parseReal(den[0], lead);
            if (lead != 0) break;
            ui_.error("the leading denominator coefficient must not be 0");
        }
        v.insert(v.end(), num.begin(), num.end());
        v.insert(v.end(), den.begin(), den.end());
    } else if (card == "SS") {
        for (int i = 1; i < 5; ++i) {
            // The matrices are typed here: their size, counted in 64 bits, is bounded (manual/treeset.md).
            // Each size is checked with the sizes not yet given at their least (1), so that some answer always fits.
            Validator sized = [i, v](const std::string& a) -> std::string {
                long long x = i == 1 ? toInt(a) : toInt(v[1]), u = i == 2 ? toInt(a) : i > 2 ? toInt(v[2]) : 1,
                          y = i == 3 ? toInt(a) : 1;
                if (i == 4) return "";
                const long long n = x * x + x * u + y * x + y * u;
                return n <= kMaxTypedCoefficients ? "" : fmt::format("NX {}, NU {}, NY {} make {} matrix entries, more than the {} "
                                                                     "treeset asks for: write this SS card in an editor",
                                                                     x, u, y, n, kMaxTypedCoefficients);
            };
            v.push_back(field(l, "SS", i, 0, {}, false, sized));
        }
        v.resize(6);
        int nx = toInt(v[1]), nu = toInt(v[2]), ny = toInt(v[3]);
        for (auto [m, r, c] : {std::tuple{"A", nx, nx}, {"B", nx, nu}, {"C", ny, nx}, {"D", ny, nu}}) {
            if (r * c == 0) continue;
            std::vector<std::string> x = reals(fmt::format("{}: matrix {} ({}x{}), row by row", l, m, r, c), r * c, "reals separated by blanks");
            v.insert(v.end(), x.begin(), x.end());
        }
    } else if (card == "LIMIT") {
        std::string lo = field(l, "LIMIT", 1, 0, {}, true);
        std::string hi = field(l, "LIMIT", 2, 0, {}, true, [lo](const std::string& a) {
            double a1 = 0, b1 = 0;
            parseReal(lo, a1);
            parseReal(a, b1);
            return b1 > a1 ? "" : "UPPER must be greater than LOWER";
        });
        v.push_back(lo);
        v.push_back(hi);
    }
    return makeCard(card, v);
}

// A USER block (deck.md §6): USER, optional USERPAR and the USERLIB card,
// checked together once all three are given.
void Wizard::userBlock() {
    std::vector<int> used;
    for (const UserSpec& u : context().spec.users) used.push_back(u.id);
    int id = newId("USER", used);
    std::string l = "USER " + str(id);
    UserSpec card;
    card.id = id;
    std::vector<std::string> v{str(id)};
    v.push_back(field(l, "USER", 1, 0, std::string("1")));
    v.push_back(field(l, "USER", 2, 0, std::string("1")));
    v.push_back(field(l, "USER", 3));
    v.push_back(field(l, "USER", 4));
    v.push_back(field(l, "USER", 5));
    card.nin = toInt(v[1]);
    card.nout = toInt(v[2]);
    card.nstate = toInt(v[3]);
    doc_.add(makeCard("USER", v));
    int np = askCount(ui_, l + ": number of real parameters handed to the block (USERPAR)", 0, 0, 600,
                      "an integer from 0 to 600; the library reads them as p[0] ... (see treetops_user.h)");
    if (np > 0) {
        std::vector<std::string> p = reals(fmt::format("USERPAR {}: the {} parameters P1 ... P{}", id, np, np), np,
                                           "reals separated by blanks, in order");
        p.insert(p.begin(), str(id));
        doc_.add(makeCard("USERPAR", p));
    }
    fs::path dir = fs::path(doc_.path()).parent_path();
    auto resolved = [dir](const std::string& a) { return fs::path(a).is_relative() ? (dir / a).lexically_normal() : fs::path(a); };
    Question lib{fmt::format("USERLIB {}: shared library of USER {} (path relative to the deck's folder)", id, id),
                 "the .so built from the block's C code (lib/ctrl/treetops_user.h); no blanks in the path; a file "
                 "that does not exist yet is accepted with a warning (build it before the run)",
                 "", {}, [](const std::string& a) -> std::string {
                     if (a.empty()) return "the library path is required";
                     return a.find_first_of(" \t") == std::string::npos ? "" : "the path must not contain blanks";
                 }};
    lib.warn = [resolved](const std::string& a) -> std::string {
        std::error_code ec;
        fs::path p = resolved(a);
        if (!fs::exists(p, ec)) return fmt::format("there is no file {} (yet): treetops will not run until it is built", p.string());
        if (!fs::is_regular_file(p, ec)) return fmt::format("{} is not a file", p.string());
        return "";
    };
    std::string path = ask(ui_, lib);
    std::string stem = fs::path(path).stem().string();
    auto identifier = [](const std::string& a) {
        if (a.empty() || std::isdigit(static_cast<unsigned char>(a[0]))) return false;
        return std::all_of(a.begin(), a.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
    };
    Question sym{fmt::format("USERLIB {}: C symbol of the block's entry function (a tt_user_entry)", id),
                 "the name of the function in the library that returns the block's tt_user_table",
                 identifier(stem) ? stem : "", {}, [identifier](const std::string& a) -> std::string {
                     if (a.empty()) return "the symbol is required";
                     return identifier(a) ? "" : fmt::format("\"{}\" is not a C identifier", a);
                 }};
    UserLibSpec libSpec{id, path, "", {}};
    sym.warn = [resolved, path, card, libSpec](const std::string& a) mutable -> std::string {
        std::error_code ec;
        fs::path p = resolved(path);
        if (!fs::is_regular_file(p, ec)) return "";   // already warned: no library to look in
        std::string why;
        std::unique_ptr<UserLib> loaded = UserLib::load(p.string(), a, why);
        if (!loaded) return why;
        libSpec.symbol = a;
        return checkUserSizes(loaded->table(), card, libSpec);
    };
    std::string symbol = ask(ui_, sym);
    doc_.add(makeTextCard("USERLIB", fmt::format("{} {} {}", id, path, symbol)));
    checkUnit();
}

void Wizard::links() {
    int n = askCount(ui_, "Number of signal connections (CONNECT) to add", 0, 0, 9999);
    for (int k = 0; k < n; ++k) {
        std::string from = upper(field("CONNECT", "CONNECT", 0));
        std::string to = upper(field("CONNECT " + from, "CONNECT", 1));
        std::string gain = field("CONNECT " + from + " " + to, "CONNECT", 2);
        add(makeCard("CONNECT", {from, to, gain}));
    }
}

void Wizard::run_() {
    ModelSpec spec = context().spec;
    if (!spec.integ && askYesNo(ui_, "Integration settings other than RK8PD with default tolerances (INTEG)?", false)) {
        std::vector<std::string> v;
        for (int i = 0; i < 4; ++i) v.push_back(field("INTEG", "INTEG", i));
        add(makeCard("INTEG", v));
    }
    if (spec.time) return;
    std::string t0 = field("TIME", "TIME", 0);
    std::string tf = field("TIME", "TIME", 1, 0, {}, false, [t0](const std::string& a) {
        double x = 0, y = 0;
        parseReal(t0, x);
        parseReal(a, y);
        return y > x ? "" : "TF must be after T0";
    });
    std::string dt = field("TIME", "TIME", 2);
    add(makeCard("TIME", {t0, tf, dt}));
}

namespace {

// Output names a misspelt one may have meant: coordinates and rates, signals, ENERGY ...
std::vector<std::string> outputCandidates(const ModelSpec& spec) {
    std::vector<std::string> v{"ENERGY", "WORK", "HX", "HY", "HZ", "PX", "PY", "PZ"};
    for (const HingeSpec& h : spec.hinges) {
        int n = hingeNRot(spec, h) + hingeNTran(spec, h.id);
        for (int d = 1; d <= n; ++d)
            for (const char* q : {"Q", "U"}) v.push_back(fmt::format("H{}.{}{}", h.id, q, d));
    }
    for (const SensorSpec& x : spec.sensors) v.push_back(fmt::format("S{}", x.id));
    for (const ActuatorSpec& x : spec.actuators) v.push_back(fmt::format("A{}", x.id));
    for (const FuncSpec& x : spec.funcs) v.push_back(fmt::format("F{}", x.id));
    return v;
}

}  // namespace

// Output names, checked against the model; at most `max` (0: any number).
std::vector<std::string> Wizard::askOutputNames(size_t max) {
    auto spec = std::make_shared<ModelSpec>(context().spec);
    Question q{max ? fmt::format("OUTPUT: up to {} names to print, separated by blanks", max)
                   : "OUTPUT: names to print, separated by blanks (empty line: done)",
               "H<k>.Q<i>, H<k>.U<i>, B<k>.X, N<k>.<n>.X, S<id>, F<id>, A<id>, ENERGY, WORK, HX, PX ...; "
               "without OUTPUT cards every coordinate and rate is printed", "", {},
               [spec, max](const std::string& a) -> std::string {
                   std::istringstream in(a);
                   size_t n = 0;
                   for (std::string w; in >> w; ++n) {
                       std::optional<OutputName> o = parseOutputName(w);
                       if (!o || w.size() > 12) return fmt::format("\"{}\" is no output name{}", w, didYouMean(w, outputCandidates(*spec)));
                       std::string why = outputNameProblem(*spec, *o);
                       if (!why.empty()) return fmt::format("{}: {}", w, why);
                   }
                   if (max && n == 0) return "at least one name is required";
                   if (max && n > max) return fmt::format("one OUTPUT card holds at most {} names, got {}: add another card for the rest", max, n);
                   return "";
               }, max ? "" : "done"};
    std::istringstream in(ask(ui_, q));
    std::vector<std::string> names;
    for (std::string w; in >> w;) names.push_back(upper(w));
    return names;
}

void Wizard::outputs() {
    for (;;) {
        std::vector<std::string> names = askOutputNames(0);
        if (names.empty()) return;
        for (size_t i = 0; i < names.size(); i += 6)
            add(makeCard("OUTPUT", std::vector<std::string>(names.begin() + i, names.begin() + std::min(names.size(), i + 6))));
    }
}

void Wizard::linear() {
    if (context().spec.linear || !askYesNo(ui_, "Linearize the model (LINEAR)?", false)) return;
    std::vector<std::string> v;
    for (int i = 0; i < 3; ++i) v.push_back(field("LINEAR", "LINEAR", i));
    add(makeCard("LINEAR", v));
    // Frequency responses (extension FREQRESP): from an actuator command to a sensor.
    ModelSpec spec = context().spec;
    if (spec.actuators.empty() || spec.sensors.empty()) return;
    int n = askCount(ui_, "Frequency responses of the linear model, actuator to sensor (FREQRESP cards) to add", 0, 0, 999,
                     "an integer from 0 to 999: each FREQRESP card prints a table of G(j2 pi f) from one actuator "
                     "command A<id> to one sensor S<id> in the .lin file (deck reference section 9)");
    std::string acts, sens;
    for (const ActuatorSpec& a : spec.actuators) acts += fmt::format(" A{}", a.id);
    for (const SensorSpec& x : spec.sensors) sens += fmt::format(" S{}", x.id);
    for (int k = 0; k < n; ++k) {
        std::vector<std::string> f;
        for (int i = 0; i < 5; ++i) {
            Question q = fieldQuestion("FREQRESP", "FREQRESP", i);
            if (i == 0) q.help += "; choose from:" + acts;
            if (i == 1) q.help += "; choose from:" + sens;
            alsoCheck(q, simCheck("FREQRESP", f, i));
            std::string a = ask(ui_, q);
            f.push_back(i < 2 ? upper(a) : a);
        }
        add(makeCard("FREQRESP", f));
    }
}

}  // namespace tt::setup
