#include "sim/devices.hpp"
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fmt/format.h>

namespace tt {

namespace {

Vector3d vec(const Vec3& v) { return Vector3d(v[0], v[1], v[2]); }

Vector3d unitOr(const Vec3& v) {
    const Vector3d a = vec(v);
    return a.norm() > 0 ? Vector3d(a.normalized()) : Vector3d::UnitX();
}

}  // namespace

Devices buildDevices(const ModelSpec& spec, const Model& m) {
    Devices d;
    std::vector<const ActuatorSpec*> acts;
    for (const ActuatorSpec& a : spec.actuators) acts.push_back(&a);
    std::sort(acts.begin(), acts.end(), [](auto* x, auto* y) { return x->id < y->id; });
    for (const ActuatorSpec* a : acts) {
        ActuatorDef ad;
        ad.id = a->id;
        ad.type = a->type;
        ad.gain = a->gain;
        ad.limit = a->limit;
        ad.axis = unitOr(a->axis);
        if (a->type == ActuatorType::TMotor) {
            ad.hinge = m.bodyIndex(a->body);
            ad.dof = a->node - 1;
            const HingeDof* hd = ad.hinge >= 0 ? m.bodies[ad.hinge].dof(a->node) : nullptr;
            ad.speed = hd ? hd->u : -1;
        } else {
            ad.node = findNode(m, a->body, a->node);
        }
        if (a->type == ActuatorType::Hydr) {
            ad.ref = findNode(m, a->rbody, a->rnode);
            ad.tau = a->param;
            if (ad.tau > 0) {
                ad.state = d.nStates++;
                d.stateNames.push_back(fmt::format("A{}.X", a->id));
            }
        }
        if (a->type == ActuatorType::Wheel)
            for (size_t w = 0; w < m.wheels.size(); ++w)
                if (m.wheels[w].actuator == a->id) ad.wheel = static_cast<int>(w);
        for (const JetLogicSpec& j : spec.jetlogic)
            if (j.actuator == a->id && a->type == ActuatorType::Jet) {
                ad.logicThresh = j.thresh;
                ad.logicHyst = j.hyst;
                ad.logicPeriod = j.period;
                // whole periods covering MINON, at least the firing sample itself
                ad.logicMinOnSamples = std::max(1LL, static_cast<long long>(std::ceil(j.minon / j.period - 1e-9)));
            }
        d.actuators.push_back(ad);
    }
    std::vector<const SensorSpec*> sens;
    for (const SensorSpec& s : spec.sensors) sens.push_back(&s);
    std::sort(sens.begin(), sens.end(), [](auto* x, auto* y) { return x->id < y->id; });
    for (const SensorSpec* s : sens) {
        SensorDef sd;
        sd.id = s->id;
        sd.type = s->type;
        sd.gain = s->gain;
        sd.bias = s->bias;
        sd.axis = unitOr(s->axis);
        if (s->type == SensorType::Tach || s->type == SensorType::Pot) {
            sd.hinge = m.bodyIndex(s->body);
            sd.dof = s->node - 1;
        } else {
            sd.node = findNode(m, s->body, s->node);
        }
        if (s->type == SensorType::Pos || s->type == SensorType::Vel) sd.ref = findNode(m, s->rbody, s->rnode);
        if (s->type == SensorType::IGyro) {
            sd.state = d.nStates++;
            d.stateNames.push_back(fmt::format("S{}.X", s->id));
        }
        for (const SNoiseSpec& n : spec.snoise)
            if (n.sensor == s->id) {
                sd.noiseSigma = n.sigma;
                sd.noiseDt = n.dt;
                sd.noiseSeed = n.seed;
            }
        for (const SQuantSpec& q : spec.squant)
            if (q.sensor == s->id) sd.quantStep = q.step;
        for (const SLagSpec& l : spec.slag)
            if (l.sensor == s->id) {
                sd.lagTau = l.tau;
                sd.lagSettled = l.settled;
            }
        d.sensors.push_back(sd);
    }
    // the sensor filters' states after the HYDR lags and IGYRO integrals
    for (SensorDef& sd : d.sensors)
        if (sd.lagTau > 0) {
            sd.lagState = d.nStates++;
            d.stateNames.push_back(fmt::format("S{}.L", sd.id));
        }
    return d;
}

namespace {

// The free speeds of body k (hinge DOFs, modes), and of its wheels when asked.
void bodySpeeds(const Model& m, int k, bool wheels, std::vector<int>& out) {
    const Body& b = m.bodies[k];
    for (const std::vector<HingeDof>* dofs : {&b.rot, &b.tran})
        for (const HingeDof& d : *dofs)
            if (d.u >= 0) out.push_back(d.u);
    for (int l = 0; l < b.nmodes; ++l) out.push_back(b.etaU + l);
    if (wheels)
        for (int w : b.wheels) out.push_back(m.wheels[w].u);
}

// The free speeds of body k and of its ancestors (none for the inertial frame).
std::vector<int> pathSpeeds(const Model& m, int k) {
    std::vector<int> v;
    for (; k >= 0; k = m.bodies[k].parent) bodySpeeds(m, k, false, v);
    return v;
}

// For each body, one free speed of the body or of its nearest ancestor that has
// one (-1: none up to the inertial frame). Memoized walk, O(n) over the tree.
std::vector<int> representativeSpeeds(const Model& m) {
    const size_t n = m.bodies.size();
    std::vector<int> rep(n, -1);
    std::vector<char> done(n, 0);
    std::vector<int> path;
    for (size_t k = 0; k < n; ++k) {
        int j = static_cast<int>(k);
        while (j >= 0 && !done[static_cast<size_t>(j)]) {
            path.push_back(j);
            j = m.bodies[static_cast<size_t>(j)].parent;
        }
        int above = j >= 0 ? rep[static_cast<size_t>(j)] : -1;
        for (size_t i = path.size(); i-- > 0;) {   // from the top down
            const int b = path[i];
            std::vector<int> own;
            bodySpeeds(m, b, false, own);
            above = own.empty() ? above : own.front();
            rep[static_cast<size_t>(b)] = above;
            done[static_cast<size_t>(b)] = 1;
        }
        path.clear();
    }
    return rep;
}

int root(std::vector<int>& parent, int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
}

}  // namespace

PlantFeedthrough plantFeedthrough(const Model& m, const Devices& d) {
    // Blocks of M (union-find over the speeds): a body's speeds, its wheels'
    // spins and the speeds of its ancestors are coupled.
    std::vector<int> block(static_cast<size_t>(m.ns));
    for (int i = 0; i < m.ns; ++i) block[i] = i;
    // Linking a body's speeds to one speed of its nearest ancestor with speeds is
    // enough (that one is linked to its own ancestors): O(n), not O(n · depth).
    const std::vector<int> rep = representativeSpeeds(m);
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        std::vector<int> own;
        bodySpeeds(m, static_cast<int>(k), true, own);
        if (own.empty()) continue;
        const int parent = m.bodies[k].parent;
        if (parent >= 0 && rep[static_cast<size_t>(parent)] >= 0) own.push_back(rep[static_cast<size_t>(parent)]);
        for (int s : own) block[root(block, s)] = root(block, own.front());
    }
    auto blocksOf = [&](const std::vector<int>& speeds) {
        std::vector<int> v;
        for (int s : speeds) v.push_back(root(block, s));
        return v;
    };
    PlantFeedthrough p;
    for (const ActuatorDef& a : d.actuators) {
        std::vector<int> reach;
        switch (a.type) {
        case ActuatorType::Jet: reach = pathSpeeds(m, a.node.body); break;
        case ActuatorType::Hydr:
            if (a.tau > 0) break;   // a lag: the force is a state, not the command
            reach = pathSpeeds(m, a.node.body);
            for (int s : pathSpeeds(m, a.ref.body)) reach.push_back(s);
            break;
        case ActuatorType::Wheel:
            if (a.wheel < 0) break;
            reach = pathSpeeds(m, m.wheels[a.wheel].body);
            reach.push_back(m.wheels[a.wheel].u);
            break;
        case ActuatorType::TMotor:
            if (a.speed >= 0) reach.push_back(a.speed);
            break;
        }
        const std::vector<int> from = blocksOf(reach);
        for (const SensorDef& s : d.sensors) {
            if (s.type != SensorType::Accel || s.lagState >= 0) continue;   // a lagged reading is a state
            const std::vector<int> to = blocksOf(pathSpeeds(m, s.node.body));
            const bool coupled = std::any_of(from.begin(), from.end(), [&](int b) {
                return std::find(to.begin(), to.end(), b) != to.end();
            });
            if (coupled) p.pairs.emplace_back(a.id, s.id);
        }
    }
    return p;
}

