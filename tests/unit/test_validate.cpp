// Cross-card validation (model/validate.cpp) against hand-built ModelSpecs.
// Expected locations follow deck.md §1: field k of a fixed-format card on line L
// is on line L + k/6 at column 9 + 12·(k mod 6).
#include <doctest/doctest.h>
#include <cmath>
#include "model/func.hpp"
#include "model/validate.hpp"
#include "test_validate_util.hpp"

using namespace tt;
using namespace tt::testing;

namespace {
Diagnostics run(const ModelSpec& s) {
    Diagnostics d;
    validate(s, d);
    return d;
}
}  // namespace

TEST_CASE("validate: a plain pendulum has no errors or warnings") {
    Diagnostics d = run(pendulum());
    CHECK_MESSAGE(d.errorCount() == 0, dump(d));
    CHECK_MESSAGE(d.warningCount() == 0, dump(d));
}

TEST_CASE("validate: RIGID mass must not be negative, at field MASS; a massless body is legal") {
    ModelSpec s = pendulum();
    s.bodies[0].mass = -1;
    Diagnostics d = run(s);
    CHECK_MESSAGE(hasError(d, 2, 33, "BODY 1 field MASS: mass must not be negative, got -1"), dump(d));
    // spec §3 sets no lower bound but physics: a massless frame (a gimbal ring)
    // is a model, not a deck error (its DOFs may get inertia from outboard)
    s.bodies[0].mass = 0;
    CHECK(run(s).errorCount() == 0);
}

TEST_CASE("validate: inertia principal moments and triangle inequality") {
    ModelSpec s = pendulum();
    s.bodies[0].inertia = {1, 1, 3, 0, 0, 0};   // 1 + 1 < 3
    CHECK(hasError(run(s), 3, 9, "BODY 1 field IXX"));
    s.bodies[0].inertia = {1, 1, 2, 0, 0, 0};   // 1 + 1 = 2: a thin plate, legal
    CHECK(run(s).errorCount() == 0);
    s.bodies[0].inertia = {0, 0, 0, 0, 0, 0};   // point mass, legal
    CHECK(run(s).errorCount() == 0);
    s.bodies[0].inertia = {1, 1, 1, 2, 0, 0};   // eigenvalues 1 ± 2 → −1
    Diagnostics d = run(s);
    CHECK_MESSAGE(hasError(d, 3, 9, "negative principal moment"), dump(d));
    s.bodies[0].inertia = {2, 2, 2, 1, 0, 0};   // eigenvalues 1, 2, 3: fine
    CHECK(run(s).errorCount() == 0);
}

TEST_CASE("validate: duplicate keys point at the second card and name the first's line") {
    ModelSpec s = pendulum();
    s.nodes.push_back(node(1, 2, {1, 0, 0}, 10));
    s.nodes.push_back(node(1, 2, {2, 0, 0}, 11));
    s.nodes.push_back(node(0, 2, {2, 0, 0}, 12));   // other body: a different key
    s.hinges[0].pnode = 2;
    s.hinges[0].parent = 0;
    Diagnostics d = run(s);
    // spec §1: an error about a whole card (a duplicate key) points at its column 1
    CHECK_MESSAGE(hasError(d, 11, 1, "NODE 1 2 field NODE: duplicate key (BODY, NODE), first given at line 10"), dump(d));
    CHECK(d.errorCount() == 1);
}

TEST_CASE("validate: TF, SS, SUM and LIMIT share one ID space") {
    ModelSpec s = pendulum();
    TFSpec tf;
    tf.id = 4; tf.nnum = 0; tf.nden = 1; tf.num = {1}; tf.den = {1, 1}; tf.src = org(10);
    s.tfs.push_back(tf);
    LimitSpec lim;
    lim.id = 4; lim.lower = -1; lim.upper = 1; lim.src = org(12);
    s.limits.push_back(lim);
    Diagnostics d = run(s);
    CHECK_MESSAGE(hasError(d, 12, 1, "LIMIT 4 field ID"), dump(d));
    CHECK(hasError(d, 12, 1, "TF at line 10"));
}

