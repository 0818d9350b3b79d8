#include "sim/simulate.hpp"
#include "model/validate.hpp"
#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

namespace tt {

RunSettings runSettings(const ModelSpec& spec) {
    RunSettings r;
    if (spec.time) {
        r.t0 = spec.time->t0;
        r.tf = spec.time->tf;
        r.printdt = spec.time->printdt;
    }
    r.step = r.printdt / 10;
    if (spec.integ) {
        r.method = spec.integ->method;
        if (spec.integ->step) r.step = *spec.integ->step;
        r.reltol = spec.integ->reltol;
        r.abstol = spec.integ->abstol;
    }
    return r;
}

namespace {

std::vector<int> sensorIds(const ModelSpec& spec) {
    std::vector<int> v;
    for (const SensorSpec& s : spec.sensors) v.push_back(s.id);
    std::sort(v.begin(), v.end());
    return v;
}

std::vector<int> actuatorIds(const ModelSpec& spec) {
    std::vector<int> v;
    for (const ActuatorSpec& a : spec.actuators) v.push_back(a.id);
    std::sort(v.begin(), v.end());
    return v;
}

// Why solveAccelerations failed at t: M is not positive definite (named by the
// speed of the first Cholesky pivot that is not positive: the DOF that adds no
// inertia of its own to the ones before it), or something is not finite.
std::string solveFailure(const Model& m, const Workspace& ws, double t) {
    const Cholesky& c = ws.llt;
    const auto speed = [&](Eigen::Index i) { return m.speedNames[static_cast<size_t>(i)]; };
    if (c.status() == Cholesky::Status::NotPositive) {
        const Eigen::Index j = c.failedPivot();
        return fmt::format("mass matrix not positive definite at speed {} (pivot {:.3g}, diagonal {:.3g}) at t = {}",
                           speed(j), c.failedPivotValue(), ws.M(j, j), t);
    }
    std::string what;
    for (Eigen::Index j = 0; j < ws.M.cols() && what.empty(); ++j)
        for (Eigen::Index i = j; i < ws.M.rows() && what.empty(); ++i)
            if (!std::isfinite(ws.M(i, j)))
                what = fmt::format("mass matrix entry ({}, {}) is {}", speed(i), speed(j), ws.M(i, j));
    for (Eigen::Index i = 0; i < ws.f.size() && what.empty(); ++i)
        if (!std::isfinite(ws.f(i))) what = fmt::format("generalized force on speed {} is {}", speed(i), ws.f(i));
    if (what.empty())
        return fmt::format("non-finite accelerations at t = {}: solving M*udot = f overflowed", t);
    return fmt::format("non-finite accelerations at t = {}: {} (the state or the forces became NaN or Inf)", t, what);
}

// The message of a failed dynamics stage at t: what failed, where, and what to do.
std::string dynFailure(const Model& m, const Workspace& ws, const DynStatus& st, double t) {
    switch (st.code) {
    case DynStatus::Code::Ok: return {};
    case DynStatus::Code::NotPositiveDefinite:
    case DynStatus::Code::NonFinite: return solveFailure(m, ws, t);
    case DynStatus::Code::GeomStiffDiverged:
        return fmt::format("the geometric-stiffness loads did not converge at t = {} (the accelerations depend "
                           "on the deflection too strongly: the elastic deflection is too large for the linear "
                           "geometric stiffness model, or GSTIFF values are wrong)", t);
    case DynStatus::Code::DeflectionOutOfRange: {
        const Body& b = m.bodies[static_cast<size_t>(st.body)];
        return fmt::format("body {}: elastic deflection {:.4g} m exceeds the body's size {:.4g} m, so the "
                           "linear modal model is out of its range (the motion diverged; a spinning or "
                           "accelerating body may need geometric stiffness: GSTIFF cards, treeflx --geometric)",
                           b.id, ws.bodies[static_cast<size_t>(st.body)].maxDeflection, b.size);
    }
    }
    return {};
}

}  // namespace

std::shared_ptr<const SimModel> buildSimModel(const ModelSpec& spec, const Model& m, Diagnostics& diags,
                                              UserLoading loading) {
    auto sm = std::make_shared<SimModel>();
    sm->model = &m;
    sm->dev = buildDevices(spec, m);
    sm->run = runSettings(spec);
    sm->linear = spec.linear;
    const Devices& dev = sm->dev;
    if (!spec.tfs.empty() || !spec.ss.empty() || !spec.sums.empty() || !spec.limits.empty() || !spec.users.empty() ||
        !spec.connects.empty())
        sm->ctrl = Controller::build(spec, sensorIds(spec), actuatorIds(spec), plantFeedthrough(m, dev), diags, loading);
    StateLayout& L = sm->layout;
    L.nq = m.nq;
    L.ns = m.ns;
    L.iWork = m.nq + m.ns;
    L.iDev = L.iWork + 1;
    L.nDev = dev.nStates;
    L.iCtrl = L.iDev + L.nDev;
    L.nCtrl = sm->ctrl ? sm->ctrl->nContinuousStates() : 0;
    L.n = L.iCtrl + L.nCtrl;
    for (const SensorDef& sd : dev.sensors) sm->hasAccel = sm->hasAccel || sd.type == SensorType::Accel;
    // A lag-free actuator commanded instantly from an ACCEL sensor (that it does
    // not feed through: the controller rejects such loops) needs the sensor's
    // reading of this evaluation: one more solve per such sensor (see evaluate).
    for (size_t j = 0; sm->ctrl && j < dev.sensors.size(); ++j) {
        if (dev.sensors[j].type != SensorType::Accel || dev.sensors[j].lagState >= 0) continue;
        bool drives = false;
        for (size_t i = 0; i < dev.actuators.size(); ++i)
            drives = drives || (dev.actuators[i].state < 0 && sm->ctrl->dependsDirectly(static_cast<int>(i), static_cast<int>(j)));
        sm->accelPasses += drives ? 1 : 0;
    }
    return sm;
}

void checkController(const ModelSpec& spec, const Model& m, Diagnostics& diags, UserLoading loading) {
    (void)buildSimModel(spec, m, diags, loading);
}

namespace {

std::shared_ptr<const SimModel> buildIgnoringDiagnostics(const ModelSpec& spec, const Model& m) {
    Diagnostics ignored;
    return buildSimModel(spec, m, ignored);
}

}  // namespace

Plant::Plant(const ModelSpec& spec, const Model& m) : Plant(buildIgnoringDiagnostics(spec, m)) {}

Plant::Plant(std::shared_ptr<const SimModel> sm) : sm_(std::move(sm)), ws_(*sm_->model) {
    const Devices& dev = sm_->dev;
    if (sm_->ctrl) {
        cstate_ = sm_->ctrl->initialState();
        cwork_ = sm_->ctrl->workspace();
    }
    sensors_.assign(dev.sensors.size(), 0.0);
    raw_.assign(dev.sensors.size(), 0.0);
    funcs_.assign(sm_->model->funcs.size(), 0.0);
    commands_.assign(dev.actuators.size(), 0.0);
    applied_.assign(dev.actuators.size(), 0.0);
    ctrlXdot_ = Eigen::VectorXd::Zero(sm_->layout.nCtrl);
    lastApplied_.assign(dev.actuators.size(), 0.0);
    // noise draw 0 holds on [T0, T0 + DT); the jet logic first runs at T0
    noise_.assign(dev.sensors.size(), 0.0);
    noiseK_.assign(dev.sensors.size(), 0);
    for (size_t i = 0; i < dev.sensors.size(); ++i)
        if (dev.sensors[i].noiseDt > 0) noise_[i] = dev.sensors[i].noiseSigma * noiseSample(dev.sensors[i].noiseSeed, dev.sensors[i].id, 0);
    jetState_.assign(dev.actuators.size(), 0);
    jetFiredAt_.assign(dev.actuators.size(), 0);
    jetK_.assign(dev.actuators.size(), 0);
}

void Plant::initial(double t0, double* y) const {
    initialState((*sm_->model), t0, y, y + sm_->layout.nq);
    for (int i = sm_->layout.iWork; i < sm_->layout.n; ++i) y[i] = 0;
}

void Plant::settle(double t0, double* y) {
    bool any = false;
    for (const SensorDef& s : sm_->dev.sensors) any = any || s.lagSettled;
    if (!any) return;
    ws_.side = FuncGen::Side::Right;
    kinematics((*sm_->model), t0, y, y + sm_->layout.nq, ws_);
    // SETTLED is not for ACCEL sensors (validate): kinematics is all they need
    measureSensors((*sm_->model), sm_->dev, ws_, y + sm_->layout.iDev, false, noise_.data(), unsaturated_, raw_.data(), sensors_.data());
    for (size_t i = 0; i < sm_->dev.sensors.size(); ++i)
        if (sm_->dev.sensors[i].lagSettled) y[sm_->layout.iDev + sm_->dev.sensors[i].lagState] = raw_[i];
}

void Plant::setUnsaturated(bool on) {
    unsaturated_ = on;
    cwork_.unsaturatedLimits = on;
}

const std::vector<std::string>& Plant::controllerStateNames() const {
    static const std::vector<std::string> none;
    return sm_->ctrl ? sm_->ctrl->continuousStateNames() : none;
}

double Plant::demand(size_t i) const {
    const ActuatorDef& a = sm_->dev.actuators[i];
    return unsaturated_ ? a.gain * commands_[i] : actuatorDemand(a, commands_[i]);
}

// The applied output: a HYDR lag's state, an on/off jet's held ±LIMIT or 0
// (ideal in the linear model), else the clamped demand.
double Plant::applied(size_t i, const double* y) const {
    const ActuatorDef& a = sm_->dev.actuators[i];
    if (a.state >= 0) return y[sm_->layout.iDev + a.state];
    if (a.logicPeriod > 0 && !unsaturated_) return jetState_[i] * a.limit;
    return demand(i);
}

// Controller commands from the current sensor and function outputs.
void Plant::commands(double t, const double* y, std::vector<double>& cmd, bool derivative) {
    if (inputMode == InputMode::Open) {
        for (size_t i = 0; i < cmd.size(); ++i) cmd[i] = commandInput[i];
        return;
    }
    if (!sm_->ctrl) {
        for (size_t i = 0; i < cmd.size(); ++i) cmd[i] = inputMode == InputMode::Closed ? commandInput[i] : 0.0;
        return;
    }
    for (int i = 0; i < sm_->layout.nCtrl; ++i) cstate_.x(i) = y[sm_->layout.iCtrl + i];
    std::span<double> xdot = derivative ? std::span<double>(ctrlXdot_.data(), ctrlXdot_.size()) : std::span<double>();
    if (!sm_->ctrl->evaluate(t, sensors_, funcs_, cstate_, cwork_, cmd, xdot)) failure = cwork_.error;
    if (inputMode == InputMode::Closed)
        for (size_t i = 0; i < cmd.size(); ++i) cmd[i] += commandInput[i];
}

// The forces of lag-free actuators commanded from ACCEL sensors depend on this
// evaluation's accelerations. As no such actuator feeds through to a sensor it
// depends on (no algebraic loop), the dependencies form chains ACCEL → actuator
// → ACCEL … of at most sm_->accelPasses links: each further solve makes one more
// link exact, and a solve whose forces equal the previous one's is the answer.
bool Plant::evaluate(double t, const double* y) {
    const double* q = y;
    const double* u = y + sm_->layout.nq;
    const Model& m = (*sm_->model);
    failure.clear();   // each evaluation stands alone: an earlier (perturbed) one's failure is not this one's
    ws_.side = side;
    for (size_t i = 0; i < m.funcs.size(); ++i) funcs_[i] = m.funcs[i].eval(t, side).v;
    for (int pass = 0;; ++pass) {
        if (const DynStatus st = fwdPosition(m, t, q, u, ws_); !st.ok()) {
            failure = dynFailure(m, ws_, st, t);
            return false;
        }
        applyForces(m, ws_);
        ws_.appliedPower = 0;
        if (pass == 0) {
            // ACCEL sensors keep their last value here; later passes correct what depends on them
            measureSensors(m, sm_->dev, ws_, y + sm_->layout.iDev, false, noise_.data(), unsaturated_, raw_.data(), sensors_.data());
            commands(t, y, commands_, false);
        }
        for (size_t i = 0; i < sm_->dev.actuators.size(); ++i) applied_[i] = applied(i, y);
        applyActuators(m, sm_->dev, applied_.data(), ws_);
        if (const DynStatus st = fwdAcceleration(m, ws_, DynSolver::Cholesky); !st.ok()) {
            failure = dynFailure(m, ws_, st, t);
            return false;
        }
        if (sm_->hasAccel) measureSensors(m, sm_->dev, ws_, y + sm_->layout.iDev, true, noise_.data(), unsaturated_, raw_.data(), sensors_.data());
        if (sm_->ctrl && inputMode != InputMode::Open) commands(t, y, commands_, true);
        if (pass == sm_->accelPasses) break;
        // the forces the new readings ask for; the same as this solve's: it stands
        for (size_t i = 0; i < sm_->dev.actuators.size(); ++i) lastApplied_[i] = applied(i, y);
        if (lastApplied_ == applied_) break;
    }
    return failure.empty();
}

bool Plant::rhs(double t, const double* y, double* dydt) {
    for (int i = 0; i < sm_->layout.n; ++i)
        if (!std::isfinite(y[i])) {
            failure = "the state is not finite (the solution diverged)";
            return false;
        }
    if (!evaluate(t, y)) return false;
    coordinateRates((*sm_->model), t, y, y + sm_->layout.nq, dydt, side);
    for (int i = 0; i < sm_->layout.ns; ++i) dydt[sm_->layout.nq + i] = ws_.udot(i);
    dydt[sm_->layout.iWork] = ws_.dampingPower + ws_.prescribedPower + ws_.appliedPower + ws_.geomPower;
    for (size_t i = 0; i < sm_->dev.actuators.size(); ++i) {
        const ActuatorDef& a = sm_->dev.actuators[i];
        if (a.state >= 0)   // τ ẋ = clamp(GAIN·command, ±LIMIT) − x
            dydt[sm_->layout.iDev + a.state] = (demand(i) - y[sm_->layout.iDev + a.state]) / a.tau;
    }
    for (size_t i = 0; i < sm_->dev.sensors.size(); ++i) {
        const SensorDef& s = sm_->dev.sensors[i];
        if (s.state >= 0) dydt[sm_->layout.iDev + s.state] = gyroRate((*sm_->model), s, ws_);
        if (s.lagState >= 0)   // SLAG: τ ẋ = m − x
            dydt[sm_->layout.iDev + s.lagState] = (raw_[i] - y[sm_->layout.iDev + s.lagState]) / s.lagTau;
    }
    for (int i = 0; i < sm_->layout.nCtrl; ++i) dydt[sm_->layout.iCtrl + i] = ctrlXdot_(i);
    return true;
}

bool Plant::sample(double t, const double* y) {
    // due when t is within 1e-9 of a period of, or past, the instant
    auto due = [&](long long k, double period) { return t >= sm_->run.t0 + static_cast<double>(k) * period - 1e-9 * period; };
    bool drawn = false;
    for (size_t i = 0; i < sm_->dev.sensors.size(); ++i) {
        const SensorDef& s = sm_->dev.sensors[i];
        if (!(s.noiseDt > 0) || !due(noiseK_[i] + 1, s.noiseDt)) continue;
        while (due(noiseK_[i] + 1, s.noiseDt)) ++noiseK_[i];
        noise_[i] = s.noiseSigma * noiseSample(s.noiseSeed, s.id, noiseK_[i]);
        drawn = true;
    }
    if (drawn && !evaluate(t, y)) return false;   // the sensors at t with the new draws
    if (sm_->ctrl && !sm_->ctrl->sample(t, sensors_, funcs_, cstate_, cwork_)) {
        failure = cwork_.error;
        return false;
    }
    bool jets = false;
    for (size_t i = 0; i < sm_->dev.actuators.size(); ++i)
        jets = jets || (sm_->dev.actuators[i].logicPeriod > 0 && due(jetK_[i], sm_->dev.actuators[i].logicPeriod));
    if (!jets) return true;
    if (!evaluate(t, y)) return false;   // the commands after the controller's update at t
    for (size_t i = 0; i < sm_->dev.actuators.size(); ++i) {
        const ActuatorDef& a = sm_->dev.actuators[i];
        if (!(a.logicPeriod > 0) || !due(jetK_[i], a.logicPeriod)) continue;
        while (due(jetK_[i] + 1, a.logicPeriod)) ++jetK_[i];
        jetLogicStep(a, a.gain * commands_[i], jetK_[i], jetState_[i], jetFiredAt_[i]);
        ++jetK_[i];
    }
    return true;
}

double Plant::nextSampleTime() const {
    double t = sm_->ctrl ? sm_->ctrl->nextSampleTime(cstate_) : std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < sm_->dev.sensors.size(); ++i)
        if (sm_->dev.sensors[i].noiseDt > 0) t = std::min(t, sm_->run.t0 + static_cast<double>(noiseK_[i] + 1) * sm_->dev.sensors[i].noiseDt);
    for (size_t i = 0; i < sm_->dev.actuators.size(); ++i)
        if (sm_->dev.actuators[i].logicPeriod > 0)
            t = std::min(t, sm_->run.t0 + static_cast<double>(jetK_[i]) * sm_->dev.actuators[i].logicPeriod);
    return t;
}

