// ModelSpec: what the deck says, card by card, after field typing but before
// cross-card validation. Built by the deck layer (deck/spec_builder), checked by
// model/validate, turned into a Model by dyn/model_build. Field meanings and
// defaults are those of ../shared/spec/deck.md; each entry keeps where it came
// from so that later stages can point at the offending field.
#pragma once
#include <array>
#include <optional>
#include <string>
#include <vector>
#include "util/diagnostics.hpp"

namespace tt {

using Vec3 = std::array<double, 3>;

// Where a card and each of its fields came from (fields numbered from 0 across
// continuation lines; blank fields have locations too).
struct Origin {
    SourceLoc card;                 // column 1 of the card's first line
    std::vector<SourceLoc> fields;  // one per field present on the card's lines
    std::string cardName;           // "NODE": the subject of diagnostics about the card
    std::string key;                // its key fields as written, upper-cased ("1 2")
    int keyField = 0;               // its last key field, the one a duplicate key is about
    // The subject of a diagnostic about field i (-1: the whole card).
    Subject about(int i) const { return {cardName, key, i}; }
    // Location of field i, or of the card when the card has no such field.
    SourceLoc at(int i) const {
        if (i >= 0 && i < static_cast<int>(fields.size())) return fields[i];
        return card;
    }
};

// Six inertia numbers as on the cards: tensor [[IXX,IXY,IXZ],[IXY,IYY,IYZ],[IXZ,IYZ,IZZ]].
struct Inertia6 {
    double xx = 0, yy = 0, zz = 0, xy = 0, xz = 0, yz = 0;
};

enum class BodyType { Rigid, Flex };
enum class HingeType { Gimbal, Sphere };
enum class PrescMode { Pos, Rate };
enum class FuncType { Const, Step, Ramp, Sine, Pulse, Cycloid, Table };
enum class SensorType { RGyro, IGyro, Accel, Pos, Vel, Tach, Pot };
enum class ActuatorType { Jet, Hydr, Wheel, TMotor };
enum class IntegMethod { RK4, RKF45, RK8PD, MSBDF };
enum class LinearMode { Open, Closed };

struct BodySpec {            // BODY ID TYPE MASS CMX CMY CMZ / IXX IYY IZZ IXY IXZ IYZ
    int id = 0;
    BodyType type = BodyType::Rigid;
    double mass = 0;
    Vec3 cm{};
    Inertia6 inertia;        // about the centre of mass
    Origin src;
};

struct NodeSpec {            // NODE BODY NODE X Y Z MASS / IXX … IYZ
    int body = 0, node = 0;
    Vec3 pos{};
    double mass = 0;
    Inertia6 inertia;        // about the node
    Origin src;
};

struct ModeSpec {            // MODE BODY MODE FREQ ZETA
    int body = 0, mode = 0;
    double freq = 0;         // Hz
    double zeta = 0;
    Origin src;
};

struct MStiffSpec {          // MSTIFF BODY I J K C
    int body = 0, i = 0, j = 0;
    double k = 0, c = 0;
    Origin src;
};

// Geometric stiffness (extension, manual/deck-reference.md §9): the loads whose
// modal geometric stiffness matrices GSTIFF cards carry. The first 12 are unit
// inertia-load distributions of the body (coefficients: the acceleration of the
// body origin minus gravity, the angular acceleration, the products of the
// angular velocity, all in b_k); the last 6 a unit force or moment at a node.
enum class GsLoad { AX, AY, AZ, ALX, ALY, ALZ, WXX, WYY, WZZ, WXY, WYZ, WZX, FX, FY, FZ, MX, MY, MZ };
constexpr int kGsInertiaLoads = 12;
constexpr int kGsLoads = 18;
inline constexpr const char* kGsLoadNames[kGsLoads] = {"AX",  "AY",  "AZ",  "ALX", "ALY", "ALZ",
                                                       "WXX", "WYY", "WZZ", "WXY", "WYZ", "WZX",
                                                       "FX",  "FY",  "FZ",  "MX",  "MY",  "MZ"};
inline bool isPointLoad(GsLoad l) { return static_cast<int>(l) >= kGsInertiaLoads; }

struct GStiffSpec {          // GSTIFF BODY LOAD NODE I J VALUE (extension)
    int body = 0;
    GsLoad load = GsLoad::AX;
    int node = -1;           // point loads only; -1 when blank
    int i = 0, j = 0;
    double value = 0;
    Origin src;
};

struct GeomStiffSpec {       // GEOMSTIF BODY STATE (extension): ON / OFF
    int body = 0;
    bool on = true;
    Origin src;
};

struct ShapeSpec {           // SHAPE BODY MODE NODE UX UY UZ / RX RY RZ
    int body = 0, mode = 0, node = 0;
    Vec3 u{};                // translation φ (body frame)
    Vec3 r{};                // small rotation ψ (body frame)
    Origin src;
};

struct HingeSpec {           // HINGE ID PARENT PNODE TYPE
    int id = 0, parent = 0, pnode = 0;
    HingeType type = HingeType::Gimbal;
    Origin src;
};

struct AxisSpec {            // HROT / HTRAN ID AX AY AZ (order of cards = DOF order)
    int hinge = 0;
    Vec3 axis{};             // as given, not normalized
    Origin src;
};

struct HFrameSpec {          // HFRAME ID PHI1 PHI2 PHI3
    int hinge = 0;
    Vec3 phi{};
    Origin src;
};

struct HPointSpec {          // HPOINT ID X Y Z
    int hinge = 0;
    Vec3 pos{};
    Origin src;
};

struct HSpringSpec {         // HSPRING ID DOF K C Q0
    int hinge = 0, dof = 0;
    double k = 0, c = 0, q0 = 0;
    Origin src;
};

struct HInitSpec {           // HINIT ID DOF Q0 U0
    int hinge = 0, dof = 0;
    std::optional<double> q0, u0;   // blank = not given (0)
    Origin src;
};

struct HQuatSpec {           // HQUAT ID E0 E1 E2 E3
    int hinge = 0;
    std::array<double, 4> e{1, 0, 0, 0};
    Origin src;
};

struct HPrescSpec {          // HPRESC ID DOF MODE FUNC
    int hinge = 0, dof = 0;
    PrescMode mode = PrescMode::Pos;
    int func = 0;
    Origin src;
};

struct MInitSpec {           // MINIT BODY MODE ETA0 ETAD0
    int body = 0, mode = 0;
    double eta0 = 0, etad0 = 0;
    Origin src;
};

struct GravitySpec {         // GRAVITY GX GY GZ
    Vec3 g{};
    Origin src;
};

struct SpringSpec {          // SPRING ID BODY1 NODE1 BODY2 NODE2 K / C L0
    int id = 0, body1 = 0, node1 = 0, body2 = 0, node2 = 0;
    double k = 0, c = 0;
    std::optional<double> l0;       // blank = initial distance
    Origin src;
};

struct BushingSpec {         // BUSHING ID B1 N1 B2 N2 / KX KY KZ KRX KRY KRZ / CX … CRZ
    int id = 0, body1 = 0, node1 = 0, body2 = 0, node2 = 0;
    Vec3 k{}, kr{}, c{}, cr{};
    Origin src;
};

struct FuncSpec {            // FUNC ID TYPE P1 P2 P3 P4 / …
    int id = 0;
    FuncType type = FuncType::Const;
    // Named parameters (those a type does not use stay 0).
    double value = 0, t0 = 0, amp = 0, slope = 0, freq = 0, phase = 0, width = 0, duration = 0;
    std::vector<double> tableT, tableV;   // TABLE points
    Origin src;
};

struct SensorSpec {          // SENSOR ID TYPE BODY NODE RBODY RNODE / AX AY AZ GAIN BIAS
    int id = 0;
    SensorType type = SensorType::RGyro;
    int body = 0, node = 0, rbody = 0, rnode = 0;
    Vec3 axis{};
    double gain = 1, bias = 0;
    Origin src;
};

struct ActuatorSpec {        // ACTUATOR ID TYPE BODY NODE RBODY RNODE / AX AY AZ GAIN LIMIT PARAM
    int id = 0;
    ActuatorType type = ActuatorType::Jet;
    int body = 0, node = 0, rbody = 0, rnode = 0;
    Vec3 axis{};
    double gain = 1, limit = 0, param = 0;
    Origin src;
};

struct WInitSpec {           // WINIT ID OMEGA0
    int actuator = 0;
    double omega0 = 0;
    Origin src;
};

// A signal or input name: S3, F2, C4.2, U1.3, A5 (k = 0 when the name has no ".k";
// for C and U blocks ".1" is meant then).
struct SignalName {
    char kind = 0;           // 'S', 'F', 'C', 'U', 'A'
    int id = 0;
    int index = 0;           // k of C<id>.<k> / U<id>.<k>; 0 = not written
    std::string text;        // as written (upper case)
};

struct ConnectSpec {         // CONNECT FROM TO GAIN
    SignalName from, to;
    double gain = 1;
    Origin src;
};

struct TFSpec {              // TF ID NNUM NDEN / coefficients ; ZTF … PERIOD
    int id = 0, nnum = 0, nden = 0;
    std::vector<double> num, den;   // highest power first
    double period = 0;              // 0 = continuous (TF); > 0 for ZTF
    bool discrete = false;          // true for ZTF cards
    Origin src;
};

struct SSSpec {              // SS ID NX NU NY PERIOD / A B C D (row by row)
    int id = 0, nx = 0, nu = 0, ny = 0;
    double period = 0;
    std::vector<double> a, b, c, d;
    Origin src;
};

struct SumSpec {             // SUM ID
    int id = 0;
    Origin src;
};

struct LimitSpec {           // LIMIT ID LOWER UPPER
    int id = 0;
    double lower = 0, upper = 0;
    Origin src;
};

struct UserSpec {            // USER ID NIN NOUT NSTATE PERIOD FEEDTHRU
    int id = 0, nin = 0, nout = 0, nstate = 0;
    double period = 0;
    int feedthru = 0;
    Origin src;
};

struct UserParSpec {         // USERPAR ID P1 … P6 / …
    int id = 0;
    std::vector<double> params;
    Origin src;
};

struct UserLibSpec {         // USERLIB ID path symbol (text card)
    int id = 0;
    std::string path;        // resolved relative to the folder of the file holding the card
    std::string symbol;
    Origin src;
};

struct IntegSpec {           // INTEG METHOD STEP RELTOL ABSTOL
    IntegMethod method = IntegMethod::RK8PD;
    std::optional<double> step;     // blank = PRINTDT/10
    double reltol = 1e-8, abstol = 1e-10;
    Origin src;
};

struct TimeSpec {            // TIME T0 TF PRINTDT
    double t0 = 0, tf = 0, printdt = 0;
    Origin src;
};

struct OutputSpec {          // OUTPUT name… (one entry per name, in order)
    std::string name;        // upper case
    SourceLoc loc;
    SourceLoc card;          // column 1 of the OUTPUT card
};

struct LinearSpec {          // LINEAR TLIN DELTA MODE
    double tlin = 0, delta = 1e-6;
    LinearMode mode = LinearMode::Open;
    Origin src;
};

struct FreqRespSpec {        // FREQRESP INPUT OUTPUT FMIN FMAX NPTS (extension)
    SignalName input, output;   // A<id>, S<id>
    double fmin = 0, fmax = 0;  // Hz
    int npts = 50;
    Origin src;
};

// Sensor and actuator realism (extensions, manual/deck-reference.md §9).
struct SNoiseSpec {          // SNOISE ID SIGMA SEED DT: noise drawn every DT and held
    int sensor = 0;
    double sigma = 0;
    int seed = 0;
    double dt = 0;
    Origin src;
};

struct SQuantSpec {          // SQUANT ID STEP: output rounded to a multiple of STEP
    int sensor = 0;
    double step = 0;
    Origin src;
};

struct SLagSpec {            // SLAG ID TAU START: first-order low-pass on the measurement
    int sensor = 0;
    double tau = 0;
    bool settled = false;    // START SETTLED: x(T0) = the measurement at T0 (else 0)
    Origin src;
};

struct JetLogicSpec {        // JETLOGIC ID THRESH HYST MINON PERIOD: on/off jet
    int actuator = 0;
    double thresh = 0, hyst = 0, minon = 0, period = 0;
    Origin src;
};

// Everything a deck defines. Lists are in card order (INCLUDEs expanded in place).
struct ModelSpec {
    std::string title;
    SourceLoc titleLoc;
    SourceLoc topFile;       // line 1 of the top file: where "missing X" errors point
    bool topRead = true;     // false when the top file could not be read (its one error says why)
    std::string deckDir;     // folder of the top file

