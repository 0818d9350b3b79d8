#include "core/question.hpp"
#include <algorithm>
#include <cctype>
#include <fmt/format.h>
#include <sstream>
#include "deck/fields.hpp"
#include "util/format.hpp"
#include "model/names.hpp"

namespace tt::setup {

std::string trim(const std::string& s) {
    size_t b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return "";
    size_t e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
}

std::string upper(std::string s) {
    for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

std::string choiceLine(const Question& q, size_t i) {
    if (i >= q.choices.size() || i >= q.choiceHelp.size() || q.choiceHelp[i].empty()) return "";
    return q.choices[i] + ": " + q.choiceHelp[i];
}

namespace {

size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<size_t> row(b.size() + 1);
    for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (size_t i = 1; i <= a.size(); ++i) {
        size_t diag = row[0];
        row[0] = i;
        for (size_t j = 1; j <= b.size(); ++j) {
            size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diag = up;
        }
    }
    return row[b.size()];
}

}  // namespace

std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates) {
    const std::string w = upper(word);
    size_t best = std::max<size_t>(1, w.size() / 3) + 1;
    std::string pick;
    for (const std::string& c : candidates) {
        size_t d = editDistance(w, upper(c));
        if (d < best) { best = d; pick = c; }
    }
    return pick.empty() ? "" : " (did you mean " + pick + "?)";
}

std::string ask(Asker& ui, const Question& q) {
    for (;;) {
        std::string a = trim(ui.line(q));
        if (a == "?") {
            ui.say(q.help.empty() ? "no help for this question" : q.help);
            for (size_t i = 0; i < q.choices.size(); ++i)
                if (std::string l = choiceLine(q, i); !l.empty()) ui.say("  " + l);
            continue;
        }
        if (a.empty()) a = q.dflt;
        std::string why = q.check ? q.check(a) : "";
        if (why.empty()) {
            std::string w = q.warn ? q.warn(a) : "";
            if (!w.empty()) ui.say("warning: " + w);
            return a;
        }
        ui.error(why);
    }
}

bool askYesNo(Asker& ui, const std::string& prompt, bool dflt, const std::string& help) {
    Question q{prompt + " (yes/no)", help.empty() ? "answer yes or no" : help, dflt ? "yes" : "no", {"yes", "no"},
               [](const std::string& a) {
                   std::string u = upper(a);
                   return u == "Y" || u == "YES" || u == "N" || u == "NO" ? "" : "expected yes or no, got \"" + a + "\"";
               }};
    return upper(ask(ui, q))[0] == 'Y';
}

int askCount(Asker& ui, const std::string& prompt, int dflt, int lo, int hi, const std::string& help) {
    Question q{prompt, help.empty() ? fmt::format("an integer from {} to {}", lo, hi) : help, std::to_string(dflt), {},
               [lo, hi](const std::string& a) { return checkInteger(a, lo, hi); }};
    return *parseInteger(ask(ui, q));
}

std::string checkInteger(const std::string& text, std::optional<double> min, std::optional<double> max) {
    std::optional<int> v = parseInteger(text);
    if (!v) return fmt::format("expected an integer, got \"{}\"", text);
    if (min && *v < *min) return fmt::format("expected an integer >= {}, got {}", *min, *v);
    if (max && *v > *max) return fmt::format("expected an integer <= {}, got {}", *max, *v);
    return "";
}

std::string checkReal(const std::string& text, const FieldInfo* f) {
    double v = 0;
    RealStatus s = parseReal(text, v);
    if (s == RealStatus::NonFinite) return fmt::format("expected a finite real, got \"{}\"", text);
    if (s != RealStatus::Ok) return fmt::format("expected a real, got \"{}\"", text);
    if (text.size() > 12) return fmt::format("\"{}\" is longer than 12 characters", text);
    if (f && f->min && (v < *f->min || (f->minOpen && v == *f->min)))
        return fmt::format("expected a real {} {}, got {}", f->minOpen ? ">" : ">=", formatReal(*f->min), text);
    if (f && f->max && v > *f->max) return fmt::format("expected a real <= {}, got {}", formatReal(*f->max), text);
    return "";
}

std::string checkKeyword(const std::string& text, const std::vector<std::string>& choices) {
    std::string u = upper(text);
    if (std::find(choices.begin(), choices.end(), u) != choices.end()) return "";
    std::string all;
    for (const std::string& c : choices) all += (all.empty() ? "" : ", ") + c;
    return fmt::format("expected one of {}, got \"{}\"", all, text);
}

