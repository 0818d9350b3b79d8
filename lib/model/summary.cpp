// `treetops --check`: a model summary of at most 80 columns — bodies, hinges,
// the DOF count NS with the DOF map in the order of deck.md §3 "Generalized
// speeds", the tree drawn as text, and controller counts.
#include <algorithm>
#include <cmath>
#include <ostream>
#include <map>
#include <set>
#include <sstream>
#include <fmt/format.h>
#include "model/names.hpp"
#include "model/validate.hpp"
#include "util/format.hpp"

namespace tt {

namespace {

constexpr size_t kWidth = 80;

std::string clip(std::string s) {
    if (s.size() > kWidth) s = s.substr(0, kWidth - 3) + "...";
    return s;
}

// Writes `head` followed by `items`, wrapping at 80 columns under `indent`.
void writeWrapped(std::ostream& os, const std::string& head, const std::vector<std::string>& items, size_t indent) {
    std::string line = head;
    bool first = true;
    for (const std::string& it : items) {
        if (!first && line.size() + 1 + it.size() > kWidth) {
            os << line << '\n';
            line = std::string(indent, ' ');
            first = true;
        }
        if (!first) line += ' ';
        line += it;
        first = false;
    }
    os << clip(line) << '\n';
}

// The cards of each body and hinge, gathered once: the summary of n bodies is
// O(n log n), not a scan of every card per body.
struct Gathered {
    std::map<int, double> nodeMass;
    std::map<int, int> nodeCount;
    std::map<int, std::vector<const AxisSpec*>> rot, tran;
    std::map<int, std::set<int>> modes, wheels;
    std::map<int, std::vector<const HingeSpec*>> kids;   // by parent, ascending ID
    explicit Gathered(const ModelSpec& s) {
        for (const NodeSpec& n : s.nodes) {
            nodeMass[n.body] += n.mass;
            ++nodeCount[n.body];
        }
        for (const AxisSpec& a : s.hrot) rot[a.hinge].push_back(&a);
        for (const AxisSpec& a : s.htran) tran[a.hinge].push_back(&a);
        for (const ModeSpec& m : s.modes) modes[m.body].insert(m.mode);
        for (const ActuatorSpec& a : s.actuators)
            if (a.type == ActuatorType::Wheel) wheels[a.body].insert(a.id);
        for (const HingeSpec& h : s.hinges)
            if (findBody(s, h.id)) kids[h.parent].push_back(&h);
        for (auto& [parent, list] : kids)
            std::stable_sort(list.begin(), list.end(), [](const HingeSpec* a, const HingeSpec* b) { return a->id < b->id; });
    }
    template <class Map>
    static const typename Map::mapped_type& of(const Map& map, int key) {
        static const typename Map::mapped_type none{};
        auto it = map.find(key);
        return it == map.end() ? none : it->second;
    }
};

double bodyMass(const Gathered& g, const BodySpec& b) {
    return b.type == BodyType::Rigid ? b.mass : Gathered::of(g.nodeMass, b.id);
}

std::vector<int> sortedBodyIds(const ModelSpec& s) {
    std::set<int> ids;
    for (const BodySpec& b : s.bodies) ids.insert(b.id);
    return {ids.begin(), ids.end()};
}

std::string axisText(char kind, const Vec3& a) {
    return fmt::format("{}({:.6g},{:.6g},{:.6g})", kind, a[0], a[1], a[2]);
}

// The hinge's DOFs as `R(0,0,1) T(1,0,0)`, a `*` after prescribed ones.
std::vector<std::string> hingeDofTexts(const ModelSpec& s, const Gathered& g, const HingeSpec& h) {
    std::vector<std::string> out;
    int dof = 0;
    if (h.type == HingeType::Sphere) {
        out.push_back("R(sphere)");
        dof = 3;
    } else {
        for (const AxisSpec* a : Gathered::of(g.rot, h.id))
            out.push_back(axisText('R', a->axis) + (findPresc(s, h.id, ++dof) ? "*" : ""));
    }
    for (const AxisSpec* a : Gathered::of(g.tran, h.id))
        out.push_back(axisText('T', a->axis) + (findPresc(s, h.id, ++dof) ? "*" : ""));
    if (out.empty()) out.push_back("(welded)");
    return out;
}

struct DofEntry { std::string name, what; };

// DOF map, deck.md §3: ascending body ID; rotations, translations (prescribed
// left out), modes by MODE number, wheel spins by actuator ID.
std::vector<DofEntry> dofMap(const ModelSpec& s, const Gathered& g) {
    std::vector<DofEntry> map;
    for (int id : sortedBodyIds(s)) {
        if (const HingeSpec* h = findHinge(s, id)) {
            int nr = hingeNRot(s, *h), nt = hingeNTran(s, id);
            for (int i = 1; i <= nr + nt; ++i) {
                if (findPresc(s, id, i)) continue;
                bool rot = i <= nr;
                map.push_back({fmt::format("H{}.U{}", id, i),
                               fmt::format("body {} {} {}", id, rot ? "rotation" : "translation", rot ? i : i - nr)});
            }
        }
        for (int m : Gathered::of(g.modes, id))
            map.push_back({fmt::format("ED{}.{}", id, m), fmt::format("body {} mode {}", id, m)});
        for (int w : Gathered::of(g.wheels, id)) map.push_back({fmt::format("A{}.W", w), fmt::format("body {} wheel spin", id)});
    }
    return map;
}

void printBodies(const ModelSpec& s, const Gathered& g, std::ostream& os) {
    os << fmt::format("Bodies: {}\n", s.bodies.size());
    os << fmt::format("  {:>5}  {:<5}  {:>14}  {:>5}  {:>5}\n", "ID", "TYPE", "MASS", "NODES", "MODES");
    for (int id : sortedBodyIds(s)) {
        const BodySpec& b = *findBody(s, id);
        os << fmt::format("  {:>5}  {:<5}  {:>14.8g}  {:>5}  {:>5}\n", b.id, b.type == BodyType::Rigid ? "RIGID" : "FLEX",
                          bodyMass(g, b), Gathered::of(g.nodeCount, b.id), modeCount(s, b.id));
    }
}

void printHinges(const ModelSpec& s, const Gathered& g, std::ostream& os) {
    os << fmt::format("Hinges: {}  (* = prescribed)\n", s.hinges.size());
    os << fmt::format("  {:>5} {:>6} {:>5}  {:<6}  {}\n", "ID", "PARENT", "PNODE", "TYPE", "DOFS");
    std::vector<const HingeSpec*> hs;
    for (const HingeSpec& h : s.hinges) hs.push_back(&h);
    std::stable_sort(hs.begin(), hs.end(), [](const HingeSpec* a, const HingeSpec* b) { return a->id < b->id; });
    for (const HingeSpec* h : hs) {
        std::string head = fmt::format("  {:>5} {:>6} {:>5}  {:<6} ", h->id, h->parent, h->pnode,
                                       h->type == HingeType::Gimbal ? "GIMBAL" : "SPHERE");
        writeWrapped(os, head, hingeDofTexts(s, g, *h), head.size());
    }
}

void printDofs(const ModelSpec& s, const Gathered& g, std::ostream& os) {
    std::vector<DofEntry> map = dofMap(s, g);
    os << fmt::format("Degrees of freedom: NS = {}\n", map.size());
    for (size_t i = 0; i < map.size(); ++i)
        os << clip(fmt::format("  {:>4}  {:<12}  {}", i + 1, map[i].name, map[i].what)) << '\n';
}

// The tree drawn depth first, without recursion (a chain may be 100 000 deep);
// indentation stops growing past the 80 columns a line shows.
void printTree(const ModelSpec& s, const Gathered& g, std::ostream& os) {
    struct Item { const HingeSpec* h; std::string prefix; bool last; };
    std::set<int> seen;
    std::vector<Item> stack;
    auto pushKids = [&](int parent, const std::string& prefix) {
        const std::vector<const HingeSpec*>& kids = Gathered::of(g.kids, parent);
        for (size_t i = kids.size(); i-- > 0;)   // reversed: the first child is drawn first
            if (!seen.count(kids[i]->id)) stack.push_back({kids[i], prefix, i + 1 == kids.size()});
    };
    pushKids(0, "  ");
    while (!stack.empty()) {
        const Item it = stack.back();
        stack.pop_back();
        const HingeSpec& h = *it.h;
        if (!seen.insert(h.id).second) continue;
        const BodySpec& b = *findBody(s, h.id);
        const int nr = hingeNRot(s, h), nt = hingeNTran(s, h.id), nm = modeCount(s, h.id);
        os << clip(fmt::format("{}{}body {} {} at node {} ({} {}R {}T{})", it.prefix, it.last ? "`-- " : "|-- ", h.id,
                               b.type == BodyType::Rigid ? "RIGID" : "FLEX", h.pnode,
                               h.type == HingeType::Gimbal ? "GIMBAL" : "SPHERE", nr, nt,
                               nm ? fmt::format(" {}M", nm) : ""))
           << '\n';
        const std::string deeper = it.prefix.size() < kWidth ? it.prefix + (it.last ? "    " : "|   ") : it.prefix;
        pushKids(h.id, deeper);
    }
}

void printController(const ModelSpec& s, std::ostream& os) {
    int ztf = static_cast<int>(std::count_if(s.tfs.begin(), s.tfs.end(), [](const TFSpec& t) { return t.discrete; }));
    int tf = static_cast<int>(s.tfs.size()) - ztf;
    os << fmt::format("Sensors: {}  Actuators: {}  Functions: {}  Springs: {}  Bushings: {}\n", s.sensors.size(),
                      s.actuators.size(), s.funcs.size(), s.springs.size(), s.bushings.size());
    os << fmt::format("Controller: TF {}  ZTF {}  SS {}  SUM {}  LIMIT {}  USER {}  CONNECT {}\n", tf, ztf,
                      s.ss.size(), s.sums.size(), s.limits.size(), s.users.size(), s.connects.size());
}

}  // namespace

void printSummary(const ModelSpec& spec, std::ostream& os) {
    const SpecIndexScope index(spec);
    const Gathered g(spec);
    os << clip("Title: " + (spec.title.empty() ? std::string("(none)") : spec.title)) << '\n';
    printBodies(spec, g, os);
    printHinges(spec, g, os);
    printDofs(spec, g, os);
    os << "Tree:\n  N (inertial frame, body 0)\n";
    printTree(spec, g, os);
    printController(spec, os);
    if (spec.time)
        os << fmt::format("Time: T0 {}  TF {}  PRINTDT {}\n", spec.time->t0, spec.time->tf, spec.time->printdt);
}

// What is connected to what: sensors, actuators, springs, bushings and the
// signal connections, one sentence each (after printSummary's tree).
std::vector<std::string> connectionLines(const ModelSpec& spec) {
    std::vector<std::string> v{"", "What is connected to what:"};
    auto at = [](int body, int node) {
        return body == 0 ? "N node " + std::to_string(node) : "body " + std::to_string(body) + " node " + std::to_string(node);
    };
    auto num = [](double x) { return formatReal(x); };
    for (const SensorSpec& x : spec.sensors) {
        std::string t = sensorTypeName(x.type);
        bool dof = t == "TACH" || t == "POT";
        // The extensions on the sensor (deck reference §9), in the order they act.
        std::string ext;
        for (const SLagSpec& e : spec.slag)
            if (e.sensor == x.id) ext += ", lag " + num(e.tau) + " s" + (e.settled ? " (settled)" : "");
        for (const SNoiseSpec& e : spec.snoise)
            if (e.sensor == x.id) ext += ", noise " + num(e.sigma) + " every " + num(e.dt) + " s";
        for (const SQuantSpec& e : spec.squant)
            if (e.sensor == x.id) ext += ", quantized to " + num(e.step);
        v.push_back("  S" + std::to_string(x.id) + " " + t + " measures " +
                    (dof ? "hinge " + std::to_string(x.body) + " DOF " + std::to_string(x.node) : at(x.body, x.node)) + ext);
    }
    for (const ActuatorSpec& x : spec.actuators) {
        std::string t = actuatorTypeName(x.type);
        std::string ext;
        for (const JetLogicSpec& e : spec.jetlogic)
            if (e.actuator == x.id) ext += ", on/off above " + num(e.thresh) + " every " + num(e.period) + " s";
        v.push_back("  A" + std::to_string(x.id) + " " + t + " drives " +
                    (t == "TMOTOR" ? "hinge " + std::to_string(x.body) + " DOF " + std::to_string(x.node)
                                   : at(x.body, x.node) + (t == "HYDR" ? " against " + at(x.rbody, x.rnode) : "")) + ext);
    }
    for (const BodySpec& b : spec.bodies) {
        int n = 0;
        for (const GStiffSpec& g : spec.gstiff) n += g.body == b.id;
        if (n == 0) continue;
        bool off = false;
        for (const GeomStiffSpec& g : spec.geomstif) off = off || (g.body == b.id && !g.on);
        v.push_back("  body " + std::to_string(b.id) + ": geometric stiffness, " + std::to_string(n) + " GSTIFF entries, " +
                    (off ? "OFF (GEOMSTIF)" : "on"));
    }
    for (const SpringSpec& x : spec.springs)
        v.push_back("  SPRING " + std::to_string(x.id) + " joins " + at(x.body1, x.node1) + " and " + at(x.body2, x.node2));
    for (const BushingSpec& x : spec.bushings)
        v.push_back("  BUSHING " + std::to_string(x.id) + " joins " + at(x.body1, x.node1) + " and " + at(x.body2, x.node2));
    for (const ConnectSpec& c : spec.connects) {
        std::ostringstream g;
        g << c.gain;
        v.push_back("  " + c.from.text + " -> " + c.to.text + "  (gain " + g.str() + ")");
    }
    if (v.size() == 2) v.push_back("  nothing (no sensors, actuators, springs or connections)");
    return v;
}

}  // namespace tt