double Plant::controllerSignal(const std::string& name) const {
    if (!sm_->ctrl) return std::nan("");
    const int i = sm_->ctrl->signalIndex(name);
    return i < 0 ? std::nan("") : sm_->ctrl->signal(i, cwork_);
}

// ---------------------------------------------------------------- outputs

namespace {

std::vector<std::string> defaultOutputs(const Model& m) {
    std::vector<std::string> names, rates;
    for (const Body& b : m.bodies) {
        const std::string h = fmt::format("H{}", b.id);
        if (b.hingeType == HingeType::Sphere)
            for (int i = 0; i < 4; ++i) names.push_back(fmt::format("{}.E{}", h, i));
        int i = 1;
        for (const std::vector<HingeDof>* dofs : {&b.rot, &b.tran})
            for (const HingeDof& d : *dofs) {
                if (!(b.hingeType == HingeType::Sphere && d.rotation)) names.push_back(fmt::format("{}.Q{}", h, i));
                rates.push_back(fmt::format("{}.U{}", h, i));
                ++i;
            }
        for (int l = 1; l <= b.nmodes; ++l) {
            names.push_back(fmt::format("E{}.{}", b.id, l));
            rates.push_back(fmt::format("ED{}.{}", b.id, l));
        }
    }
    names.insert(names.end(), rates.begin(), rates.end());
    return names;
}


}  // namespace

