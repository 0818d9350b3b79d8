// FLEX bodies in modal-integral form (the default) against the node-by-node
// reference form (Model::flexByNodes). The point masses' terms are at most
// quadratic in η, so the two forms agree to rounding on any state; nodes with
// rotary inertia keep their node-by-node terms, so they agree to rounding too.
// Expected values: the reference form (a different computation, the sums over
// every node), and for the node count the hand-counted carrying nodes.
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include "fixture.hpp"

using namespace tt;
using namespace tt::test;

namespace {

// A FLEX body of nn nodes along x with 3 modes of 3-D shapes (translation and
// rotation); rotary inertia at the nodes when `rotary`.
std::string flexArm(int id, int nn, bool rotary) {
    std::string d = fmt::format("BODY,{},FLEX\n", id);
    for (int n = 1; n <= nn; ++n) {
        d += fmt::format("NODE,{},{},{},{},{},{}\n", id, n, 2.0 * n / nn, 0.05 * std::sin(n), 0.03 * std::cos(n),
                         0.2 + 0.1 * (n % 3));
        if (rotary) d += "+,0.002,0.001,0.0015\n";
    }
    for (int l = 1; l <= 3; ++l) {
        d += fmt::format("MODE,{},{},{},0.02\nMINIT,{},{},{},{}\n", id, l, 1.3 * l, id, l, 0.04 / l, 0.3 - 0.2 * l);
        for (int n = 1; n <= nn; ++n) {
            const double s = static_cast<double>(n) / nn;
            d += fmt::format("SHAPE,{},{},{},{},{},{}\n+,{},{},{}\n", id, l, n, 0.1 * s * s * (l == 3),
                             std::sin(l * 1.2 * s), 0.5 * std::cos(l * 0.7 * s) * s, 0.3 * s * (l == 2),
                             -0.4 * s * l, 0.8 * s);
        }
    }
    return d;
}

// Free-flying hub (SPHERE + 3 HTRAN) carrying the arm; a rigid body at node 3,
// a JET at node 5, a SPRING from N to node 6, an accelerometer at node 7, gravity.
std::string spacecraft(int nn, bool rotary) {
    std::string d = "TITLE integral form\nBODY,1,RIGID,40,0.1,0,0.05\n+,20,25,30,0.5,0.2,0.1\nNODE,1,1,0.5,0,0\n";
    d += "HINGE,1,0,0,SPHERE\nHTRAN,1,1,0,0\nHTRAN,1,0,1,0\nHTRAN,1,0,0,1\n";
    d += "HQUAT,1,0.9,0.3,-0.2,0.2449489742783178\nHINIT,1,1,,0.05\nHINIT,1,2,,-0.1\nHINIT,1,3,,0.2\n";
    d += "HINIT,1,4,0,0.1\nHINIT,1,5,0,-0.1\nHINIT,1,6,0,0.05\n";
    d += flexArm(2, nn, rotary);
    d += "HINGE,2,1,1\nHROT,2,0,0,1\nHROT,2,0,1,0\nHFRAME,2,0.1,-0.2,0.3\nHINIT,2,1,0.2,0.3\nHINIT,2,2,-0.1,0.7\n";
    d += "BODY,3,RIGID,2,0.2,0.1,0\n+,0.05,0.06,0.07,0.01,0,0\nHINGE,3,2,3\nHROT,3,1,0,0\nHINIT,3,1,0.4,-1\n";
    d += "ACTUATOR,1,JET,2,5\n+,0,0,1,2,5\nSENSOR,1,ACCEL,2,7\n+,0,1,0\nCONNECT,S1,A1,0.1\n";
    d += "SPRING,1,0,0,2,6,30\n+,0.2,1.0\n";
    return d + "GRAVITY,0.3,-9.81,0.5\nTIME,0,1,0.01\n";
}

// Right-hand side of both forms at the initial state, a step later and perturbed.
std::vector<std::vector<double>> bothForms(const Loaded& l, double etaScale) {
    Model integrals = l.model, byNodes = l.model;
    integrals.flexByNodes = false;   // whatever TREETOPS_FLEXFORM says
    byNodes.flexByNodes = true;
    std::vector<std::vector<double>> out;
    for (const Model* m : std::initializer_list<const Model*>{&integrals, &byNodes}) {
        Plant plant(l.spec, *m);
        std::vector<double> y(static_cast<size_t>(plant.layout().n)), dy(y.size());
        plant.initial(0.0, y.data());
        const Body& arm = m->bodies[static_cast<size_t>(m->bodyIndex(2))];
        for (int i = 0; i < arm.nmodes; ++i) y[static_cast<size_t>(arm.etaQ + i)] *= etaScale;
        REQUIRE(plant.rhs(0.1, y.data(), dy.data()));
        out.push_back(dy);
    }
    return out;
}

double relDiff(const std::vector<double>& a, const std::vector<double>& b) {
    double d = 0, s = 0;
    for (size_t i = 0; i < a.size(); ++i) {
        d = std::max(d, std::abs(a[i] - b[i]));
        s = std::max(s, std::abs(b[i]));
    }
    return d / s;
}

}  // namespace

