#include "core/catalogue.hpp"
#include <fmt/format.h>
#include "deck/cards.hpp"
#include "util/format.hpp"

namespace tt::setup {
namespace {

constexpr Kind I = Kind::Int;
constexpr Kind R = Kind::Real;
constexpr Kind K = Kind::Keyword;
constexpr Kind F = Kind::Ref;

FieldInfo id(const char* meaning) { return {.name = "ID", .meaning = meaning, .kind = I, .dflt = "", .min = 1}; }
FieldInfo ref(const char* name, const char* meaning, Ref r, int of = -1) {
    return {.name = name, .meaning = meaning, .kind = F, .dflt = "", .ref = r, .refField = of};
}
FieldInfo real(const char* name, const char* meaning, const char* unit, const char* dflt = "0") {
    return {.name = name, .meaning = meaning, .unit = unit, .kind = R, .dflt = dflt};
}
FieldInfo nonneg(const char* name, const char* meaning, const char* unit, const char* dflt = "0") {
    return {.name = name, .meaning = meaning, .unit = unit, .kind = R, .dflt = dflt, .min = 0};
}
FieldInfo kw(const char* name, const char* meaning, std::vector<std::string> choices, const char* dflt = "") {
    return {.name = name, .meaning = meaning, .kind = K, .choices = std::move(choices), .dflt = dflt};
}
// The allowed values of a keyword field, from the card table (deck/cards.hpp).
std::vector<std::string> choicesOf(const char* card, const char* field) {
    std::vector<std::string> names;
    for (const Choice& c : findFieldDef(card, field)->choices) names.push_back(c.name);
    return names;
}
std::vector<FieldInfo> inertia(const char* of) {
    std::vector<FieldInfo> v;
    for (const char* n : {"IXX", "IYY", "IZZ"}) v.push_back(nonneg(n, of, "kg*m^2"));
    for (const char* n : {"IXY", "IXZ", "IYZ"}) v.push_back(real(n, of, "kg*m^2"));
    return v;
}
std::vector<FieldInfo> cat(std::vector<FieldInfo> a, const std::vector<FieldInfo>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
}
std::vector<FieldInfo> axis(const char* of) {
    return {real("AX", of, ""), real("AY", of, ""), real("AZ", of, "")};
}

std::vector<CardInfo> build() {
    FieldInfo coef = real("COEF", "coefficient", "", "");
    return {
        {"TITLE", "run title, printed on every output", Section::Title, {}, {}, true},
        {"BODY", "a body: RIGID with mass properties, or FLEX (data from NODE/MODE/SHAPE cards)", Section::Bodies,
         cat({id("body ID"), kw("TYPE", "body type", choicesOf("BODY", "TYPE")),
              nonneg("MASS", "mass of the body (blank for FLEX)", "kg", ""),
              real("CMX", "centre of mass from the body origin, x", "m"),
              real("CMY", "centre of mass from the body origin, y", "m"),
              real("CMZ", "centre of mass from the body origin, z", "m")},
             inertia("inertia about the centre of mass"))},
        {"INCLUDE", "reads another deck file in its place (path relative to this deck)", Section::Bodies, {}, {}, true},
        {"NODE", "a point of a body (undeformed position, body frame)", Section::Nodes,
         cat({ref("BODY", "body the node belongs to (0 = inertial frame)", Ref::BodyOrZero),
              {.name = "NODE", .meaning = "node number", .kind = I, .dflt = "", .min = 1},
              real("X", "position x", "m"), real("Y", "position y", "m"), real("Z", "position z", "m"),
              nonneg("MASS", "lumped mass (FLEX bodies only)", "kg")},
             inertia("lumped inertia about the node (FLEX bodies only)"))},
        {"MODE", "a mode of a FLEX body", Section::Nodes,
         {ref("BODY", "FLEX body", Ref::FlexBody), {.name = "MODE", .meaning = "mode number", .kind = I, .dflt = "", .min = 1},
          {.name = "FREQ", .meaning = "natural frequency", .unit = "Hz", .kind = R, .dflt = "", .min = 0, .minOpen = true},
          nonneg("ZETA", "damping ratio", "")}},
        {"MSTIFF", "entry of a full modal stiffness and damping matrix", Section::Nodes,
         {ref("BODY", "FLEX body", Ref::FlexBody), ref("I", "row mode", Ref::Mode, 0), ref("J", "column mode", Ref::Mode, 0),
          real("K", "modal stiffness", ""), real("C", "modal damping", "")}},
        {"SHAPE", "mode shape at a node (body frame)", Section::Nodes,
         {ref("BODY", "FLEX body", Ref::FlexBody), ref("MODE", "mode", Ref::Mode, 0), ref("NODE", "node", Ref::Node, 0),
          real("UX", "translation x", "m"), real("UY", "translation y", "m"), real("UZ", "translation z", "m"),
          real("RX", "rotation x", "rad"), real("RY", "rotation y", "rad"), real("RZ", "rotation z", "rad")}},
        {"HINGE", "the hinge joining a body to its parent", Section::Hinges,
         {ref("ID", "body whose hinge this is", Ref::Body), ref("PARENT", "parent body (0 = inertial frame)", Ref::BodyOrZero),
          ref("PNODE", "node of the parent where the hinge sits (0 = its origin)", Ref::Node, 1),
          kw("TYPE", "hinge type", choicesOf("HINGE", "TYPE"), "GIMBAL")}},
        {"HROT", "one rotational DOF of a GIMBAL hinge (axis in the rotated frame)", Section::Hinges,
         cat({ref("ID", "hinge", Ref::Hinge)}, axis("rotation axis, need not be unit"))},
        {"HTRAN", "one translational DOF (axis fixed in the hinge frame)", Section::Hinges,
         cat({ref("ID", "hinge", Ref::Hinge)}, axis("translation axis, need not be unit"))},
        {"HFRAME", "orientation of the hinge frame relative to the parent node frame", Section::Hinges,
         {ref("ID", "hinge", Ref::Hinge), real("PHI1", "rotation about x", "rad"), real("PHI2", "then about y", "rad"),
          real("PHI3", "then about z", "rad")}},
        {"HPOINT", "hinge point in N (PARENT 0 and PNODE 0 only)", Section::Hinges,
         {ref("ID", "hinge", Ref::Hinge), real("X", "x", "m"), real("Y", "y", "m"), real("Z", "z", "m")}},
        {"HSPRING", "spring and damper on one DOF", Section::Hinges,
         {ref("ID", "hinge", Ref::Hinge), ref("DOF", "DOF of the hinge", Ref::Dof, 0),
          nonneg("K", "stiffness", "N*m/rad or N/m"), nonneg("C", "damping", "N*m*s/rad or N*s/m"),
          real("Q0", "unstretched coordinate", "rad or m")}},
        {"HINIT", "initial coordinate and rate of one DOF", Section::Hinges,
         {ref("ID", "hinge", Ref::Hinge), ref("DOF", "DOF of the hinge", Ref::Dof, 0),
          real("Q0", "initial coordinate", "rad or m"), real("U0", "initial rate", "rad/s or m/s")}},
        {"HQUAT", "initial orientation of a SPHERE hinge (Euler parameters)", Section::Hinges,
         {ref("ID", "hinge", Ref::Hinge), real("E0", "scalar part", "", "1"), real("E1", "e1", ""), real("E2", "e2", ""),
          real("E3", "e3", "")}},
        {"HPRESC", "prescribed motion of one DOF", Section::Hinges,
         {ref("ID", "hinge", Ref::Hinge), ref("DOF", "DOF of the hinge", Ref::Dof, 0),
          kw("MODE", "POS: the function is the coordinate; RATE: the function is the rate", choicesOf("HPRESC", "MODE")),
          ref("FUNC", "function generator", Ref::Func)}},
        {"MINIT", "initial modal coordinate and rate", Section::Hinges,
         {ref("BODY", "FLEX body", Ref::FlexBody), ref("MODE", "mode", Ref::Mode, 0), real("ETA0", "initial coordinate", ""),
          real("ETAD0", "initial rate", "1/s")}},
        {"GRAVITY", "uniform gravity, components in N", Section::Hinges,
         {real("GX", "gravity x", "m/s^2"), real("GY", "gravity y", "m/s^2"), real("GZ", "gravity z", "m/s^2")}},
        {"SPRING", "point-to-point spring-damper between two nodes", Section::Connections,
         {id("spring ID"), ref("BODY1", "first body", Ref::BodyOrZero), ref("NODE1", "node of the first body", Ref::Node, 1),
          ref("BODY2", "second body", Ref::BodyOrZero), ref("NODE2", "node of the second body", Ref::Node, 3),
          nonneg("K", "stiffness", "N/m"), nonneg("C", "damping", "N*s/m"),
          nonneg("L0", "free length (blank = initial distance)", "m", "initial distance")}},
        {"BUSHING", "six-axis spring-damper between two node frames", Section::Connections,
         {id("bushing ID"), ref("BODY1", "first body", Ref::BodyOrZero), ref("NODE1", "node of the first body", Ref::Node, 1),
          ref("BODY2", "second body", Ref::BodyOrZero), ref("NODE2", "node of the second body", Ref::Node, 3),
          {.name = "6", .meaning = "unused", .kind = I},
          nonneg("KX", "stiffness x", "N/m"), nonneg("KY", "stiffness y", "N/m"), nonneg("KZ", "stiffness z", "N/m"),
          nonneg("KRX", "rotational stiffness x", "N*m/rad"), nonneg("KRY", "rotational stiffness y", "N*m/rad"),
          nonneg("KRZ", "rotational stiffness z", "N*m/rad"),
          nonneg("CX", "damping x", "N*s/m"), nonneg("CY", "damping y", "N*s/m"), nonneg("CZ", "damping z", "N*s/m"),
          nonneg("CRX", "rotational damping x", "N*m*s/rad"), nonneg("CRY", "rotational damping y", "N*m*s/rad"),
          nonneg("CRZ", "rotational damping z", "N*m*s/rad")}},
        {"FUNC", "function generator, output signal F<id>", Section::Functions,
         {id("function ID"), kw("TYPE", "function type", choicesOf("FUNC", "TYPE")),
          real("P1", "parameter 1", ""), real("P2", "parameter 2", ""), real("P3", "parameter 3", ""),
          real("P4", "parameter 4", "")}, real("P", "TABLE point t or v", "")},
        {"SENSOR", "sensor, output signal S<id> = GAIN*measurement + BIAS", Section::Sensors,
         cat({id("sensor ID"), kw("TYPE", "sensor type", choicesOf("SENSOR", "TYPE")), ref("BODY", "body (TACH/POT: hinge)", Ref::BodyOrZero),
              ref("NODE", "node (TACH/POT: DOF)", Ref::Node, 2), ref("RBODY", "reference body (POS/VEL)", Ref::BodyOrZero),
              ref("RNODE", "reference node (POS/VEL)", Ref::Node, 4)},
             cat(axis("measuring axis"), {real("GAIN", "gain", "", "1"), real("BIAS", "bias", "")}))},
        {"ACTUATOR", "actuator, command input A<id>", Section::Actuators,
         cat({id("actuator ID"), kw("TYPE", "actuator type", choicesOf("ACTUATOR", "TYPE")), ref("BODY", "body (TMOTOR: hinge)", Ref::BodyOrZero),
              ref("NODE", "node (TMOTOR: DOF)", Ref::Node, 2), ref("RBODY", "second body (HYDR)", Ref::BodyOrZero),
              ref("RNODE", "second node (HYDR)", Ref::Node, 4)},
             cat(axis("axis"), {real("GAIN", "gain", "", "1"), nonneg("LIMIT", "output limit (0 = none)", ""),
                                nonneg("PARAM", "HYDR lag time constant (s) or WHEEL spin inertia (kg*m^2)", "")}))},
        {"WINIT", "initial spin rate of a WHEEL", Section::Actuators,
         {ref("ID", "WHEEL actuator", Ref::Actuator), real("OMEGA0", "initial spin rate", "rad/s")}},
        {"TF", "continuous transfer function block C<id>", Section::Controller,
         {id("block ID"), {.name = "NNUM", .meaning = "numerator degree (<= NDEN)", .kind = I, .min = 0},
          {.name = "NDEN", .meaning = "denominator degree", .kind = I, .min = 0}}, coef},
        {"ZTF", "discrete transfer function block C<id>", Section::Controller,
         {id("block ID"), {.name = "NNUM", .meaning = "numerator degree (<= NDEN)", .kind = I, .min = 0},
          {.name = "NDEN", .meaning = "denominator degree", .kind = I, .min = 0},
          {.name = "PERIOD", .meaning = "sample period", .unit = "s", .kind = R, .dflt = "", .min = 0, .minOpen = true}},
         coef},
        {"SS", "state-space block C<id>", Section::Controller,
         {id("block ID"), {.name = "NX", .meaning = "states", .kind = I, .dflt = "", .min = 0},
          {.name = "NU", .meaning = "inputs", .kind = I, .dflt = "", .min = 1},
          {.name = "NY", .meaning = "outputs", .kind = I, .dflt = "", .min = 1},
          nonneg("PERIOD", "sample period (0 = continuous)", "s")}, coef},
        {"SUM", "summing junction C<id>", Section::Controller, {id("block ID")}},
        {"LIMIT", "saturation block C<id>", Section::Controller,
         {id("block ID"), real("LOWER", "lower bound", ""), real("UPPER", "upper bound", "")}},
        {"USER", "user controller U<id> from a shared library", Section::Controller,
         {id("user block ID"), {.name = "NIN", .meaning = "inputs", .kind = I, .min = 0},
          {.name = "NOUT", .meaning = "outputs", .kind = I, .min = 0}, {.name = "NSTATE", .meaning = "states", .kind = I, .min = 0},
          nonneg("PERIOD", "sample period (0 = continuous)", "s"),
          {.name = "FEEDTHRU", .meaning = "1 when outputs depend directly on inputs", .kind = I, .min = 0, .max = 1}}},
        {"USERPAR", "real parameters of a USER block", Section::Controller, {ref("ID", "USER block", Ref::User)},
         real("P", "parameter", "")},
        {"USERLIB", "library of a USER block: ID path symbol", Section::Controller, {}, {}, true},
        {"CONNECT", "adds GAIN*FROM to input TO", Section::Links,
         {ref("FROM", "signal (S<id>, F<id>, C<id>.<k>, U<id>.<k>)", Ref::Signal),
          ref("TO", "input (A<id>, C<id>.<k>, U<id>.<k>)", Ref::Input), real("GAIN", "gain", "", "1")}},
        {"INTEG", "integration method", Section::Run,
         {kw("METHOD", "RK4 fixed step; RKF45, RK8PD adaptive; MSBDF stiff", choicesOf("INTEG", "METHOD"), "RK8PD"),
          {.name = "STEP", .meaning = "(first) step", .unit = "s", .kind = R, .dflt = "PRINTDT/10", .min = 0, .minOpen = true},
          {.name = "RELTOL", .meaning = "relative tolerance", .kind = R, .dflt = "1e-8", .min = 0, .minOpen = true},
          {.name = "ABSTOL", .meaning = "absolute tolerance", .kind = R, .dflt = "1e-10", .min = 0, .minOpen = true}}},
        {"TIME", "start, end and print interval", Section::Run,
         {real("T0", "start time", "s"), real("TF", "end time", "s", ""),
          {.name = "PRINTDT", .meaning = "print interval", .unit = "s", .kind = R, .dflt = "", .min = 0, .minOpen = true}}},
        {"OUTPUT", "variables to print, in order", Section::Outputs, {},
         FieldInfo{.name = "NAME", .meaning = "output name (H1.Q1, B2.X, S3, ENERGY ...)", .kind = Kind::Text, .dflt = ""}},
        {"LINEAR", "linearization", Section::Linear,
         {real("TLIN", "time of linearization", "s"),
          {.name = "DELTA", .meaning = "relative perturbation", .kind = R, .dflt = "1e-6", .min = 0, .minOpen = true},
          kw("MODE", "OPEN plant or CLOSED loop", choicesOf("LINEAR", "MODE"), "OPEN")}},
        // Extensions (manual/deck-reference.md §9).
        {"GSTIFF", "entry (I, J) of a FLEX body's modal geometric stiffness for one unit load (treeflx --geometric)",
         Section::Nodes,
         {ref("BODY", "FLEX body", Ref::FlexBody),
          kw("LOAD", "unit load: AX..AZ acceleration, ALX..ALZ angular acceleration, WXX..WZX angular velocity "
                     "products (inertia loads), FX..FZ force, MX..MZ moment at NODE",
             choicesOf("GSTIFF", "LOAD")),
          {.name = "NODE", .meaning = "node of the point load (FX..MZ only)", .kind = F,
           .dflt = "blank (inertia loads)", .ref = Ref::Node, .refField = 0},
          ref("I", "row mode", Ref::Mode, 0), ref("J", "column mode", Ref::Mode, 0),
          real("VALUE", "generalized stiffness per unit load coefficient",
               "with unit modal mass: 1 for W.., 1/m for A.., 1 for AL.., 1/(kg*m) for F.., 1/(kg*m^2) for M..", "")},
         {}, false, true},
        {"GEOMSTIF", "geometric stiffness of a FLEX body with GSTIFF cards on or off", Section::Nodes,
         {ref("BODY", "FLEX body with GSTIFF cards", Ref::FlexBody),
          kw("STATE", "ON: the GSTIFF cards act; OFF: the conventional modal model, cards kept", choicesOf("GEOMSTIF", "STATE"))},
         {}, false, true},
        {"SNOISE", "white noise on a sensor's output, drawn every DT and held", Section::Sensors,
         {ref("ID", "sensor", Ref::Sensor), nonneg("SIGMA", "standard deviation of the noise", "output unit", ""),
          {.name = "SEED", .meaning = "seed of the noise stream (reproducible)", .kind = I, .min = 0},
          {.name = "DT", .meaning = "hold interval: a new value every DT", .unit = "s", .kind = R, .dflt = "", .min = 0,
           .minOpen = true}},
         {}, false, true},
        {"SQUANT", "quantization of a sensor's output to multiples of STEP", Section::Sensors,
         {ref("ID", "sensor", Ref::Sensor),
          {.name = "STEP", .meaning = "resolution", .unit = "output unit", .kind = R, .dflt = "", .min = 0, .minOpen = true}},
         {}, false, true},
        {"SLAG", "first-order lag (bandwidth) of a sensor's measurement", Section::Sensors,
         {ref("ID", "sensor", Ref::Sensor),
          {.name = "TAU", .meaning = "time constant", .unit = "s", .kind = R, .dflt = "", .min = 0, .minOpen = true},
          kw("START", "ZERO: the filter starts at 0; SETTLED: at the measurement at T0 (not ACCEL)", choicesOf("SLAG", "START"),
             "ZERO")},
         {}, false, true},
        {"JETLOGIC", "on/off logic of a JET: fires +-LIMIT above a threshold, sampled every PERIOD", Section::Actuators,
         {ref("ID", "JET actuator with a LIMIT (its thrust)", Ref::Actuator),
          {.name = "THRESH", .meaning = "firing threshold on GAIN*command", .kind = R, .dflt = "", .min = 0, .minOpen = true},
          nonneg("HYST", "hysteresis: a firing jet stays on while GAIN*command >= THRESH - HYST (at most THRESH)", ""),
          nonneg("MINON", "minimum on-time (rounded up to whole periods)", "s"),
          {.name = "PERIOD", .meaning = "sample interval of the logic", .unit = "s", .kind = R, .dflt = "", .min = 0,
           .minOpen = true}},
         {}, false, true},
        {"FREQRESP", "frequency response of the linear model from one input to one output", Section::Linear,
         {{.name = "INPUT", .meaning = "actuator command A<id>", .kind = Kind::Text, .dflt = ""},
          {.name = "OUTPUT", .meaning = "sensor output S<id>", .kind = Kind::Text, .dflt = ""},
          {.name = "FMIN", .meaning = "lowest frequency", .unit = "Hz", .kind = R, .dflt = "", .min = 0, .minOpen = true},
          {.name = "FMAX", .meaning = "highest frequency (> FMIN)", .unit = "Hz", .kind = R, .dflt = "", .min = 0,
           .minOpen = true},
          {.name = "NPTS", .meaning = "number of frequencies, log spaced", .kind = I, .dflt = "50", .min = 2, .max = 10000}},
         {}, false, true},
    };
}

}  // namespace

const std::vector<CardInfo>& catalogue() {
    static const std::vector<CardInfo> cards = build();
    return cards;
}

const CardInfo* cardInfo(std::string_view name) {
    for (const CardInfo& c : catalogue())
        if (name == c.name) return &c;
    return nullptr;
}

const FieldInfo* fieldInfo(const CardInfo& card, int i) {
    if (i < 0) return nullptr;
    if (i < static_cast<int>(card.fields.size())) return &card.fields[i];
    return card.tail ? &*card.tail : nullptr;
}

const char* sectionName(Section s) {
    static const char* names[] = {"title", "bodies", "nodes", "hinges", "connections", "functions", "sensors",
                                  "actuators", "controller", "links", "run", "outputs", "linear"};
    return names[static_cast<int>(s)];
}

const std::vector<Section>& sections() {
    static const std::vector<Section> all = {Section::Title, Section::Bodies, Section::Nodes, Section::Hinges,
        Section::Connections, Section::Functions, Section::Sensors, Section::Actuators, Section::Controller,
        Section::Links, Section::Run, Section::Outputs, Section::Linear};
    return all;
}

std::string choiceMeaning(std::string_view card, std::string_view field, std::string_view choice) {
    if (const FieldDef* f = findFieldDef(card, field))
        for (const Choice& c : f->choices)
            if (choice == c.name) return c.meaning;
    return "";
}

std::string helpLine(const FieldInfo& f, bool required) {
    std::string s = fmt::format("{}: {}", f.name, f.meaning);
    if (f.unit[0]) s += fmt::format(" ({})", f.unit);
    s += f.required() || required ? "; required" : fmt::format("; default {}", f.dflt);
    if (f.min) s += fmt::format("; {} {}", f.minOpen ? ">" : ">=", formatReal(*f.min));
    if (f.max) s += fmt::format("; <= {}", formatReal(*f.max));
    if (!f.choices.empty()) {
        s += "; one of";
        for (const std::string& c : f.choices) s += " " + c;
    }
    return s;
}

}  // namespace tt::setup