double actuatorDemand(const ActuatorDef& a, double command) {
    const double v = a.gain * command;
    return a.limit > 0 ? std::clamp(v, -a.limit, a.limit) : v;
}

void applyActuators(const Model& m, const Devices& d, const double* applied, Workspace& ws) {
    for (WheelKin& wk : ws.wheels) wk.torque = 0;
    for (size_t i = 0; i < d.actuators.size(); ++i) {
        const ActuatorDef& a = d.actuators[i];
        const double F = applied[i];
        switch (a.type) {
        case ActuatorType::Jet: {
            // force along the axis of the node frame, at the node
            const FrameKin n = nodeFrame(m, ws, a.node);
            const Vector3d f = n.R * a.axis * F;
            applyWrench(m, ws, a.node, wrenchAt(n.p, f, Vector3d::Zero()));
            ws.appliedPower += f.dot(n.v);
            break;
        }
        case ActuatorType::Hydr: {
            // equal and opposite forces along the line, positive pushing apart
            const FrameKin n1 = nodeFrame(m, ws, a.node), n2 = nodeFrame(m, ws, a.ref);
            const Vector3d dvec = n2.p - n1.p;
            const double len = dvec.norm();
            if (len == 0) break;
            const Vector3d e = dvec / len;
            applyWrench(m, ws, a.ref, wrenchAt(n2.p, F * e, Vector3d::Zero()));
            applyWrench(m, ws, a.node, wrenchAt(n1.p, -F * e, Vector3d::Zero()));
            ws.appliedPower += F * e.dot(n2.v - n1.v);
            break;
        }
        case ActuatorType::Wheel:
            if (a.wheel >= 0) {
                // motor torque τ on the rotor (its spin equation); −τ on the carrier
                // cancels it in the carrier's subtree sum, which already holds the rotor
                ws.wheels[a.wheel].torque = F;
                ws.wheels[a.wheel].W.head<3>() -= ws.wheels[a.wheel].aN * F;
                ws.appliedPower += F * ws.wheels[a.wheel].omega;
            }
            break;
        case ActuatorType::TMotor:
            // generalized active force of the DOF only (the motor sits in the hinge)
            if (a.hinge >= 0 && a.dof >= 0 && a.dof < 6) {
                ws.bodies[a.hinge].Qhinge[a.dof] += F;
                ws.appliedPower += F * ws.bodies[a.hinge].qd[a.dof];
            }
            break;
        }
    }
}