TEST_CASE("validate: every body has one hinge, every hinge a body, parents exist") {
    ModelSpec s = pendulum();
    s.bodies.push_back(rigidBody(2, 10));
    CHECK(hasError(run(s), 10, 9, "BODY 2 field ID: body 2 has no HINGE card"));
    s = pendulum();
    s.hinges.push_back(hinge(7, 1, 0, 10));
    CHECK(hasError(run(s), 10, 9, "HINGE 7 field ID: there is no BODY 7"));
    s = pendulum();
    s.hinges[0].parent = 5;
    CHECK(hasError(run(s), 4, 21, "HINGE 1 field PARENT: there is no body 5"));
    s = pendulum();
    s.hinges[0].pnode = 3;   // body 0 has no node 3
    CHECK(hasError(run(s), 4, 33, "HINGE 1 field PNODE: body 0 has no node 3"));
    s.nodes.push_back(node(0, 3, {0, 0, 1}, 10));   // body 0 nodes are NODE cards with BODY 0
    CHECK(run(s).errorCount() == 0);
}

TEST_CASE("validate: a loop of parents cannot reach the inertial frame") {
    ModelSpec s = pendulum();
    s.bodies.push_back(rigidBody(2, 10));
    s.bodies.push_back(rigidBody(3, 12));
    s.hinges.push_back(hinge(2, 3, 0, 14));
    s.hinges.push_back(hinge(3, 2, 0, 15));
    Diagnostics d = run(s);
    CHECK_MESSAGE(hasError(d, 14, 21, "HINGE 2 field PARENT: body 2 cannot reach the inertial frame"), dump(d));
    CHECK(hasError(d, 15, 21, "HINGE 3 field PARENT"));
    CHECK(d.errorCount() == 2);
}

TEST_CASE("validate: HROT and HTRAN counts, SPHERE, zero axes") {
    ModelSpec s = pendulum();
    s.hinges[0].type = HingeType::Sphere;
    CHECK(hasError(run(s), 5, 9, "HROT 1 field ID: a SPHERE hinge"));
    s = pendulum();
    s.hrot.push_back(axis(1, {1, 0, 0}, 10));
    s.hrot.push_back(axis(1, {0, 1, 0}, 11));
    s.hrot.push_back(axis(1, {0, 0, 1}, 12));
    CHECK(hasError(run(s), 12, 9, "more than 3 HROT"));
    s = pendulum();
    s.htran.push_back(axis(1, {0, 0, 0}, 10));
    CHECK(hasError(run(s), 10, 21, "HTRAN 1 field AX: the axis must not be zero"));
}

TEST_CASE("validate: DOF numbers, SPHERE rotations first then translations") {
    ModelSpec s = pendulum();
    s.hinges[0].type = HingeType::Sphere;
    s.hrot.clear();
    s.htran.push_back(axis(1, {1, 0, 0}, 10));   // SPHERE: 3 rotations, so this is DOF 4
    HSpringSpec k;
    k.hinge = 1; k.dof = 5; k.k = 1; k.src = org(12);
    s.hspring.push_back(k);
    Diagnostics d = run(s);
    CHECK_MESSAGE(hasError(d, 12, 21, "HSPRING 1 5 field DOF: hinge 1 has DOFs 1..4, got 5"), dump(d));
    s.hspring[0].dof = 2;   // a SPHERE rotation
    CHECK(hasError(run(s), 12, 21, "SPHERE rotation"));
    s.hspring[0].dof = 4;
    CHECK(run(s).errorCount() == 0);

    HInitSpec i;
    i.hinge = 1; i.dof = 2; i.q0 = 0.1; i.src = org(14);
    s.hinit.push_back(i);
    CHECK(hasError(run(s), 14, 33, "HINIT 1 2 field Q0"));
    s.hinit[0].q0.reset();
    s.hinit[0].u0 = 0.5;   // U0 on a SPHERE rotation is legal
    CHECK(run(s).errorCount() == 0);
}

