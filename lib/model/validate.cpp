// Cross-card validation (../shared/spec/deck.md): duplicate keys (§1 Keys), the
// tree (§3), hinge DOFs, flexible bodies, physical ranges, connections (§4),
// functions, sensors and actuators (§5), controller signals (§6), run control and
// output names (§7). Each message names card, ID and field, at that field.
#include "model/validate.hpp"
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>
#include <Eigen/Dense>
#include <fmt/format.h>
#include "model/func.hpp"
#include "model/names.hpp"

namespace tt {

namespace {

struct Ctx {
    const ModelSpec& spec;
    Diagnostics& diags;
    void error(const Origin& o, int field, const std::string& msg) { diags.error(o.at(field), msg, o.about(field)); }
    void warning(const Origin& o, int field, const std::string& msg) { diags.warning(o.at(field), msg, o.about(field)); }
    // An error about the whole card (at its column 1) that names one field: a duplicate key.
    void cardError(const Origin& o, int field, const std::string& msg) { diags.error(o.card, msg, o.about(field)); }
};

// "line 5" in the same file as `here`, else "file:5".
std::string lineOf(const Origin& first, const Origin& here) {
    if (first.card.file == here.card.file) return fmt::format("line {}", first.card.line);
    return fmt::format("{}:{}", first.card.file, first.card.line);
}

bool isZero(const Vec3& v) { return v[0] == 0 && v[1] == 0 && v[2] == 0; }

Eigen::Vector3d vec(const Vec3& v) { return Eigen::Vector3d(v[0], v[1], v[2]); }

// ---------------------------------------------------------------- duplicates

// Reports every card whose key was seen on an earlier card (§1 Keys), at column 1
// of the later card (an error about a whole card). `label(card)` gives
// "NODE 1 2 field NODE".
template <class T, class KeyFn, class LabelFn>
void checkDuplicates(Ctx& c, const std::vector<T>& cards, KeyFn key, LabelFn label, const char* keyName) {
    using Key = decltype(key(cards.front()));
    std::map<Key, const Origin*> seen;
    for (const T& card : cards) {
        auto [it, fresh] = seen.emplace(key(card), &card.src);
        if (!fresh)
            c.cardError(card.src, card.src.keyField, fmt::format("{}: duplicate {}, first given at {}", label(card),
                                                 keyName, lineOf(*it->second, card.src)));
    }
}

// TF, ZTF, SS, SUM and LIMIT share one ID space (§6).
void checkBlockIds(Ctx& c) {
    struct Entry { int id; const char* card; const Origin* src; };
    std::vector<Entry> all;
    for (const TFSpec& t : c.spec.tfs) all.push_back({t.id, t.discrete ? "ZTF" : "TF", &t.src});
    for (const SSSpec& s : c.spec.ss) all.push_back({s.id, "SS", &s.src});
    for (const SumSpec& s : c.spec.sums) all.push_back({s.id, "SUM", &s.src});
    for (const LimitSpec& l : c.spec.limits) all.push_back({l.id, "LIMIT", &l.src});
    std::stable_sort(all.begin(), all.end(), [](const Entry& a, const Entry& b) {
        return std::tie(a.id, a.src->card.file, a.src->card.line) <
               std::tie(b.id, b.src->card.file, b.src->card.line);
    });
    for (size_t i = 1; i < all.size(); ++i) {
        if (all[i].id != all[i - 1].id) continue;
        size_t first = i - 1;
        while (first > 0 && all[first - 1].id == all[i].id) --first;
        c.cardError(*all[i].src, 0, fmt::format("{} {} field ID: controller block {} already defined by {} at {}",
                                            all[i].card, all[i].id, all[i].id, all[first].card,
                                            lineOf(*all[first].src, *all[i].src)));
    }
}

std::tuple<char, int, int> signalKey(const SignalName& s) {
    return {s.kind, s.id, (s.kind == 'C' || s.kind == 'U') && s.index == 0 ? 1 : s.index};
}

void checkAllDuplicates(Ctx& c) {
    const ModelSpec& s = c.spec;
    auto byId = [](const auto& x) { return x.id; };
    checkDuplicates(c, s.bodies, byId, [](const BodySpec& b) { return fmt::format("BODY {} field ID", b.id); }, "BODY ID");
    checkDuplicates(c, s.nodes, [](const NodeSpec& n) { return std::pair(n.body, n.node); },
                    [](const NodeSpec& n) { return fmt::format("NODE {} {} field NODE", n.body, n.node); }, "key (BODY, NODE)");
    checkDuplicates(c, s.modes, [](const ModeSpec& m) { return std::pair(m.body, m.mode); },
                    [](const ModeSpec& m) { return fmt::format("MODE {} {} field MODE", m.body, m.mode); }, "key (BODY, MODE)");
    checkDuplicates(c, s.minit, [](const MInitSpec& m) { return std::pair(m.body, m.mode); },
                    [](const MInitSpec& m) { return fmt::format("MINIT {} {} field MODE", m.body, m.mode); }, "key (BODY, MODE)");
    checkDuplicates(c, s.shapes, [](const ShapeSpec& h) { return std::tuple(h.body, h.mode, h.node); },
                    [](const ShapeSpec& h) { return fmt::format("SHAPE {} {} {} field NODE", h.body, h.mode, h.node); },
                    "key (BODY, MODE, NODE)");
    // Entry (I, J) is also entry (J, I) (§3 MSTIFF).
    checkDuplicates(c, s.mstiff, [](const MStiffSpec& m) { return std::tuple(m.body, std::min(m.i, m.j), std::max(m.i, m.j)); },
                    [](const MStiffSpec& m) { return fmt::format("MSTIFF {} {} {} field J", m.body, m.i, m.j); },
                    "key (BODY, I, J)");
    // GSTIFF entry (I, J) is also entry (J, I); inertia loads have node -1.
    checkDuplicates(c, s.gstiff, [](const GStiffSpec& g) {
        return std::tuple(g.body, static_cast<int>(g.load), g.node, std::min(g.i, g.j), std::max(g.i, g.j)); },
                    [](const GStiffSpec& g) { return fmt::format("GSTIFF {} {} field J", g.body, kGsLoadNames[static_cast<int>(g.load)]); },
                    "key (BODY, LOAD, NODE, I, J)");
    checkDuplicates(c, s.geomstif, [](const GeomStiffSpec& g) { return g.body; },
                    [](const GeomStiffSpec& g) { return fmt::format("GEOMSTIF {} field BODY", g.body); }, "GEOMSTIF BODY");
    checkDuplicates(c, s.hinges, [](const HingeSpec& h) { return h.id; },
                    [](const HingeSpec& h) { return fmt::format("HINGE {} field ID", h.id); }, "HINGE ID");
    checkDuplicates(c, s.hframe, [](const HFrameSpec& h) { return h.hinge; },
                    [](const HFrameSpec& h) { return fmt::format("HFRAME {} field ID", h.hinge); }, "HFRAME ID");
    checkDuplicates(c, s.hpoint, [](const HPointSpec& h) { return h.hinge; },
                    [](const HPointSpec& h) { return fmt::format("HPOINT {} field ID", h.hinge); }, "HPOINT ID");
    checkDuplicates(c, s.hquat, [](const HQuatSpec& h) { return h.hinge; },
                    [](const HQuatSpec& h) { return fmt::format("HQUAT {} field ID", h.hinge); }, "HQUAT ID");
    checkDuplicates(c, s.hspring, [](const HSpringSpec& h) { return std::pair(h.hinge, h.dof); },
                    [](const HSpringSpec& h) { return fmt::format("HSPRING {} {} field DOF", h.hinge, h.dof); }, "key (ID, DOF)");
    checkDuplicates(c, s.hinit, [](const HInitSpec& h) { return std::pair(h.hinge, h.dof); },
                    [](const HInitSpec& h) { return fmt::format("HINIT {} {} field DOF", h.hinge, h.dof); }, "key (ID, DOF)");
    checkDuplicates(c, s.hpresc, [](const HPrescSpec& h) { return std::pair(h.hinge, h.dof); },
                    [](const HPrescSpec& h) { return fmt::format("HPRESC {} {} field DOF", h.hinge, h.dof); }, "key (ID, DOF)");
    checkDuplicates(c, s.springs, byId, [](const SpringSpec& x) { return fmt::format("SPRING {} field ID", x.id); }, "SPRING ID");
    checkDuplicates(c, s.bushings, byId, [](const BushingSpec& x) { return fmt::format("BUSHING {} field ID", x.id); }, "BUSHING ID");
    checkDuplicates(c, s.funcs, byId, [](const FuncSpec& x) { return fmt::format("FUNC {} field ID", x.id); }, "FUNC ID");
    checkDuplicates(c, s.sensors, byId, [](const SensorSpec& x) { return fmt::format("SENSOR {} field ID", x.id); }, "SENSOR ID");
    checkDuplicates(c, s.actuators, byId, [](const ActuatorSpec& x) { return fmt::format("ACTUATOR {} field ID", x.id); }, "ACTUATOR ID");
    checkDuplicates(c, s.winit, [](const WInitSpec& w) { return w.actuator; },
                    [](const WInitSpec& w) { return fmt::format("WINIT {} field ID", w.actuator); }, "WINIT ID");
    checkDuplicates(c, s.connects, [](const ConnectSpec& k) { return std::pair(signalKey(k.from), signalKey(k.to)); },
                    [](const ConnectSpec& k) { return fmt::format("CONNECT {} {} field TO", k.from.text, k.to.text); },
                    "key (FROM, TO)");
    checkDuplicates(c, s.users, byId, [](const UserSpec& x) { return fmt::format("USER {} field ID", x.id); }, "USER ID");
    checkDuplicates(c, s.userpars, byId, [](const UserParSpec& x) { return fmt::format("USERPAR {} field ID", x.id); }, "USERPAR ID");
    checkDuplicates(c, s.userlibs, byId, [](const UserLibSpec& x) { return fmt::format("USERLIB {} field ID", x.id); }, "USERLIB ID");
    checkBlockIds(c);
}

// ---------------------------------------------------------------- tree (§3)

// Follows parents to the inertial frame; a repeat means a loop. Each body's
// verdict is remembered, so that a chain of n bodies costs O(n log n), not O(n²).
void checkLoops(Ctx& c) {
    const ModelSpec& s = c.spec;
    enum class Reach { Unknown, Root, Loop };
    std::map<int, Reach> reach;
    for (const HingeSpec& h : s.hinges) {
        if (!findBody(s, h.id) || findHinge(s, h.id) != &h) continue;
        std::vector<int> path{h.id};
        std::map<int, size_t> onPath{{h.id, 0}};
        Reach verdict = Reach::Root;
        int cur = h.parent;
        while (cur != 0) {
            const HingeSpec* p = findHinge(s, cur);
            if (!p || !findBody(s, cur)) break;   // reported above
            const Reach known = reach.count(cur) ? reach[cur] : Reach::Unknown;
            if (known == Reach::Root) break;
            if (known == Reach::Loop) {
                c.error(h.src, 1, fmt::format("HINGE {} field PARENT: body {} cannot reach the inertial frame (its "
                                              "parents lead to body {}, which is on or leads to a loop)", h.id, h.id, cur));
                verdict = Reach::Loop;
                break;
            }
            if (onPath.count(cur)) {
                path.push_back(cur);
                std::string chain;
                for (size_t i = 0; i < path.size(); ++i) chain += (i ? " -> " : "") + std::to_string(path[i]);
                c.error(h.src, 1, fmt::format("HINGE {} field PARENT: body {} cannot reach the inertial frame (loop {})",
                                              h.id, h.id, chain));
                verdict = Reach::Loop;
                break;
            }
            onPath.emplace(cur, path.size());
            path.push_back(cur);
            cur = p->parent;
        }
        // a body reached from the inertial frame: so is every body on its path; a loop:
        // only this body is marked, the others report their own chain at their card
        if (verdict == Reach::Root)
            for (int b : path) reach[b] = Reach::Root;
        else
            reach[h.id] = Reach::Loop;
    }
}

void checkTree(Ctx& c) {
    const ModelSpec& s = c.spec;
    if (s.bodies.empty()) c.diags.error(s.topFile, "BODY: the deck defines no body");
    for (const BodySpec& b : s.bodies) {
        if (b.id <= 0) c.error(b.src, 0, fmt::format("BODY {} field ID: body IDs must be positive (0 is the inertial frame)", b.id));
        else if (!findHinge(s, b.id)) c.error(b.src, 0, fmt::format("BODY {} field ID: body {} has no HINGE card", b.id, b.id));
    }
    for (const HingeSpec& h : s.hinges) {
        if (!findBody(s, h.id)) {
            c.error(h.src, 0, fmt::format("HINGE {} field ID: there is no BODY {}", h.id, h.id));
            continue;
        }
        if (!bodyExists(s, h.parent))
            c.error(h.src, 1, fmt::format("HINGE {} field PARENT: there is no body {}", h.id, h.parent));
        else if (!nodeExists(s, h.parent, h.pnode))
            c.error(h.src, 2, fmt::format("HINGE {} field PNODE: body {} has no node {}", h.id, h.parent, h.pnode));
    }
    checkLoops(c);
}

// Axis cards of one kind (HROT or HTRAN).
void checkAxes(Ctx& c, const std::vector<AxisSpec>& axes, const char* card, bool rot) {
    std::map<int, int> count;
    for (const AxisSpec& a : axes) {
        const HingeSpec* h = findHinge(c.spec, a.hinge);
        if (!h) { c.error(a.src, 0, fmt::format("{} {} field ID: there is no HINGE {}", card, a.hinge, a.hinge)); continue; }
        if (rot && h->type == HingeType::Sphere)
            c.error(a.src, 0, fmt::format("{} {} field ID: a SPHERE hinge has its three rotations built in; HROT is for GIMBAL hinges", card, a.hinge));
        else if (++count[a.hinge] == 4)
            c.error(a.src, 0, fmt::format("{} {} field ID: more than 3 {} cards for hinge {}", card, a.hinge, card, a.hinge));
        if (isZero(a.axis)) c.error(a.src, 1, fmt::format("{} {} field AX: the axis must not be zero", card, a.hinge));
    }
}

// Checks hinge and DOF of a (ID, DOF) card; returns the hinge when both are valid.
const HingeSpec* dofHinge(Ctx& c, const char* card, const Origin& src, int hinge, int dof) {
    const HingeSpec* h = findHinge(c.spec, hinge);
    if (!h) { c.error(src, 0, fmt::format("{} {} {} field ID: there is no HINGE {}", card, hinge, dof, hinge)); return nullptr; }
    int n = hingeNRot(c.spec, *h) + hingeNTran(c.spec, hinge);
    if (dof < 1 || dof > n) {
        c.error(src, 1, n == 0 ? fmt::format("{} {} {} field DOF: hinge {} has no DOFs, got {}", card, hinge, dof, hinge, dof)
                               : fmt::format("{} {} {} field DOF: hinge {} has DOFs 1..{}, got {}", card, hinge, dof, hinge, n, dof));
        return nullptr;
    }
    return h;
}

bool isSphereRot(const HingeSpec& h, int dof) { return h.type == HingeType::Sphere && dof <= 3; }

// --------------------------------------------------------- functions (§5)

// The validator evaluates FUNC cards with the simulation's own Func (model/func.hpp),
// so a jump it refuses and a breakpoint the integrator restarts at are the same
// thing. Only for a card that checkFuncs accepts (a TABLE of >= 2 increasing times).
bool funcUsable(const FuncSpec& f) {
    if (f.type != FuncType::Table) return true;
    if (f.tableT.size() < 2 || f.tableV.size() != f.tableT.size()) return false;
    for (size_t i = 1; i < f.tableT.size(); ++i)
        if (!(f.tableT[i] > f.tableT[i - 1])) return false;
    return true;
}

void checkFuncs(Ctx& c) {
    for (const FuncSpec& f : c.spec.funcs) {
        if (f.type == FuncType::Pulse && f.width <= 0)
            c.error(f.src, 3, fmt::format("FUNC {} field WIDTH: PULSE width must be positive, got {}", f.id, f.width));
        if (f.type == FuncType::Cycloid && f.duration <= 0)
            c.error(f.src, 3, fmt::format("FUNC {} field DURATION: CYCLOID duration must be positive, got {}", f.id, f.duration));
        if (f.type == FuncType::Sine && f.freq < 0)
            c.error(f.src, 3, fmt::format("FUNC {} field FREQ: SINE frequency must not be negative, got {}", f.id, f.freq));
        if (f.type != FuncType::Table) continue;
        if (f.tableT.size() < 2)
            c.error(f.src, 6, fmt::format("FUNC {} field T(1): a TABLE needs at least 2 points, got {}", f.id, f.tableT.size()));
        for (size_t i = 1; i < f.tableT.size(); ++i)
            if (!(f.tableT[i] > f.tableT[i - 1]))
                c.error(f.src, static_cast<int>(6 + 2 * i),
                        fmt::format("FUNC {} field T({}): TABLE times must be strictly increasing, got {} after {}",
                                    f.id, i + 1, f.tableT[i], f.tableT[i - 1]));
    }
}

// ------------------------------------------------------------ hinge cards

void checkHPresc(Ctx& c, const HPrescSpec& p, const HingeSpec& h) {
    if (isSphereRot(h, p.dof)) {
        c.error(p.src, 1, fmt::format("HPRESC {} {} field DOF: DOF {} is a SPHERE rotation; only GIMBAL rotations and translations can be prescribed", p.hinge, p.dof, p.dof));
        return;
    }
    const FuncSpec* f = findFunc(c.spec, p.func);
    if (!f) { c.error(p.src, 3, fmt::format("HPRESC {} {} field FUNC: there is no FUNC {}", p.hinge, p.dof, p.func)); return; }
    if (!c.spec.time) return;
    double t0 = c.spec.time->t0, tf = c.spec.time->tf;
    bool pos = p.mode == PrescMode::Pos;
    if (!funcUsable(*f)) return;   // its own errors are reported by checkFuncs
    for (const FuncBreak& b : Func(*f).discontinuities(t0, tf)) {
        if (!(b.t > t0 && b.t < tf)) continue;
        // POS: the function is the coordinate (value and slope must be continuous);
        // RATE: the function is the rate (its value must be continuous).
        if (b.order == 0 || (pos && b.order == 1))
            c.error(p.src, 3, fmt::format("HPRESC {} {} field FUNC: FUNC {} ({}) makes the {} of DOF {} jump at t={}, inside (T0, TF)",
                                          p.hinge, p.dof, f->id, funcTypeName(f->type),
                                          pos && b.order == 0 ? "coordinate" : "rate", p.dof, b.t));
    }
}

void checkHingeCards(Ctx& c) {
    const ModelSpec& s = c.spec;
    checkAxes(c, s.hrot, "HROT", true);
    checkAxes(c, s.htran, "HTRAN", false);
    for (const HSpringSpec& k : s.hspring) {
        const HingeSpec* h = dofHinge(c, "HSPRING", k.src, k.hinge, k.dof);
        if (h && isSphereRot(*h, k.dof))
            c.error(k.src, 1, fmt::format("HSPRING {} {} field DOF: DOF {} is a SPHERE rotation; HSPRING is for GIMBAL rotations and translations", k.hinge, k.dof, k.dof));
        if (k.c < 0) c.warning(k.src, 3, fmt::format("HSPRING {} {} field C: negative damping {} feeds energy into DOF {}", k.hinge, k.dof, k.c, k.dof));
        if (k.k < 0) c.warning(k.src, 2, fmt::format("HSPRING {} {} field K: negative stiffness {} makes DOF {} statically unstable", k.hinge, k.dof, k.k, k.dof));
    }
    for (const HInitSpec& i : s.hinit) {
        const HingeSpec* h = dofHinge(c, "HINIT", i.src, i.hinge, i.dof);
        if (!h) continue;
        if (isSphereRot(*h, i.dof) && i.q0)
            c.error(i.src, 2, fmt::format("HINIT {} {} field Q0: DOF {} is a SPHERE rotation; give its orientation on an HQUAT card", i.hinge, i.dof, i.dof));
        else if (i.q0 && i.dof <= hingeNRot(s, *h) && std::abs(*i.q0) > 2 * M_PI)
            // angles are in radians: 90 here is more likely meant as degrees than as 14 turns
            c.warning(i.src, 2, fmt::format("HINIT {} {} field Q0: initial angle {} rad is more than a full turn (2 pi = "
                                            "6.283 rad); angles are in radians (degrees x pi/180)", i.hinge, i.dof, *i.q0));
        const HPrescSpec* p = findPresc(s, i.hinge, i.dof);
        if (p && p->mode == PrescMode::Pos)
            c.error(i.src, 1, fmt::format("HINIT {} {} field DOF: DOF {} is prescribed POS (HPRESC at {}); its initial state comes from the function",
                                          i.hinge, i.dof, i.dof, lineOf(p->src, i.src)));
        else if (p && i.u0)
            c.error(i.src, 3, fmt::format("HINIT {} {} field U0: DOF {} is prescribed RATE (HPRESC at {}); its rate comes from the function",
                                          i.hinge, i.dof, i.dof, lineOf(p->src, i.src)));
    }
    for (const HPrescSpec& p : s.hpresc)
        if (const HingeSpec* h = dofHinge(c, "HPRESC", p.src, p.hinge, p.dof)) checkHPresc(c, p, *h);
    for (const HQuatSpec& q : s.hquat) {
        const HingeSpec* h = findHinge(s, q.hinge);
        if (!h) { c.error(q.src, 0, fmt::format("HQUAT {} field ID: there is no HINGE {}", q.hinge, q.hinge)); continue; }
        if (h->type != HingeType::Sphere)
            c.error(q.src, 0, fmt::format("HQUAT {} field ID: hinge {} is GIMBAL; HQUAT is for SPHERE hinges (use HINIT)", q.hinge, q.hinge));
        double norm = std::sqrt(q.e[0] * q.e[0] + q.e[1] * q.e[1] + q.e[2] * q.e[2] + q.e[3] * q.e[3]);
        if (std::abs(norm - 1) > 1e-6)
            c.error(q.src, 1, fmt::format("HQUAT {} field E0: Euler parameters must have unit norm, got |e| = {}", q.hinge, norm));
        else if (norm != 1)
            c.warning(q.src, 1, fmt::format("HQUAT {} field E0: |e| = {} normalized to 1", q.hinge, norm));
    }
    for (const HPointSpec& p : s.hpoint) {
        const HingeSpec* h = findHinge(s, p.hinge);
        if (!h) c.error(p.src, 0, fmt::format("HPOINT {} field ID: there is no HINGE {}", p.hinge, p.hinge));
        else if (h->parent != 0 || h->pnode != 0)
            c.error(p.src, 0, fmt::format("HPOINT {} field ID: HPOINT is only for PARENT 0 with PNODE 0; hinge {} has PARENT {} PNODE {}",
                                          p.hinge, p.hinge, h->parent, h->pnode));
    }
    for (const HFrameSpec& f : s.hframe)
        if (!findHinge(s, f.hinge)) c.error(f.src, 0, fmt::format("HFRAME {} field ID: there is no HINGE {}", f.hinge, f.hinge));
}

// Initial angle of GIMBAL rotation `dof`: HINIT Q0, or a POS function at T0.
using HInitIndex = std::map<std::pair<int, int>, std::vector<const HInitSpec*>>;
double initialAngle(const ModelSpec& s, const HInitIndex& initsOf, int hinge, int dof) {
    if (const HPrescSpec* p = findPresc(s, hinge, dof)) {
        const FuncSpec* f = findFunc(s, p->func);
        if (p->mode == PrescMode::Pos && f && funcUsable(*f)) return Func(*f).eval(s.time ? s.time->t0 : 0).v;
    }
    const auto it = initsOf.find({hinge, dof});
    if (it == initsOf.end()) return 0;
    for (const HInitSpec* i : it->second)
        if (i->q0) return *i->q0;
    return 0;
}

Eigen::Matrix3d rotation(const Eigen::Vector3d& a, double theta) {
    return Eigen::AngleAxisd(theta, a).toRotationMatrix();
}

// §3: smallest singular value of [ℓ1 … ℓNR] in P at the initial angles.
void checkGimbalAxes(Ctx& c) {
    const ModelSpec& s = c.spec;
    std::map<int, std::vector<const AxisSpec*>> rotOf;
    for (const AxisSpec& a : s.hrot) rotOf[a.hinge].push_back(&a);
    HInitIndex initsOf;
    for (const HInitSpec& i : s.hinit) initsOf[{i.hinge, i.dof}].push_back(&i);
    for (const HingeSpec& h : s.hinges) {
        if (h.type != HingeType::Gimbal) continue;
        const std::vector<const AxisSpec*>& rot = rotOf[h.id];
        if (rot.size() < 2 || rot.size() > 3) continue;
        if (std::any_of(rot.begin(), rot.end(), [](const AxisSpec* a) { return isZero(a->axis); })) continue;
        Eigen::MatrixXd L(3, rot.size());
        Eigen::Matrix3d C = Eigen::Matrix3d::Identity();   // C_P,frame before rotation i
        for (size_t i = 0; i < rot.size(); ++i) {
            Eigen::Vector3d l = vec(rot[i]->axis).normalized();
            L.col(static_cast<Eigen::Index>(i)) = C * l;
            C = C * rotation(l, initialAngle(s, initsOf, h.id, static_cast<int>(i) + 1));
        }
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(L);
        double smin = svd.singularValues().minCoeff();
        const AxisSpec& last = *rot.back();
        std::string msg = fmt::format("HROT {} field AX: the GIMBAL axes of hinge {} are {} at the initial angles (smallest singular value {:.3g})",
                                      h.id, h.id, smin < 1e-6 ? "linearly dependent" : "nearly dependent", smin);
        if (smin < 1e-6) c.error(last.src, 1, msg);
        else if (smin < 0.05) c.warning(last.src, 1, msg);
    }
}

// ------------------------------------------------------ bodies and nodes

// "" when the inertia tensor is physical (§2), else the reason.
std::string inertiaProblem(const Inertia6& I) {
    Eigen::Matrix3d J;
    J << I.xx, I.xy, I.xz, I.xy, I.yy, I.yz, I.xz, I.yz, I.zz;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(J, Eigen::EigenvaluesOnly);
    Eigen::Vector3d l = es.eigenvalues();   // ascending
    double tol = 1e-9 * std::max(l.cwiseAbs().maxCoeff(), 1e-300);
    if (l[0] < -tol) return fmt::format("inertia has a negative principal moment ({:.6g})", l[0]);
    if (l[0] + l[1] < l[2] - tol)
        return fmt::format("principal moments {:.6g}, {:.6g}, {:.6g} break the triangle inequality", l[0], l[1], l[2]);
    return "";
}

bool inertiaZero(const Inertia6& I) {
    return I.xx == 0 && I.yy == 0 && I.zz == 0 && I.xy == 0 && I.xz == 0 && I.yz == 0;
}

void checkBodies(Ctx& c) {
    const ModelSpec& s = c.spec;
    std::map<int, double> nodeMass;
    for (const NodeSpec& n : s.nodes) nodeMass[n.body] += n.mass;
    for (const BodySpec& b : s.bodies) {
        if (b.type == BodyType::Rigid) {
            // a massless body is legal (an intermediate frame, a gimbal ring): if
            // nothing outboard gives its DOFs inertia, the run stops on a
            // singular mass matrix, naming the DOF
            if (!(b.mass >= 0)) c.error(b.src, 2, fmt::format("BODY {} field MASS: mass must not be negative, got {}", b.id, b.mass));
            std::string why = inertiaProblem(b.inertia);
            if (!why.empty()) c.error(b.src, 6, fmt::format("BODY {} field IXX: {}", b.id, why));
            continue;
        }
        if (nodeMass[b.id] == 0 && modeCount(s, b.id) > 0)
            c.warning(b.src, 2, fmt::format("BODY {} field MASS: a FLEX body without mass (its NODE masses are 0): its modes have no modal mass, and the mass matrix is singular", b.id));
    }
    for (const NodeSpec& n : s.nodes) {
        const BodySpec* b = findBody(s, n.body);
        if (n.body != 0 && !b) { c.error(n.src, 0, fmt::format("NODE {} {} field BODY: there is no body {}", n.body, n.node, n.body)); continue; }
        if (n.node <= 0) c.error(n.src, 1, fmt::format("NODE {} {} field NODE: node numbers must be positive (node 0 is the body origin)", n.body, n.node));
        if (!b || b->type == BodyType::Rigid) {
            const char* what = b ? "a RIGID body" : "body 0";
            if (n.mass != 0) c.error(n.src, 5, fmt::format("NODE {} {} field MASS: nodes of {} are massless, got {}", n.body, n.node, what, n.mass));
            if (!inertiaZero(n.inertia)) c.error(n.src, 6, fmt::format("NODE {} {} field IXX: nodes of {} carry no inertia", n.body, n.node, what));
            continue;
        }
        if (n.mass < 0) c.error(n.src, 5, fmt::format("NODE {} {} field MASS: node mass must not be negative, got {}", n.body, n.node, n.mass));
        std::string why = inertiaProblem(n.inertia);
        if (!why.empty()) c.error(n.src, 6, fmt::format("NODE {} {} field IXX: {}", n.body, n.node, why));
    }
}

// The body of a MODE/SHAPE/MSTIFF/MINIT card must be FLEX.
bool flexBody(Ctx& c, const char* card, const Origin& src, int body, const std::string& key) {
    const BodySpec* b = findBody(c.spec, body);
    if (!b) { c.error(src, 0, fmt::format("{} {} field BODY: there is no body {}", card, key, body)); return false; }
    if (b->type != BodyType::Flex) {
        c.error(src, 0, fmt::format("{} {} field BODY: body {} is RIGID; {} cards belong to FLEX bodies", card, key, body, card));
        return false;
    }
    return true;
}

using KeySet = std::set<std::pair<int, int>>;

KeySet modeKeys(const ModelSpec& s) {
    KeySet keys;
    for (const ModeSpec& m : s.modes) keys.insert({m.body, m.mode});
    return keys;
}

void checkMStiffMatrices(Ctx& c) {
    const ModelSpec& s = c.spec;
    std::map<int, std::vector<const MStiffSpec*>> byBody;
    for (const MStiffSpec& m : s.mstiff) byBody[m.body].push_back(&m);
    for (const auto& [body, cards] : byBody) {
        int nm = modeCount(s, body);
        if (nm == 0) continue;
        Eigen::MatrixXd K = Eigen::MatrixXd::Zero(nm, nm), C = Eigen::MatrixXd::Zero(nm, nm);
        bool ok = true;
        for (const MStiffSpec* m : cards) {
            if (m->i < 1 || m->i > nm || m->j < 1 || m->j > nm) { ok = false; break; }
            K(m->i - 1, m->j - 1) = K(m->j - 1, m->i - 1) = m->k;
            C(m->i - 1, m->j - 1) = C(m->j - 1, m->i - 1) = m->c;
        }
        if (!ok) continue;
        const MStiffSpec& first = *cards.front();
        double kmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
        double cmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
        if (kmin < -1e-9 * std::max(K.cwiseAbs().maxCoeff(), 1e-300))
            c.warning(first.src, 3, fmt::format("MSTIFF {} {} {} field K: the modal stiffness matrix of body {} is not positive semi-definite (eigenvalue {:.6g}): the body is statically unstable",
                                              first.body, first.i, first.j, body, kmin));
        if (cmin < -1e-9 * std::max(C.cwiseAbs().maxCoeff(), 1e-300))
            c.warning(first.src, 4, fmt::format("MSTIFF {} {} {} field C: the modal damping matrix of body {} is not positive semi-definite (eigenvalue {:.6g}): it feeds energy into the modes",
                                              first.body, first.i, first.j, body, cmin));
    }
}

// GSTIFF and GEOMSTIF (extension): entries of FLEX bodies' modal matrices, point
// loads at nodes of the body, a switch only where there is something to switch.
void checkGeometricStiffness(Ctx& c) {
    const ModelSpec& s = c.spec;
    const KeySet modes = modeKeys(s);
    for (const GStiffSpec& g : s.gstiff) {
        const char* load = kGsLoadNames[static_cast<int>(g.load)];
        std::string key = isPointLoad(g.load) ? fmt::format("{} {} {} {} {}", g.body, load, g.node, g.i, g.j)
                                              : fmt::format("{} {} {} {}", g.body, load, g.i, g.j);
        if (!flexBody(c, "GSTIFF", g.src, g.body, key)) continue;
        if (isPointLoad(g.load) && !nodeExists(s, g.body, g.node))
            c.error(g.src, 2, fmt::format("GSTIFF {} field NODE: body {} has no node {}", key, g.body, g.node));
        if (!modes.count({g.body, g.i})) c.error(g.src, 3, fmt::format("GSTIFF {} field I: body {} has no MODE {}", key, g.body, g.i));
        if (!modes.count({g.body, g.j})) c.error(g.src, 4, fmt::format("GSTIFF {} field J: body {} has no MODE {}", key, g.body, g.j));
    }
    for (const GeomStiffSpec& g : s.geomstif) {
        std::string key = std::to_string(g.body);
        if (!flexBody(c, "GEOMSTIF", g.src, g.body, key)) continue;
        const bool has = std::any_of(s.gstiff.begin(), s.gstiff.end(), [&](const GStiffSpec& e) { return e.body == g.body; });
        if (g.on && !has)
            c.error(g.src, 1, fmt::format("GEOMSTIF {} field STATE: body {} has no GSTIFF cards, so there is no geometric "
                                          "stiffness to switch on (make them with treeflx --geometric)", key, g.body));
    }
}

void checkFlex(Ctx& c) {
    const ModelSpec& s = c.spec;
    const KeySet modes = modeKeys(s);
    KeySet originNodes;   // nodes at the body origin (its hinge point)
    for (const NodeSpec& n : s.nodes)
        if (isZero(n.pos)) originNodes.insert({n.body, n.node});
    for (const ModeSpec& m : s.modes) {
        std::string key = fmt::format("{} {}", m.body, m.mode);
        if (!flexBody(c, "MODE", m.src, m.body, key)) continue;
        int nm = modeCount(s, m.body);
        if (m.mode < 1 || m.mode > nm)
            c.error(m.src, 1, fmt::format("MODE {} field MODE: body {} has {} MODE cards, so its modes are numbered 1..{}, got {}",
                                          key, m.body, nm, nm, m.mode));
        if (m.freq < 0) c.error(m.src, 2, fmt::format("MODE {} field FREQ: frequency must not be negative, got {}", key, m.freq));
        if (m.zeta < 0) c.warning(m.src, 3, fmt::format("MODE {} field ZETA: negative damping ratio {} makes the mode grow", key, m.zeta));
    }
    for (const ShapeSpec& h : s.shapes) {
        std::string key = fmt::format("{} {} {}", h.body, h.mode, h.node);
        if (!flexBody(c, "SHAPE", h.src, h.body, key)) continue;
        if (!modes.count({h.body, h.mode}))
            c.error(h.src, 1, fmt::format("SHAPE {} field MODE: body {} has no MODE {}", key, h.body, h.mode));
        if (!nodeExists(s, h.body, h.node)) {
            c.error(h.src, 2, fmt::format("SHAPE {} field NODE: body {} has no node {}", key, h.body, h.node));
            continue;
        }
        const bool atOrigin = h.node == 0 || originNodes.count({h.body, h.node});
        if (atOrigin && !(isZero(h.u) && isZero(h.r)))
            c.warning(h.src, 3, fmt::format("SHAPE {} field UX: mode {} moves the origin of body {} (its hinge point)", key, h.mode, h.body));
    }
    for (const MStiffSpec& m : s.mstiff) {
        std::string key = fmt::format("{} {} {}", m.body, m.i, m.j);
        if (!flexBody(c, "MSTIFF", m.src, m.body, key)) continue;
        if (!modes.count({m.body, m.i})) c.error(m.src, 1, fmt::format("MSTIFF {} field I: body {} has no MODE {}", key, m.body, m.i));
        if (!modes.count({m.body, m.j})) c.error(m.src, 2, fmt::format("MSTIFF {} field J: body {} has no MODE {}", key, m.body, m.j));
        // negative diagonal entries: the matrices' check below warns
    }
    checkMStiffMatrices(c);
    checkGeometricStiffness(c);
    for (const MInitSpec& m : s.minit) {
        std::string key = fmt::format("{} {}", m.body, m.mode);
        if (!flexBody(c, "MINIT", m.src, m.body, key)) continue;
        if (!modes.count({m.body, m.mode})) c.error(m.src, 1, fmt::format("MINIT {} field MODE: body {} has no MODE {}", key, m.body, m.mode));
    }
}

// -------------------------------------------- connections, sensors, actuators

// Body and node fields (at `bodyField`, `bodyField+1`) of a card.
bool checkNodeRef(Ctx& c, const Origin& src, const std::string& label, int bodyField,
                  const char* bodyName, const char* nodeName, int body, int node) {
    if (!bodyExists(c.spec, body)) {
        c.error(src, bodyField, fmt::format("{} field {}: there is no body {}", label, bodyName, body));
        return false;
    }
    if (!nodeExists(c.spec, body, node)) {
        c.error(src, bodyField + 1, fmt::format("{} field {}: body {} has no node {}", label, nodeName, body, node));
        return false;
    }
    return true;
}

void checkSprings(Ctx& c) {
    for (const SpringSpec& k : c.spec.springs) {
        std::string label = fmt::format("SPRING {}", k.id);
        bool ok = checkNodeRef(c, k.src, label, 1, "BODY1", "NODE1", k.body1, k.node1);
        ok = checkNodeRef(c, k.src, label, 3, "BODY2", "NODE2", k.body2, k.node2) && ok;
        if (ok && k.body1 == k.body2 && k.node1 == k.node2)
            c.error(k.src, 4, fmt::format("{} field NODE2: both ends are node {} of body {}", label, k.node2, k.body2));
        if (k.k < 0) c.warning(k.src, 5, fmt::format("{} field K: negative stiffness {} pushes the nodes apart", label, k.k));
        if (k.c < 0) c.warning(k.src, 6, fmt::format("{} field C: negative damping {} feeds energy into the motion", label, k.c));
        if (k.l0 && *k.l0 < 0) c.error(k.src, 7, fmt::format("{} field L0: free length must not be negative, got {}", label, *k.l0));
    }
    static const char* kNames[] = {"KX", "KY", "KZ", "KRX", "KRY", "KRZ"};
    static const char* cNames[] = {"CX", "CY", "CZ", "CRX", "CRY", "CRZ"};
    for (const BushingSpec& b : c.spec.bushings) {
        std::string label = fmt::format("BUSHING {}", b.id);
        bool ok = checkNodeRef(c, b.src, label, 1, "BODY1", "NODE1", b.body1, b.node1);
        ok = checkNodeRef(c, b.src, label, 3, "BODY2", "NODE2", b.body2, b.node2) && ok;
        if (ok && b.body1 == b.body2 && b.node1 == b.node2)
            c.error(b.src, 4, fmt::format("{} field NODE2: both ends are node {} of body {}", label, b.node2, b.body2));
        for (int i = 0; i < 6; ++i) {
            double k = i < 3 ? b.k[i] : b.kr[i - 3];
            double d = i < 3 ? b.c[i] : b.cr[i - 3];
            if (k < 0) c.warning(b.src, 6 + i, fmt::format("{} field {}: negative stiffness {} is statically unstable", label, kNames[i], k));
            if (d < 0) c.warning(b.src, 12 + i, fmt::format("{} field {}: negative damping {} feeds energy into the motion", label, cNames[i], d));
        }
    }
}

// TACH, POT, TMOTOR: BODY is a hinge, NODE one of its DOFs.
const HingeSpec* checkHingeDofRef(Ctx& c, const Origin& src, const std::string& label, int hinge, int dof) {
    const HingeSpec* h = findHinge(c.spec, hinge);
    if (!h) { c.error(src, 2, fmt::format("{} field BODY: there is no hinge {}", label, hinge)); return nullptr; }
    int n = hingeNRot(c.spec, *h) + hingeNTran(c.spec, hinge);
    if (dof < 1 || dof > n) {
        c.error(src, 3, fmt::format("{} field NODE: hinge {} has DOFs 1..{}, got {}", label, hinge, n, dof));
        return nullptr;
    }
    return h;
}

void checkSensors(Ctx& c) {
    for (const SensorSpec& s : c.spec.sensors) {
        std::string label = fmt::format("SENSOR {}", s.id);
        if (s.type == SensorType::Tach || s.type == SensorType::Pot) {
            const HingeSpec* h = checkHingeDofRef(c, s.src, label, s.body, s.node);
            if (h && s.type == SensorType::Pot && isSphereRot(*h, s.node))
                c.error(s.src, 3, fmt::format("{} field NODE: POT cannot measure SPHERE rotation {} of hinge {}", label, s.node, s.body));
            continue;
        }
        checkNodeRef(c, s.src, label, 2, "BODY", "NODE", s.body, s.node);
        if (s.type == SensorType::Pos || s.type == SensorType::Vel)
            checkNodeRef(c, s.src, label, 4, "RBODY", "RNODE", s.rbody, s.rnode);
        if (isZero(s.axis)) c.error(s.src, 6, fmt::format("{} field AX: the axis must not be zero", label));
    }
}

void checkActuators(Ctx& c) {
    const ModelSpec& spec = c.spec;
    for (const ActuatorSpec& a : spec.actuators) {
        std::string label = fmt::format("ACTUATOR {}", a.id);
        if (a.limit < 0) c.error(a.src, 10, fmt::format("{} field LIMIT: limit must not be negative (0 = none), got {}", label, a.limit));
        if (a.type == ActuatorType::TMotor) { checkHingeDofRef(c, a.src, label, a.body, a.node); continue; }
        bool ok = checkNodeRef(c, a.src, label, 2, "BODY", "NODE", a.body, a.node);
        if (a.type == ActuatorType::Hydr) {
            if (checkNodeRef(c, a.src, label, 4, "RBODY", "RNODE", a.rbody, a.rnode) && ok &&
                a.body == a.rbody && a.node == a.rnode)
                c.error(a.src, 5, fmt::format("{} field RNODE: both ends are node {} of body {}", label, a.node, a.body));
            if (a.param < 0) c.error(a.src, 11, fmt::format("{} field PARAM: HYDR lag time must not be negative, got {}", label, a.param));
            continue;
        }
        if (isZero(a.axis)) c.error(a.src, 6, fmt::format("{} field AX: the axis must not be zero", label));
        if (a.type != ActuatorType::Wheel) continue;
        if (!(a.param > 0)) c.error(a.src, 11, fmt::format("{} field PARAM: WHEEL spin inertia must be positive, got {}", label, a.param));
        if (a.body == 0) c.error(a.src, 2, fmt::format("{} field BODY: a WHEEL cannot sit on body 0 (the inertial frame)", label));
    }
    for (const WInitSpec& w : spec.winit) {
        const ActuatorSpec* a = findActuator(spec, w.actuator);
        if (!a) c.error(w.src, 0, fmt::format("WINIT {} field ID: there is no ACTUATOR {}", w.actuator, w.actuator));
        else if (a->type != ActuatorType::Wheel)
            c.error(w.src, 0, fmt::format("WINIT {} field ID: ACTUATOR {} is {}, not a WHEEL", w.actuator, w.actuator, actuatorTypeName(a->type)));
    }
}

// ------------------------------------------------------------ controller (§6)

// "" when `sig` is a signal a CONNECT may read.
std::string fromProblem(const ModelSpec& s, const SignalName& sig) {
    if (sig.kind == 'A') return fmt::format("{} is an actuator command (an input), not a signal", sig.text);
    OutputName o;
    o.kind = OutKind::Signal;
    o.signal = sig.kind;
    o.id = sig.id;
    o.index = sig.index;
    return outputNameProblem(s, o);
}

// "" when `sig` is an input a CONNECT may feed.
std::string toProblem(const ModelSpec& s, const SignalName& sig) {
    int k = sig.index == 0 ? 1 : sig.index;
    switch (sig.kind) {
        case 'S': case 'F': return fmt::format("{} is an output; inputs are A<id>, C<id>.<k> and U<id>.<k>", sig.text);
        case 'A': return findActuator(s, sig.id) ? "" : fmt::format("there is no ACTUATOR {}", sig.id);
        case 'C': {
            std::optional<BlockPorts> b = findBlock(s, sig.id);
            if (!b) return fmt::format("there is no controller block {}", sig.id);
            if (k > b->nin) return fmt::format("{} {} has {} inputs, not {}", b->card, sig.id, b->nin, k);
            return "";
        }
        case 'U': {
            const UserSpec* u = findUser(s, sig.id);
            if (!u) return fmt::format("there is no USER {}", sig.id);
            if (k > u->nin) return fmt::format("USER {} has NIN {}, not {}", sig.id, u->nin, k);
            return "";
        }
        default: return fmt::format("{} is not a signal name", sig.text);
    }
}

void checkConnects(Ctx& c) {
    for (const ConnectSpec& k : c.spec.connects) {
        std::string label = fmt::format("CONNECT {} {}", k.from.text, k.to.text);
        std::string why = fromProblem(c.spec, k.from);
        if (!why.empty()) c.error(k.src, 0, fmt::format("{} field FROM: {}", label, why));
        why = toProblem(c.spec, k.to);
        if (!why.empty()) c.error(k.src, 1, fmt::format("{} field TO: {}", label, why));
    }
    std::set<int> fed;
    for (const ConnectSpec& k : c.spec.connects)
        if (k.to.kind == 'A') fed.insert(k.to.id);
    for (const ActuatorSpec& a : c.spec.actuators) {
        if (!fed.count(a.id)) c.warning(a.src, 0, fmt::format("ACTUATOR {} field ID: no CONNECT feeds A{}; its command stays 0", a.id, a.id));
    }
}

void checkBlocks(Ctx& c) {
    const ModelSpec& s = c.spec;
    for (const TFSpec& t : s.tfs) {
        std::string label = fmt::format("{} {}", t.discrete ? "ZTF" : "TF", t.id);
        if (t.nnum < 0) c.error(t.src, 1, fmt::format("{} field NNUM: degree must not be negative, got {}", label, t.nnum));
        if (t.nden < 0) c.error(t.src, 2, fmt::format("{} field NDEN: degree must not be negative, got {}", label, t.nden));
        if (t.nnum > t.nden)
            c.error(t.src, 1, fmt::format("{} field NNUM: improper transfer function, NNUM {} > NDEN {}", label, t.nnum, t.nden));
        if (!t.den.empty() && t.den.front() == 0)
            c.error(t.src, 6 + t.nnum + 1, fmt::format("{} field DEN(1): the leading denominator coefficient must not be 0", label));
        if (t.discrete && !(t.period > 0))
            c.error(t.src, 3, fmt::format("{} field PERIOD: sample period must be positive, got {}", label, t.period));
    }
    for (const SSSpec& b : s.ss) {
        std::string label = fmt::format("SS {}", b.id);
        if (b.nx < 0) c.error(b.src, 1, fmt::format("{} field NX: must not be negative, got {}", label, b.nx));
        if (b.nu < 0) c.error(b.src, 2, fmt::format("{} field NU: must not be negative, got {}", label, b.nu));
        if (b.ny < 0) c.error(b.src, 3, fmt::format("{} field NY: must not be negative, got {}", label, b.ny));
        if (b.period < 0) c.error(b.src, 4, fmt::format("{} field PERIOD: sample period must not be negative, got {}", label, b.period));
    }
    for (const LimitSpec& l : s.limits)
        if (l.lower > l.upper)
            c.error(l.src, 2, fmt::format("LIMIT {} field UPPER: UPPER {} is below LOWER {}", l.id, l.upper, l.lower));
    for (const UserSpec& u : s.users) {
        std::string label = fmt::format("USER {}", u.id);
        if (u.nin < 0) c.error(u.src, 1, fmt::format("{} field NIN: must not be negative, got {}", label, u.nin));
        if (u.nout < 0) c.error(u.src, 2, fmt::format("{} field NOUT: must not be negative, got {}", label, u.nout));
        if (u.nstate < 0) c.error(u.src, 3, fmt::format("{} field NSTATE: must not be negative, got {}", label, u.nstate));
        if (u.period < 0) c.error(u.src, 4, fmt::format("{} field PERIOD: sample period must not be negative, got {}", label, u.period));
        if (u.feedthru != 0 && u.feedthru != 1) c.error(u.src, 5, fmt::format("{} field FEEDTHRU: must be 0 or 1, got {}", label, u.feedthru));
        bool hasLib = std::any_of(s.userlibs.begin(), s.userlibs.end(), [&](const UserLibSpec& l) { return l.id == u.id; });
        if (!hasLib) c.error(u.src, 0, fmt::format("{} field ID: no USERLIB card names the library of USER {}", label, u.id));
    }
    for (const UserParSpec& p : s.userpars)
        if (!findUser(s, p.id)) c.error(p.src, 0, fmt::format("USERPAR {} field ID: there is no USER {}", p.id, p.id));
    for (const UserLibSpec& l : s.userlibs)
        if (!findUser(s, l.id)) c.error(l.src, 0, fmt::format("USERLIB {} field ID: there is no USER {}", l.id, l.id));
}

// ---------------------------------------------------------- run control (§7)

// "" when a run over [T0, TF] can take intervals of `dt` (a step, print interval
// or sample period) at most `cap` times, each advancing t; else the reason.
std::string intervalProblem(const TimeSpec& t, double dt, double cap, const char* what) {
    if (!(t.tf > t.t0) || !(dt > 0) || !std::isfinite(dt)) return "";   // reported elsewhere
    const double span = t.tf - t.t0, tmax = std::max(std::abs(t.t0), std::abs(t.tf));
    if (dt < std::numeric_limits<double>::min())
        return fmt::format("{} {:.3g} is below the smallest normal number 2.2e-308", what, dt);
    if (dt < kMinRelativeStep * tmax)
        return fmt::format("{} {:.3g} is too small to advance the time at |t| = {:.6g} (it must be at least "
                           "{:g} x max(|T0|, |TF|) = {:.3g})", what, dt, tmax, kMinRelativeStep, kMinRelativeStep * tmax);
    if (!(span / dt <= cap))
        return fmt::format("{} {:.3g} over TF - T0 = {:.6g} makes {:.3g} intervals, more than the limit of {:.0e}",
                           what, dt, span, span / dt, cap);
    return "";
}

// Output names a "did you mean" may offer: the model's hinge coordinates and
// rates, modal coordinates, devices, functions and the whole-system quantities.
std::vector<std::string> knownOutputNames(const ModelSpec& s) {
    std::vector<std::string> v{"ENERGY", "WORK", "HX", "HY", "HZ", "PX", "PY", "PZ"};
    for (const HingeSpec& h : s.hinges) {
        const int n = hingeNRot(s, h) + hingeNTran(s, h.id);
        for (int i = 1; i <= n; ++i) {
            if (!(h.type == HingeType::Sphere && i <= 3)) v.push_back(fmt::format("H{}.Q{}", h.id, i));
            v.push_back(fmt::format("H{}.U{}", h.id, i));
        }
        if (h.type == HingeType::Sphere)
            for (int i = 0; i < 4; ++i) v.push_back(fmt::format("H{}.E{}", h.id, i));
    }
    for (const ModeSpec& m : s.modes) v.push_back(fmt::format("E{}.{}", m.body, m.mode));
    for (const SensorSpec& x : s.sensors) v.push_back(fmt::format("S{}", x.id));
    for (const ActuatorSpec& x : s.actuators) v.push_back(fmt::format("A{}", x.id));
    for (const FuncSpec& x : s.funcs) v.push_back(fmt::format("F{}", x.id));
    return v;
}

// §7 and the run limits (manual/limits.md §8): rows, RK4 steps, sample instants.
void checkRunLimits(Ctx& c) {
    const ModelSpec& s = c.spec;
    if (!s.time) return;
    const TimeSpec& t = *s.time;
    auto check = [&](const Origin& o, int field, const std::string& label, double dt, double cap, const char* what,
                     const char* fix) {
        const std::string why = intervalProblem(t, dt, cap, what);
        if (!why.empty()) c.error(o, field, fmt::format("{}: {}; {}", label, why, fix));
    };
    check(t.src, 2, "TIME field PRINTDT", t.printdt, kMaxPrintRows, "print interval",
          "give a larger PRINTDT or a shorter run");
    const bool rk4 = s.integ && s.integ->method == IntegMethod::RK4;
    if (rk4 && s.integ->step)
        check(s.integ->src, 1, "INTEG field STEP", *s.integ->step, kMaxFixedSteps, "RK4 step",
              "give a larger STEP, a shorter run, or an adaptive method (RK8PD)");
    else if (rk4)   // the default step PRINTDT/10
        check(t.src, 2, "TIME field PRINTDT", t.printdt / 10, kMaxFixedSteps, "the default RK4 step PRINTDT/10",
              "give INTEG a STEP or a larger PRINTDT");
    const char* fix = "give a larger PERIOD or a shorter run";
    for (const TFSpec& b : s.tfs)
        if (b.discrete) check(b.src, 3, fmt::format("ZTF {} field PERIOD", b.id), b.period, kMaxSamples, "sample period", fix);
    for (const SSSpec& b : s.ss)
        if (b.period > 0) check(b.src, 4, fmt::format("SS {} field PERIOD", b.id), b.period, kMaxSamples, "sample period", fix);
    for (const UserSpec& u : s.users)
        if (u.period > 0) check(u.src, 4, fmt::format("USER {} field PERIOD", u.id), u.period, kMaxSamples, "sample period", fix);
    for (const SNoiseSpec& n : s.snoise)
        if (n.dt > 0) check(n.src, 3, fmt::format("SNOISE {} field DT", n.sensor), n.dt, kMaxSamples, "noise interval",
                            "give a larger DT or a shorter run");
    for (const JetLogicSpec& j : s.jetlogic)
        if (j.period > 0) check(j.src, 4, fmt::format("JETLOGIC {} field PERIOD", j.actuator), j.period, kMaxSamples,
                                "logic period", fix);
}

void checkRunControl(Ctx& c) {
    const ModelSpec& s = c.spec;
    if (!s.time) {
        c.diags.error(s.topFile, "TIME: the deck has no TIME card (T0, TF, PRINTDT are required)");
    } else {
        const TimeSpec& t = *s.time;
        if (!(t.tf > t.t0)) c.error(t.src, 1, fmt::format("TIME field TF: TF must be greater than T0 = {}, got {}", t.t0, t.tf));
        if (!(t.printdt > 0)) c.error(t.src, 2, fmt::format("TIME field PRINTDT: print interval must be positive, got {}", t.printdt));
    }
    if (s.integ) {
        const IntegSpec& i = *s.integ;
        if (i.step && !(*i.step > 0)) c.error(i.src, 1, fmt::format("INTEG field STEP: step must be positive, got {}", *i.step));
        if (!(i.reltol > 0)) c.error(i.src, 2, fmt::format("INTEG field RELTOL: tolerance must be positive, got {}", i.reltol));
        if (!(i.abstol > 0)) c.error(i.src, 3, fmt::format("INTEG field ABSTOL: tolerance must be positive, got {}", i.abstol));
    }
    if (s.linear) {
        const LinearSpec& l = *s.linear;
        if (s.time && (l.tlin < s.time->t0 || l.tlin > s.time->tf))
            c.error(l.src, 0, fmt::format("LINEAR field TLIN: TLIN must lie in [T0, TF] = [{}, {}], got {}", s.time->t0, s.time->tf, l.tlin));
        if (!(l.delta > 0)) c.error(l.src, 1, fmt::format("LINEAR field DELTA: perturbation must be positive, got {}", l.delta));
    }
    std::vector<std::string> known;   // built at the first bad name
    auto suggest = [&](const std::string& name) {
        if (known.empty()) known = knownOutputNames(s);
        return didYouMean(name, known);
    };
    for (const OutputSpec& o : s.outputs) {
        std::optional<OutputName> n = parseOutputName(o.name);
        if (!n) {
            c.diags.error(o.loc, fmt::format("OUTPUT field {}: not an output name of the deck format{}", o.name, suggest(o.name)));
            continue;
        }
        std::string why = outputNameProblem(s, *n);
        if (!why.empty()) c.diags.error(o.loc, fmt::format("OUTPUT field {}: {}{}", o.name, why, suggest(o.name)));
    }
}

// ---------------------------------------------------------------- warnings

void warnUnusedNodes(Ctx& c) {
    const ModelSpec& s = c.spec;
    std::set<std::pair<int, int>> used;
    for (const HingeSpec& h : s.hinges) used.insert({h.parent, h.pnode});
    for (const SensorSpec& x : s.sensors) {
        if (x.type == SensorType::Tach || x.type == SensorType::Pot) continue;
        used.insert({x.body, x.node});
        if (x.type == SensorType::Pos || x.type == SensorType::Vel) used.insert({x.rbody, x.rnode});
    }
    for (const ActuatorSpec& a : s.actuators) {
        if (a.type == ActuatorType::TMotor) continue;
        used.insert({a.body, a.node});
        if (a.type == ActuatorType::Hydr) used.insert({a.rbody, a.rnode});
    }
    for (const SpringSpec& k : s.springs) { used.insert({k.body1, k.node1}); used.insert({k.body2, k.node2}); }
    for (const BushingSpec& b : s.bushings) { used.insert({b.body1, b.node1}); used.insert({b.body2, b.node2}); }
    for (const OutputSpec& o : s.outputs) {
        std::optional<OutputName> n = parseOutputName(o.name);
        if (n && n->kind == OutKind::NodePos) used.insert({n->id, n->index});
    }
    for (const NodeSpec& n : s.nodes) {
        const BodySpec* b = findBody(s, n.body);
        if (b && b->type == BodyType::Flex && (n.mass > 0 || !inertiaZero(n.inertia))) continue;
        if (!used.count({n.body, n.node}))
            c.warning(n.src, 1, fmt::format("NODE {} {} field NODE: node {} of body {} is not used by any hinge, sensor, actuator, spring, bushing or output",
                                            n.body, n.node, n.node, n.body));
    }
}

}  // namespace

// FREQRESP frequencies must be representable: 2 pi f neither overflows nor is
// subnormal, and the points differ in the 7 digits the table prints.
void checkFreqRange(const FreqRespSpec& f, Diagnostics& diags) {
    constexpr double kMaxHz = 1e300;   // 2 pi f, and f times the largest state scale, stay finite
    constexpr double kMinStep = 1e-6;  // neighbouring points differ by more than the printed 6.6 digits
    if (!(f.fmin > 0) || !(f.fmax > f.fmin) || f.npts < 2) return;   // the card's own checks report these
    if (f.fmin < std::numeric_limits<double>::min())
        diags.error(f.src.at(2), fmt::format("FREQRESP field FMIN: {:g} Hz is below the smallest normal number "
                                             "2.2e-308 (give FMIN of at least 1e-300 Hz)", f.fmin));
    else if (f.fmin < 1e-300)
        diags.error(f.src.at(2), fmt::format("FREQRESP field FMIN: {:g} Hz is too small to be represented "
                                             "(give FMIN of at least 1e-300 Hz)", f.fmin));
    if (f.fmax > kMaxHz)
        diags.error(f.src.at(3), fmt::format("FREQRESP field FMAX: {:g} Hz is too large (2 pi f overflows near "
                                             "2.9e307; give FMAX of at most {:g} Hz)", f.fmax, kMaxHz));
    const double ratio = std::pow(f.fmax / f.fmin, 1.0 / (f.npts - 1)) - 1;
    if (std::isfinite(ratio) && ratio < kMinStep)
        diags.error(f.src.at(3), fmt::format("FREQRESP field FMAX: FMIN {:g} to FMAX {:g} Hz in {} points puts "
                                             "neighbouring points {:.2g} apart (relative), closer than the 7 digits "
                                             "the table prints: widen the range or give fewer points",
                                             f.fmin, f.fmax, f.npts, ratio));
}

// FREQRESP (extension): needs LINEAR; its input an actuator, its output a sensor.
void checkFreqResp(const ModelSpec& spec, Diagnostics& diags) {
    for (const FreqRespSpec& f : spec.freqresp) {
        if (!spec.linear)
            diags.error(f.src.card, "FREQRESP: needs a LINEAR card (the response is that of the linear model)");
        if (!findActuator(spec, f.input.id))
            diags.error(f.src.at(0), fmt::format("FREQRESP field INPUT: no ACTUATOR {}", f.input.id));
        if (!findSensor(spec, f.output.id))
            diags.error(f.src.at(1), fmt::format("FREQRESP field OUTPUT: no SENSOR {}", f.output.id));
        checkFreqRange(f, diags);
    }
}

// Sensor and actuator realism (extensions): SNOISE, SQUANT and SLAG name a
// sensor, JETLOGIC a JET with a LIMIT (its thrust); one card of each per device.
void checkRealism(const ModelSpec& spec, Diagnostics& diags) {
    Ctx c{spec, diags};
    auto sensorRef = [&](const char* card, int id, const Origin& src) {
        const SensorSpec* s = findSensor(spec, id);
        if (!s) c.error(src, 0, fmt::format("{} {} field ID: there is no SENSOR {}", card, id, id));
        return s;
    };
    for (const SNoiseSpec& n : spec.snoise) sensorRef("SNOISE", n.sensor, n.src);
    for (const SQuantSpec& q : spec.squant) sensorRef("SQUANT", q.sensor, q.src);
    for (const SLagSpec& l : spec.slag)
        if (const SensorSpec* s = sensorRef("SLAG", l.sensor, l.src); s && l.settled && s->type == SensorType::Accel)
            c.error(l.src, 2, fmt::format("SLAG {} field START: SETTLED is not for an ACCEL sensor (its reading at "
                                          "T0 depends on forces that may depend on it)", l.sensor));
    for (const JetLogicSpec& j : spec.jetlogic) {
        const ActuatorSpec* a = findActuator(spec, j.actuator);
        if (!a) c.error(j.src, 0, fmt::format("JETLOGIC {} field ID: there is no ACTUATOR {}", j.actuator, j.actuator));
        else if (a->type != ActuatorType::Jet)
            c.error(j.src, 0, fmt::format("JETLOGIC {} field ID: ACTUATOR {} is {}, not a JET", j.actuator, j.actuator,
                                          actuatorTypeName(a->type)));
        else if (!(a->limit > 0))
            c.error(j.src, 0, fmt::format("JETLOGIC {} field ID: JET {} needs a LIMIT > 0 (the thrust of the on/off jet)",
                                          j.actuator, j.actuator));
    }
    auto sensorKey = [](const auto& x) { return x.sensor; };
    checkDuplicates(c, spec.snoise, sensorKey, [](const SNoiseSpec& x) { return fmt::format("SNOISE {} field ID", x.sensor); }, "SNOISE ID");
    checkDuplicates(c, spec.squant, sensorKey, [](const SQuantSpec& x) { return fmt::format("SQUANT {} field ID", x.sensor); }, "SQUANT ID");
    checkDuplicates(c, spec.slag, sensorKey, [](const SLagSpec& x) { return fmt::format("SLAG {} field ID", x.sensor); }, "SLAG ID");
    checkDuplicates(c, spec.jetlogic, [](const JetLogicSpec& x) { return x.actuator; },
                    [](const JetLogicSpec& x) { return fmt::format("JETLOGIC {} field ID", x.actuator); }, "JETLOGIC ID");
}

void validate(const ModelSpec& spec, Diagnostics& diags) {
    if (!spec.topRead) return;   // an unread deck has one error, not one per missing card
    const SpecIndexScope index(spec);   // the find*/count queries below in O(log n)
    checkFreqResp(spec, diags);
    checkRealism(spec, diags);
    Ctx c{spec, diags};
    checkAllDuplicates(c);
    checkTree(c);
    checkHingeCards(c);
    checkGimbalAxes(c);
    checkBodies(c);
    checkFlex(c);
    checkSprings(c);
    checkFuncs(c);
    checkSensors(c);
    checkActuators(c);
    checkConnects(c);
    checkBlocks(c);
    checkRunControl(c);
    checkRunLimits(c);
    warnUnusedNodes(c);
}

void validateBuilt(const ModelSpec& spec, Diagnostics& diags) {
    if (!diags.hasErrors()) {
        validate(spec, diags);
        return;
    }
    std::set<std::pair<std::string, int>> errorLines;
    for (const Diagnostic& d : diags.all())
        if (d.severity == Severity::Error) errorLines.insert({d.loc.file, d.loc.line});
    Diagnostics more;
    validate(spec, more);
    for (const Diagnostic& d : more.all())
        if (d.severity == Severity::Error && !errorLines.count({d.loc.file, d.loc.line})) diags.error(d.loc, d.message);
}

}  // namespace tt