double gyroRate(const Model& m, const SensorDef& s, const Workspace& ws) {
    const FrameKin n = nodeFrame(m, ws, s.node);
    return (n.R.transpose() * n.w).dot(s.axis);
}

void measureSensors(const Model& m, const Devices& d, const Workspace& ws, const double* deviceStates,
                    bool withAccel, const double* noise, bool ideal, double* raw, double* out) {
    for (size_t i = 0; i < d.sensors.size(); ++i) {
        const SensorDef& s = d.sensors[i];
        const bool accelLater = s.type == SensorType::Accel && !withAccel;
        double v = 0;
        switch (s.type) {
        case SensorType::RGyro: v = gyroRate(m, s, ws); break;
        case SensorType::IGyro: v = deviceStates[s.state]; break;
        case SensorType::Accel: {
            if (accelLater) break;
            // specific force: inertial acceleration of the node minus gravity, node axes
            const FrameKin n = nodeFrame(m, ws, s.node);
            const Vector3d a = n.aB + n.AJ.tail<3>() + n.AJ.head<3>().cross(n.p) - m.gravity;
            v = (n.R.transpose() * a).dot(s.axis);
            break;
        }
        case SensorType::Pos: {
            const FrameKin n = nodeFrame(m, ws, s.node), r = nodeFrame(m, ws, s.ref);
            v = (r.R.transpose() * (n.p - r.p)).dot(s.axis);
            break;
        }
        case SensorType::Vel: {
            const FrameKin n = nodeFrame(m, ws, s.node), r = nodeFrame(m, ws, s.ref);
            v = (r.R.transpose() * (n.v - r.v - r.w.cross(n.p - r.p))).dot(s.axis);
            break;
        }
        case SensorType::Tach: v = s.hinge >= 0 ? ws.bodies[s.hinge].qd[s.dof] : 0; break;
        case SensorType::Pot: v = s.hinge >= 0 ? ws.bodies[s.hinge].q[s.dof] : 0; break;
        }
        if (!accelLater) raw[i] = v;
        if (s.lagState >= 0) v = deviceStates[s.lagState];
        else if (accelLater) continue;
        double y = s.gain * v + s.bias;
        if (!ideal) {
            y += noise[i];
            if (s.quantStep > 0) y = s.quantStep * std::round(y / s.quantStep);
        }
        out[i] = y;
    }
}

namespace {

// SplitMix64 (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
std::uint64_t splitmix(std::uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

// A uniform number in (0, 1) from 53 bits of a hash.
double unitOpen(std::uint64_t h) { return (static_cast<double>(h >> 11) + 0.5) * 0x1.0p-53; }

}  // namespace

double noiseSample(int seed, int sensorId, long long k) {
    const std::uint64_t stream =
        splitmix(splitmix(static_cast<std::uint64_t>(static_cast<std::uint32_t>(seed))) ^ static_cast<std::uint64_t>(static_cast<std::uint32_t>(sensorId)));
    const std::uint64_t c = 2 * static_cast<std::uint64_t>(k);
    const double u1 = unitOpen(splitmix(stream ^ splitmix(c))), u2 = unitOpen(splitmix(stream ^ splitmix(c + 1)));
    return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);   // Box–Muller
}

void jetLogicStep(const ActuatorDef& a, double v, long long k, int& state, long long& firedAt) {
    if (state != 0) {
        const bool held = k - firedAt < a.logicMinOnSamples;
        if (!held && state * v < a.logicThresh - a.logicHyst) state = 0;
    }
    if (state == 0) {
        if (v >= a.logicThresh) state = 1;
        else if (v <= -a.logicThresh) state = -1;
        if (state != 0) firedAt = k;
    }
}

}  // namespace tt
