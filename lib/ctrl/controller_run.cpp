// Running the controller: continuous evaluation (Eqs. 31–32), sampling of the
// discrete blocks, USER calls. Nothing here allocates except on an error.
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <fmt/format.h>
#include "ctrl/controller_impl.hpp"

namespace tt {

int Controller::nSensors() const { return static_cast<int>(p_->sensorIds.size()); }
int Controller::nFuncs() const { return static_cast<int>(p_->funcIds.size()); }
int Controller::nActuators() const { return static_cast<int>(p_->actuatorIds.size()); }
bool Controller::empty() const {
    return p_->cont.empty() && p_->disc.empty() && p_->limits.empty() && p_->users.empty() && p_->quad.ny() == 0;
}
int Controller::nContinuousStates() const { return static_cast<int>(p_->xNames.size()); }
const std::vector<std::string>& Controller::continuousStateNames() const { return p_->xNames; }
const Quad& Controller::continuous() const { return p_->quad; }
const std::vector<double>& Controller::samplePeriods() const { return p_->periods; }
const Quad& Controller::discrete(int group) const { return p_->dquad[static_cast<size_t>(group)]; }
const std::vector<std::string>& Controller::sampledUserStateNames() const { return p_->xusNames; }

ControllerState Controller::initialState() const {
    const Impl& m = *p_;
    ControllerState s;
    s.x = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m.xNames.size()));   // block states start at 0
    for (const Quad& q : m.dquad) s.xd.push_back(Eigen::VectorXd::Zero(q.nx()));
    s.xus = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(m.xusNames.size()));
    s.held = Eigen::VectorXd::Zero(m.quad.nu());
    s.nextSample.assign(m.periods.size(), 0);
    return s;
}

ControllerWork Controller::workspace() const {
    const Impl& m = *p_;
    ControllerWork w;
    w.u = Eigen::VectorXd::Zero(m.quad.nu());
    w.r = Eigen::VectorXd::Zero(m.quad.ny());
    w.y = Eigen::VectorXd::Zero(m.Cy.rows());
    w.xtmp = Eigen::VectorXd::Zero(m.maxDiscNx);
    size_t nin = 0, nout = 0, nx = 0;
    for (const Impl::UserBlock& u : m.users) {
        w.user.push_back(u.proto);
        nin += static_cast<size_t>(u.card.nin);
        nout += static_cast<size_t>(u.card.nout);
        nx += static_cast<size_t>(u.card.nstate);
    }
    w.userIn.assign(nin, 0.0);
    w.userOut.assign(nout, 0.0);
    w.userX.assign(nx, 0.0);
    w.userXdot.assign(nx, 0.0);
    w.due.assign(m.periods.size(), 0);
    w.error.reserve(256);
    return w;
}