    std::vector<BodySpec> bodies;
    std::vector<NodeSpec> nodes;
    std::vector<ModeSpec> modes;
    std::vector<MStiffSpec> mstiff;
    std::vector<ShapeSpec> shapes;
    std::vector<HingeSpec> hinges;
    std::vector<AxisSpec> hrot, htran;
    std::vector<HFrameSpec> hframe;
    std::vector<HPointSpec> hpoint;
    std::vector<HSpringSpec> hspring;
    std::vector<HInitSpec> hinit;
    std::vector<HQuatSpec> hquat;
    std::vector<HPrescSpec> hpresc;
    std::vector<MInitSpec> minit;
    std::optional<GravitySpec> gravity;
    std::vector<SpringSpec> springs;
    std::vector<BushingSpec> bushings;
    std::vector<FuncSpec> funcs;
    std::vector<SensorSpec> sensors;
    std::vector<ActuatorSpec> actuators;
    std::vector<WInitSpec> winit;
    std::vector<ConnectSpec> connects;
    std::vector<TFSpec> tfs;         // TF and ZTF cards
    std::vector<SSSpec> ss;
    std::vector<SumSpec> sums;
    std::vector<LimitSpec> limits;
    std::vector<UserSpec> users;
    std::vector<UserParSpec> userpars;
    std::vector<UserLibSpec> userlibs;
    std::optional<IntegSpec> integ;
    std::optional<TimeSpec> time;
    std::vector<OutputSpec> outputs;
    std::optional<LinearSpec> linear;
    std::vector<FreqRespSpec> freqresp;   // extension
    std::vector<GStiffSpec> gstiff;       // extension: geometric stiffness
    std::vector<GeomStiffSpec> geomstif;  // extension: per-body switch
    std::vector<SNoiseSpec> snoise;       // extensions: sensor and actuator realism
    std::vector<SQuantSpec> squant;
    std::vector<SLagSpec> slag;
    std::vector<JetLogicSpec> jetlogic;
};

}  // namespace tt
