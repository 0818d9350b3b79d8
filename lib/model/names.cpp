// Output and signal names (deck.md §6–7) and the model queries they need.
#include "model/names.hpp"
#include "util/format.hpp"   // parseInteger
#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <fmt/format.h>

namespace tt {

namespace {

std::string upper(std::string_view s) {
    std::string u(s);
    for (char& c : u) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return u;
}

// Reads an unsigned integer at s[pos…]; advances pos. nullopt when no digit.
std::optional<int> readInt(const std::string& s, size_t& pos) {
    size_t start = pos;
    long v = 0;
    while (pos < s.size() && std::isdigit(static_cast<unsigned char>(s[pos]))) {
        v = v * 10 + (s[pos] - '0');
        if (v > 1000000000L) return std::nullopt;
        ++pos;
    }
    if (pos == start) return std::nullopt;
    return static_cast<int>(v);
}

bool startsWith(const std::string& s, size_t pos, std::string_view p) {
    return s.compare(pos, p.size(), p) == 0;
}

// X/Y/Z → 0..2.
std::optional<int> xyz(std::string_view s) {
    if (s == "X") return 0;
    if (s == "Y") return 1;
    if (s == "Z") return 2;
    return std::nullopt;
}

// E0..E3 → 0..3.
std::optional<int> euler(std::string_view s) {
    if (s.size() == 2 && s[0] == 'E' && s[1] >= '0' && s[1] <= '3') return s[1] - '0';
    return std::nullopt;
}

// H<k>.<rest>
std::optional<OutputName> parseHinge(const std::string& s) {
    size_t pos = 1;
    std::optional<int> k = readInt(s, pos);
    if (!k || pos >= s.size() || s[pos] != '.') return std::nullopt;
    std::string rest = s.substr(pos + 1);
    OutputName n;
    n.id = *k;
    if (std::optional<int> e = euler(rest)) {
        n.kind = OutKind::HingeE;
        n.comp = *e;
        return n;
    }
    size_t p = 0;
    if (startsWith(rest, 0, "UD")) { n.kind = OutKind::HingeUD; p = 2; }
    else if (startsWith(rest, 0, "Q")) { n.kind = OutKind::HingeQ; p = 1; }
    else if (startsWith(rest, 0, "U")) { n.kind = OutKind::HingeU; p = 1; }
    else if (startsWith(rest, 0, "F")) { n.kind = OutKind::HingeF; p = 1; }
    else return std::nullopt;
    std::optional<int> i = readInt(rest, p);
    if (!i || p != rest.size()) return std::nullopt;
    n.index = *i;
    return n;
}

// E<b>.<l>, ED<b>.<l>, EDD<b>.<l>
std::optional<OutputName> parseModal(const std::string& s) {
    OutputName n;
    size_t pos = 1;
    n.kind = OutKind::ModalE;
    if (startsWith(s, 0, "EDD")) { n.kind = OutKind::ModalEDD; pos = 3; }
    else if (startsWith(s, 0, "ED")) { n.kind = OutKind::ModalED; pos = 2; }
    std::optional<int> b = readInt(s, pos);
    if (!b || pos >= s.size() || s[pos] != '.') return std::nullopt;
    ++pos;
    std::optional<int> l = readInt(s, pos);
    if (!l || pos != s.size()) return std::nullopt;
    n.id = *b;
    n.index = *l;
    return n;
}

// B<k>.X/Y/Z, B<k>.E0..E3, B<k>.WX/WY/WZ
std::optional<OutputName> parseBody(const std::string& s) {
    size_t pos = 1;
    std::optional<int> k = readInt(s, pos);
    if (!k || pos >= s.size() || s[pos] != '.') return std::nullopt;
    std::string rest = s.substr(pos + 1);
    OutputName n;
    n.id = *k;
    if (std::optional<int> c = xyz(rest)) { n.kind = OutKind::BodyPos; n.comp = *c; return n; }
    if (std::optional<int> e = euler(rest)) { n.kind = OutKind::BodyE; n.comp = *e; return n; }
    if (rest.size() == 2 && rest[0] == 'W') {
        if (std::optional<int> c = xyz(rest.substr(1))) { n.kind = OutKind::BodyW; n.comp = *c; return n; }
    }
    return std::nullopt;
}

// N<k>.<n>.X/Y/Z
std::optional<OutputName> parseNode(const std::string& s) {
    size_t pos = 1;
    std::optional<int> k = readInt(s, pos);
    if (!k || pos >= s.size() || s[pos] != '.') return std::nullopt;
    ++pos;
    std::optional<int> node = readInt(s, pos);
    if (!node || pos >= s.size() || s[pos] != '.') return std::nullopt;
    std::optional<int> c = xyz(std::string_view(s).substr(pos + 1));
    if (!c) return std::nullopt;
    OutputName n;
    n.kind = OutKind::NodePos;
    n.id = *k;
    n.index = *node;
    n.comp = *c;
    return n;
}

// Parsed S/F/C/U/A name, with ".W" allowed for A when `allowWheel`.
std::optional<OutputName> parseSignalOut(const std::string& s, bool allowWheel) {
    if (s.empty()) return std::nullopt;
    char kind = s[0];
    if (std::string_view("SFCUA").find(kind) == std::string_view::npos) return std::nullopt;
    size_t pos = 1;
    std::optional<int> id = readInt(s, pos);
    if (!id) return std::nullopt;
    OutputName n;
    n.kind = OutKind::Signal;
    n.signal = kind;
    n.id = *id;
    if (pos == s.size()) return n;
    if (s[pos] != '.') return std::nullopt;
    ++pos;
    if (kind == 'A' && allowWheel && s.substr(pos) == "W") { n.kind = OutKind::WheelSpin; return n; }
    if (kind != 'C' && kind != 'U') return std::nullopt;
    std::optional<int> k = readInt(s, pos);
    if (!k || pos != s.size() || *k < 1) return std::nullopt;
    n.index = *k;
    return n;
}

}  // namespace

std::optional<OutputName> parseOutputName(std::string_view text) {
    std::string s = upper(text);
    if (s.empty()) return std::nullopt;
    OutputName n;
    if (s == "ENERGY") { n.kind = OutKind::Energy; return n; }
    if (s == "WORK") { n.kind = OutKind::Work; return n; }
    if (s.size() == 2 && (s[0] == 'H' || s[0] == 'P')) {
        if (std::optional<int> c = xyz(s.substr(1))) {
            n.kind = s[0] == 'H' ? OutKind::AngMom : OutKind::LinMom;
            n.comp = *c;
            return n;
        }
    }
    switch (s[0]) {
        case 'H': return parseHinge(s);
        case 'E': return parseModal(s);
        case 'B': return parseBody(s);
        case 'N': return parseNode(s);
        default: return parseSignalOut(s, true);
    }
}

std::optional<SignalName> parseSignalName(std::string_view text) {
    std::string u = upper(text);
    if (u.size() < 2 || std::string_view("SFCUA").find(u[0]) == std::string_view::npos) return std::nullopt;
    SignalName s;
    s.kind = u[0];
    s.text = u;
    size_t dot = u.find('.');
    std::string idPart = u.substr(1, dot == std::string::npos ? std::string::npos : dot - 1);
    if (idPart.empty() || idPart.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
    std::optional<int> id = parseInteger(idPart);
    if (!id) return std::nullopt;
    s.id = *id;
    if (dot != std::string::npos) {
        // Only block and user-controller signals have a ".k" (k from 1).
        if (s.kind != 'C' && s.kind != 'U') return std::nullopt;
        std::string kPart = u.substr(dot + 1);
        if (kPart.empty() || kPart.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
        std::optional<int> k = parseInteger(kPart);
        if (!k || *k < 1) return std::nullopt;
        s.index = *k;
    }
    return s;
}


struct SpecIndexScope::Index {
    const ModelSpec* spec = nullptr;
    std::map<int, const BodySpec*> bodies;
    std::map<int, const HingeSpec*> hinges;
    std::map<int, const FuncSpec*> funcs;
    std::map<int, const SensorSpec*> sensors;
    std::map<int, const ActuatorSpec*> actuators;
    std::map<int, const UserSpec*> users;
    std::map<std::pair<int, int>, const HPrescSpec*> presc;
    std::set<std::pair<int, int>> nodes;
    std::map<int, int> nrot, ntran, nmodes;
};

namespace {

thread_local SpecIndexScope::Index* activeIndex = nullptr;

const SpecIndexScope::Index* indexOf(const ModelSpec& spec) {
    return activeIndex && activeIndex->spec == &spec ? activeIndex : nullptr;
}

// The first card with each key, as the scans below find it.
template <class Map, class T, class KeyFn>
void addFirst(Map& map, const std::vector<T>& cards, KeyFn key) {
    for (const T& c : cards) map.emplace(key(c), &c);
}

template <class Map, class Key>
auto lookup(const Map& map, const Key& key) -> typename Map::mapped_type {
    auto it = map.find(key);
    return it == map.end() ? nullptr : it->second;
}

int countOf(const std::map<int, int>& counts, int key) {
    auto it = counts.find(key);
    return it == counts.end() ? 0 : it->second;
}

}  // namespace

SpecIndexScope::SpecIndexScope(const ModelSpec& spec) : previous_(activeIndex), index_(std::make_unique<Index>()) {
    Index& x = *index_;
    x.spec = &spec;
    auto byId = [](const auto& c) { return c.id; };
    addFirst(x.bodies, spec.bodies, byId);
    addFirst(x.hinges, spec.hinges, byId);
    addFirst(x.funcs, spec.funcs, byId);
    addFirst(x.sensors, spec.sensors, byId);
    addFirst(x.actuators, spec.actuators, byId);
    addFirst(x.users, spec.users, byId);
    addFirst(x.presc, spec.hpresc, [](const HPrescSpec& p) { return std::pair(p.hinge, p.dof); });
    for (const NodeSpec& n : spec.nodes) x.nodes.insert({n.body, n.node});
    for (const AxisSpec& a : spec.hrot) ++x.nrot[a.hinge];
    for (const AxisSpec& a : spec.htran) ++x.ntran[a.hinge];
    for (const ModeSpec& m : spec.modes) ++x.nmodes[m.body];
    activeIndex = index_.get();
}

SpecIndexScope::~SpecIndexScope() { activeIndex = previous_; }

const BodySpec* findBody(const ModelSpec& spec, int id) {
    if (const auto* x = indexOf(spec)) return lookup(x->bodies, id);
    for (const BodySpec& b : spec.bodies) if (b.id == id) return &b;
    return nullptr;
}
const HingeSpec* findHinge(const ModelSpec& spec, int id) {
    if (const auto* x = indexOf(spec)) return lookup(x->hinges, id);
    for (const HingeSpec& h : spec.hinges) if (h.id == id) return &h;
    return nullptr;
}
const FuncSpec* findFunc(const ModelSpec& spec, int id) {
    if (const auto* x = indexOf(spec)) return lookup(x->funcs, id);
    for (const FuncSpec& f : spec.funcs) if (f.id == id) return &f;
    return nullptr;
}
const SensorSpec* findSensor(const ModelSpec& spec, int id) {
    if (const auto* x = indexOf(spec)) return lookup(x->sensors, id);
    for (const SensorSpec& s : spec.sensors) if (s.id == id) return &s;
    return nullptr;
}
const ActuatorSpec* findActuator(const ModelSpec& spec, int id) {
    if (const auto* x = indexOf(spec)) return lookup(x->actuators, id);
    for (const ActuatorSpec& a : spec.actuators) if (a.id == id) return &a;
    return nullptr;
}
const UserSpec* findUser(const ModelSpec& spec, int id) {
    if (const auto* x = indexOf(spec)) return lookup(x->users, id);
    for (const UserSpec& u : spec.users) if (u.id == id) return &u;
    return nullptr;
}
const HPrescSpec* findPresc(const ModelSpec& spec, int hinge, int dof) {
    if (const auto* x = indexOf(spec)) return lookup(x->presc, std::pair(hinge, dof));
    for (const HPrescSpec& p : spec.hpresc) if (p.hinge == hinge && p.dof == dof) return &p;
    return nullptr;
}

bool bodyExists(const ModelSpec& spec, int body) {
    return body == 0 || findBody(spec, body) != nullptr;
}

bool nodeExists(const ModelSpec& spec, int body, int node) {
    if (!bodyExists(spec, body)) return false;
    if (node == 0) return true;
    if (const auto* x = indexOf(spec)) return x->nodes.count({body, node}) > 0;
    return std::any_of(spec.nodes.begin(), spec.nodes.end(),
                       [&](const NodeSpec& n) { return n.body == body && n.node == node; });
}

int hingeNRot(const ModelSpec& spec, const HingeSpec& h) {
    if (h.type == HingeType::Sphere) return 3;
    if (const auto* x = indexOf(spec)) return countOf(x->nrot, h.id);
    return static_cast<int>(std::count_if(spec.hrot.begin(), spec.hrot.end(),
                                          [&](const AxisSpec& a) { return a.hinge == h.id; }));
}

int hingeNTran(const ModelSpec& spec, int hinge) {
    if (const auto* x = indexOf(spec)) return countOf(x->ntran, hinge);
    return static_cast<int>(std::count_if(spec.htran.begin(), spec.htran.end(),
                                          [&](const AxisSpec& a) { return a.hinge == hinge; }));
}

int modeCount(const ModelSpec& spec, int body) {
    if (const auto* x = indexOf(spec)) return countOf(x->nmodes, body);
    return static_cast<int>(std::count_if(spec.modes.begin(), spec.modes.end(),
                                          [&](const ModeSpec& m) { return m.body == body; }));
}

std::optional<BlockPorts> findBlock(const ModelSpec& spec, int id) {
    for (const TFSpec& t : spec.tfs)
        if (t.id == id) return BlockPorts{t.discrete ? "ZTF" : "TF", 1, 1, &t.src};
    for (const SSSpec& s : spec.ss)
        if (s.id == id) return BlockPorts{"SS", s.nu, s.ny, &s.src};
    for (const SumSpec& s : spec.sums)
        if (s.id == id) return BlockPorts{"SUM", 1, 1, &s.src};
    for (const LimitSpec& l : spec.limits)
        if (l.id == id) return BlockPorts{"LIMIT", 1, 1, &l.src};
    return std::nullopt;
}

namespace {

std::string hingeDofProblem(const ModelSpec& spec, const OutputName& n) {
    const HingeSpec* h = findHinge(spec, n.id);
    if (!h) return fmt::format("no hinge {}", n.id);
    int nr = hingeNRot(spec, *h);
    int nt = hingeNTran(spec, h->id);
    if (n.kind == OutKind::HingeE) {
        if (h->type != HingeType::Sphere) return fmt::format("hinge {} is not a SPHERE hinge", n.id);
        return "";
    }
    if (n.index < 1 || n.index > nr + nt)
        return fmt::format("hinge {} has DOFs 1..{}, not {}", n.id, nr + nt, n.index);
    bool sphereRot = h->type == HingeType::Sphere && n.index <= 3;
    if (n.kind == OutKind::HingeQ && sphereRot)
        return fmt::format("hinge {} DOF {} is a SPHERE rotation: its coordinates are H{}.E0..E3",
                           n.id, n.index, n.id);
    if (n.kind == OutKind::HingeF && !findPresc(spec, n.id, n.index))
        return fmt::format("hinge {} DOF {} is not prescribed", n.id, n.index);
    return "";
}

std::string signalProblem(const ModelSpec& spec, const OutputName& n) {
    int k = n.index == 0 ? 1 : n.index;
    switch (n.signal) {
        case 'S': return findSensor(spec, n.id) ? "" : fmt::format("no SENSOR {}", n.id);
        case 'F': return findFunc(spec, n.id) ? "" : fmt::format("no FUNC {}", n.id);
        case 'A': return findActuator(spec, n.id) ? "" : fmt::format("no ACTUATOR {}", n.id);
        case 'C': {
            std::optional<BlockPorts> b = findBlock(spec, n.id);
            if (!b) return fmt::format("no controller block {}", n.id);
            if (k > b->nout) return fmt::format("{} {} has {} outputs, not {}", b->card, n.id, b->nout, k);
            return "";
        }
        case 'U': {
            const UserSpec* u = findUser(spec, n.id);
            if (!u) return fmt::format("no USER {}", n.id);
            if (k > u->nout) return fmt::format("USER {} has NOUT {}, not {}", n.id, u->nout, k);
            return "";
        }
        default: return "not a signal";
    }
}

}  // namespace

std::string outputNameProblem(const ModelSpec& spec, const OutputName& n) {
    switch (n.kind) {
        case OutKind::HingeQ: case OutKind::HingeU: case OutKind::HingeUD:
        case OutKind::HingeF: case OutKind::HingeE:
            return hingeDofProblem(spec, n);
        case OutKind::ModalE: case OutKind::ModalED: case OutKind::ModalEDD: {
            const BodySpec* b = findBody(spec, n.id);
            if (!b) return fmt::format("no body {}", n.id);
            int nm = modeCount(spec, n.id);
            if (n.index < 1 || n.index > nm)
                return fmt::format("body {} has {} modes, not mode {}", n.id, nm, n.index);
            return "";
        }
        case OutKind::BodyPos: case OutKind::BodyE: case OutKind::BodyW:
            return findBody(spec, n.id) ? "" : fmt::format("no body {}", n.id);
        case OutKind::NodePos:
            if (!bodyExists(spec, n.id)) return fmt::format("no body {}", n.id);
            return nodeExists(spec, n.id, n.index) ? "" : fmt::format("body {} has no node {}", n.id, n.index);
        case OutKind::Signal:
            return signalProblem(spec, n);
        case OutKind::WheelSpin: {
            const ActuatorSpec* a = findActuator(spec, n.id);
            if (!a) return fmt::format("no ACTUATOR {}", n.id);
            return a->type == ActuatorType::Wheel ? "" : fmt::format("ACTUATOR {} is not a WHEEL", n.id);
        }
        default:
            return "";
    }
}

const char* sensorTypeName(SensorType t) {
    switch (t) {
        case SensorType::RGyro: return "RGYRO";
        case SensorType::IGyro: return "IGYRO";
        case SensorType::Accel: return "ACCEL";
        case SensorType::Pos: return "POS";
        case SensorType::Vel: return "VEL";
        case SensorType::Tach: return "TACH";
        case SensorType::Pot: return "POT";
    }
    return "?";
}

const char* actuatorTypeName(ActuatorType t) {
    switch (t) {
        case ActuatorType::Jet: return "JET";
        case ActuatorType::Hydr: return "HYDR";
        case ActuatorType::Wheel: return "WHEEL";
        case ActuatorType::TMotor: return "TMOTOR";
    }
    return "?";
}

const char* funcTypeName(FuncType t) {
    switch (t) {
        case FuncType::Const: return "CONST";
        case FuncType::Step: return "STEP";
        case FuncType::Ramp: return "RAMP";
        case FuncType::Sine: return "SINE";
        case FuncType::Pulse: return "PULSE";
        case FuncType::Cycloid: return "CYCLOID";
        case FuncType::Table: return "TABLE";
    }
    return "?";
}

}  // namespace tt