TEST_CASE("validate: HPRESC rules (SPHERE, missing FUNC, HINIT on POS, U0 on RATE)") {
    ModelSpec s = pendulum();
    FuncSpec f;
    f.id = 3; f.type = FuncType::Const; f.value = 0.2; f.src = org(10);
    s.funcs.push_back(f);
    HPrescSpec p;
    p.hinge = 1; p.dof = 1; p.mode = PrescMode::Pos; p.func = 3; p.src = org(12);
    s.hpresc.push_back(p);
    CHECK(run(s).errorCount() == 0);
    s.hpresc[0].func = 9;
    CHECK(hasError(run(s), 12, 45, "HPRESC 1 1 field FUNC: there is no FUNC 9"));
    s.hpresc[0].func = 3;
    HInitSpec i;
    i.hinge = 1; i.dof = 1; i.src = org(14);
    s.hinit.push_back(i);
    CHECK(hasError(run(s), 14, 21, "HINIT 1 1 field DOF: DOF 1 is prescribed POS"));
    s.hpresc[0].mode = PrescMode::Rate;
    s.hinit[0].q0 = 0.3;   // Q0 on a RATE DOF is its start value
    CHECK(run(s).errorCount() == 0);
    s.hinit[0].u0 = 1;
    CHECK(hasError(run(s), 14, 45, "HINIT 1 1 field U0"));

    ModelSpec q = pendulum();
    q.hinges[0].type = HingeType::Sphere;
    q.hrot.clear();
    q.funcs.push_back(f);
    p.func = 3;
    q.hpresc.push_back(p);
    CHECK(hasError(run(q), 12, 21, "HPRESC 1 1 field DOF"));
}

TEST_CASE("validate: HQUAT only on SPHERE, unit norm within 1e-6") {
    ModelSpec s = pendulum();
    HQuatSpec q;
    q.hinge = 1; q.e = {1, 0, 0, 0}; q.src = org(10);
    s.hquat.push_back(q);
    CHECK(hasError(run(s), 10, 9, "HQUAT 1 field ID"));
    s.hinges[0].type = HingeType::Sphere;
    s.hrot.clear();
    CHECK(run(s).errorCount() == 0);
    s.hquat[0].e = {1 + 5e-7, 0, 0, 0};
    Diagnostics d = run(s);
    CHECK(d.errorCount() == 0);
    CHECK(hasWarning(d, 10, 21, "HQUAT 1 field E0"));
    s.hquat[0].e = {0.5, 0.5, 0.5, 0.6};
    CHECK(hasError(run(s), 10, 21, "HQUAT 1 field E0: Euler parameters must have unit norm"));
}

TEST_CASE("validate: HPOINT only for PARENT 0 with PNODE 0") {
    ModelSpec s = pendulum();
    HPointSpec p;
    p.hinge = 1; p.src = org(10);
    s.hpoint.push_back(p);
    CHECK(run(s).errorCount() == 0);
    s.nodes.push_back(node(0, 1, {1, 0, 0}, 12));
    s.hinges[0].pnode = 1;
    CHECK(hasError(run(s), 10, 9, "HPOINT 1 field ID"));
}

TEST_CASE("validate: GIMBAL axes dependent at the initial angles") {
    ModelSpec s = pendulum();
    s.hrot.push_back(axis(1, {0, 0, 2}, 10));   // parallel to the first
    CHECK(hasError(run(s), 10, 21, "HROT 1 field AX: the GIMBAL axes of hinge 1 are linearly dependent"));

    // x-y-z gimbal: at θ2 = π/2 the third axis in P is R(y, π/2) z = x = ℓ1.
    s = pendulum();
    s.hrot = {axis(1, {1, 0, 0}, 5), axis(1, {0, 1, 0}, 10), axis(1, {0, 0, 1}, 11)};
    CHECK(run(s).errorCount() == 0);
    HInitSpec i;
    i.hinge = 1; i.dof = 2; i.q0 = M_PI / 2; i.src = org(13);
    s.hinit.push_back(i);
    CHECK(hasError(run(s), 11, 21, "linearly dependent"));
    // θ2 = π/2 − 0.01: σmin = sqrt(1 − cos 0.01) ≈ 0.00707 < 0.05, a warning only.
    s.hinit[0].q0 = M_PI / 2 - 0.01;
    Diagnostics d = run(s);
    CHECK(d.errorCount() == 0);
    CHECK_MESSAGE(hasWarning(d, 11, 21, "nearly dependent"), dump(d));
    // θ2 = π/2 − 0.2: σmin = sqrt(1 − cos 0.2) ≈ 0.141, no warning.
    s.hinit[0].q0 = M_PI / 2 - 0.2;
    CHECK(run(s).warningCount() == 0);
}