TEST_CASE("FLEX integral form: the same state derivative as node by node, point-mass nodes") {
    for (int nn : {8, 40}) {
        CAPTURE(nn);
        const Loaded l = loadOk(spacecraft(nn, false));
        for (double scale : {1.0, 5.0}) {   // large η too: the point-mass terms are exact in η
            CAPTURE(scale);
            const auto r = bothForms(l, scale);
            CHECK(relDiff(r[0], r[1]) < 1e-12);
        }
    }
}

TEST_CASE("FLEX integral form: the same state derivative as node by node, nodes with rotary inertia") {
    const Loaded l = loadOk(spacecraft(12, true));
    const auto r = bothForms(l, 3.0);
    CHECK(relDiff(r[0], r[1]) < 1e-12);
}

TEST_CASE("FLEX integral form: kinematics only at the nodes that carry something") {
    // child hinge (3), JET (5), SPRING (6): 3 nodes; the accelerometer (7) is read on demand
    Loaded l = loadOk(spacecraft(200, false));
    l.model.flexByNodes = false;
    const Body& arm = l.model.bodies[static_cast<size_t>(l.model.bodyIndex(2))];
    std::vector<int> ids;
    for (int n : arm.kinNodes) ids.push_back(arm.nodes[static_cast<size_t>(n)].id);
    CHECK(ids == std::vector<int>{3, 6});   // the JET node joins at its first load
    Plant plant(l.spec, l.model);
    std::vector<double> y(static_cast<size_t>(plant.layout().n)), dy(y.size());
    plant.initial(0.0, y.data());
    REQUIRE(plant.rhs(0.0, y.data(), dy.data()));
}

TEST_CASE("FLEX integral form: energy and momenta of a free-flying flexible spacecraft are conserved") {
    // No gravity, jet, spring or damping: H, P and T + V stay at their initial values.
    std::string d = spacecraft(10, false);
    auto cut = [&](const std::string& from, const std::string& to) {
        const size_t a = d.find(from);
        REQUIRE(a != std::string::npos);
        d.erase(a, d.find(to, a) - a);
    };
    cut("ACTUATOR,1", "SPRING,1");
    cut("SPRING,1", "GRAVITY");
    cut("GRAVITY", "TIME");
    for (size_t p = 0; (p = d.find(",0.02\nMINIT", p)) != std::string::npos;) d.replace(p, 5, ",0");
    d.replace(d.find("TIME,0,1,0.01"), 13, "TIME,0,2,0.01\nINTEG,RK8PD,,1e-11,1e-13");
    d += "OUTPUT,ENERGY,HX,HY,HZ\nOUTPUT,PX,PY,PZ\n";
    Loaded l = loadOk(d);
    l.model.flexByNodes = false;   // whatever TREETOPS_FLEXFORM says
    const History h = run(l);
    REQUIRE(h.complete);
    for (const char* name : {"ENERGY", "HX", "HY", "HZ", "PX", "PY", "PZ"}) {
        CAPTURE(name);
        const std::vector<double> s = series(h, name);
        double scale = 1;
        for (double v : s) scale = std::max(scale, std::abs(v));
        CHECK(maxDeviation(s) < 1e-8 * scale);
    }
}

TEST_CASE("FLEX form: TREETOPS_FLEXFORM=NODES selects the node-by-node form, otherwise integrals") {
    const std::string deck = spacecraft(8, false);
    ::setenv("TREETOPS_FLEXFORM", "NODES", 1);
    const Loaded nodes = loadOk(deck);
    ::setenv("TREETOPS_FLEXFORM", "INTEGRALS", 1);
    const Loaded integrals = loadOk(deck);
    ::unsetenv("TREETOPS_FLEXFORM");
    const Loaded unset = loadOk(deck);
    CHECK(nodes.model.flexByNodes);
    CHECK_FALSE(integrals.model.flexByNodes);
    CHECK_FALSE(unset.model.flexByNodes);
}