OutputSet::OutputSet(const ModelSpec& spec, const Model& m) {
    for (const OutputSpec& o : spec.outputs) names_.push_back(o.name);
    if (names_.empty()) names_ = defaultOutputs(m);
    for (const std::string& n : names_) parsed_.push_back(parseOutputName(n).value_or(OutputName{}));
    lastQuat_.assign(m.bodies.size(), Eigen::Vector4d::Zero());
    newQuat_ = lastQuat_;
    haveQuat_.assign(m.bodies.size(), false);
}

void OutputSet::values(const Plant& plant, const double* y, std::vector<double>& out) {
    const Model& m = plant.model();
    const Workspace& ws = plant.ws();
    const StateLayout& L = plant.layout();
    out.resize(parsed_.size());
    bool haveEnergy = false;
    double energy = 0;
    Vector3d H = Vector3d::Zero(), P = Vector3d::Zero();
    bool haveH = false, haveP = false;
    for (size_t j = 0; j < parsed_.size(); ++j) {
        const OutputName& o = parsed_[j];
        double v = 0;
        const int k = (o.kind == OutKind::Signal || o.kind == OutKind::WheelSpin) ? -1 : m.bodyIndex(o.id);
        switch (o.kind) {
        case OutKind::HingeQ: v = ws.bodies[k].q[o.index - 1]; break;
        case OutKind::HingeU: v = ws.bodies[k].qd[o.index - 1]; break;
        case OutKind::HingeUD: {
            const HingeDof& d = *m.bodies[k].dof(o.index);   // validated: the DOF exists
            v = d.u >= 0 ? ws.udot(d.u) : ws.bodies[k].qdd[o.index - 1];
            break;
        }
        case OutKind::HingeF: v = ws.bodies[k].Fdrive[o.index - 1]; break;
        case OutKind::HingeE: {
            const int q0 = m.bodies[k].qSphere;
            const double n = std::sqrt(y[q0] * y[q0] + y[q0 + 1] * y[q0 + 1] + y[q0 + 2] * y[q0 + 2] + y[q0 + 3] * y[q0 + 3]);
            v = y[q0 + o.comp] / n;
            break;
        }
        case OutKind::ModalE: v = y[m.bodies[k].etaQ + o.index - 1]; break;
        case OutKind::ModalED: v = y[L.nq + m.bodies[k].etaU + o.index - 1]; break;
        case OutKind::ModalEDD: v = ws.udot(m.bodies[k].etaU + o.index - 1); break;
        case OutKind::BodyPos: v = (ws.origin + ws.bodies[k].f.p)(o.comp); break;
        case OutKind::BodyE: {
            // Euler parameters of C_N,bk, sign kept continuous from row to row
            Eigen::Vector4d e = dcmToEuler(ws.bodies[k].f.R);
            if (haveQuat_[k] && e.dot(lastQuat_[k]) < 0) e = -e;
            newQuat_[k] = e;
            v = e(o.comp);
            break;
        }
        case OutKind::BodyW: v = (ws.bodies[k].f.R.transpose() * ws.bodies[k].f.w)(o.comp); break;
        case OutKind::NodePos: {
            const NodeRef r = findNode(m, o.id, o.index);
            v = (ws.origin + nodeFrame(m, ws, r).p)(o.comp);
            break;
        }
        case OutKind::Signal:
            if (o.signal == 'F') {
                const int fi = m.funcIndex(o.id);
                v = fi >= 0 ? m.funcs[fi].eval(ws.t).v : 0;
            } else if (o.signal == 'S' || o.signal == 'A') {
                const Devices& d = plant.devices();
                if (o.signal == 'S') {
                    for (size_t i = 0; i < d.sensors.size(); ++i)
                        if (d.sensors[i].id == o.id) v = plant.sensorOutputs()[i];
                } else {
                    for (size_t i = 0; i < d.actuators.size(); ++i)
                        if (d.actuators[i].id == o.id) v = plant.actuatorOutputs()[i];
                }
            } else {
                v = plant.controllerSignal(names_[j]);
            }
            break;
        case OutKind::WheelSpin:
            for (const Wheel& w : m.wheels)
                if (w.actuator == o.id) v = y[L.nq + w.u];
            break;
        case OutKind::Energy:
            if (!haveEnergy) energy = kineticEnergy(m, ws) + potentialEnergy(m, ws);
            haveEnergy = true;
            v = energy;
            break;
        case OutKind::Work: v = y[L.iWork]; break;
        case OutKind::AngMom:
            if (!haveH) H = angularMomentum(m, ws);
            haveH = true;
            v = H(o.comp);
            break;
        case OutKind::LinMom:
            if (!haveP) P = linearMomentum(m, ws);
            haveP = true;
            v = P(o.comp);
            break;
        }
        out[j] = v;
    }
    for (size_t k = 0; k < newQuat_.size(); ++k)
        if (newQuat_[k](0) != 0 || newQuat_[k].tail<3>().squaredNorm() != 0) {
            lastQuat_[k] = newQuat_[k];
            haveQuat_[k] = true;
        }
}

