// The simulation driver: state vector layout, the right-hand side handed to
// GSL odeiv2, print/breakpoint event times, and failure reporting (spec §7–8).
#pragma once
#include <csignal>
#include <functional>
#include <memory>
#include <string>
#include <vector>
#include <optional>
#include "ctrl/controller.hpp"
#include "dyn/dynamics.hpp"
#include "sim/devices.hpp"
#include "dyn/model.hpp"
#include "model/names.hpp"
#include "model/spec.hpp"

namespace tt {

// Layout of the integrated state y: coordinates, speeds, the WORK integral,
// device states (HYDR lags, IGYRO integrals, SLAG filters), continuous
// controller states.
struct StateLayout {
    int nq = 0, ns = 0;
    int iWork = 0, iDev = 0, nDev = 0, iCtrl = 0, nCtrl = 0;
    int n = 0;
};

struct RunSettings {
    IntegMethod method = IntegMethod::RK8PD;
    double step = 0, reltol = 1e-8, abstol = 1e-10;
    double t0 = 0, tf = 0, printdt = 0;
};
RunSettings runSettings(const ModelSpec& spec);

// The constant part of a simulation, built once from a validated deck: the dyn
// Model, devices, controller, state layout and run settings. Shared (never
// changed) by every Plant made from it, the live run's and the linearizer's copy.
struct SimModel {
    const Model* model = nullptr;
    Devices dev;
    std::optional<Controller> ctrl;
    StateLayout layout;
    RunSettings run;
    std::optional<LinearSpec> linear;   // the LINEAR card: TLIN, DELTA, OPEN/CLOSED
    bool hasAccel = false;   // an ACCEL sensor: sensors are measured again after the solve
    int accelPasses = 0;     // extra solves for actuators driven from ACCEL sensors
};

// Builds the SimModel of a validated deck; controller errors (algebraic loops,
// USER libraries) go to diags with their locations. With UserLoading::InspectOnly
// no USER library code runs (treetops --check).
std::shared_ptr<const SimModel> buildSimModel(const ModelSpec& spec, const Model& m, Diagnostics& diags,
                                              UserLoading loading = UserLoading::Run);

// buildSimModel for its diagnostics only.
void checkController(const ModelSpec& spec, const Model& m, Diagnostics& diags,
                     UserLoading loading = UserLoading::Run);

// Everything the right-hand side needs; one per simulation (not thread-shared).
// A copy is an independent simulation state (discrete states, workspaces) on
// the same SimModel: the linearizer perturbs a copy, never the live plant.
class Plant {
public:
    Plant(const ModelSpec& spec, const Model& m);
    explicit Plant(std::shared_ptr<const SimModel> sm);
    const SimModel& simModel() const { return *sm_; }
    const Model& model() const { return *sm_->model; }
    const StateLayout& layout() const { return sm_->layout; }
    Workspace& ws() { return ws_; }
    const Workspace& ws() const { return ws_; }
    // dy/dt; false (with `failure` set) for a mass matrix that is not positive
    // definite, non-finite accelerations or a non-finite state.
    bool rhs(double t, const double* y, double* dydt);
    // Evaluates everything at (t, y) for outputs (kinematics, accelerations).
    bool evaluate(double t, const double* y);
    void initial(double t0, double* y) const;
    // SLAG START SETTLED: sets those filter states in y to their measurement at t0.
    void settle(double t0, double* y);
    // At a sample instant (after evaluate(t, y)): draws the noise due at t, runs
    // the sampled controller blocks due at t, then the jet logic due at t (on
    // the commands after that update). Each reads the sensors at t.
    bool sample(double t, const double* y);
    // Earliest pending sample time: controller groups, noise draws, jet logic.
    double nextSampleTime() const;
    const Devices& devices() const { return sm_->dev; }
    const std::vector<double>& sensorOutputs() const { return sensors_; }
    const std::vector<double>& actuatorOutputs() const { return applied_; }
    // The controller's quadruples with state, input and output names ("" without one).
    std::string controllerListing() const { return sm_->ctrl ? sm_->ctrl->listing() : std::string(); }
    // Controller signal C<id>.<k> / U<id>.<k> by name (NaN when absent).
    double controllerSignal(const std::string& name) const;
    std::string failure;
    FuncGen::Side side = FuncGen::Side::Right;
    // Linearization hooks (spec §7 LINEAR): OPEN takes the actuator commands from
    // `commandInput` instead of the controller; CLOSED adds `commandInput` to the
    // controller's commands. `unsaturated` makes LIMIT blocks and actuator clamps
    // pass with slope 1, and makes sensors and jets ideal: no noise, no
    // quantization, no on/off jet logic (SLAG filters stay: they are states).
    enum class InputMode { Normal, Open, Closed } inputMode = InputMode::Normal;
    std::vector<double> commandInput;
    void setUnsaturated(bool on);
    bool hasController() const { return sm_->ctrl.has_value(); }
    const std::vector<std::string>& controllerStateNames() const;
private:
    void commands(double t, const double* y, std::vector<double>& cmd, bool derivative);
    std::shared_ptr<const SimModel> sm_;
    Workspace ws_;
    ControllerState cstate_;
    ControllerWork cwork_;
    std::vector<double> sensors_, raw_, funcs_, commands_, applied_;
    // realism extensions: held noise per sensor and its draw index; jet logic
    // state (−1, 0, +1), the sample at which it fired, its next sample index
    std::vector<double> noise_;
    std::vector<long long> noiseK_, jetFiredAt_, jetK_;
    std::vector<int> jetState_;
    Eigen::VectorXd ctrlXdot_;
    std::vector<double> lastApplied_;
    bool unsaturated_ = false;
    double demand(size_t i) const;
    double applied(size_t i, const double* y) const;
};

// Values of the requested outputs at the current evaluation of `plant`.
class OutputSet {
public:
    OutputSet(const ModelSpec& spec, const Model& m);
    const std::vector<std::string>& names() const { return names_; }
    void values(const Plant& plant, const double* y, std::vector<double>& out);
private:
    std::vector<std::string> names_;
    std::vector<OutputName> parsed_;
    std::vector<Eigen::Vector4d> lastQuat_, newQuat_;   // sign continuity of B<k>.E
    std::vector<bool> haveQuat_;
};

struct History {
    std::vector<std::string> names;
    std::vector<double> times;
    std::vector<std::vector<double>> rows;
    std::string controllerListing;   // printed in the .out listing
    bool complete = true;
    double failTime = 0;
    std::string failCause;
};

// Called once when the integration reaches `at` (the LINEAR card's TLIN) with
// the plant and the state there.
struct StateHook {
    double at = -1;
    std::function<void(Plant&, double, const std::vector<double>&)> call;
};

// Where the rows go while the run goes on, and when to stop early.
struct Recorder {
    // Called once with the output names before the first row, then with every
    // row as it is computed; a non-empty return (a write error) stops the run
    // with that text as its cause.
    std::function<std::string(const std::vector<std::string>&)> begin;
    std::function<std::string(double, const std::vector<double>&)> row;
    // false: rows go only to `row` and History holds none (bounded memory).
    bool keepRows = true;
    // Set asynchronously (a signal handler): the run stops after the current
    // step, incomplete, its cause `interrupted by <stopCause()>`.
    const volatile std::sig_atomic_t* stop = nullptr;
    std::function<std::string()> stopCause;
};

// Integrates from T0 to TF, recording a row at every print time. Progress is
// reported through `progress` (fraction done) when given: after every
// integration step and at every print time.
History simulate(const ModelSpec& spec, const Model& m, const std::function<void(double)>& progress = {},
                 const StateHook& hook = {}, const Recorder& recorder = {});

}  // namespace tt
