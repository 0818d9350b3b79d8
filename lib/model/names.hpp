// Output and signal names of ../shared/spec/deck.md §6–7 (H3.Q1, E2.1, N1.4.X,
// S2, C4.2, A5.W, ENERGY …), parsed into a typed form and checked against a
// ModelSpec, plus the small model queries both need (hinge DOF counts, nodes,
// controller block ports). Shared by the validator and the simulation.
#pragma once
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include "model/spec.hpp"

namespace tt {

enum class OutKind {
    HingeQ, HingeU, HingeUD, HingeF,   // H<k>.Q<i> / U<i> / UD<i> / F<i>
    HingeE,                            // H<k>.E0..E3 (SPHERE orientation)
    ModalE, ModalED, ModalEDD,         // E<b>.<l>, ED<b>.<l>, EDD<b>.<l>
    BodyPos, BodyE, BodyW,             // B<k>.X/Y/Z, B<k>.E0..E3, B<k>.WX/WY/WZ
    NodePos,                           // N<k>.<n>.X/Y/Z
    Signal,                            // S<id>, F<id>, C<id>[.<k>], U<id>[.<k>], A<id>
    WheelSpin,                         // A<id>.W
    Energy, Work,                      // ENERGY, WORK
    AngMom, LinMom                     // HX HY HZ, PX PY PZ (comp 0..2)
};

struct OutputName {
    OutKind kind = OutKind::Energy;
    int id = 0;       // hinge, body or signal ID
    int index = 0;    // DOF i, mode l, node n, or k of C/U signals (0 = not written)
    int comp = 0;     // X/Y/Z → 0..2, E0..E3 → 0..3
    char signal = 0;  // 'S', 'F', 'C', 'U', 'A' for Signal and WheelSpin
};

// Syntax only (case-insensitive); nullopt when `text` is no name of §7.
std::optional<OutputName> parseOutputName(std::string_view text);

// A signal or input name of §6 (S3, F2, C4, C4.2, U1.3, A5), case-insensitive,
// without reporting (upper-cases it); nullopt when malformed. The deck layer's
// typed accessor (deck/fields.hpp signal) reports on top of it.
std::optional<SignalName> parseSignalName(std::string_view text);

// "" when the named quantity exists in the model, else the reason it does not
// ("no hinge 9", "hinge 2 DOF 1 is not prescribed", …).
std::string outputNameProblem(const ModelSpec& spec, const OutputName& name);

// --- model queries (first matching card; nullptr when none) ---
const BodySpec* findBody(const ModelSpec& spec, int id);
const HingeSpec* findHinge(const ModelSpec& spec, int id);
const FuncSpec* findFunc(const ModelSpec& spec, int id);
const SensorSpec* findSensor(const ModelSpec& spec, int id);
const ActuatorSpec* findActuator(const ModelSpec& spec, int id);
const UserSpec* findUser(const ModelSpec& spec, int id);
const HPrescSpec* findPresc(const ModelSpec& spec, int hinge, int dof);

// Body 0 (inertial frame) and every BODY card exist.
bool bodyExists(const ModelSpec& spec, int body);
// Node 0 of an existing body, or a NODE card (BODY 0 included).
bool nodeExists(const ModelSpec& spec, int body, int node);

// Rotations of a hinge: 3 for SPHERE, the HROT count for GIMBAL.
int hingeNRot(const ModelSpec& spec, const HingeSpec& h);
int hingeNTran(const ModelSpec& spec, int hinge);
int modeCount(const ModelSpec& spec, int body);   // MODE cards of the body

// While a SpecIndexScope lives, the queries above on its spec (which must not
// change meanwhile) use maps built once, O(log n) instead of a scan of the
// cards: validate() holds one, so that checking n bodies is O(n log n).
class SpecIndexScope {
public:
    explicit SpecIndexScope(const ModelSpec& spec);
    ~SpecIndexScope();
    SpecIndexScope(const SpecIndexScope&) = delete;
    SpecIndexScope& operator=(const SpecIndexScope&) = delete;
    struct Index;

private:
    Index* previous_;
    std::unique_ptr<Index> index_;
};

// A controller block of the shared ID space (TF, ZTF, SS, SUM, LIMIT).
struct BlockPorts {
    const char* card = "";
    int nin = 0, nout = 0;
    const Origin* src = nullptr;
};
std::optional<BlockPorts> findBlock(const ModelSpec& spec, int id);

const char* sensorTypeName(SensorType t);
const char* actuatorTypeName(ActuatorType t);
const char* funcTypeName(FuncType t);

}  // namespace tt