std::optional<std::vector<std::string>> parseAxis(const std::string& text, std::string* why) {
    std::string u = upper(trim(text));
    bool neg = !u.empty() && u[0] == '-';
    std::string letter = neg ? u.substr(1) : u;
    if (letter == "X" || letter == "Y" || letter == "Z") {
        std::vector<std::string> v{"0.0", "0.0", "0.0"};
        v[letter[0] - 'X'] = neg ? "-1.0" : "1.0";
        return v;
    }
    std::istringstream in(u);
    std::vector<std::string> v;
    std::string w;
    bool nonzero = false;
    while (in >> w) {
        double x = 0;
        if (parseReal(w, x) != RealStatus::Ok || w.size() > 12) {
            if (why) *why = fmt::format("expected x, y, z, -x, -y, -z or three reals, got \"{}\"", text);
            return std::nullopt;
        }
        nonzero = nonzero || x != 0;
        v.push_back(w);
    }
    if (v.size() != 3) {
        if (why) *why = fmt::format("expected x, y, z, -x, -y, -z or three reals, got \"{}\"", text);
        return std::nullopt;
    }
    if (!nonzero) {
        if (why) *why = "the axis must not be zero";
        return std::nullopt;
    }
    return v;
}

std::vector<int> Context::bodies() const {
    std::vector<int> v;
    for (const BodySpec& b : spec.bodies) v.push_back(b.id);
    return v;
}

std::vector<int> Context::nodes(int body) const {
    std::vector<int> v{0};
    for (const NodeSpec& n : spec.nodes)
        if (n.body == body) v.push_back(n.node);
    return v;
}

int Context::dofCount(int hinge) const {
    const HingeSpec* h = findHinge(spec, hinge);
    return h ? hingeNRot(spec, *h) + hingeNTran(spec, hinge) : 0;
}

std::vector<int> Context::funcs() const {
    std::vector<int> v;
    for (const FuncSpec& f : spec.funcs) v.push_back(f.id);
    return v;
}

namespace {

// Block outputs/inputs C<id>.<k> of every controller block and U<id>.<k> of USER blocks.
void blockPorts(const ModelSpec& spec, bool outputs, std::vector<std::string>& v) {
    std::vector<int> ids;
    for (const TFSpec& t : spec.tfs) ids.push_back(t.id);
    for (const SSSpec& s : spec.ss) ids.push_back(s.id);
    for (const SumSpec& s : spec.sums) ids.push_back(s.id);
    for (const LimitSpec& s : spec.limits) ids.push_back(s.id);
    std::sort(ids.begin(), ids.end());
    for (int id : ids) {
        std::optional<BlockPorts> p = findBlock(spec, id);
        int n = p ? (outputs ? p->nout : p->nin) : 1;
        for (int k = 1; k <= std::max(n, 1); ++k) v.push_back(n <= 1 ? fmt::format("C{}", id) : fmt::format("C{}.{}", id, k));
    }
    for (const UserSpec& u : spec.users)
        for (int k = 1; k <= (outputs ? u.nout : u.nin); ++k) v.push_back(fmt::format("U{}.{}", u.id, k));
}

}  // namespace

std::vector<std::string> Context::signals() const {
    std::vector<std::string> v;
    for (const SensorSpec& s : spec.sensors) v.push_back(fmt::format("S{}", s.id));
    for (const FuncSpec& f : spec.funcs) v.push_back(fmt::format("F{}", f.id));
    blockPorts(spec, true, v);
    return v;
}

std::vector<std::string> Context::inputs() const {
    std::vector<std::string> v;
    for (const ActuatorSpec& a : spec.actuators) v.push_back(fmt::format("A{}", a.id));
    blockPorts(spec, false, v);
    return v;
}

bool Context::exists(Ref ref, int id, int owner) const {
    switch (ref) {
    case Ref::Body: return findBody(spec, id) != nullptr;
    case Ref::BodyOrZero: return id == 0 || findBody(spec, id) != nullptr;
    case Ref::FlexBody: { const BodySpec* b = findBody(spec, id); return b && b->type == BodyType::Flex; }
    case Ref::Node: return nodeExists(spec, owner, id);
    case Ref::Hinge: return findHinge(spec, id) != nullptr;
    case Ref::Dof: return id >= 1 && id <= dofCount(owner);
    case Ref::Func: return findFunc(spec, id) != nullptr;
    case Ref::Mode: return id >= 1 && id <= modeCount(spec, owner);
    case Ref::Actuator: return findActuator(spec, id) != nullptr;
    case Ref::Sensor: return std::any_of(spec.sensors.begin(), spec.sensors.end(), [id](const SensorSpec& s) { return s.id == id; });
    case Ref::Block: return findBlock(spec, id).has_value();
    case Ref::User: return findUser(spec, id) != nullptr;
    default: return true;
    }
}

