#include "deck/cards.hpp"
#include "deck/document.hpp"
#include <array>

namespace tt {
namespace {

constexpr FieldKind I = FieldKind::Int;
constexpr FieldKind R = FieldKind::Real;
constexpr FieldKind T = FieldKind::Text;
constexpr FieldKind X = FieldKind::Unused;

// Field lists copied from the card tables of deck.md §3–7; a continuation
// line starts at field 6.
const std::vector<CardDef>& schema() {
    static const std::vector<CardDef> cards = {
        // §3 the tree
        {"BODY", {{"ID", I}, {"TYPE", T, {
                      {"RIGID", "a rigid body: MASS, centre of mass and inertia on the card"},
                      {"FLEX", "a flexible body: assumed modes from NODE, MODE and SHAPE cards (a beam, or treeflx)"}}},
                  {"MASS", R}, {"CMX", R}, {"CMY", R}, {"CMZ", R},
                  {"IXX", R}, {"IYY", R}, {"IZZ", R}, {"IXY", R}, {"IXZ", R}, {"IYZ", R}}, 1},
        {"NODE", {{"BODY", I}, {"NODE", I}, {"X", R}, {"Y", R}, {"Z", R}, {"MASS", R},
                  {"IXX", R}, {"IYY", R}, {"IZZ", R}, {"IXY", R}, {"IXZ", R}, {"IYZ", R}}, 2},
        {"MODE", {{"BODY", I}, {"MODE", I}, {"FREQ", R}, {"ZETA", R}}, 2},
        {"MSTIFF", {{"BODY", I}, {"I", I}, {"J", I}, {"K", R}, {"C", R}}, 3},
        {"SHAPE", {{"BODY", I}, {"MODE", I}, {"NODE", I}, {"UX", R}, {"UY", R}, {"UZ", R},
                   {"RX", R}, {"RY", R}, {"RZ", R}}, 3},
        {"HINGE", {{"ID", I}, {"PARENT", I}, {"PNODE", I}, {"TYPE", T, {
            {"GIMBAL", "0 to 3 rotations about HROT axes, the angles as coordinates (gimbal lock possible)"},
            {"SPHERE", "3 rotations, Euler parameters as coordinates: any attitude, no gimbal lock"}}}}, 1},
        {"HROT", {{"ID", I}, {"AX", R}, {"AY", R}, {"AZ", R}}, 1},
        {"HTRAN", {{"ID", I}, {"AX", R}, {"AY", R}, {"AZ", R}}, 1},
        {"HFRAME", {{"ID", I}, {"PHI1", R}, {"PHI2", R}, {"PHI3", R}}, 1},
        {"HPOINT", {{"ID", I}, {"X", R}, {"Y", R}, {"Z", R}}, 1},
        {"HSPRING", {{"ID", I}, {"DOF", I}, {"K", R}, {"C", R}, {"Q0", R}}, 2},
        {"HINIT", {{"ID", I}, {"DOF", I}, {"Q0", R}, {"U0", R}}, 2},
        {"HQUAT", {{"ID", I}, {"E0", R}, {"E1", R}, {"E2", R}, {"E3", R}}, 1},
        {"HPRESC", {{"ID", I}, {"DOF", I}, {"MODE", T, {
            {"POS", "the function is the coordinate (its rate and acceleration follow)"},
            {"RATE", "the function is the rate; the coordinate starts at HINIT Q0"}}}, {"FUNC", I}}, 2},
        {"MINIT", {{"BODY", I}, {"MODE", I}, {"ETA0", R}, {"ETAD0", R}}, 2},
        {"GRAVITY", {{"GX", R}, {"GY", R}, {"GZ", R}}, 0},
        // §4 connections
        {"SPRING", {{"ID", I}, {"BODY1", I}, {"NODE1", I}, {"BODY2", I}, {"NODE2", I}, {"K", R},
                    {"C", R}, {"L0", R}}, 1},
        {"BUSHING", {{"ID", I}, {"BODY1", I}, {"NODE1", I}, {"BODY2", I}, {"NODE2", I}, {"6", X},
                     {"KX", R}, {"KY", R}, {"KZ", R}, {"KRX", R}, {"KRY", R}, {"KRZ", R},
                     {"CX", R}, {"CY", R}, {"CZ", R}, {"CRX", R}, {"CRY", R}, {"CRZ", R}}, 1},
        // §5 functions, sensors, actuators
        {"FUNC", {{"ID", I}, {"TYPE", T, {
                      {"CONST", "VALUE for all t"},
                      {"STEP", "0 before T0, AMP after"},
                      {"RAMP", "SLOPE*(t - T0) from T0"},
                      {"SINE", "AMP*sin(2 pi FREQ (t - T0) + PHASE) from T0"},
                      {"PULSE", "AMP on [T0, T0 + WIDTH), 0 elsewhere"},
                      {"CYCLOID", "smooth rise from 0 at T0 to AMP at T0 + DURATION"},
                      {"TABLE", "points (t, v): a natural cubic spline through them, linear for 2 points"}}},
                  {"P1", R}, {"P2", R}, {"P3", R}, {"P4", R}}, 1, R},
        {"SENSOR", {{"ID", I}, {"TYPE", T, {
                        {"RGYRO", "rate gyro: inertial angular velocity of the node along the axis (rad/s)"},
                        {"IGYRO", "integrated rate: time integral of the rate, 0 at T0 (rad); the attitude angle of a "
                                  "SPHERE hinge, which has no angle coordinate"},
                        {"ACCEL", "accelerometer: specific force of the node along the axis (m/s^2)"},
                        {"POS", "position of the node relative to node RNODE of RBODY, along the axis (m)"},
                        {"VEL", "rate of the POS measurement (m/s)"},
                        {"TACH", "tachometer: rate of one DOF of a hinge (rad/s or m/s)"},
                        {"POT", "potentiometer: coordinate of one DOF of a hinge (rad or m); not a SPHERE rotation"}}},
                    {"BODY", I}, {"NODE", I}, {"RBODY", I}, {"RNODE", I},
                    {"AX", R}, {"AY", R}, {"AZ", R}, {"GAIN", R}, {"BIAS", R}}, 1},
        {"ACTUATOR", {{"ID", I}, {"TYPE", T, {
                          {"JET", "reaction jet: force along the axis at the node (N)"},
                          {"HYDR", "hydraulic cylinder: equal and opposite forces on two nodes, along the line between "
                                   "them (N)"},
                          {"WHEEL", "momentum wheel at the node, spin axis along the axis; PARAM its spin inertia (N*m)"},
                          {"TMOTOR", "torque motor on one DOF of a hinge, inside the hinge (N*m or N)"}}},
                      {"BODY", I}, {"NODE", I}, {"RBODY", I}, {"RNODE", I},
                      {"AX", R}, {"AY", R}, {"AZ", R}, {"GAIN", R}, {"LIMIT", R}, {"PARAM", R}}, 1},
        {"WINIT", {{"ID", I}, {"OMEGA0", R}}, 1},
        // §6 controller
        {"CONNECT", {{"FROM", T}, {"TO", T}, {"GAIN", R}}, 2},
        {"TF", {{"ID", I}, {"NNUM", I}, {"NDEN", I}, {"4", X}, {"5", X}, {"6", X}}, 1, R},
        {"ZTF", {{"ID", I}, {"NNUM", I}, {"NDEN", I}, {"PERIOD", R}, {"5", X}, {"6", X}}, 1, R},
        {"SS", {{"ID", I}, {"NX", I}, {"NU", I}, {"NY", I}, {"PERIOD", R}, {"6", X}}, 1, R},
        {"SUM", {{"ID", I}}, 1},
        {"LIMIT", {{"ID", I}, {"LOWER", R}, {"UPPER", R}}, 1},
        {"USER", {{"ID", I}, {"NIN", I}, {"NOUT", I}, {"NSTATE", I}, {"PERIOD", R}, {"FEEDTHRU", I}}, 1},
        {"USERPAR", {{"ID", I}}, 1, R},
        // §7 run control
        {"INTEG", {{"METHOD", T, {
                       {"RK4", "classic Runge-Kutta, fixed STEP"},
                       {"RKF45", "Runge-Kutta-Fehlberg 4(5), adaptive step"},
                       {"RK8PD", "Runge-Kutta Prince-Dormand 8(9), adaptive step (the default)"},
                       {"MSBDF", "multistep BDF for stiff models, adaptive step"}}},
                   {"STEP", R}, {"RELTOL", R}, {"ABSTOL", R}}, 0},
        {"TIME", {{"T0", R}, {"TF", R}, {"PRINTDT", R}}, 0},
        {"OUTPUT", {{"NAME1", T}, {"NAME2", T}, {"NAME3", T}, {"NAME4", T}, {"NAME5", T}, {"NAME6", T}}, 0},
        {"LINEAR", {{"TLIN", R}, {"DELTA", R}, {"MODE", T, {
            {"OPEN", "the plant: inputs the actuator commands, outputs the sensors"},
            {"CLOSED", "the loop closed by the continuous controller: inputs disturbances at the commands"}}}}, 0},
        // extension (manual/deck-reference.md §9): frequency response of the linear model
        {"FREQRESP", {{"INPUT", T}, {"OUTPUT", T}, {"FMIN", R}, {"FMAX", R}, {"NPTS", I}}, 2},
        // extension: geometric stiffness of FLEX bodies and its per-body switch
        {"GSTIFF", {{"BODY", I}, {"LOAD", T, {{"AX", ""}, {"AY", ""}, {"AZ", ""}, {"ALX", ""}, {"ALY", ""},
            {"ALZ", ""}, {"WXX", ""}, {"WYY", ""}, {"WZZ", ""}, {"WXY", ""}, {"WYZ", ""}, {"WZX", ""}, {"FX", ""},
            {"FY", ""}, {"FZ", ""}, {"MX", ""}, {"MY", ""}, {"MZ", ""}}}, {"NODE", I}, {"I", I}, {"J", I}, {"VALUE", R}}, 5},
        {"GEOMSTIF", {{"BODY", I}, {"STATE", T, {
            {"ON", "the GSTIFF cards act"},
            {"OFF", "the conventional modal model; the GSTIFF cards are kept"}}}}, 1},
        // extensions: sensor noise, quantization and bandwidth; on/off jets
        {"SNOISE", {{"ID", I}, {"SIGMA", R}, {"SEED", I}, {"DT", R}}, 1},
        {"SQUANT", {{"ID", I}, {"STEP", R}}, 1},
        {"SLAG", {{"ID", I}, {"TAU", R}, {"START", T, {
            {"ZERO", "the filter starts at 0"},
            {"SETTLED", "the filter starts at the measurement at T0 (not ACCEL)"}}}}, 1},
        {"JETLOGIC", {{"ID", I}, {"THRESH", R}, {"HYST", R}, {"MINON", R}, {"PERIOD", R}}, 1},
    };
    return cards;
}

}  // namespace

const CardDef* findCardDef(std::string_view upperName) {
    for (const CardDef& def : schema())
        if (upperName == def.name) return &def;
    return nullptr;
}

const FieldDef* findFieldDef(std::string_view card, std::string_view field) {
    const CardDef* def = findCardDef(card);
    if (!def) return nullptr;
    for (const FieldDef& f : def->fields)
        if (field == f.name) return &f;
    return nullptr;
}

FieldKind fieldKind(const CardDef& def, int i) {
    if (i < 0) return FieldKind::Unused;
    if (i < static_cast<int>(def.fields.size())) return def.fields[i].kind;
    return def.tail;
}

FieldPos fieldPos(int i) {
    const int slot = i % kFieldsPerLine;
    return {i, i / kFieldsPerLine, kNameWidth + 1 + slot * kFieldWidth, kNameWidth + (slot + 1) * kFieldWidth};
}

std::optional<FieldPos> fieldOf(std::string_view card, std::string_view field) {
    const CardDef* def = findCardDef(card);
    if (!def) return std::nullopt;
    for (size_t i = 0; i < def->fields.size(); ++i)
        if (field == def->fields[i].name) return fieldPos(static_cast<int>(i));
    return std::nullopt;
}

std::string fieldName(const CardDef& def, int i) {
    if (i >= 0 && i < static_cast<int>(def.fields.size())) return def.fields[i].name;
    return std::to_string(i + 1);
}

bool isCampaignCard(std::string_view upperName) {
    return upperName == "CAMPAIGN" || upperName == "VARY" || upperName == "CORREL" || upperName == "DERIVE" ||
           upperName == "ROWS";
}

}  // namespace tt
