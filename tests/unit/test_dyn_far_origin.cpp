// A model far from the origin of N. Newton's laws do not care where the origin
// is: translating a model by a constant vector s leaves its accelerations
// unchanged, moves every position by s, changes the potential energy of uniform
// gravity by −M g·s and the angular momentum about O by s × P (P the linear
// momentum). The equations are formed about a reference point that moves with
// the model (dyn/dynamics.hpp), so that these hold to rounding even thousands of
// kilometres away, and an adaptive integrator takes the same steps there as at
// the origin (it used to slow down as a free flier drifted away: the moment
// parts of twists and wrenches about O grew with the distance and their
// cancellations fed rounding noise into u̇).
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <cmath>
#include "fixture.hpp"
#include "tree_decks.hpp"

using namespace tt;
using namespace tt::test;

namespace {

const Vector3d kShift(3.0e5, -2.0e5, 1.0e5);

std::string shiftedTree(bool gravity, const Vector3d& s) {
    // free flier (SPHERE + 3 translations), no spring to the ground; the root's
    // hinge point moved to s
    std::string d = branchedTree({}, "SPHERE", gravity, true, false);
    if (!s.isZero(0)) d += fmt::format("HPOINT,7,{},{},{}\n", s(0), s(1), s(2));
    return d;
}

struct Snapshot {
    Eigen::VectorXd udot;
    double T = 0, V = 0, mass = 0;
    Vector3d H, P, rootPos, flexNode;
};

Snapshot snapshot(const Loaded& L) {
    const Model& m = L.model;
    Workspace ws(m);
    std::vector<double> q(m.nq), u(m.ns);
    initialState(m, 0, q.data(), u.data());
    REQUIRE(evaluateDynamics(m, 0, q.data(), u.data(), ws));
    Snapshot s;
    s.udot = ws.udot;
    s.T = kineticEnergy(m, ws);
    s.V = potentialEnergy(m, ws);
    s.H = angularMomentum(m, ws);
    s.P = linearMomentum(m, ws);
    s.rootPos = ws.origin + ws.bodies[m.bodyIndex(7)].f.p;
    s.flexNode = ws.origin + nodeFrame(m, ws, findNode(m, 3, 2)).p;
    for (const Body& b : m.bodies) {
        s.mass += b.mass;
        for (const Node& n : b.nodes) s.mass += b.type == BodyType::Flex ? n.mass : 0.0;
    }
    return s;
}

// Right-hand-side evaluations of RKF45 at tolerance 1e-10 over [0, tf].
long evaluationsToIntegrate(const Loaded& L, double tf) {
    Plant plant(L.spec, L.model);
    struct Counted {
        Plant* p;
        long calls = 0;
    } c{&plant};
    auto f = [](double t, const double y[], double dydt[], void* param) -> int {
        auto* cc = static_cast<Counted*>(param);
        ++cc->calls;
        return cc->p->rhs(t, y, dydt) ? GSL_SUCCESS : GSL_EBADFUNC;
    };
    const int n = plant.layout().n;
    gsl_odeiv2_system sys{f, nullptr, static_cast<size_t>(n), &c};
    gsl_odeiv2_driver* drv = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rkf45, 1e-3, 1e-10, 1e-10);
    std::vector<double> y(n);
    plant.initial(0, y.data());
    double t = 0;
    const int status = gsl_odeiv2_driver_apply(drv, &t, tf, y.data());
    gsl_odeiv2_driver_free(drv);
    REQUIRE(status == GSL_SUCCESS);
    return c.calls;
}

}  // namespace

TEST_CASE("far from the origin: the same accelerations; positions, V and H shift as Newton says") {
    for (bool gravity : {false, true}) {
        CAPTURE(gravity);
        const Loaded A = loadOk(shiftedTree(gravity, Vector3d::Zero()));
        const Loaded B = loadOk(shiftedTree(gravity, kShift));
        const Snapshot a = snapshot(A), b = snapshot(B);
        // accelerations: to rounding of the positions themselves (|s| ε ≈ 1e-10 m)
        CHECK((b.udot - a.udot).lpNorm<Eigen::Infinity>() < 1e-8 * a.udot.lpNorm<Eigen::Infinity>());
        CHECK(std::abs(b.T - a.T) < 1e-12 * a.T);
        CHECK((b.rootPos - a.rootPos - kShift).norm() < 1e-9);
        CHECK((b.flexNode - a.flexNode - kShift).norm() < 1e-9);
        CHECK((b.P - a.P).norm() < 1e-12 * a.P.norm());
        // H_O(B) = H_O(A) + s × P
        CHECK((b.H - a.H - kShift.cross(a.P)).norm() < 1e-9 * kShift.cross(a.P).norm());
        // V(B) = V(A) − M g·s
        const Vector3d g = gravity ? Vector3d(0.3, -9.81, 0.5) : Vector3d::Zero();
        CHECK(std::abs(b.V - a.V + a.mass * g.dot(kShift)) < 1e-9 * std::max(1.0, a.mass * g.norm() * kShift.norm()));
    }
}

TEST_CASE("far from the origin: an adaptive integrator takes the same effort") {
    const Loaded A = loadOk(shiftedTree(false, Vector3d::Zero()));
    const Loaded B = loadOk(shiftedTree(false, kShift));
    const long na = evaluationsToIntegrate(A, 2.0), nb = evaluationsToIntegrate(B, 2.0);
    CAPTURE(na);
    CAPTURE(nb);
    CHECK(nb < 1.1 * na);
}