// The validator evaluates a FUNC as the simulation does (one Func, model/func.hpp):
// a POS TABLE's initial angle is the natural spline's value, not the chord's.
TEST_CASE("validate: a prescribed GIMBAL angle at T0 is the simulation's TABLE spline value") {
    // Knots t = (-1, 1, 2), v = (0, c, c): by hand, h0 = 2, h1 = 1, the natural
    // spline's interior moment is 6 M1 = 6 (0 - c/2), M1 = -c/2, and at t = 0
    // S(0) = M1/12 + (c + c/3)/2 = 5c/8; the chord gives c/2.
    const double c = 4 * M_PI / 5;   // spline: π/2 (locked); chord: 2π/5 (σmin ≈ 0.22)
    FuncSpec f;
    f.id = 1; f.type = FuncType::Table; f.tableT = {-1, 1, 2}; f.tableV = {0, c, c}; f.src = org(20);
    CHECK(Func(f).eval(0).v == doctest::Approx(5 * c / 8).epsilon(1e-14));
    ModelSpec s = pendulum();
    s.time->tf = 1.5;   // the TABLE's last knot (a slope jump) lies after TF
    s.hrot = {axis(1, {1, 0, 0}, 5), axis(1, {0, 1, 0}, 10), axis(1, {0, 0, 1}, 11)};
    s.funcs.push_back(f);
    HPrescSpec p;
    p.hinge = 1; p.dof = 2; p.mode = PrescMode::Pos; p.func = 1; p.src = org(22);
    s.hpresc.push_back(p);
    Diagnostics d = run(s);
    CHECK_MESSAGE(hasError(d, 11, 21, "linearly dependent"), dump(d));
    CHECK_MESSAGE(d.errorCount() == 1, dump(d));
}

// spec §3–4 set no sign on K and C: negative values are models (a destabilizing
// spring, an energy source), warned about, not refused.
TEST_CASE("validate: negative stiffness and damping are warnings") {
    ModelSpec s = pendulum();
    HSpringSpec k;
    k.hinge = 1; k.dof = 1; k.k = -2; k.c = -0.1; k.src = org(10);
    s.hspring.push_back(k);
    Diagnostics d = run(s);
    CHECK(d.errorCount() == 0);
    CHECK(hasWarning(d, 10, 45, "HSPRING 1 1 field C"));
    CHECK(hasWarning(d, 10, 33, "HSPRING 1 1 field K"));

    s = pendulum();
    SpringSpec sp;
    sp.id = 2; sp.body1 = 0; sp.node1 = 0; sp.body2 = 1; sp.node2 = 0; sp.k = 1; sp.c = -1; sp.src = org(10);
    s.springs.push_back(sp);
    CHECK(hasWarning(run(s), 11, 9, "SPRING 2 field C"));
    s.springs[0].c = 0;
    s.springs[0].k = -1;
    CHECK(hasWarning(run(s), 10, 69, "SPRING 2 field K"));
    CHECK(run(s).errorCount() == 0);

    s = pendulum();
    BushingSpec b;
    b.id = 3; b.body1 = 0; b.body2 = 1; b.cr = {0, 0, -1}; b.src = org(10);
    s.bushings.push_back(b);
    CHECK(hasWarning(run(s), 12, 69, "BUSHING 3 field CRZ"));   // field 17: third line, column 69
}

