// buildSpec: types every card of a read deck into a ModelSpec
// (../shared/spec/deck.md §1 defaults and required fields, §3–7 cards).
// Only what a card alone can tell is checked here; model/validate does the rest.
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <fmt/format.h>
#include "deck/cards.hpp"
#include "deck/deck.hpp"
#include "deck/document.hpp"
#include "deck/fields.hpp"
#include "util/format.hpp"

namespace fs = std::filesystem;

namespace tt {
namespace {

Vec3 vec3OrBlank(CardFields& c, int first) {
    const CardDef& d = *c.def();
    return {realOrBlank(c, first, fieldName(d, first)), realOrBlank(c, first + 1, fieldName(d, first + 1)),
            realOrBlank(c, first + 2, fieldName(d, first + 2))};
}

Inertia6 inertiaOrBlank(CardFields& c, int first) {
    const CardDef& d = *c.def();
    Inertia6 in;
    double* slot[6] = {&in.xx, &in.yy, &in.zz, &in.xy, &in.xz, &in.yz};
    for (int k = 0; k < 6; ++k) *slot[k] = realOrBlank(c, first + k, fieldName(d, first + k));
    return in;
}

int intField(CardFields& c, int i) { return integer(c, i, fieldName(*c.def(), i)); }
int intOrBlank(CardFields& c, int i, int dflt = 0) { return integerOrBlank(c, i, fieldName(*c.def(), i), dflt); }
double realField(CardFields& c, int i) { return real(c, i, fieldName(*c.def(), i)); }
double realBlank(CardFields& c, int i, double dflt = 0) { return realOrBlank(c, i, fieldName(*c.def(), i), dflt); }

// §3 BODY: MASS and IXX–IZZ required for RIGID; a FLEX body leaves MASS…IYZ blank.
void buildBody(CardFields& c, ModelSpec& s) {
    BodySpec b;
    b.id = intField(c, 0);
    int type = keyword(c, 1);
    b.type = type == 1 ? BodyType::Flex : BodyType::Rigid;
    if (type == 1) {
        for (int i = 2; i < 12; ++i)
            mustBeBlank(c, i, fieldName(*c.def(), i), "a FLEX body takes its mass properties from its nodes");
    } else {
        bool rigid = type == 0;
        b.mass = rigid ? realField(c, 2) : realBlank(c, 2);
        b.cm = vec3OrBlank(c, 3);
        b.inertia = inertiaOrBlank(c, 6);
        if (rigid) {
            for (int i = 6; i < 9; ++i) if (c.blank(i)) realField(c, i);
        }
    }
    b.src = c.origin();
    s.bodies.push_back(std::move(b));
}

void buildNode(CardFields& c, ModelSpec& s) {
    NodeSpec n;
    n.body = intField(c, 0);
    n.node = intField(c, 1);
    n.pos = vec3OrBlank(c, 2);
    n.mass = realBlank(c, 5);
    n.inertia = inertiaOrBlank(c, 6);
    n.src = c.origin();
    s.nodes.push_back(std::move(n));
}

void buildMode(CardFields& c, ModelSpec& s) {
    ModeSpec m;
    m.body = intField(c, 0);
    m.mode = intField(c, 1);
    m.freq = realField(c, 2);
    m.zeta = realBlank(c, 3);
    m.src = c.origin();
    s.modes.push_back(std::move(m));
}

void buildMStiff(CardFields& c, ModelSpec& s) {
    MStiffSpec m;
    m.body = intField(c, 0);
    m.i = intField(c, 1);
    m.j = intField(c, 2);
    m.k = realBlank(c, 3);
    m.c = realBlank(c, 4);
    m.src = c.origin();
    s.mstiff.push_back(std::move(m));
}

void buildShape(CardFields& c, ModelSpec& s) {
    ShapeSpec sh;
    sh.body = intField(c, 0);
    sh.mode = intField(c, 1);
    sh.node = intField(c, 2);
    sh.u = vec3OrBlank(c, 3);
    sh.r = vec3OrBlank(c, 6);
    sh.src = c.origin();
    s.shapes.push_back(std::move(sh));
}

void buildHinge(CardFields& c, ModelSpec& s) {
    HingeSpec h;
    h.id = intField(c, 0);
    h.parent = intField(c, 1);
    h.pnode = intField(c, 2);
    h.type = keywordOrBlank(c, 3, 0) == 1 ? HingeType::Sphere : HingeType::Gimbal;
    h.src = c.origin();
    s.hinges.push_back(std::move(h));
}

AxisSpec axisCard(CardFields& c) {
    AxisSpec a;
    a.hinge = intField(c, 0);
    a.axis = vec3OrBlank(c, 1);
    a.src = c.origin();
    return a;
}

void buildHRot(CardFields& c, ModelSpec& s) { s.hrot.push_back(axisCard(c)); }
void buildHTran(CardFields& c, ModelSpec& s) { s.htran.push_back(axisCard(c)); }

void buildHFrame(CardFields& c, ModelSpec& s) {
    HFrameSpec f;
    f.hinge = intField(c, 0);
    f.phi = vec3OrBlank(c, 1);
    f.src = c.origin();
    s.hframe.push_back(std::move(f));
}

void buildHPoint(CardFields& c, ModelSpec& s) {
    HPointSpec p;
    p.hinge = intField(c, 0);
    p.pos = vec3OrBlank(c, 1);
    p.src = c.origin();
    s.hpoint.push_back(std::move(p));
}

void buildHSpring(CardFields& c, ModelSpec& s) {
    HSpringSpec h;
    h.hinge = intField(c, 0);
    h.dof = intField(c, 1);
    h.k = realBlank(c, 2);
    h.c = realBlank(c, 3);
    h.q0 = realBlank(c, 4);
    h.src = c.origin();
    s.hspring.push_back(std::move(h));
}

void buildHInit(CardFields& c, ModelSpec& s) {
    HInitSpec h;
    h.hinge = intField(c, 0);
    h.dof = intField(c, 1);
    h.q0 = realOrNone(c, 2, "Q0");
    h.u0 = realOrNone(c, 3, "U0");
    h.src = c.origin();
    s.hinit.push_back(std::move(h));
}

void buildHQuat(CardFields& c, ModelSpec& s) {
    HQuatSpec q;
    q.hinge = intField(c, 0);
    for (int k = 0; k < 4; ++k) q.e[k] = realBlank(c, 1 + k);
    q.src = c.origin();
    s.hquat.push_back(std::move(q));
}

void buildHPresc(CardFields& c, ModelSpec& s) {
    HPrescSpec p;
    p.hinge = intField(c, 0);
    p.dof = intField(c, 1);
    p.mode = keyword(c, 2) == 1 ? PrescMode::Rate : PrescMode::Pos;
    p.func = intField(c, 3);
    p.src = c.origin();
    s.hpresc.push_back(std::move(p));
}

void buildMInit(CardFields& c, ModelSpec& s) {
    MInitSpec m;
    m.body = intField(c, 0);
    m.mode = intField(c, 1);
    m.eta0 = realBlank(c, 2);
    m.etad0 = realBlank(c, 3);
    m.src = c.origin();
    s.minit.push_back(std::move(m));
}

void buildGravity(CardFields& c, ModelSpec& s) {
    GravitySpec g;
    g.g = vec3OrBlank(c, 0);
    g.src = c.origin();
    s.gravity = std::move(g);
}

// §4 SPRING: L0 blank = the initial distance (nullopt).
void buildSpring(CardFields& c, ModelSpec& s) {
    SpringSpec sp;
    sp.id = intField(c, 0);
    sp.body1 = intField(c, 1);
    sp.node1 = intField(c, 2);
    sp.body2 = intField(c, 3);
    sp.node2 = intField(c, 4);
    sp.k = realBlank(c, 5);
    sp.c = realBlank(c, 6);
    sp.l0 = realOrNone(c, 7, "L0");
    sp.src = c.origin();
    s.springs.push_back(std::move(sp));
}

void buildBushing(CardFields& c, ModelSpec& s) {
    BushingSpec b;
    b.id = intField(c, 0);
    b.body1 = intField(c, 1);
    b.node1 = intField(c, 2);
    b.body2 = intField(c, 3);
    b.node2 = intField(c, 4);
    b.k = vec3OrBlank(c, 6);
    b.kr = vec3OrBlank(c, 9);
    b.c = vec3OrBlank(c, 12);
    b.cr = vec3OrBlank(c, 15);
    b.src = c.origin();
    s.bushings.push_back(std::move(b));
}

// §5 FUNC parameters by type: which of P1–P4 each type reads, in order.
struct FuncParam {
    const char* name;
    bool required;
    double FuncSpec::*member;
};

const std::vector<FuncParam>& funcParams(FuncType t) {
    static const std::map<FuncType, std::vector<FuncParam>> table = {
        {FuncType::Const, {{"VALUE", true, &FuncSpec::value}}},
        {FuncType::Step, {{"T0", false, &FuncSpec::t0}, {"AMP", true, &FuncSpec::amp}}},
        {FuncType::Ramp, {{"T0", false, &FuncSpec::t0}, {"SLOPE", true, &FuncSpec::slope}}},
        {FuncType::Sine, {{"AMP", true, &FuncSpec::amp}, {"FREQ", true, &FuncSpec::freq},
                          {"PHASE", false, &FuncSpec::phase}, {"T0", false, &FuncSpec::t0}}},
        {FuncType::Pulse, {{"T0", false, &FuncSpec::t0}, {"WIDTH", true, &FuncSpec::width},
                           {"AMP", true, &FuncSpec::amp}}},
        {FuncType::Cycloid, {{"T0", false, &FuncSpec::t0}, {"DURATION", true, &FuncSpec::duration},
                             {"AMP", true, &FuncSpec::amp}}},
        {FuncType::Table, {}},
    };
    return table.at(t);
}

constexpr const char* kFuncTypes[] = {"CONST", "STEP", "RAMP", "SINE", "PULSE", "CYCLOID", "TABLE"};

// §5 TABLE: pairs t, v from the first continuation, three pairs per line,
// t strictly increasing, at least 2 points.
void tablePoints(CardFields& c, FuncSpec& f) {
    int last = c.lastNonBlank();
    int given = last >= 6 ? last - 5 : 0;
    if (given % 2 != 0) {
        c.fieldError(last + 1, fmt::format("V({})", given / 2 + 1), "expected a real, got a blank field");
        return;
    }
    if (given < 4) {
        c.cardError(fmt::format("a TABLE needs at least 2 points (t, v pairs on continuation lines), got {}", given / 2));
        return;
    }
    for (int k = 0; k < given / 2; ++k) {
        int ti = 6 + 2 * k;
        double t = realOrBlank(c, ti, fmt::format("T({})", k + 1));
        double v = realOrBlank(c, ti + 1, fmt::format("V({})", k + 1));
        if (!f.tableT.empty() && !(t > f.tableT.back()))
            c.fieldError(ti, fmt::format("T({})", k + 1),
                         fmt::format("expected a time greater than T({}) = {}, got {}", k, f.tableT.back(),
                                     c.blank(ti) ? std::string("a blank field") : fmt::format("\"{}\"", c.raw(ti))));
        f.tableT.push_back(t);
        f.tableV.push_back(v);
    }
}

void buildFunc(CardFields& c, ModelSpec& s) {
    FuncSpec f;
    f.id = intField(c, 0);
    int type = keyword(c, 1);
    if (type < 0) {
        for (int i = 2; i < c.size(); ++i) realOrBlank(c, i, fieldName(*c.def(), i));
    } else {
        f.type = static_cast<FuncType>(type);
        const std::vector<FuncParam>& params = funcParams(f.type);
        std::string why = fmt::format("not used by {}", kFuncTypes[type]);
        for (int k = 0; k < 4; ++k) {
            int i = 2 + k;
            if (k >= static_cast<int>(params.size())) {
                mustBeBlank(c, i, fmt::format("P{}", k + 1), why);
                continue;
            }
            const FuncParam& p = params[k];
            f.*(p.member) = p.required ? real(c, i, p.name) : realOrBlank(c, i, p.name);
        }
        if (f.type == FuncType::Table) tablePoints(c, f);
        else if (c.lastNonBlank() >= 6)
        {
            int i = 6;
            while (c.blank(i)) ++i;
            c.fieldError(i, std::to_string(i + 1),
                         fmt::format("{} takes no continuation fields, got \"{}\"", kFuncTypes[type], c.raw(i)));
        }
    }
    f.src = c.origin();
    s.funcs.push_back(std::move(f));
}

// §5 "Which fields each type uses": RBODY/RNODE for POS, VEL, HYDR; the axis
// for RGYRO, IGYRO, ACCEL, POS, VEL, JET and WHEEL. Other fields stay blank.
struct MountUse {
    bool reference;   // RBODY, RNODE
    bool axis;        // AX, AY, AZ
};

void mountFields(CardFields& c, const char* typeName, MountUse use, int& body, int& node,
                 int& rbody, int& rnode, Vec3& axis) {
    std::string why = fmt::format("not used by {}", typeName);
    body = intField(c, 2);
    node = intField(c, 3);
    if (use.reference) {
        rbody = intField(c, 4);
        rnode = intField(c, 5);
    } else {
        mustBeBlank(c, 4, "RBODY", why);
        mustBeBlank(c, 5, "RNODE", why);
    }
    if (use.axis) {
        axis = vec3OrBlank(c, 6);
        if (c.blank(6) && c.blank(7) && c.blank(8))
            c.fieldError(6, "AX", fmt::format("{} needs an axis, got blank AX, AY and AZ", typeName));
    } else {
        for (int i = 6; i < 9; ++i) mustBeBlank(c, i, fieldName(*c.def(), i), why);
    }
}

void lenientMount(CardFields& c, int& body, int& node, int& rbody, int& rnode, Vec3& axis) {
    body = intOrBlank(c, 2);
    node = intOrBlank(c, 3);
    rbody = intOrBlank(c, 4);
    rnode = intOrBlank(c, 5);
    axis = vec3OrBlank(c, 6);
}

// The name of choice `type` of the card's TYPE (field 2) in the card table.
const char* typeName(const CardFields& c, int type) { return c.def()->fields[1].choices[type].name; }

void buildSensor(CardFields& c, ModelSpec& s) {
    SensorSpec sn;
    sn.id = intField(c, 0);
    int type = keyword(c, 1);
    if (type >= 0) {
        sn.type = static_cast<SensorType>(type);
        bool reference = sn.type == SensorType::Pos || sn.type == SensorType::Vel;
        bool axis = sn.type != SensorType::Tach && sn.type != SensorType::Pot;
        mountFields(c, typeName(c, type), {reference, axis}, sn.body, sn.node, sn.rbody, sn.rnode, sn.axis);
    } else {
        lenientMount(c, sn.body, sn.node, sn.rbody, sn.rnode, sn.axis);
    }
    sn.gain = realBlank(c, 9, 1.0);
    sn.bias = realBlank(c, 10);
    sn.src = c.origin();
    s.sensors.push_back(std::move(sn));
}

void buildActuator(CardFields& c, ModelSpec& s) {
    ActuatorSpec a;
    a.id = intField(c, 0);
    int type = keyword(c, 1);
    if (type >= 0) {
        a.type = static_cast<ActuatorType>(type);
        bool reference = a.type == ActuatorType::Hydr;
        bool axis = a.type == ActuatorType::Jet || a.type == ActuatorType::Wheel;
        mountFields(c, typeName(c, type), {reference, axis}, a.body, a.node, a.rbody, a.rnode, a.axis);
        // PARAM is HYDR's lag τ and WHEEL's spin inertia J only.
        if (a.type == ActuatorType::Hydr || a.type == ActuatorType::Wheel) a.param = realBlank(c, 11);
        else mustBeBlank(c, 11, "PARAM", fmt::format("not used by {}", typeName(c, type)));
    } else {
        lenientMount(c, a.body, a.node, a.rbody, a.rnode, a.axis);
        a.param = realBlank(c, 11);
    }
    a.gain = realBlank(c, 9, 1.0);
    a.limit = realBlank(c, 10);
    a.src = c.origin();
    s.actuators.push_back(std::move(a));
}

void buildWInit(CardFields& c, ModelSpec& s) {
    WInitSpec w;
    w.actuator = intField(c, 0);
    w.omega0 = realBlank(c, 1);
    w.src = c.origin();
    s.winit.push_back(std::move(w));
}

// §6 CONNECT: A<id> is never a FROM; S and F are never a TO.
void buildConnect(CardFields& c, ModelSpec& s) {
    ConnectSpec k;
    std::optional<SignalName> from = signal(c, 0, "FROM", "SFCU");
    std::optional<SignalName> to = signal(c, 1, "TO", "ACU");
    if (from) k.from = *from;
    if (to) k.to = *to;
    k.gain = realBlank(c, 2, 1.0);
    k.src = c.origin();
    s.connects.push_back(std::move(k));
}

// Reads `count` reals packed from field 6 (the first continuation); the
// fields given (up to the last non-blank one) must be exactly `count`.
std::vector<double> packedReals(CardFields& c, int count, std::string_view what,
                                const std::function<std::string(int)>& name) {
    int last = c.lastNonBlank();
    int given = last >= 6 ? last - 5 : 0;
    std::vector<double> values;
    if (given != count) {
        int extra = 6 + count;
        while (given > count && c.blank(extra)) ++extra;
        SourceLoc at = given > count ? c.loc(extra) : c.card().loc;
        c.diags().error(at, fmt::format("{}: expected {} {} on continuation lines, got {}",
                                        c.label(), count, what, given), c.subject(given > count ? extra : -1));
        return values;
    }
    for (int k = 0; k < count; ++k) values.push_back(realOrBlank(c, 6 + k, name(k)));
    return values;
}

// §6 TF / ZTF: NNUM+1 numerator then NDEN+1 denominator coefficients.
void transferFunction(CardFields& c, TFSpec& tf) {
    tf.id = intField(c, 0);
    tf.nnum = intOrBlank(c, 1);
    tf.nden = intOrBlank(c, 2);
    if (tf.nnum < 0) c.fieldError(1, "NNUM", fmt::format("expected a degree >= 0, got \"{}\"", c.raw(1)));
    if (tf.nden < 0) c.fieldError(2, "NDEN", fmt::format("expected a degree >= 0, got \"{}\"", c.raw(2)));
    if (tf.nnum < 0 || tf.nden < 0) return;
    if (tf.nden > kMaxTFDegree) {   // checked before any count is formed from it
        c.fieldError(2, "NDEN", fmt::format("expected a degree of at most {}, got {}", kMaxTFDegree, c.raw(2)));
        return;
    }
    if (tf.nnum > tf.nden)
        c.fieldError(1, "NNUM", fmt::format("the numerator degree {} exceeds the denominator degree {}", tf.nnum, tf.nden));
    int nn = tf.nnum + 1, nd = tf.nden + 1;
    std::vector<double> coef = packedReals(
        c, nn + nd, fmt::format("coefficients (NNUM+1 = {} numerator, NDEN+1 = {} denominator)", nn, nd),
        [nn](int k) { return k < nn ? fmt::format("NUM({})", k + 1) : fmt::format("DEN({})", k - nn + 1); });
    if (coef.empty()) return;
    tf.num.assign(coef.begin(), coef.begin() + nn);
    tf.den.assign(coef.begin() + nn, coef.end());
    if (tf.den[0] == 0) c.fieldError(6 + nn, "DEN(1)", "the leading denominator coefficient must not be 0");
}

void buildTF(CardFields& c, ModelSpec& s) {
    TFSpec tf;
    transferFunction(c, tf);
    tf.src = c.origin();
    s.tfs.push_back(std::move(tf));
}

void buildZTF(CardFields& c, ModelSpec& s) {
    TFSpec tf;
    tf.discrete = true;
    tf.period = real(c, 3, "PERIOD");
    if (!c.blank(3) && tf.period <= 0 && c.errors() == 0)
        c.fieldError(3, "PERIOD", fmt::format("expected a sample period > 0, got \"{}\"", c.raw(3)));
    transferFunction(c, tf);
    tf.src = c.origin();
    s.tfs.push_back(std::move(tf));
}

// §6 SS: A (NX×NX), B (NX×NU), C (NY×NX), D (NY×NU), row by row, packed.
void buildSS(CardFields& c, ModelSpec& s) {
    SSSpec m;
    m.id = intField(c, 0);
    m.nx = intOrBlank(c, 1);
    m.nu = intOrBlank(c, 2);
    m.ny = intOrBlank(c, 3);
    m.period = realBlank(c, 4);
    bool sizesOk = true;
    const int sizes[] = {m.nx, m.nu, m.ny};
    for (int i = 1; i <= 3; ++i) {
        if (sizes[i - 1] >= 0 && sizes[i - 1] <= kMaxSSSize) continue;
        c.fieldError(i, fieldName(*c.def(), i),
                     sizes[i - 1] < 0 ? fmt::format("expected a size >= 0, got \"{}\"", c.raw(i))
                                      : fmt::format("expected a size of at most {}, got {}", kMaxSSSize, c.raw(i)));
        sizesOk = false;
    }
    if (m.period < 0) c.fieldError(4, "PERIOD", fmt::format("expected 0 (continuous) or a sample period > 0, got \"{}\"", c.raw(4)));
    if (sizesOk) {
        int na = m.nx * m.nx, nb = m.nx * m.nu, nc = m.ny * m.nx, nd = m.ny * m.nu;
        int nx = m.nx, nu = m.nu;
        auto name = [=](int k) {
            auto rc = [](const char* mat, int idx, int cols) { return fmt::format("{}({},{})", mat, idx / cols + 1, idx % cols + 1); };
            if (k < na) return rc("A", k, nx);
            if (k < na + nb) return rc("B", k - na, nu);
            if (k < na + nb + nc) return rc("C", k - na - nb, nx);
            return rc("D", k - na - nb - nc, nu);
        };
        std::vector<double> v = packedReals(
            c, na + nb + nc + nd,
            fmt::format("matrix entries (A {}, B {}, C {}, D {})", na, nb, nc, nd), name);
        if (!v.empty()) {
            auto take = [&](std::vector<double>& out, int from, int n) { out.assign(v.begin() + from, v.begin() + from + n); };
            take(m.a, 0, na);
            take(m.b, na, nb);
            take(m.c, na + nb, nc);
            take(m.d, na + nb + nc, nd);
        }
    }
    m.src = c.origin();
    s.ss.push_back(std::move(m));
}

void buildSum(CardFields& c, ModelSpec& s) {
    SumSpec m;
    m.id = intField(c, 0);
    m.src = c.origin();
    s.sums.push_back(std::move(m));
}

void buildLimit(CardFields& c, ModelSpec& s) {
    LimitSpec m;
    m.id = intField(c, 0);
    m.lower = realBlank(c, 1);
    m.upper = realBlank(c, 2);
    m.src = c.origin();
    s.limits.push_back(std::move(m));
}

void buildUser(CardFields& c, ModelSpec& s) {
    UserSpec u;
    u.id = intField(c, 0);
    u.nin = intOrBlank(c, 1);
    u.nout = intOrBlank(c, 2);
    u.nstate = intOrBlank(c, 3);
    u.period = realBlank(c, 4);
    u.feedthru = intOrBlank(c, 5);
    const int counts[] = {u.nin, u.nout, u.nstate};
    for (int i = 1; i <= 3; ++i)
        if (counts[i - 1] < 0)
            c.fieldError(i, fieldName(*c.def(), i), fmt::format("expected a count >= 0, got \"{}\"", c.raw(i)));
        else if (counts[i - 1] > kMaxUserSize)
            c.fieldError(i, fieldName(*c.def(), i), fmt::format("expected a count of at most {}, got {}", kMaxUserSize, c.raw(i)));
    if (u.feedthru != 0 && u.feedthru != 1)
        c.fieldError(5, "FEEDTHRU", fmt::format("expected 0 or 1, got \"{}\"", c.raw(5)));
    u.src = c.origin();
    s.users.push_back(std::move(u));
}

void buildUserPar(CardFields& c, ModelSpec& s) {
    UserParSpec u;
    u.id = intField(c, 0);
    int last = c.lastNonBlank();
    for (int i = 1; i <= last; ++i) u.params.push_back(realOrBlank(c, i, fmt::format("P{}", i)));
    u.src = c.origin();
    s.userpars.push_back(std::move(u));
}

// §7 run control.
void buildInteg(CardFields& c, ModelSpec& s) {
    IntegSpec g;
    int m = keywordOrBlank(c, 0, 2);
    g.method = m < 0 ? IntegMethod::RK8PD : static_cast<IntegMethod>(m);
    g.step = realOrNone(c, 1, "STEP");
    g.reltol = realBlank(c, 2, 1e-8);
    g.abstol = realBlank(c, 3, 1e-10);
    g.src = c.origin();
    s.integ = std::move(g);
}

void buildTime(CardFields& c, ModelSpec& s) {
    TimeSpec t;
    t.t0 = realBlank(c, 0);
    t.tf = realBlank(c, 1);
    t.printdt = realBlank(c, 2);
    t.src = c.origin();
    s.time = std::move(t);
}

void buildOutput(CardFields& c, ModelSpec& s) {
    for (int i = 0; i < 6 && i < c.size(); ++i) {
        std::optional<std::string> name = textOrBlank(c, i, fieldName(*c.def(), i));
        if (name) s.outputs.push_back({*name, c.loc(i), c.origin().card});
    }
}

void buildLinear(CardFields& c, ModelSpec& s) {
    LinearSpec l;
    l.tlin = realBlank(c, 0);
    l.delta = realBlank(c, 1, 1e-6);
    l.mode = keywordOrBlank(c, 2, 0) == 1 ? LinearMode::Closed : LinearMode::Open;
    l.src = c.origin();
    s.linear = std::move(l);
}

// FREQRESP INPUT OUTPUT FMIN FMAX NPTS (extension): log-spaced points in Hz.
void buildFreqResp(CardFields& c, ModelSpec& s) {
    FreqRespSpec f;
    std::optional<SignalName> in = signal(c, 0, "INPUT", "A");
    std::optional<SignalName> out = signal(c, 1, "OUTPUT", "S");
    if (in) f.input = *in;
    if (out) f.output = *out;
    f.fmin = real(c, 2, "FMIN");
    f.fmax = real(c, 3, "FMAX");
    f.npts = intOrBlank(c, 4, 50);
    if (f.fmin <= 0) c.fieldError(2, "FMIN", fmt::format("expected a frequency > 0 Hz, got {}", c.raw(2)));
    if (f.fmax <= f.fmin) c.fieldError(3, "FMAX", fmt::format("expected a frequency above FMIN, got {}", c.raw(3)));
    if (f.npts < 2 || f.npts > 10000) c.fieldError(4, "NPTS", fmt::format("expected 2 to 10000 points, got {}", c.raw(4)));
    f.src = c.origin();
    s.freqresp.push_back(std::move(f));
}

// GSTIFF BODY LOAD NODE I J VALUE (extension): one entry (I, J) = (J, I) of the
// modal geometric stiffness of a FLEX body for one unit load. NODE names the node
// of a point load (FX…MZ) and is blank for the inertia loads (AX…WZX).
void buildGStiff(CardFields& c, ModelSpec& s) {
    GStiffSpec g;
    g.body = intField(c, 0);
    const int load = keyword(c, 1);
    if (load >= 0) g.load = static_cast<GsLoad>(load);
    if (load >= 0 && isPointLoad(g.load)) {
        g.node = intField(c, 2);
    } else if (load >= 0) {
        mustBeBlank(c, 2, "NODE", "an inertia load (AX…WZX) acts on the whole body, not at a node");
    }
    g.i = intField(c, 3);
    g.j = intField(c, 4);
    g.value = realField(c, 5);
    g.src = c.origin();
    s.gstiff.push_back(std::move(g));
}

// GEOMSTIF BODY STATE (extension): geometric stiffness of the body on or off.
void buildGeomStif(CardFields& c, ModelSpec& s) {
    GeomStiffSpec g;
    g.body = intField(c, 0);
    g.on = keyword(c, 1) != 1;
    g.src = c.origin();
    s.geomstif.push_back(std::move(g));
}

// Extensions (manual/deck-reference.md §9): sensor noise, quantization, lag;
// on/off jet logic. What refers to other cards is checked in validate.
void positive(CardFields& c, int i, double v, const char* what) {
    if (!c.blank(i) && !(v > 0)) c.fieldError(i, fieldName(*c.def(), i), fmt::format("expected {} > 0, got {}", what, c.raw(i)));
}

void notNegative(CardFields& c, int i, double v, const char* what) {
    if (!c.blank(i) && v < 0) c.fieldError(i, fieldName(*c.def(), i), fmt::format("expected {} >= 0, got {}", what, c.raw(i)));
}

void buildSNoise(CardFields& c, ModelSpec& s) {
    SNoiseSpec n;
    n.sensor = intField(c, 0);
    n.sigma = realField(c, 1);
    n.seed = intOrBlank(c, 2);
    n.dt = realField(c, 3);
    notNegative(c, 1, n.sigma, "a standard deviation");
    if (n.seed < 0) c.fieldError(2, "SEED", fmt::format("expected an integer >= 0, got {}", c.raw(2)));
    positive(c, 3, n.dt, "a hold interval in s");
    n.src = c.origin();
    s.snoise.push_back(std::move(n));
}

void buildSQuant(CardFields& c, ModelSpec& s) {
    SQuantSpec q;
    q.sensor = intField(c, 0);
    q.step = realField(c, 1);
    positive(c, 1, q.step, "a resolution");
    q.src = c.origin();
    s.squant.push_back(std::move(q));
}

void buildSLag(CardFields& c, ModelSpec& s) {
    SLagSpec l;
    l.sensor = intField(c, 0);
    l.tau = realField(c, 1);
    positive(c, 1, l.tau, "a time constant in s");
    l.settled = keywordOrBlank(c, 2, 0) == 1;
    l.src = c.origin();
    s.slag.push_back(std::move(l));
}

void buildJetLogic(CardFields& c, ModelSpec& s) {
    JetLogicSpec j;
    j.actuator = intField(c, 0);
    j.thresh = realField(c, 1);
    j.hyst = realBlank(c, 2);
    j.minon = realBlank(c, 3);
    j.period = realField(c, 4);
    positive(c, 1, j.thresh, "a threshold");
    notNegative(c, 2, j.hyst, "a hysteresis");
    if (j.hyst > j.thresh && j.thresh > 0)
        c.fieldError(2, "HYST", fmt::format("expected a hysteresis no larger than THRESH, got {}", c.raw(2)));
    notNegative(c, 3, j.minon, "a minimum on-time");
    positive(c, 4, j.period, "a sample interval in s");
    j.src = c.origin();
    s.jetlogic.push_back(std::move(j));
}

using CardBuilder = void (*)(CardFields&, ModelSpec&);

const std::map<std::string, CardBuilder>& builders() {
    static const std::map<std::string, CardBuilder> table = {
        {"BODY", buildBody}, {"NODE", buildNode}, {"MODE", buildMode}, {"MSTIFF", buildMStiff},
        {"SHAPE", buildShape}, {"HINGE", buildHinge}, {"HROT", buildHRot}, {"HTRAN", buildHTran},
        {"HFRAME", buildHFrame}, {"HPOINT", buildHPoint}, {"HSPRING", buildHSpring},
        {"HINIT", buildHInit}, {"HQUAT", buildHQuat}, {"HPRESC", buildHPresc}, {"MINIT", buildMInit},
        {"GRAVITY", buildGravity}, {"SPRING", buildSpring}, {"BUSHING", buildBushing},
        {"FUNC", buildFunc}, {"SENSOR", buildSensor}, {"ACTUATOR", buildActuator},
        {"WINIT", buildWInit}, {"CONNECT", buildConnect}, {"TF", buildTF}, {"ZTF", buildZTF},
        {"SS", buildSS}, {"SUM", buildSum}, {"LIMIT", buildLimit}, {"USER", buildUser},
        {"USERPAR", buildUserPar}, {"INTEG", buildInteg}, {"TIME", buildTime},
        {"OUTPUT", buildOutput}, {"LINEAR", buildLinear}, {"FREQRESP", buildFreqResp},
        {"GSTIFF", buildGStiff}, {"GEOMSTIF", buildGeomStif},
        {"SNOISE", buildSNoise}, {"SQUANT", buildSQuant}, {"SLAG", buildSLag}, {"JETLOGIC", buildJetLogic},
    };
    return table;
}

// Fields past the card's last field, and slots it does not use, must be blank.
void checkExtraFields(CardFields& c) {
    const CardDef& def = *c.def();
    int nfields = static_cast<int>(def.fields.size());
    for (int i = 0; i < c.size(); ++i) {
        if (c.blank(i)) continue;
        if (i < nfields && def.fields[i].kind == FieldKind::Unused) {
            c.fieldError(i, def.fields[i].name, fmt::format("not used by {}, expected a blank field, got \"{}\"",
                                                            def.name, c.raw(i)));
        } else if (i >= nfields && def.tail == FieldKind::Unused) {
            c.diags().error(c.loc(i), fmt::format("{}: too many fields: {} has {} field{}, got \"{}\" in field {}",
                                                  c.label(), def.name, nfields, nfields == 1 ? "" : "s", c.raw(i), i + 1), c.subject(i));
        }
    }
}

// USERLIB text: "ID path symbol", path relative to the folder of the card's file.
void buildUserLib(const Deck& deck, const Card& card, ModelSpec& s, Diagnostics& diags) {
    std::istringstream in(card.text);
    std::vector<std::string> words;
    for (std::string w; in >> w;) words.push_back(w);
    if (words.size() != 3) {
        diags.error(card.textLoc, fmt::format("USERLIB: expected \"ID path symbol\", got \"{}\"", card.text), {"USERLIB", "", -1});
        return;
    }
    UserLibSpec u;
    std::optional<int> id = parseInteger(words[0]);
    if (!id) {
        diags.error(card.textLoc, fmt::format("USERLIB field ID: expected an integer, got \"{}\"", words[0]), {"USERLIB", "", 0});
        return;
    }
    u.id = *id;
    fs::path p(words[1]);
    if (p.is_relative()) p = fs::path(deck.files[card.file].path).parent_path() / p;
    u.path = p.lexically_normal().string();
    u.symbol = words[2];
    u.src.card = card.loc;
    u.src.fields.push_back(card.textLoc);
    u.src.cardName = "USERLIB";
    u.src.key = words[0];
    s.userlibs.push_back(std::move(u));
}

// One card into the spec: TITLE, USERLIB, or the builder of its name.
void buildCard(const Deck& deck, const Card& card, ModelSpec& spec, Diagnostics& diags) {
    if (card.name == "TITLE") {
        spec.title = card.text;
        spec.titleLoc = card.loc;
        return;
    }
    if (card.name == "USERLIB") {
        buildUserLib(deck, card, spec, diags);
        return;
    }
    const CardDef* def = findCardDef(card.name);
    auto b = builders().find(card.name);
    if (!def || b == builders().end()) {
        std::vector<std::string> known{"TITLE", "INCLUDE", "USERLIB"};
        for (const auto& [name, builder] : builders()) known.push_back(name);
        if (isCampaignCard(card.name))
            diags.error(card.loc, fmt::format("{} is a campaign card (deck reference section 10): this file is a campaign; "
                                              "run treetops campaign generate FILE -o DIR, then treetops campaign run DIR",
                                              card.name), {card.name, "", -1});
        else
            diags.error(card.loc, fmt::format("unknown card \"{}\"{}", card.name, didYouMean(card.name, known)),
                        {card.name, "", -1});
        return;
    }
    CardFields fields(card, def, diags);
    checkExtraFields(fields);
    b->second(fields, spec);
}

// Cards refused by a field error stay in the spec with the defaults of their bad
// fields (so that what refers to them still finds them), except the cards whose
// entries have a structure their fields size (lists, matrices, tables, signal
// names): those leave the spec, so that the cross-card checks never see a half-built one.
void dropRefused(ModelSpec& s, const std::set<std::pair<std::string, int>>& refused) {
    if (refused.empty()) return;
    auto isRefused = [&](const SourceLoc& at) { return refused.count({at.file, at.line}) > 0; };
    auto list = [&](auto& v) { std::erase_if(v, [&](const auto& x) { return isRefused(x.src.card); }); };
    list(s.funcs); list(s.tfs); list(s.ss); list(s.sums); list(s.limits); list(s.users); list(s.userpars);
    list(s.userlibs); list(s.connects); list(s.freqresp); list(s.gstiff);
    std::erase_if(s.outputs, [&](const OutputSpec& o) { return isRefused(o.card); });
}

}  // namespace

ModelSpec buildSpec(const Deck& deck, Diagnostics& diags) {
    ModelSpec spec;
    if (!deck.files.empty()) {
        spec.topFile = {deck.files[0].path, 1, 1};
        spec.deckDir = fs::path(deck.files[0].path).parent_path().string();
    }
    // §1: TITLE, GRAVITY, INTEG, TIME and LINEAR appear at most once.
    std::map<std::string, SourceLoc> once;
    for (const char* n : {"TITLE", "GRAVITY", "INTEG", "TIME", "LINEAR"}) once[n] = {};
    // Cards with a field error (dropRefused says what becomes of them).
    std::set<std::pair<std::string, int>> refused;
    for (const Card& card : deck.cards) {
        auto o = once.find(card.name);
        if (o != once.end()) {
            if (o->second.line != 0) {
                diags.error(card.loc, fmt::format("second {} card: {} appears at most once (the first is at {}:{})",
                                                  card.name, card.name, o->second.file, o->second.line), {card.name, "", -1});
                // its fields are still checked, into a spec that is thrown away
                ModelSpec scratch;
                scratch.topFile = spec.topFile;
                scratch.deckDir = spec.deckDir;
                if (!card.bad) buildCard(deck, card, scratch, diags);
                continue;
            }
            o->second = card.loc;
        }
        if (card.name == "INCLUDE") continue;
        if (card.bad) {
            // its line was refused (a TAB, a control character, a long line): read
            // what it says anyway, quietly, so that the cards it defines exist
            Diagnostics quiet;
            buildCard(deck, card, spec, quiet);
            refused.insert({card.loc.file, card.loc.line});
            continue;
        }
        const int errorsBefore = diags.errorCount();
        buildCard(deck, card, spec, diags);
        if (diags.errorCount() > errorsBefore) refused.insert({card.loc.file, card.loc.line});
    }
    dropRefused(spec, refused);
    spec.topRead = !deck.files.empty() && !deck.files[0].canonical.empty();
    if (spec.topRead && once["TIME"].line == 0)
        diags.error(spec.topFile, "missing TIME card (TIME T0 TF PRINTDT is required)");
    return spec;
}

}  // namespace tt