// ---------------------------------------------------------------- driver

namespace {

struct GslContext {
    Plant* plant;
    double segmentEnd;
};

int gslRhs(double t, const double y[], double dydt[], void* params) {
    GslContext* c = static_cast<GslContext*>(params);
    // A stage at or an ulp past the breakpoint ending this segment sees the
    // functions' left limits at the breakpoint itself.
    const bool atEnd = t >= c->segmentEnd;
    c->plant->side = atEnd ? FuncGen::Side::Left : FuncGen::Side::Right;
    return c->plant->rhs(atEnd ? c->segmentEnd : t, y, dydt) ? GSL_SUCCESS : GSL_EBADFUNC;
}

// Jacobian for MSBDF by central differences of the right-hand side.
int gslJac(double t, const double y[], double* dfdy, double dfdt[], void* params) {
    GslContext* c = static_cast<GslContext*>(params);
    const int n = c->plant->layout().n;
    std::vector<double> yp(y, y + n), f1(n), f2(n);
    for (int j = 0; j < n; ++j) {
        const double h = 1e-6 * std::max(1.0, std::abs(y[j]));
        yp[j] = y[j] + h;
        if (gslRhs(t, yp.data(), f1.data(), params) != GSL_SUCCESS) return GSL_EBADFUNC;
        yp[j] = y[j] - h;
        if (gslRhs(t, yp.data(), f2.data(), params) != GSL_SUCCESS) return GSL_EBADFUNC;
        yp[j] = y[j];
        for (int i = 0; i < n; ++i) dfdy[i * n + j] = (f1[i] - f2[i]) / (2 * h);
    }
    const double ht = 1e-6 * std::max(1.0, std::abs(t));
    if (gslRhs(t + ht, y, f1.data(), params) != GSL_SUCCESS) return GSL_EBADFUNC;
    if (gslRhs(t - ht, y, f2.data(), params) != GSL_SUCCESS) return GSL_EBADFUNC;
    for (int i = 0; i < n; ++i) dfdt[i] = (f1[i] - f2[i]) / (2 * ht);
    return GSL_SUCCESS;
}

// Guards against runs that never end: a state beyond this magnitude has
// diverged, and this many steps inside one print interval is a runaway.
constexpr double kDivergence = 1e15;
constexpr long kMaxStepsPerPrint = 2000000;

const gsl_odeiv2_step_type* stepType(IntegMethod m) {
    switch (m) {
    case IntegMethod::RK4: return gsl_odeiv2_step_rk4;
    case IntegMethod::RKF45: return gsl_odeiv2_step_rkf45;
    case IntegMethod::RK8PD: return gsl_odeiv2_step_rk8pd;
    case IntegMethod::MSBDF: return gsl_odeiv2_step_msbdf;
    }
    return gsl_odeiv2_step_rk8pd;
}

// Stepper, control and evolve come from a driver: GSL's msbdf needs the
// driver attached to its stepper (gsl_odeiv2_step_set_driver), and the driver
// does that for every method.
struct GslObjects {
    gsl_odeiv2_driver* driver = nullptr;
    gsl_odeiv2_step* step = nullptr;
    gsl_odeiv2_control* control = nullptr;
    gsl_odeiv2_evolve* evolve = nullptr;
    GslObjects(const gsl_odeiv2_system* sys, IntegMethod m, double h, double abstol, double reltol) {
        driver = gsl_odeiv2_driver_alloc_y_new(sys, stepType(m), h, abstol, reltol);
        if (!driver) return;   // GSL refused the step or the tolerances
        step = driver->s;
        control = driver->c;
        evolve = driver->e;
    }
    ~GslObjects() {
        if (driver) gsl_odeiv2_driver_free(driver);
    }
    GslObjects(const GslObjects&) = delete;
    GslObjects& operator=(const GslObjects&) = delete;
};

// Times where the integrator must stop and restart: function breakpoints.
std::vector<double> breakTimes(const Model& m, double t0, double tf) {
    std::vector<double> b;
    for (const FuncGen& f : m.funcs)
        for (double t : f.breakpoints(t0, tf))
            if (t > t0 && t < tf) b.push_back(t);
    std::sort(b.begin(), b.end());
    b.erase(std::unique(b.begin(), b.end()), b.end());
    return b;
}

// The first step of an adaptive method is only a hint (manual: INTEG STEP):
// clamped to [1e-9 of the print interval (and 1e-12 of |t|), the print interval],
// so that an absurd hint neither trips the step-underflow guard nor skips a row.
double initialStep(const RunSettings& rs) {
    if (rs.method == IntegMethod::RK4) return rs.step;
    const double span = std::min(rs.printdt, rs.tf - rs.t0);
    const double tmax = std::max({1.0, std::abs(rs.t0), std::abs(rs.tf)});
    const double lower = std::max(1e-9 * span, kMinRelativeStep * tmax);
    const double hint = std::isfinite(rs.step) && rs.step > 0 ? rs.step : span;
    return std::min(std::max(hint, lower), span);
}

// Print rows are at T0 + k·PRINTDT for k = 1..count strictly before TF − tol;
// counted without a loop over k. Returns -1 when there are more than the limit.
long printCount(const RunSettings& rs, double tfTol) {
    const double est = std::floor((rs.tf - tfTol - rs.t0) / rs.printdt);
    if (!(est <= kMaxPrintRows)) return -1;
    long n = std::max(0L, static_cast<long>(est));
    auto before = [&](long k) { return rs.t0 + static_cast<double>(k) * rs.printdt < rs.tf - tfTol; };
    while (n > 0 && !before(n)) --n;    // rounding of the estimate: a step or two
    while (before(n + 1)) ++n;
    return n;
}

}  // namespace