TEST_CASE("validate: connection and sensor references to bodies and nodes") {
    ModelSpec s = pendulum();
    SpringSpec sp;
    sp.id = 2; sp.body1 = 0; sp.node1 = 0; sp.body2 = 4; sp.node2 = 0; sp.k = 1; sp.src = org(10);
    s.springs.push_back(sp);
    CHECK(hasError(run(s), 10, 45, "SPRING 2 field BODY2: there is no body 4"));
    s.springs[0].body2 = 1;
    s.springs[0].node2 = 6;
    CHECK(hasError(run(s), 10, 57, "SPRING 2 field NODE2: body 1 has no node 6"));

    s = pendulum();
    SensorSpec g;
    g.id = 1; g.type = SensorType::RGyro; g.body = 1; g.node = 0; g.axis = {0, 0, 0}; g.src = org(10);
    s.sensors.push_back(g);
    CHECK(hasError(run(s), 11, 9, "SENSOR 1 field AX: the axis must not be zero"));
    s.sensors[0].type = SensorType::Pot;   // POT: BODY = hinge 1, NODE = DOF
    s.sensors[0].node = 2;
    CHECK(hasError(run(s), 10, 45, "SENSOR 1 field NODE: hinge 1 has DOFs 1..1, got 2"));
    s.sensors[0].node = 1;
    CHECK(run(s).errorCount() == 0);
    s.hinges[0].type = HingeType::Sphere;
    s.hrot.clear();
    CHECK(hasError(run(s), 10, 45, "POT cannot measure SPHERE rotation"));
    s.sensors[0].type = SensorType::Tach;   // rate of a SPHERE rotation is fine
    CHECK(run(s).errorCount() == 0);
}

TEST_CASE("validate: actuators, wheels, WINIT") {
    ModelSpec s = pendulum();
    ActuatorSpec a;
    a.id = 5; a.type = ActuatorType::Wheel; a.body = 1; a.axis = {0, 0, 1}; a.param = 0; a.src = org(10);
    s.actuators.push_back(a);
    Diagnostics d = run(s);
    CHECK(hasError(d, 11, 69, "ACTUATOR 5 field PARAM: WHEEL spin inertia must be positive"));
    CHECK(hasWarning(d, 10, 9, "ACTUATOR 5 field ID: no CONNECT"));
    s.actuators[0].param = 0.01;
    WInitSpec w;
    w.actuator = 5; w.omega0 = 10; w.src = org(12);
    s.winit.push_back(w);
    CHECK(run(s).errorCount() == 0);
    s.actuators[0].type = ActuatorType::Jet;
    CHECK(hasError(run(s), 12, 9, "WINIT 5 field ID: ACTUATOR 5 is JET, not a WHEEL"));
    s.winit.clear();
    s.actuators[0].type = ActuatorType::Hydr;
    s.actuators[0].param = -1;
    s.actuators[0].rbody = 0;
    CHECK(hasError(run(s), 11, 69, "HYDR lag time must not be negative"));
    s.actuators[0].param = 0;   // PARAM 0 is legal for HYDR
    CHECK(run(s).errorCount() == 0);
}

TEST_CASE("validate: CONNECT signals must exist and be of the right kind") {
    ModelSpec s = pendulum();
    ActuatorSpec a;
    a.id = 1; a.type = ActuatorType::TMotor; a.body = 1; a.node = 1; a.src = org(10);
    s.actuators.push_back(a);
    TFSpec tf;
    tf.id = 4; tf.nnum = 0; tf.nden = 1; tf.num = {1}; tf.den = {1, 1}; tf.src = org(12);
    s.tfs.push_back(tf);
    UserSpec u;
    u.id = 2; u.nin = 2; u.nout = 1; u.src = org(14);
    s.users.push_back(u);
    UserLibSpec lib;
    lib.id = 2; lib.path = "x.so"; lib.symbol = "f"; lib.src = org(15, 0);
    s.userlibs.push_back(lib);
    auto connect = [&](SignalName from, SignalName to, int line) {
        ConnectSpec k;
        k.from = from; k.to = to; k.src = org(line);
        s.connects.push_back(k);
    };
    connect(sig('C', 4), sig('A', 1), 20);
    connect(sig('U', 2, 1), sig('C', 4), 21);
    CHECK_MESSAGE(run(s).errorCount() == 0, dump(run(s)));
    connect(sig('S', 9), sig('C', 4), 22);       // no sensor 9
    connect(sig('C', 4, 2), sig('A', 1), 23);    // a TF has one output
    connect(sig('F', 1), sig('U', 2, 3), 24);    // no FUNC 1; USER 2 has NIN 2
    connect(sig('U', 2, 1), sig('S', 1), 25);    // S is an output
    connect(sig('A', 1), sig('C', 4), 26);       // A is an input
    Diagnostics d = run(s);
    CHECK(hasError(d, 22, 9, "CONNECT S9 C4 field FROM: no SENSOR 9"));
    CHECK(hasError(d, 23, 9, "TF 4 has 1 outputs, not 2"));
    CHECK(hasError(d, 24, 9, "no FUNC 1"));
    CHECK(hasError(d, 24, 21, "USER 2 has NIN 2, not 3"));
    CHECK(hasError(d, 25, 21, "S1 is an output"));
    CHECK(hasError(d, 26, 9, "A1 is an actuator command"));
}