namespace {
using Impl = Controller::Impl;

enum class UserCall { Output, Derivative, Update };

// Quadruple output row i = C_i x + D_i u with the current u.
double rowValue(const Impl& m, int row, const ControllerState& s, const ControllerWork& w) {
    double v = m.quad.D.row(row).dot(w.u);
    if (m.nxq > 0) v += m.quad.C.row(row).dot(s.x.head(m.nxq));
    return v;
}

// Points the block at this workspace's buffers, copies the states in and calls.
bool callUser(const Impl& m, int ui, UserCall call, double t, const ControllerState& s, ControllerWork& w) {
    const Impl::UserBlock& u = m.users[static_cast<size_t>(ui)];
    tt_user_block& b = w.user[static_cast<size_t>(ui)];
    b.t = t;
    b.in = w.userIn.data() + u.bufIn;
    b.out = w.userOut.data() + u.bufOut;
    b.x = w.userX.data() + u.bufX;
    b.xdot = w.userXdot.data() + u.bufX;
    b.msg[0] = '\0';
    const Eigen::VectorXd& xs = u.card.period > 0 ? s.xus : s.x;
    for (int j = 0; j < u.card.nstate; ++j) b.x[j] = xs[u.x0 + j];
    const tt_user_table& tab = u.lib->table();
    const int rc = call == UserCall::Output ? tab.output(&b) : call == UserCall::Derivative ? tab.derivative(&b) : tab.update(&b);
    if (rc == 0) return true;
    static constexpr const char* names[] = {"output", "derivative", "update"};
    const std::string_view msg = userMessage(b);   // the block may leave msg unterminated
    w.error = fmt::format("USER {} {} at t={}: {}", u.card.id, names[static_cast<int>(call)], t,
                          msg.empty() ? std::string_view("failed") : msg);
    return false;
}

// USER inputs from the quadruple's output rows.
void userInputs(const Impl& m, int ui, const ControllerState& s, ControllerWork& w) {
    const Impl::UserBlock& u = m.users[static_cast<size_t>(ui)];
    for (int j = 0; j < u.card.nin; ++j) w.userIn[static_cast<size_t>(u.bufIn + j)] = rowValue(m, u.in0 + j, s, w);
}

// Sensors, functions and held sampled outputs into u.
void fillSources(const Impl& m, std::span<const double> sensors, std::span<const double> funcs,
                 const ControllerState& s, ControllerWork& w) {
    for (size_t i = 0; i < m.sensorCol.size(); ++i)
        if (m.sensorCol[i] >= 0) w.u[m.sensorCol[i]] = sensors[i];
    for (size_t i = 0; i < m.funcCol.size(); ++i)
        if (m.funcCol[i] >= 0) w.u[m.funcCol[i]] = funcs[i];
    for (int c : m.heldCols) w.u[c] = s.held[c];
}

// Continuous USER blocks without feed-through: outputs from t and x only.
bool contUserOutputs(const Impl& m, double t, const ControllerState& s, ControllerWork& w) {
    for (int ui : m.contUserNoFt) {
        if (!callUser(m, ui, UserCall::Output, t, s, w)) return false;
        const Impl::UserBlock& u = m.users[static_cast<size_t>(ui)];
        for (int k = 0; k < u.card.nout; ++k) w.u[u.out0 + k] = w.userOut[static_cast<size_t>(u.bufOut + k)];
    }
    return true;
}

// One step of a plan. `due` (sampling only) says which groups sample now;
// outputs of sampled blocks are held in *hs.
bool runStep(const Impl& m, const Impl::Step& st, double t, const ControllerState& s, ControllerWork& w,
             const std::vector<char>* due, ControllerState* hs) {
    switch (st.kind) {
    case Impl::StepKind::Limit: {
        const Impl::LimitBlock& l = m.limits[static_cast<size_t>(st.index)];
        const double v = rowValue(m, l.in, s, w);
        w.u[l.out] = w.unsaturatedLimits ? v : std::min(std::max(v, l.lower), l.upper);
        return true;
    }
    case Impl::StepKind::User: {
        const Impl::UserBlock& u = m.users[static_cast<size_t>(st.index)];
        const bool sampled = u.card.period > 0;
        if (sampled && !(due && (*due)[static_cast<size_t>(u.group)])) return true;
        userInputs(m, st.index, s, w);
        if (!callUser(m, st.index, UserCall::Output, t, s, w)) return false;
        for (int k = 0; k < u.card.nout; ++k) {
            const double v = w.userOut[static_cast<size_t>(u.bufOut + k)];
            w.u[u.out0 + k] = v;
            if (sampled) hs->held[u.out0 + k] = v;
        }
        return true;
    }
    case Impl::StepKind::Disc: {
        const Impl::DiscBlock& d = m.disc[static_cast<size_t>(st.index)];
        if (!(due && (*due)[static_cast<size_t>(d.group)])) return true;
        // y_k,i = C_i x_k + D_i u_k, the inputs read from the network now.
        double y = 0;
        for (int j = 0; j < d.q.nu(); ++j)
            if (d.q.D(st.channel, j) != 0) y += d.q.D(st.channel, j) * rowValue(m, d.in0 + j, s, w);
        if (d.q.nx() > 0) y += d.q.C.row(st.channel).dot(s.xd[static_cast<size_t>(d.group)].segment(d.x0, d.q.nx()));
        w.u[d.out0 + st.channel] = y;
        hs->held[d.out0 + st.channel] = y;
        return true;
    }
    }
    return true;
}

// r = C x + D u and the continuous block outputs y = Cy x + Dy u.
void networkOutputs(const Impl& m, const ControllerState& s, ControllerWork& w) {
    w.r.noalias() = m.quad.D * w.u;
    w.y.noalias() = m.Dy * w.u;
    if (m.nxq > 0) {
        w.r.noalias() += m.quad.C * s.x.head(m.nxq);
        w.y.noalias() += m.Cy * s.x.head(m.nxq);
    }
}
}  // namespace

bool Controller::evaluate(double t, std::span<const double> sensors, std::span<const double> funcs,
                          const ControllerState& s, ControllerWork& w, std::span<double> commands,
                          std::span<double> xdot) const {
    const Impl& m = *p_;
    fillSources(m, sensors, funcs, s, w);
    if (!contUserOutputs(m, t, s, w)) return false;
    for (const Impl::Step& st : m.rhsPlan)
        if (!runStep(m, st, t, s, w, nullptr, nullptr)) return false;
    networkOutputs(m, s, w);
    for (size_t a = 0; a < m.actRow.size() && a < commands.size(); ++a)
        commands[a] = m.actRow[a] >= 0 ? w.r[m.actRow[a]] : 0.0;
    if (xdot.empty()) return true;
    // Eq. (31): ẋ = A x + B u, then the continuous USER derivatives.
    Eigen::Map<Eigen::VectorXd> xd(xdot.data(), static_cast<Eigen::Index>(xdot.size()));
    if (m.nxq > 0) {
        xd.head(m.nxq).noalias() = m.quad.B * w.u;
        xd.head(m.nxq).noalias() += m.quad.A * s.x.head(m.nxq);
    }
    for (int ui : m.contUserStates) {
        userInputs(m, ui, s, w);
        if (!callUser(m, ui, UserCall::Derivative, t, s, w)) return false;
        const Impl::UserBlock& u = m.users[static_cast<size_t>(ui)];
        for (int j = 0; j < u.card.nstate; ++j) xd[u.x0 + j] = w.userXdot[static_cast<size_t>(u.bufX + j)];
    }
    return true;
}

