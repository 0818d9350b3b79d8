// The staged dynamics pipeline (fwdPosition → forces → fwdAcceleration) and its
// DynStatus: what failed and where, for the program and the tests alike.
#include <cmath>
#include "fixture.hpp"

using namespace tt;
using namespace tt::test;

namespace {

// Body 2, a point mass at its own hinge point, turns about x and moves no mass:
// its row and column of M are exactly zero (speed index 1, H2.U1).
const char* kDeadDof =
    "BODY,1,RIGID,1.0,0.5,0,0\n+,0.1,0.1,0.1\nNODE,1,1,1.0,0,0\n"
    "HINGE,1,0,0\nHROT,1,0,0,1\nHINIT,1,1,0,0.2\n"
    "BODY,2,RIGID,2.0,0,0,0\n+,0,0,0\nHINGE,2,1,1\nHROT,2,1,0,0\n"
    "GRAVITY,0,-9.81,0\nTIME,0,1,0.1\n";

const char* kPendulum =
    "BODY,1,RIGID,1.0,0,-1.0,0\n+,0,0,0\nHINGE,1,0,0\nHROT,1,0,0,1\nHINIT,1,1,0.3,0.1\nGRAVITY,0,-9.81,0\nTIME,0,1,0.1\n";

struct State {
    std::vector<double> q, u;
    explicit State(const Model& m) : q(static_cast<size_t>(m.nq)), u(static_cast<size_t>(m.ns)) {
        initialState(m, 0.0, q.data(), u.data());
    }
};

}  // namespace

TEST_CASE("forwardDynamics: a DOF that moves no mass is NotPositiveDefinite at that speed") {
    const Loaded L = loadOk(kDeadDof);
    Workspace ws(L.model);
    State s(L.model);
    const DynStatus st = forwardDynamics(L.model, 0.0, s.q.data(), s.u.data(), ws, DynSolver::Cholesky);
    CHECK(st.code == DynStatus::Code::NotPositiveDefinite);
    REQUIRE(st.speed >= 0);
    CHECK(L.model.speedNames[static_cast<size_t>(st.speed)] == "H2.U1");
    CHECK_FALSE(evaluateDynamics(L.model, 0.0, s.q.data(), s.u.data(), ws));
}

TEST_CASE("forwardDynamics: an infinite speed gives NonFinite, not a speed") {
    const Loaded L = loadOk(kPendulum);
    Workspace ws(L.model);
    State s(L.model);
    s.u[0] = INFINITY;
    const DynStatus st = forwardDynamics(L.model, 0.0, s.q.data(), s.u.data(), ws);
    CHECK(st.code == DynStatus::Code::NonFinite);
    CHECK(st.speed == -1);
}

TEST_CASE("forwardDynamics: the pendulum's acceleration is -g/l sin(q) and the status is Ok") {
    const Loaded L = loadOk(kPendulum);
    Workspace ws(L.model);
    State s(L.model);
    const DynStatus st = forwardDynamics(L.model, 0.0, s.q.data(), s.u.data(), ws);
    REQUIRE(st.ok());
    // point mass 1 kg at 1 m below the hinge about z: l·u̇ = -g sin q
    CHECK(ws.udot(0) == doctest::Approx(-9.81 * std::sin(0.3)).epsilon(1e-12));
}

TEST_CASE("the program's evaluation runs the same stages: Plant::evaluate's u̇ is forwardDynamics' bit for bit") {
    const Loaded L = loadOk(kPendulum);
    Plant plant(L.spec, L.model);
    std::vector<double> y(static_cast<size_t>(plant.layout().n));
    plant.initial(0.0, y.data());
    REQUIRE(plant.evaluate(0.25, y.data()));
    Workspace ws(L.model);
    REQUIRE(forwardDynamics(L.model, 0.25, y.data(), y.data() + L.model.nq, ws).ok());
    CHECK(ws.udot(0) == plant.ws().udot(0));
}