TEST_CASE("validate: transfer functions, LIMIT, USER cards") {
    ModelSpec s = pendulum();
    TFSpec tf;
    tf.id = 4; tf.nnum = 2; tf.nden = 1; tf.num = {1, 0, 0}; tf.den = {0, 1}; tf.src = org(10);
    s.tfs.push_back(tf);
    Diagnostics d = run(s);
    CHECK(hasError(d, 10, 21, "TF 4 field NNUM"));
    CHECK(hasError(d, 11, 45, "TF 4 field DEN(1)"));   // field 6 + 3 = 9: second line, column 45
    s.tfs[0] = tf;
    s.tfs[0].nnum = 0; s.tfs[0].num = {1}; s.tfs[0].den = {1, 1};
    s.tfs[0].discrete = true; s.tfs[0].period = -0.1;
    CHECK(hasError(run(s), 10, 45, "ZTF 4 field PERIOD"));

    s = pendulum();
    LimitSpec l;
    l.id = 1; l.lower = 2; l.upper = 1; l.src = org(10);
    s.limits.push_back(l);
    CHECK(hasError(run(s), 10, 33, "LIMIT 1 field UPPER"));

    s = pendulum();
    UserSpec u;
    u.id = 3; u.src = org(10);
    s.users.push_back(u);
    UserParSpec p;
    p.id = 8; p.src = org(12);
    s.userpars.push_back(p);
    d = run(s);
    CHECK(hasError(d, 10, 9, "USER 3 field ID: no USERLIB"));
    CHECK(hasError(d, 12, 9, "USERPAR 8 field ID: there is no USER 8"));
}

TEST_CASE("validate: FUNC parameters") {
    ModelSpec s = pendulum();
    FuncSpec f;
    f.id = 1; f.type = FuncType::Pulse; f.width = 0; f.amp = 1; f.src = org(10);
    s.funcs.push_back(f);
    CHECK(hasError(run(s), 10, 45, "FUNC 1 field WIDTH"));
    s.funcs[0].type = FuncType::Cycloid;
    s.funcs[0].duration = -1;
    CHECK(hasError(run(s), 10, 45, "FUNC 1 field DURATION"));
    s.funcs[0].type = FuncType::Sine;
    s.funcs[0].freq = -1;
    CHECK(hasError(run(s), 10, 45, "FUNC 1 field FREQ"));
}

namespace {
// Pendulum (TIME 0..10) with DOF 1 prescribed by FUNC 1 of the given shape.
ModelSpec prescribed(FuncSpec f, PrescMode mode) {
    ModelSpec s = pendulum();
    f.id = 1;
    f.src = org(10);
    s.funcs.push_back(f);
    HPrescSpec p;
    p.hinge = 1; p.dof = 1; p.mode = mode; p.func = 1; p.src = org(12);
    s.hpresc.push_back(p);
    return s;
}
bool jumps(const FuncSpec& f, PrescMode mode) { return hasError(run(prescribed(f, mode)), 12, 45, "HPRESC 1 1 field FUNC"); }
}  // namespace

