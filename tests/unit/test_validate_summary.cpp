// `treetops --check` summary (model/summary.cpp): NS and the DOF map in the
// order of deck.md §3 "Generalized speeds", the tree, 80 columns.
#include <doctest/doctest.h>
#include <sstream>
#include "model/validate.hpp"
#include "test_validate_util.hpp"

using namespace tt;
using namespace tt::testing;

namespace {
// Body 1 GIMBAL under N: HROT z, HROT x (prescribed), HTRAN x.
// Body 3 FLEX SPHERE under body 1 with modes 1, 2 and WHEEL actuator 7.
// Body 2 RIGID under N with no DOFs. Listed out of ID order on purpose.
ModelSpec tree() {
    ModelSpec s = pendulum();
    s.title = "summary test";
    s.hrot.push_back(axis(1, {1, 0, 0}, 7));
    s.htran.push_back(axis(1, {1, 0, 0}, 8));
    FuncSpec f;
    f.id = 1; f.type = FuncType::Const; f.src = org(9);
    s.funcs.push_back(f);
    HPrescSpec p;
    p.hinge = 1; p.dof = 2; p.func = 1; p.src = org(10);
    s.hpresc.push_back(p);
    BodySpec fb;
    fb.id = 3; fb.type = BodyType::Flex; fb.src = org(11);
    s.bodies.push_back(fb);
    s.bodies.push_back(rigidBody(2, 13));
    s.hinges.push_back(hinge(3, 1, 0, 15, HingeType::Sphere));
    s.hinges.push_back(hinge(2, 0, 0, 16));
    s.nodes.push_back(node(3, 1, {1, 0, 0}, 17, 2.5));
    for (int m = 2; m >= 1; --m) {
        ModeSpec md;
        md.body = 3; md.mode = m; md.freq = m; md.src = org(18 + m);
        s.modes.push_back(md);
    }
    ActuatorSpec w;
    w.id = 7; w.type = ActuatorType::Wheel; w.body = 3; w.node = 1; w.axis = {0, 0, 1}; w.param = 0.1; w.src = org(22);
    s.actuators.push_back(w);
    return s;
}
}  // namespace

TEST_CASE("summary: NS and the DOF map follow the spec's order") {
    ModelSpec s = tree();
    Diagnostics d;
    validate(s, d);
    CHECK_MESSAGE(d.errorCount() == 0, dump(d));
    std::ostringstream os;
    printSummary(s, os);
    std::string out = os.str();
    // body 1: rotation 1 (rotation 2 prescribed) + translation; body 2: none;
    // body 3: 3 SPHERE rotations + 2 modes + 1 wheel → NS = 2 + 0 + 6 = 8.
    CHECK_MESSAGE(out.find("NS = 8") != std::string::npos, out);
    const char* order[] = {"H1.U1", "H1.U3", "H3.U1", "H3.U2", "H3.U3", "ED3.1", "ED3.2", "A7.W"};
    size_t at = out.find("NS = 8");
    for (const char* name : order) {
        size_t next = out.find(name, at);
        CHECK_MESSAGE(next != std::string::npos, name);
        at = next;
    }
    CHECK(out.find("H1.U2") == std::string::npos);   // prescribed: not a speed
    CHECK(out.find("R(1,0,0)*") != std::string::npos);
    CHECK(out.find("summary test") != std::string::npos);
    // Tree: body 1 before body 2 (ascending ID), body 3 indented under body 1.
    size_t b1 = out.find("body 1 RIGID"), b2 = out.find("body 2 RIGID"), b3 = out.find("body 3 FLEX");
    REQUIRE(b1 != std::string::npos);
    REQUIRE(b2 != std::string::npos);
    REQUIRE(b3 != std::string::npos);
    CHECK(b1 < b3);
    CHECK(b3 < b2);
    // Flex mass is the sum of node masses.
    CHECK(out.find("2.5") != std::string::npos);
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);) CHECK_MESSAGE(line.size() <= 80, line);
}

TEST_CASE("summary: long hinge DOF lists wrap within 80 columns") {
    ModelSpec s = pendulum();
    s.hrot = {axis(1, {0.123456789, 0.987654321, 0.5555555}, 5), axis(1, {0.1234567, -0.7654321, 0.33333}, 6),
              axis(1, {-0.1234567, 0.7654321, 0.111111}, 7)};
    s.htran = {axis(1, {0.1234567, -0.7654321, 0.33333}, 8), axis(1, {0.4, 0.5, 0.6}, 9),
               axis(1, {-0.1234567, 0.7654321, 0.111111}, 10)};
    std::ostringstream os;
    printSummary(s, os);
    std::istringstream lines(os.str());
    for (std::string line; std::getline(lines, line);) CHECK_MESSAGE(line.size() <= 80, line);
    CHECK(os.str().find("NS = 6") != std::string::npos);
}

// treeset's summary screen (model/summary.cpp connectionLines): one sentence per
// device and link, written here by hand from the cards.
TEST_CASE("summary: what is connected to what, one sentence each") {
    ModelSpec s = pendulum();
    CHECK(connectionLines(s) == std::vector<std::string>{"", "What is connected to what:",
                                                        "  nothing (no sensors, actuators, springs or connections)"});
    SensorSpec gyro;
    gyro.id = 1; gyro.type = SensorType::RGyro; gyro.body = 1; gyro.node = 2;
    SensorSpec pot;
    pot.id = 2; pot.type = SensorType::Pot; pot.body = 1; pot.node = 1;
    s.sensors = {gyro, pot};
    SLagSpec lag;
    lag.sensor = 1; lag.tau = 0.5; lag.settled = true;
    s.slag.push_back(lag);
    SQuantSpec q;
    q.sensor = 1; q.step = 0.01;
    s.squant.push_back(q);
    ActuatorSpec motor;
    motor.id = 3; motor.type = ActuatorType::TMotor; motor.body = 1; motor.node = 1;
    s.actuators.push_back(motor);
    SpringSpec k;
    k.id = 4; k.body1 = 0; k.node1 = 1; k.body2 = 1; k.node2 = 2;
    s.springs.push_back(k);
    const std::vector<std::string> want{"", "What is connected to what:",
                                        "  S1 RGYRO measures body 1 node 2, lag 0.5 s (settled), quantized to 0.01",
                                        "  S2 POT measures hinge 1 DOF 1",
                                        "  A3 TMOTOR drives hinge 1 DOF 1",
                                        "  SPRING 4 joins N node 1 and body 1 node 2"};
    CHECK(connectionLines(s) == want);
}
