// The controller of deck.md §6: block diagram (TF, ZTF, SS, SUM, LIMIT, USER,
// CONNECT) reduced once into one continuous quadruple and one discrete
// quadruple per distinct PERIOD (paper Eqs. 31–32), then evaluated without
// allocation. Controller is const after build; ControllerState holds what
// evolves in time; ControllerWork is preallocated scratch.
//
// Signals. The continuous quadruple's inputs u are the external signals that
// feed the network: sensors S<id> and functions F<id> that some CONNECT reads,
// LIMIT outputs, USER outputs and discrete block outputs. Its outputs r are
// what the network feeds: the actuator commands A<id> that some CONNECT drives,
// LIMIT inputs, USER inputs and discrete block inputs. Continuous TF, SS
// (PERIOD 0) and SUM blocks are folded in: with block inputs w and outputs y,
// w = G_wy y + G_wu u, r = G_ry y + G_ru u, and E = (I − D_blk G_wy)⁻¹,
//   A = A_blk + B_blk G_wy E C_blk,  B = B_blk (G_wu + G_wy E D_blk G_wu),
//   C = G_ry E C_blk,                D = G_ru + G_ry E D_blk G_wu.
// Each discrete quadruple (one per PERIOD) stacks its ZTF and SS blocks block-
// diagonally; connections between them run through the continuous network's D,
// so that the blocks of a sample run one by one in signal-flow order.
//
// Use by the simulation:
//   Controller c = *Controller::build(spec, sensorIds, actuatorIds, plant, diags);
//   ControllerState s = c.initialState(); ControllerWork w = c.workspace();
//   at T0 and at every c.nextSampleTime(s): c.sample(t, sensors, funcs, s, w);
//   in the right-hand side: c.evaluate(t, sensors, funcs, s, w, commands, xdot);
// The continuous states (s.x) are integrated with the plant's. ACCEL sensors:
// commands of actuators with plant feed-through never depend on an ACCEL sensor
// they reach (that would be an algebraic loop), so the right-hand side may call
// evaluate once with those sensors stale to get the forces, compute the
// accelerations, then call it again for xdot and the remaining commands;
// dependsDirectly() tells which commands need which sensors.
#pragma once
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>
#include <Eigen/Dense>
#include "ctrl/quad.hpp"
#include "ctrl/treetops_user.h"
#include "util/diagnostics.hpp"
#include "model/spec.hpp"

namespace tt {

class UserLib;

// Plant feed-through: (actuator id, sensor id) pairs where the actuator's
// command changes the sensor's output instantly (a force or torque seen by an
// ACCEL sensor).
struct PlantFeedthrough {
    std::vector<std::pair<int, int>> pairs;
};

// Conservative default: every JET, WHEEL, TMOTOR and lag-free HYDR (PARAM 0)
// reaches every ACCEL sensor. For a controller without a model at hand; the
// simulation uses the structural pairs of plantFeedthrough (sim/devices.hpp).
PlantFeedthrough defaultPlantFeedthrough(const ModelSpec& spec);

struct ControllerState {
    Eigen::VectorXd x;                  // continuous: quadruple states, then continuous USER states
    std::vector<Eigen::VectorXd> xd;    // per sample group: its discrete block states
    Eigen::VectorXd xus;                // states of the sampled USER blocks
    Eigen::VectorXd held;               // held outputs of sampled blocks (by quadruple input column)
    std::vector<long long> nextSample;  // per sample group: k of its next sample T0 + k·PERIOD
};

struct ControllerWork {
    Eigen::VectorXd u, r, y;            // quadruple inputs, outputs, continuous block outputs
    Eigen::VectorXd xtmp, utmp;         // discrete update scratch
    std::vector<tt_user_block> user;    // one per USER block
    std::vector<double> userIn, userOut, userX, userXdot;
    std::vector<char> due;              // sample groups due at the current sample
    bool unsaturatedLimits = false;     // LIMIT passes its input through (slope 1), for linearization
    std::string error;                  // set when evaluate/sample return false
};

// How Controller::build treats USER libraries: Run loads them (dlopen, the
// entry, init), InspectOnly only checks the file and its symbol
// (inspectUserLibrary), runs nothing of it and gives a Controller that
// cannot be evaluated (treetops --check).
enum class UserLoading { Run, InspectOnly };

class Controller {
public:
    // Builds from the deck's controller cards. sensorIds and actuatorIds are
    // the plant's sensors and actuators (sorted here; the vectors passed to
    // evaluate follow ascending ID, functions ascending FUNC ID). Errors
    // (unknown signals, bad coefficients, USER libraries, algebraic loops
    // `algebraic loop: C3 -> A1 -> S2 -> C3`) go to diags; nullopt then.
    static std::optional<Controller> build(const ModelSpec& spec, std::vector<int> sensorIds,
                                           std::vector<int> actuatorIds, const PlantFeedthrough& plant,
                                           Diagnostics& diags, UserLoading loading = UserLoading::Run);
    Controller(Controller&&) noexcept;
    Controller& operator=(Controller&&) noexcept;
    ~Controller();

    int nSensors() const;
    int nFuncs() const;
    int nActuators() const;
    bool empty() const;   // no controller cards at all

    // Continuous states: the quadruple's (C<id>.X<j>), then continuous USER
    // states (U<id>.X<j>).
    int nContinuousStates() const;
    const std::vector<std::string>& continuousStateNames() const;
    const Quad& continuous() const;
    // Sample groups, by ascending PERIOD (ZTF, discrete SS and sampled USER).
    const std::vector<double>& samplePeriods() const;
    const Quad& discrete(int group) const;
    // Names of the states of sampled USER blocks (U<id>.X<j>), as in s.xus.
    const std::vector<std::string>& sampledUserStateNames() const;

    ControllerState initialState() const;
    ControllerWork workspace() const;

    // Continuous part at t: commands (one per actuator, 0 when nothing drives
    // it) and, unless xdot is empty, the derivative of the continuous states.
    // Discrete and sampled USER outputs are the held values. False (with
    // w.error) when a USER call fails.
    bool evaluate(double t, std::span<const double> sensors, std::span<const double> funcs,
                  const ControllerState& s, ControllerWork& w, std::span<double> commands,
                  std::span<double> xdot) const;

    // Earliest pending sample time over all groups (+inf without any).
    double nextSampleTime(const ControllerState& s) const;
    // Runs every group due at t (t within 1e-9·PERIOD of, or past, its next
    // sample time): in signal-flow order each due block's outputs
    // y_k = C x_k + D u_k are computed and held, reading continuous signals at
    // t and outputs already updated; then x_{k+1} = A x_k + B u_k. The sensor
    // values are those at t (with the previously held outputs in force).
    bool sample(double t, std::span<const double> sensors, std::span<const double> funcs, ControllerState& s,
                ControllerWork& w) const;

    // Signals by output name after an evaluate or sample: `C<id>.<k>` (or
    // `C<id>`, meaning .1) and `U<id>.<k>`. -1 when there is no such signal.
    int signalIndex(std::string_view name) const;
    double signal(int index, const ControllerWork& w) const;

    // Whether the command of actuator index a depends instantly on sensor index s.
    bool dependsDirectly(int actuatorIndex, int sensorIndex) const;

    // Listing: every quadruple with row and column names, the realization
    // used, and the LIMIT and USER blocks outside the quadruples.
    std::string listing() const;

    struct Impl;   // opaque: ctrl/controller_impl.hpp

private:
    Controller();
    std::unique_ptr<Impl> p_;
};

}  // namespace tt