TEST_CASE("validate: a prescribed coordinate or rate must not jump inside (T0, TF)") {
    FuncSpec step;
    step.type = FuncType::Step; step.t0 = 5; step.amp = 1;
    CHECK(jumps(step, PrescMode::Pos));    // coordinate jumps
    CHECK(jumps(step, PrescMode::Rate));   // rate jumps
    step.t0 = 0;                           // at T0 itself: not inside
    CHECK_FALSE(jumps(step, PrescMode::Pos));
    step.t0 = 12;                          // after TF
    CHECK_FALSE(jumps(step, PrescMode::Pos));

    FuncSpec ramp;
    ramp.type = FuncType::Ramp; ramp.t0 = 2; ramp.slope = 1;
    CHECK(jumps(ramp, PrescMode::Pos));    // POS rate jumps from 0 to SLOPE
    CHECK_FALSE(jumps(ramp, PrescMode::Rate));   // rate continuous, acceleration jumps: allowed

    FuncSpec pulse;
    pulse.type = FuncType::Pulse; pulse.t0 = -1; pulse.width = 3; pulse.amp = 1;   // ends at t = 2
    CHECK(jumps(pulse, PrescMode::Rate));
    pulse.width = 20;                      // both edges outside (0, 10)
    CHECK_FALSE(jumps(pulse, PrescMode::Rate));

    FuncSpec sine;
    sine.type = FuncType::Sine; sine.amp = 1; sine.freq = 1; sine.t0 = 1;
    CHECK(jumps(sine, PrescMode::Pos));    // slope 2π jumps at T0 = 1
    CHECK_FALSE(jumps(sine, PrescMode::Rate));   // value sin(0) = 0 is continuous
    sine.phase = M_PI / 2;
    CHECK(jumps(sine, PrescMode::Rate));   // value jumps from 0 to AMP
    sine.t0 = 0;
    CHECK_FALSE(jumps(sine, PrescMode::Pos));

    FuncSpec cyc;
    cyc.type = FuncType::Cycloid; cyc.t0 = 1; cyc.duration = 2; cyc.amp = 1;
    CHECK_FALSE(jumps(cyc, PrescMode::Pos));   // value and slope continuous at both ends

    FuncSpec table;
    table.type = FuncType::Table; table.tableT = {1, 3}; table.tableV = {0, 1};
    CHECK(jumps(table, PrescMode::Pos));   // linear: slope 0.5 inside, 0 outside
    CHECK_FALSE(jumps(table, PrescMode::Rate));
    table.tableT = {-1, 11};
    CHECK_FALSE(jumps(table, PrescMode::Pos));

    FuncSpec cst;
    cst.type = FuncType::Const; cst.value = 3;
    CHECK_FALSE(jumps(cst, PrescMode::Pos));
}

TEST_CASE("validate: flexible body rules") {
    ModelSpec s = pendulum();
    BodySpec fb;
    fb.id = 2; fb.type = BodyType::Flex; fb.src = org(10);
    s.bodies.push_back(fb);
    s.hinges.push_back(hinge(2, 1, 0, 12));
    s.nodes.push_back(node(2, 1, {1, 0, 0}, 13, 0.5));
    s.nodes.push_back(node(2, 2, {2, 0, 0}, 15, 0.5));
    ModeSpec m;
    m.body = 2; m.mode = 1; m.freq = 2; m.src = org(17);
    s.modes.push_back(m);
    ShapeSpec sh;
    sh.body = 2; sh.mode = 1; sh.node = 2; sh.u = {0, 1, 0}; sh.src = org(18);
    s.shapes.push_back(sh);
    Diagnostics d = run(s);
    CHECK_MESSAGE(d.errorCount() == 0, dump(d));
    CHECK_MESSAGE(d.warningCount() == 0, dump(d));   // massive FLEX nodes are not "unused"

    ModelSpec t = s;
    t.modes[0].mode = 2;   // one MODE card: must be numbered 1
    d = run(t);
    CHECK(hasError(d, 17, 21, "MODE 2 2 field MODE"));
    CHECK(hasError(d, 18, 21, "SHAPE 2 1 2 field MODE: body 2 has no MODE 1"));

    t = s;
    t.shapes[0].node = 7;
    CHECK(hasError(run(t), 18, 33, "SHAPE 2 1 7 field NODE: body 2 has no node 7"));
    t.shapes[0].node = 0;   // node 0 moving: the mode moves the body origin
    CHECK(hasWarning(run(t), 18, 45, "moves the origin"));

    t = s;
    t.modes[0].body = 1;   // RIGID
    CHECK(hasError(run(t), 17, 9, "MODE 1 1 field BODY: body 1 is RIGID"));

    t = s;
    t.nodes[0].mass = -1;
    t.nodes[1].mass = 0.5;
    d = run(t);
    CHECK(hasError(d, 13, 69, "NODE 2 1 field MASS: node mass must not be negative"));
    t.nodes[0].mass = 0;
    t.nodes[1].mass = 0;
    d = run(t);
    CHECK(d.errorCount() == 0);
    CHECK(hasWarning(d, 10, 33, "BODY 2 field MASS: a FLEX body without mass"));

    t = s;
    t.nodes.push_back(node(1, 3, {1, 0, 0}, 20, 2));   // mass on a RIGID body's node
    d = run(t);
    CHECK(hasError(d, 20, 69, "NODE 1 3 field MASS: nodes of a RIGID body are massless"));

    t = s;
    MInitSpec mi;
    mi.body = 2; mi.mode = 3; mi.src = org(21);
    t.minit.push_back(mi);
    CHECK(hasError(run(t), 21, 21, "MINIT 2 3 field MODE"));

    t = s;
    m.mode = 2;
    t.modes.push_back(m);
    MStiffSpec k;
    k.body = 2; k.i = 1; k.j = 2; k.k = 5; k.src = org(22);
    t.mstiff.push_back(k);   // K = [[0,5],[5,0]]: eigenvalue −5
    CHECK(hasWarning(run(t), 22, 45, "not positive semi-definite"));
    CHECK(run(t).errorCount() == 0);
}

