// USER blocks through the example library data/userctl/pd_user.so (built by
// `make`): u = KP e + KD ė + KI x with ẋ = e (continuous) or x += T e (sampled);
// and the documented loader errors.
#include <filesystem>
#include "test_ctrl_helpers.hpp"

using namespace tt;
using namespace ctrltest;
using doctest::Approx;

namespace {
std::string pdLib() {
    const std::filesystem::path p = std::filesystem::path(__FILE__).parent_path() / "../../data/userctl/pd_user.so";
    return p.lexically_normal().string();
}

// USER 1 NIN 2 NOUT 1 NSTATE 1, S1 → U1.1 (e), S2 → U1.2 (ė), U1.1 → A1.
ModelSpec pdSpec(double period, std::vector<double> gains, int nin = 2, std::string symbol = "pd_user",
                 std::string path = pdLib()) {
    ModelSpec m;
    sensor(m, 1);
    sensor(m, 2);
    actuator(m, 1);
    UserSpec u;
    u.id = 1;
    u.nin = nin;
    u.nout = 1;
    u.nstate = 1;
    u.period = period;
    u.feedthru = 1;
    u.src = here();
    m.users.push_back(u);
    if (!gains.empty()) {
        UserParSpec p;
        p.id = 1;
        p.params = std::move(gains);
        p.src = here();
        m.userpars.push_back(p);
    }
    UserLibSpec l;
    l.id = 1;
    l.path = std::move(path);
    l.symbol = std::move(symbol);
    l.src = here();
    m.userlibs.push_back(l);
    connect(m, "S1", "U1.1");
    connect(m, "S2", "U1.2");
    connect(m, "U1.1", "A1");
    return m;
}
}  // namespace

TEST_CASE("ctrl user: continuous PID from the example library") {
    REQUIRE_MESSAGE(std::filesystem::exists(pdLib()), "run make to build " << pdLib());
    const Controller c = build(pdSpec(0, {3, 0.5, 2}));
    CHECK(c.continuousStateNames() == std::vector<std::string>{"U1.X1"});
    ControllerState st = c.initialState();
    ControllerWork w = c.workspace();
    st.x[0] = 0.4;
    const double s[] = {1.5, -2.0};
    double cmd[1], xd[1];
    REQUIRE(c.evaluate(0.0, s, {}, st, w, cmd, xd));
    CHECK(cmd[0] == Approx(3 * 1.5 + 0.5 * -2.0 + 2 * 0.4));   // 4.3
    CHECK(xd[0] == Approx(1.5));                               // ẋ = e
    CHECK(c.signal(c.signalIndex("U1.1"), w) == Approx(4.3));
    CHECK(c.listing().find("USER U1: NIN 2 NOUT 1 NSTATE 1") != std::string::npos);
}

TEST_CASE("ctrl user: sampled PID holds its output and updates at samples") {
    REQUIRE(std::filesystem::exists(pdLib()));
    const Controller c = build(pdSpec(0.1, {3, 0.5, 2}));
    REQUIRE(c.samplePeriods() == std::vector<double>{0.1});
    CHECK(c.nContinuousStates() == 0);
    CHECK(c.sampledUserStateNames() == std::vector<std::string>{"U1.X1"});
    ControllerState st = c.initialState();
    ControllerWork w = c.workspace();
    double cmd[1];
    const double s0[] = {1.0, 0.0}, s1[] = {2.0, 1.0}, other[] = {50.0, 50.0};
    // t = 0: u = 3·1 = 3, then x = 0 + 0.1·1 = 0.1.
    REQUIRE(c.sample(0.0, s0, {}, st, w));
    CHECK(st.xus[0] == Approx(0.1));
    REQUIRE(c.evaluate(0.05, other, {}, st, w, cmd, {}));
    CHECK(cmd[0] == Approx(3.0));
    // t = 0.1: u = 3·2 + 0.5·1 + 2·0.1 = 6.7, then x = 0.1 + 0.1·2 = 0.3.
    REQUIRE(c.sample(c.nextSampleTime(st), s1, {}, st, w));
    CHECK(st.xus[0] == Approx(0.3));
    REQUIRE(c.evaluate(0.15, other, {}, st, w, cmd, {}));
    CHECK(cmd[0] == Approx(6.7));
}

TEST_CASE("ctrl user: missing library, missing symbol, size mismatch, init failure") {
    std::string e = buildErrors(pdSpec(0, {1, 1}, 2, "pd_user", "/nonexistent/none.so"));
    CHECK(e.find("USERLIB 1: cannot load library \"/nonexistent/none.so\"") != std::string::npos);

    e = buildErrors(pdSpec(0, {1, 1}, 2, "no_such_symbol"));
    CHECK(e.find("USERLIB 1: symbol \"no_such_symbol\" not found in \"" + pdLib() + "\"") != std::string::npos);

    e = buildErrors(pdSpec(0, {1, 1}, 3));
    CHECK(e.find("USER 1: library \"" + pdLib() + "\" symbol \"pd_user\" has NIN 2, the USER card says 3") !=
          std::string::npos);

    e = buildErrors(pdSpec(0, {}));
    CHECK(e.find("USER 1: init of \"pd_user\" failed: pd_user needs USERPAR KP KD [KI], got 0 values") !=
          std::string::npos);

    ModelSpec m = pdSpec(0, {1, 1});
    m.userlibs.clear();
    e = buildErrors(m);
    CHECK(e.find("USER 1: no USERLIB card names its library") != std::string::npos);
}

TEST_CASE("ctrl user: FEEDTHRU 1 closes an algebraic loop, FEEDTHRU 0 does not") {
    ModelSpec m = pdSpec(0, {1, 1});
    sum(m, 4);
    connect(m, "U1.1", "C4");
    connect(m, "C4", "U1.1", -1);
    CHECK(buildErrors(m).find("algebraic loop: C4 -> U1 -> C4") != std::string::npos);
    // A sampled USER block with FEEDTHRU 1 still feeds through within a sample.
    m.users[0].period = 0.1;
    CHECK(buildErrors(m).find("algebraic loop: C4 -> U1 -> C4") != std::string::npos);
    // FEEDTHRU 0 says the outputs depend on the state only: no loop.
    m.users[0].period = 0;
    m.users[0].feedthru = 0;
    build(m);
}

TEST_CASE("ctrl user: a value that is not finite is named by its block and output") {
    // KP 1e308 times an error of 10 overflows to inf: the message names U1.1, not
    // the force it would have become on a hinge downstream
    REQUIRE(std::filesystem::exists(pdLib()));
    const Controller c = build(pdSpec(0, {1e308, 0, 0}));
    ControllerState st = c.initialState();
    ControllerWork w = c.workspace();
    const double s[] = {10.0, 0.0};
    double cmd[1], xd[1];
    CHECK_FALSE(c.evaluate(0.25, s, {}, st, w, cmd, xd));
    CHECK(w.error == "USER 1 output 1 (U1.1) is inf at t=0.25: the user block returned a value that is not finite");
}