double Controller::nextSampleTime(const ControllerState& s) const {
    const Impl& m = *p_;
    double t = std::numeric_limits<double>::infinity();
    for (size_t g = 0; g < m.periods.size(); ++g)
        t = std::min(t, m.t0 + static_cast<double>(s.nextSample[g]) * m.periods[g]);
    return t;
}

bool Controller::sample(double t, std::span<const double> sensors, std::span<const double> funcs,
                        ControllerState& s, ControllerWork& w) const {
    const Impl& m = *p_;
    std::vector<char>& due = w.due;   // preallocated, one flag per group
    bool any = false;
    for (size_t g = 0; g < m.periods.size(); ++g) {
        const double tk = m.t0 + static_cast<double>(s.nextSample[g]) * m.periods[g];
        due[g] = t >= tk - 1e-9 * m.periods[g];
        any = any || due[g];
    }
    if (!any) return true;
    // Outputs y_k in signal-flow order, each reading the outputs updated before it.
    fillSources(m, sensors, funcs, s, w);
    if (!contUserOutputs(m, t, s, w)) return false;
    for (const Impl::Step& st : m.samplePlan)
        if (!runStep(m, st, t, s, w, &due, &s)) return false;
    networkOutputs(m, s, w);
    // States: x_{k+1} = A x_k + B u_k with the inputs u_k of this instant.
    for (const Impl::DiscBlock& d : m.disc) {
        if (!due[static_cast<size_t>(d.group)] || d.q.nx() == 0) continue;
        Eigen::VectorXd& xg = s.xd[static_cast<size_t>(d.group)];
        w.xtmp.head(d.q.nx()).noalias() = d.q.A * xg.segment(d.x0, d.q.nx());
        w.xtmp.head(d.q.nx()).noalias() += d.q.B * w.r.segment(d.in0, d.q.nu());
        xg.segment(d.x0, d.q.nx()) = w.xtmp.head(d.q.nx());
    }
    for (size_t ui = 0; ui < m.users.size(); ++ui) {
        const Impl::UserBlock& u = m.users[ui];
        if (u.card.period <= 0 || !due[static_cast<size_t>(u.group)] || u.card.nstate == 0) continue;
        for (int j = 0; j < u.card.nin; ++j) w.userIn[static_cast<size_t>(u.bufIn + j)] = w.r[u.in0 + j];
        if (!callUser(m, static_cast<int>(ui), UserCall::Update, t, s, w)) return false;
        for (int j = 0; j < u.card.nstate; ++j) s.xus[u.x0 + j] = w.userX[static_cast<size_t>(u.bufX + j)];
    }
    for (size_t g = 0; g < m.periods.size(); ++g)
        if (due[g]) ++s.nextSample[g];
    return true;
}

int Controller::signalIndex(std::string_view name) const {
    if (name.size() < 2) return -1;
    const char kind = static_cast<char>(std::toupper(static_cast<unsigned char>(name[0])));
    int id = 0, k = 1;
    const char* end = name.data() + name.size();
    auto [p, ec] = std::from_chars(name.data() + 1, end, id);
    if (ec != std::errc()) return -1;
    if (p != end) {
        if (*p != '.') return -1;
        auto [q, ec2] = std::from_chars(p + 1, end, k);
        if (ec2 != std::errc() || q != end) return -1;
    }
    const std::vector<Impl::SignalRef>& sig = p_->signals;
    for (size_t i = 0; i < sig.size(); ++i)
        if (sig[i].kind == kind && sig[i].id == id && sig[i].k == k) return static_cast<int>(i);
    return -1;
}

double Controller::signal(int index, const ControllerWork& w) const {
    const Impl::SignalRef& r = p_->signals[static_cast<size_t>(index)];
    return r.where == 'u' ? w.u[r.index] : w.y[r.index];
}

bool Controller::dependsDirectly(int actuatorIndex, int sensorIndex) const {
    return p_->depends[static_cast<size_t>(actuatorIndex) * p_->sensorIds.size() + static_cast<size_t>(sensorIndex)] != 0;
}

}  // namespace tt