TEST_CASE("validate: run control") {
    ModelSpec s = pendulum();
    s.time.reset();
    CHECK(hasError(run(s), 1, 1, "TIME"));
    s = pendulum();
    s.time->tf = 0;
    s.time->printdt = 0;
    Diagnostics d = run(s);
    CHECK(hasError(d, 6, 21, "TIME field TF"));
    CHECK(hasError(d, 6, 33, "TIME field PRINTDT"));
    s = pendulum();
    IntegSpec in;
    in.step = 0.0; in.reltol = -1; in.src = org(10);
    s.integ = in;
    d = run(s);
    CHECK(hasError(d, 10, 21, "INTEG field STEP"));
    CHECK(hasError(d, 10, 33, "INTEG field RELTOL"));
    s = pendulum();
    LinearSpec l;
    l.tlin = 11; l.delta = 0; l.src = org(10);
    s.linear = l;
    d = run(s);
    CHECK(hasError(d, 10, 9, "LINEAR field TLIN"));
    CHECK(hasError(d, 10, 21, "LINEAR field DELTA"));
}

TEST_CASE("validate: OUTPUT names must exist in the model") {
    ModelSpec s = pendulum();
    auto out = [&](const char* name, int col) { s.outputs.push_back({name, {"t.dat", 10, col}, {}}); };
    out("H1.Q1", 9);
    out("B1.WZ", 21);
    out("ENERGY", 33);
    out("N0.0.X", 45);
    CHECK(run(s).errorCount() == 0);
    out("H1.Q2", 57);    // hinge 1 has one DOF
    out("H1.F1", 69);    // not prescribed
    s.outputs.push_back({"H2.U1", {"t.dat", 11, 9}, {}});
    s.outputs.push_back({"H1.E0", {"t.dat", 11, 21}, {}});   // not a SPHERE
    s.outputs.push_back({"FOO", {"t.dat", 11, 33}, {}});
    Diagnostics d = run(s);
    CHECK(hasError(d, 10, 57, "OUTPUT field H1.Q2"));
    CHECK(hasError(d, 10, 69, "H1.F1: hinge 1 DOF 1 is not prescribed"));
    CHECK(hasError(d, 11, 9, "no hinge 2"));
    CHECK(hasError(d, 11, 21, "not a SPHERE hinge"));
    CHECK(hasError(d, 11, 33, "not an output name"));
}

TEST_CASE("validate: unused nodes are warned about") {
    ModelSpec s = pendulum();
    s.nodes.push_back(node(1, 4, {1, 0, 0}, 10));
    Diagnostics d = run(s);
    CHECK(d.errorCount() == 0);
    CHECK(hasWarning(d, 10, 21, "NODE 1 4 field NODE: node 4 of body 1 is not used"));
    s.outputs.push_back({"N1.4.X", {"t.dat", 12, 9}, {}});
    CHECK(run(s).warningCount() == 0);
}

TEST_CASE("validate: missing things point at line 1 of the top file") {
    ModelSpec s;
    s.topFile = {"top.dat", 1, 1};
    Diagnostics d = run(s);
    CHECK(hasError(d, 1, 1, "BODY"));
    CHECK(hasError(d, 1, 1, "TIME"));
}