std::string Context::list(Ref ref, int owner) const {
    std::vector<std::string> v;
    auto ints = [&v](const std::vector<int>& ids) { for (int i : ids) v.push_back(std::to_string(i)); };
    switch (ref) {
    case Ref::Body: ints(bodies()); break;
    case Ref::BodyOrZero: v.push_back("0"); ints(bodies()); break;
    case Ref::FlexBody: for (const BodySpec& b : spec.bodies) if (b.type == BodyType::Flex) v.push_back(std::to_string(b.id)); break;
    case Ref::Node: ints(nodes(owner)); break;
    case Ref::Hinge: for (const HingeSpec& h : spec.hinges) v.push_back(std::to_string(h.id)); break;
    case Ref::Dof: for (int i = 1; i <= dofCount(owner); ++i) v.push_back(std::to_string(i)); break;
    case Ref::Mode: for (int i = 1; i <= modeCount(spec, owner); ++i) v.push_back(std::to_string(i)); break;
    case Ref::Func: ints(funcs()); break;
    case Ref::Actuator: for (const ActuatorSpec& a : spec.actuators) v.push_back(std::to_string(a.id)); break;
    case Ref::Sensor: for (const SensorSpec& x : spec.sensors) v.push_back(std::to_string(x.id)); break;
    case Ref::User: for (const UserSpec& u : spec.users) v.push_back(std::to_string(u.id)); break;
    case Ref::Signal: v = signals(); break;
    case Ref::Input: v = inputs(); break;
    default: break;
    }
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : " ") + x;
    return s.empty() ? "none" : s;
}

namespace {

const char* refNoun(Ref r) {
    switch (r) {
    case Ref::Body: case Ref::BodyOrZero: return "body";
    case Ref::FlexBody: return "FLEX body";
    case Ref::Node: return "node";
    case Ref::Hinge: return "hinge";
    case Ref::Dof: return "DOF";
    case Ref::Func: return "function";
    case Ref::Mode: return "mode";
    case Ref::Actuator: return "actuator";
    case Ref::Sensor: return "sensor";
    case Ref::Block: return "block";
    case Ref::User: return "USER block";
    default: return "item";
    }
}

std::string checkSignal(const Context& ctx, const std::string& text, bool input) {
    std::optional<SignalName> s = parseSignalName(text);
    std::string kinds = input ? "ACU" : "SFCU";
    if (!s || kinds.find(s->kind) == std::string::npos)
        return input ? fmt::format("expected an input A<id>, C<id>.<k> or U<id>.<k>, got \"{}\"", text)
                     : fmt::format("expected a signal S<id>, F<id>, C<id>.<k> or U<id>.<k>, got \"{}\"", text);
    std::vector<std::string> names = input ? ctx.inputs() : ctx.signals();
    std::string u = upper(text);
    std::string alt = s->index == 1 ? fmt::format("{}{}", s->kind, s->id) : fmt::format("{}{}.1", s->kind, s->id);
    if (std::find(names.begin(), names.end(), u) != names.end() || std::find(names.begin(), names.end(), alt) != names.end())
        return "";
    return fmt::format("no {} {} (choose from: {})", input ? "input" : "signal", u, ctx.list(input ? Ref::Input : Ref::Signal, 0));
}

}  // namespace

std::string checkField(const Context& ctx, const FieldInfo& f, const std::string& text, int owner) {
    switch (f.kind) {
    case Kind::Int: return checkInteger(text, f.min, f.max);
    case Kind::Real: return checkReal(text, &f);
    case Kind::Keyword: return checkKeyword(text, f.choices);
    case Kind::Text:
        if (text.size() > 12) return fmt::format("\"{}\" is longer than 12 characters", text);
        return text.find_first_of(" ,") == std::string::npos ? "" : fmt::format("no blanks or commas allowed in \"{}\"", text);
    case Kind::Ref: break;
    }
    if (f.ref == Ref::Signal || f.ref == Ref::Input) return checkSignal(ctx, text, f.ref == Ref::Input);
    std::string why = checkInteger(text, 0);
    if (!why.empty()) return why;
    int id = *parseInteger(text);
    if (ctx.exists(f.ref, id, owner)) return "";
    if (f.ref == Ref::Node || f.ref == Ref::Dof || f.ref == Ref::Mode)
        return fmt::format("no {} {} on {} {} (choose from: {})", refNoun(f.ref), id, f.ref == Ref::Dof ? "hinge" : "body",
                           owner, ctx.list(f.ref, owner));
    return fmt::format("no {} {} (choose from: {})", refNoun(f.ref), id, ctx.list(f.ref, owner));
}

}  // namespace tt::setup