History simulate(const ModelSpec& spec, const Model& m, const std::function<void(double)>& progress,
                 const StateHook& hook, const Recorder& recorder) {
    gsl_set_error_handler_off();
    Plant plant(buildIgnoringDiagnostics(spec, m));
    const RunSettings& rs = plant.simModel().run;
    OutputSet outputs(spec, m);
    History hist;
    hist.names = outputs.names();
    hist.controllerListing = plant.controllerListing();
    const int n = plant.layout().n;
    std::vector<double> y(n), row;
    plant.initial(rs.t0, y.data());
    plant.settle(rs.t0, y.data());

    GslContext ctx{&plant, rs.tf};
    gsl_odeiv2_system sys{gslRhs, gslJac, static_cast<size_t>(n), &ctx};
    const double h0 = initialStep(rs);
    std::vector<double> yerr(n);

    const std::vector<double> breaks = breakTimes(m, rs.t0, rs.tf);
    size_t nextBreak = 0;
    // print rows at T0 + k·PRINTDT strictly before TF (a row within rounding of TF is TF), then TF
    const double tfTol = 1e-12 * std::max(1.0, std::abs(rs.tf));
    const long nprint = printCount(rs, tfTol);
    double t = rs.t0, h = h0;

    auto fail = [&](const std::string& cause) {
        hist.complete = false;
        hist.failTime = t;
        hist.failCause = cause;
    };
    // validate() refuses these decks; a caller that skipped it gets a message, not a hang or a crash
    if (nprint < 0) {
        fail(fmt::format("TIME: more than {:.0e} print rows (TF - T0 = {:g}, PRINTDT = {:g}): give a larger PRINTDT",
                         kMaxPrintRows, rs.tf - rs.t0, rs.printdt));
        return hist;
    }
    if (!(h0 > 0) || !std::isfinite(h0)) {
        fail(fmt::format("INTEG: the step {:g} is not a positive number: give INTEG a STEP", h0));
        return hist;
    }
    GslObjects g(&sys, rs.method, h0, rs.abstol, rs.reltol);
    if (!g.driver) {
        fail(fmt::format("the integrator could not be set up (step {:g}, ABSTOL {:g}, RELTOL {:g})", h0, rs.abstol,
                         rs.reltol));
        return hist;
    }
    // a row to the recorder (streamed) and, unless it says not, to hist
    auto record = [&](double tr) {
        plant.side = FuncGen::Side::Right;
        if (!plant.evaluate(tr, y.data())) return false;
        outputs.values(plant, y.data(), row);
        if (recorder.row)
            if (std::string err = recorder.row(tr, row); !err.empty()) {
                plant.failure = err;
                return false;
            }
        if (recorder.keepRows) {
            hist.times.push_back(tr);
            hist.rows.push_back(row);
        }
        return true;
    };
    auto stopRequested = [&]() { return recorder.stop && *recorder.stop != 0; };
    auto stopNow = [&]() {
        fail("interrupted by " + (recorder.stopCause ? recorder.stopCause() : std::string("a signal")));
        return hist;
    };
    if (recorder.begin)
        if (std::string err = recorder.begin(hist.names); !err.empty()) {
            fail(err);
            return hist;
        }
    // the sampled blocks run first at T0
    if (!plant.evaluate(t, y.data()) || !plant.sample(t, y.data())) {
        fail(plant.failure);
        return hist;
    }
    if (!record(t)) {
        fail(plant.failure);
        return hist;
    }
    bool hookDone = !hook.call || hook.at < rs.t0;
    auto runHook = [&]() {
        plant.side = FuncGen::Side::Right;
        hook.call(plant, t, y);
        hookDone = true;
    };
    if (!hookDone && hook.at <= rs.t0) runHook();
    for (long k = 1; k <= nprint + 1; ++k) {
        double tPrint = k <= nprint ? rs.t0 + k * rs.printdt : rs.tf;
        if (tPrint > rs.tf) tPrint = rs.tf;
        long steps = 0;
        while (t < tPrint) {
            const double tSample = plant.nextSampleTime();
            double segEnd = nextBreak < breaks.size() ? std::min(breaks[nextBreak], tPrint) : tPrint;
            segEnd = std::min(segEnd, tSample);
            if (!hookDone) segEnd = std::min(segEnd, hook.at);
            ctx.segmentEnd = nextBreak < breaks.size() ? breaks[nextBreak] : rs.tf;
            if (!(segEnd > t)) {
                fail(fmt::format("a sample instant ({:.17g}) does not advance past t: the sample period is too small "
                                 "for the time values", segEnd));
                return hist;
            }
            int status = GSL_SUCCESS;
            if (rs.method == IntegMethod::RK4) {
                const double hs = std::min(rs.step, segEnd - t);
                if (!(t + hs > t) && segEnd - t > hs) {
                    fail(fmt::format("the RK4 step {:g} does not advance the time at t = {:.17g}: give a larger STEP", hs, t));
                    return hist;
                }
                status = gsl_odeiv2_step_apply(g.step, t, hs, y.data(), yerr.data(), nullptr, nullptr, &sys);
                if (status == GSL_SUCCESS) t = (segEnd - t - hs) <= 1e-15 * std::max(1.0, std::abs(t)) ? segEnd : t + hs;
            } else {
                status = gsl_odeiv2_evolve_apply(g.evolve, g.control, g.step, &sys, &t, segEnd, &h, y.data());
                if (status == GSL_SUCCESS && h < 1e-14 * std::max(1.0, std::abs(t)) && t < segEnd) {
                    fail(fmt::format("step size underflow (h = {:.3g})", h));
                    return hist;
                }
            }
            if (status != GSL_SUCCESS) {
                fail(plant.failure.empty() ? fmt::format("integrator failure (GSL status {})", status) : plant.failure);
                return hist;
            }
            for (double v : y)
                if (!std::isfinite(v) || std::abs(v) > kDivergence) {
                    fail(fmt::format("the state left the range ±{:g} (the solution diverged)", kDivergence));
                    return hist;
                }
            if (rs.method != IntegMethod::RK4 && ++steps > kMaxStepsPerPrint) {
                fail(fmt::format("more than {} integration steps between print times (h = {:.3g}): the "
                                 "problem is stiff or diverging; try INTEG MSBDF or check the model", kMaxStepsPerPrint, h));
                return hist;
            }
            bool restart = false;
            if (!hookDone && t >= hook.at) {
                runHook();
                restart = true;
            }
            if (nextBreak < breaks.size() && t >= breaks[nextBreak]) {
                ++nextBreak;
                restart = true;
            }
            if (t >= tSample) {
                // sample instant: sensors at t_k, due blocks update, outputs held
                plant.side = FuncGen::Side::Right;
                if (!plant.evaluate(t, y.data()) || !plant.sample(t, y.data())) {
                    fail(plant.failure);
                    return hist;
                }
                restart = true;
            }
            if (restart) {
                // restart cleanly after a discontinuity
                gsl_odeiv2_evolve_reset(g.evolve);
                gsl_odeiv2_step_reset(g.step);
                h = std::min(h0, h > 0 ? h : h0);
            }
            // between print times too, so that a long print interval still shows progress
            if (progress) progress((t - rs.t0) / (rs.tf - rs.t0));
            if (stopRequested()) return stopNow();
        }
        if (!record(tPrint)) {
            fail(plant.failure);
            return hist;
        }
        if (stopRequested()) return stopNow();
        if (progress) progress((tPrint - rs.t0) / (rs.tf - rs.t0));
    }
    return hist;
}

}  // namespace tt
