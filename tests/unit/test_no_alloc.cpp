// Plant::rhs allocates nothing (design.md: sizes are known when the Model is
// built). Global operator new/delete (every variant) are replaced here, and
// malloc/calloc/realloc are interposed (glibc, not under AddressSanitizer) so
// that Eigen's heap temporaries, which bypass operator new, are counted too.
// Counting is on only inside countAllocations(). To find an allocation, run
//   gdb -ex 'break allocatedWhileCounting' -ex run -ex bt
//       --args build/unit_tests -tc='*allocates nothing*'
#include <atomic>
#include <cstdlib>
#include <fmt/format.h>
#include <new>
#include "fixture.hpp"

// Our operator new is malloc and our operator delete is free, by design.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {

thread_local bool counting = false;
thread_local long newCalls = 0, deleteCalls = 0, mallocCalls = 0;

}  // namespace

// A breakpoint here stops at every allocation made while counting.
extern "C" __attribute__((noinline)) void allocatedWhileCounting() { asm volatile(""); }

namespace {

void* countedNew(std::size_t n) {
    if (counting) {
        ++newCalls;
        allocatedWhileCounting();
    }
    return std::malloc(n == 0 ? 1 : n);
}

void* countedNewAligned(std::size_t n, std::align_val_t al) {
    if (counting) {
        ++newCalls;
        allocatedWhileCounting();
    }
    const std::size_t a = static_cast<std::size_t>(al);
    const std::size_t size = n == 0 ? a : (n + a - 1) / a * a;   // aligned_alloc wants a multiple
    return std::aligned_alloc(a, size);
}

void* orThrow(void* p) {
    if (!p) throw std::bad_alloc();
    return p;
}

void countedDelete(void* p) noexcept {
    if (counting && p) ++deleteCalls;
    std::free(p);
}

}  // namespace

void* operator new(std::size_t n) { return orThrow(countedNew(n)); }
void* operator new[](std::size_t n) { return orThrow(countedNew(n)); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept { return countedNew(n); }
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept { return countedNew(n); }
void* operator new(std::size_t n, std::align_val_t a) { return orThrow(countedNewAligned(n, a)); }
void* operator new[](std::size_t n, std::align_val_t a) { return orThrow(countedNewAligned(n, a)); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept { return countedNewAligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
    return countedNewAligned(n, a);
}

void operator delete(void* p) noexcept { countedDelete(p); }
void operator delete[](void* p) noexcept { countedDelete(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { countedDelete(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { countedDelete(p); }
void operator delete(void* p, std::size_t) noexcept { countedDelete(p); }
void operator delete[](void* p, std::size_t) noexcept { countedDelete(p); }
void operator delete(void* p, std::align_val_t) noexcept { countedDelete(p); }
void operator delete[](void* p, std::align_val_t) noexcept { countedDelete(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { countedDelete(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { countedDelete(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { countedDelete(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { countedDelete(p); }

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
// glibc's own allocator under the interposed names; free stays glibc's.
extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t n);

void* malloc(std::size_t n) noexcept {
    if (counting) {
        ++mallocCalls;
        allocatedWhileCounting();
    }
    return __libc_malloc(n);
}

void* calloc(std::size_t n, std::size_t size) noexcept {
    if (counting) {
        ++mallocCalls;
        allocatedWhileCounting();
    }
    return __libc_calloc(n, size);
}

void* realloc(void* p, std::size_t n) noexcept {
    if (counting) {
        ++mallocCalls;
        allocatedWhileCounting();
    }
    return __libc_realloc(p, n);
}
}
#define TT_COUNTS_MALLOC 1
#else
#define TT_COUNTS_MALLOC 0
#endif

using namespace tt;
using namespace tt::test;

namespace {

struct Counts {
    long news = 0, deletes = 0, mallocs = 0;
    bool ok = true;   // every rhs returned true
};

// One warm-up rhs, then `calls` counted ones at slightly different times.
Counts countAllocations(const Loaded& l, int calls = 100) {
    Plant plant(l.spec, l.model);
    std::vector<double> y(static_cast<size_t>(plant.layout().n)), dy(y.size());
    plant.initial(0.0, y.data());
    Counts c;
    c.ok = plant.rhs(0.0, y.data(), dy.data());
    newCalls = deleteCalls = mallocCalls = 0;
    counting = true;
    for (int i = 0; i < calls; ++i) c.ok = plant.rhs(1e-3 * i, y.data(), dy.data()) && c.ok;
    counting = false;
    c.news = newCalls;
    c.deletes = deleteCalls;
    c.mallocs = mallocCalls;
    return c;
}

void checkNone(const Loaded& l) {
    const Counts c = countAllocations(l);
    INFO("operator new: " << c.news << ", operator delete: " << c.deletes << ", malloc/calloc/realloc: " << c.mallocs
                          << " (malloc counted: " << TT_COUNTS_MALLOC << ")");
    CHECK(c.ok);
    CHECK(c.news == 0);
    CHECK(c.deletes == 0);
    CHECK(c.mallocs == 0);
}

std::string chainDeck(int n, const std::string& hinge) {
    std::string d;
    for (int k = 1; k <= n; ++k) {
        d += fmt::format("BODY,{},RIGID,1.0,0.5,0,0\n+,0.01,0.1,0.1\nNODE,{},1,1.0,0,0\n", k, k);
        d += fmt::format("HINGE,{},{},{},{}\n", k, k - 1, k == 1 ? 0 : 1, hinge);
        if (hinge == "GIMBAL") d += fmt::format("HROT,{},0,0,1\nHINIT,{},1,0.1,0.2\n", k, k);
        else d += fmt::format("HINIT,{},1,,0.1\nHINIT,{},3,,-0.2\n", k, k);
    }
    return d + "GRAVITY,0,-9.81,0\nTIME,0,1,0.01\n";
}

// FLEX body `id`: `nn` nodes along x, `nm` modes (bending in y and z, twist).
std::string flexBody(int id, int nn, int nm) {
    std::string d = fmt::format("BODY,{},FLEX\n", id);
    for (int n = 1; n <= nn; ++n) d += fmt::format("NODE,{},{},{},0,0,0.4\n+,0.002,0.001,0.001\n", id, n, 0.2 * n);
    for (int l = 1; l <= nm; ++l) {
        d += fmt::format("MODE,{},{},{},0.02\nMINIT,{},{},0.01,0.03\n", id, l, 1.5 * l, id, l);
        for (int n = 1; n <= nn; ++n) {
            const double s = static_cast<double>(n) / nn, u = std::sin((l + 1) / 2 * 1.5 * s);
            d += fmt::format("SHAPE,{},{},{},0,{},{}\n+,{},{},{}\n", id, l, n, l % 2 ? u : 0.0, l % 2 ? 0.0 : u,
                             0.1 * s * (l == 3), l % 2 ? 0.0 : -u, l % 2 ? u : 0.0);
        }
    }
    return d;
}

// Hub (SPHERE + 3 HTRAN) carrying a FLEX arm with a tip body, a prescribed body
// with a momentum wheel, a RATE-driven body; a SPRING, a BUSHING, gravity.
std::string treeDeck() {
    std::string d = "TITLE no-alloc tree\n";
    d += "BODY,1,RIGID,50,0.1,0,0.05\n+,20,25,30,0.5,0.2,0.1\n";
    d += "NODE,1,1,1,0,0\nNODE,1,2,0,1,0\nNODE,1,3,0,-1,0.2\nNODE,1,4,-1,0,0\n";
    d += "HINGE,1,0,0,SPHERE\nHTRAN,1,1,0,0\nHTRAN,1,0,1,0\nHTRAN,1,0,0,1\n";
    d += "HQUAT,1,0.9,0.3,-0.2,0.2449489742783178\nHINIT,1,1,,0.05\nHINIT,1,2,,-0.1\nHINIT,1,3,,0.2\n";
    d += "HINIT,1,4,0,0.1\nHINIT,1,5,0,-0.1\nHINIT,1,6,0,0.05\n";
    d += flexBody(2, 6, 4);
    d += "HINGE,2,1,1\nHROT,2,0,0,1\nHFRAME,2,0.1,-0.2,0.3\nHINIT,2,1,0.2,0.3\n";
    d += "BODY,3,RIGID,2,0.2,0.1,0\n+,0.05,0.06,0.07,0.01,0,0\nNODE,3,1,0.4,0,0.1\n";
    d += "HINGE,3,2,6\nHROT,3,1,0,0\nHROT,3,0,1,0\nHTRAN,3,0,0,1\n";
    d += "HINIT,3,1,0.2,1\nHINIT,3,2,-0.3,0.5\nHINIT,3,3,0.05,0.1\nHSPRING,3,3,40,0.2,0.02\n";
    // body 4: position prescribed by a SINE, carrying a wheel
    d += "BODY,4,RIGID,3,0,0.3,0\n+,0.2,0.1,0.25\nNODE,4,1,0,0.6,0\nHINGE,4,1,2\nHROT,4,0,0,1\n";
    d += "FUNC,1,SINE,0.3,0.5,1.5707963267948966\nHPRESC,4,1,POS,1\nHSPRING,4,1,5,0.1\n";
    d += "ACTUATOR,1,WHEEL,4,1\n+,0.3,0.4,1.0,,,0.02\nWINIT,1,30\n";
    // body 5: rate prescribed by a TABLE, a free rotation after it
    d += "BODY,5,RIGID,1.5,0,-0.4,0\n+,0.1,0.05,0.1\nNODE,5,1,0,-0.8,0\n";
    d += "HINGE,5,1,3\nHROT,5,0,0,1\nHROT,5,1,0,0\nFUNC,2,TABLE\n+,-1,0,0,0.2,1,0.5\n+,3,0.1\n";
    d += "HPRESC,5,1,RATE,2\nHINIT,5,1,0.1\nHINIT,5,2,0.2,-0.3\n";
    d += "SPRING,1,3,1,5,1,25\n+,0.1,1.2\nSPRING,2,0,0,2,4,8\n";
    d += "BUSHING,1,1,4,2,3\n+,10,20,30,3,4,5\n+,0.1,0.2,0.3,0.01,0.02,0.03\n";
    return d + "GRAVITY,0.3,-9.81,0.5\nTIME,0,2,0.01\n";
}

// The tree with sensors, jets, a torque motor, a hydraulic lag and a controller.
std::string controlledDeck() {
    std::string d = treeDeck();
    d += "SENSOR,1,RGYRO,1,0\n+,0,0,1\nSENSOR,2,IGYRO,1,2\n+,1,0,0\nSENSOR,3,ACCEL,3,1\n+,0,1,0\n";
    d += "SENSOR,4,POS,3,1,0,0\n+,1,0,0\nSENSOR,5,VEL,3,1,1,0\n+,0,0,1\nSENSOR,6,TACH,2,1\nSENSOR,7,POT,3,2\n";
    d += "ACTUATOR,2,JET,1,2\n+,0,0,1,1,5\nACTUATOR,3,TMOTOR,2,1\nACTUATOR,4,HYDR,1,3,5,1\n+,,,,1,,0.05\n";
    d += "TF,1,1,2\n+,1,2,1,3,2\nSUM,2\nLIMIT,3,-1,1\nZTF,4,1,1,0.01\n+,0.5,0,1,-0.5\n";
    d += "CONNECT,S1,C1,-2\nCONNECT,S3,C1,0.1\nCONNECT,S2,C2\nCONNECT,S6,C2,0.5\nCONNECT,C1,A1\nCONNECT,C2,C3\n";
    d += "CONNECT,C3,A2\nCONNECT,S1,C4\nCONNECT,C4,A3,0.1\nCONNECT,S4,A4\nCONNECT,S5,A4,0.2\nCONNECT,S7,A3\n";
    return d;
}

}  // namespace

TEST_CASE("Plant::rhs allocates nothing: rigid chains") {
    SUBCASE("gimbal chain") { checkNone(loadOk(chainDeck(12, "GIMBAL"))); }
    SUBCASE("sphere chain") { checkNone(loadOk(chainDeck(12, "SPHERE"))); }
    SUBCASE("gimbal chain beyond Eigen's small-matrix paths") { checkNone(loadOk(chainDeck(80, "GIMBAL"))); }
}

// Beyond NS ≈ 390 Eigen's blocked LLT heap-allocated its packing buffers (18
// mallocs per rhs at NS 900); the mass matrix now goes through tt::Cholesky.
TEST_CASE("Plant::rhs allocates nothing: sphere chain of 300 bodies, NS 900") {
    const Counts c = countAllocations(loadOk(chainDeck(300, "SPHERE")), 10);
    INFO("malloc/calloc/realloc in 10 rhs: " << c.mallocs);
    CHECK(c.news == 0);
    CHECK(c.mallocs == 0);
}

TEST_CASE("Plant::rhs allocates nothing: tree with FLEX body, wheel, SPRING, BUSHING, prescribed motion") {
    checkNone(loadOk(treeDeck()));
}

// FLEX integral form: a JET at a node without kinematics activates it on its first
// load, an accelerometer at another is computed on demand; the reference form too.
TEST_CASE("Plant::rhs allocates nothing: FLEX body in integral form, loads and sensors at other nodes") {
    std::string d = "BODY,1,RIGID,50,0.1,0,0.05\n+,20,25,30,0.5,0.2,0.1\nNODE,1,1,1,0,0\n";
    d += "HINGE,1,0,0,SPHERE\nHINIT,1,1,,0.05\nHINIT,1,2,,-0.1\nHINIT,1,3,,0.2\n";
    d += flexBody(2, 40, 5) + "HINGE,2,1,1\nHROT,2,0,0,1\nHINIT,2,1,0.2,0.3\n";
    d += "BODY,3,RIGID,2,0.2,0.1,0\n+,0.05,0.06,0.07\nHINGE,3,2,40\nHROT,3,1,0,0\n";
    d += "ACTUATOR,1,JET,2,17\n+,0,0,1,1,5\nSENSOR,1,ACCEL,2,23\n+,0,1,0\nCONNECT,S1,A1,0.1\n";
    d += "GRAVITY,0.3,-9.81,0.5\nTIME,0,1,0.01\n";
    Loaded l = loadOk(d);
    SUBCASE("integral form") { checkNone(l); }
    SUBCASE("node by node") {
        l.model.flexByNodes = true;
        checkNone(l);
    }
}

TEST_CASE("Plant::rhs allocates nothing: sensors, actuators and controller blocks") {
    checkNone(loadOk(controlledDeck()));
}

TEST_CASE("forwardDynamics (the staged pipeline) allocates nothing: tree with FLEX body, wheel, prescribed motion") {
    const Loaded l = loadOk(treeDeck());
    Workspace ws(l.model);
    std::vector<double> q(static_cast<size_t>(l.model.nq)), u(static_cast<size_t>(l.model.ns));
    initialState(l.model, 0.0, q.data(), u.data());
    bool ok = forwardDynamics(l.model, 0.0, q.data(), u.data(), ws).ok();
    newCalls = deleteCalls = mallocCalls = 0;
    counting = true;
    for (int i = 0; i < 50; ++i) ok = forwardDynamics(l.model, 1e-3 * i, q.data(), u.data(), ws, DynSolver::Cholesky).ok() && ok;
    counting = false;
    CHECK(ok);
    CHECK(newCalls == 0);
    CHECK(deleteCalls == 0);
    CHECK(mallocCalls == 0);
}

TEST_CASE("the allocation counter sees operator new and Eigen heap temporaries") {
    newCalls = mallocCalls = 0;
    counting = true;
    std::vector<double>* v = new std::vector<double>(10);
    Eigen::MatrixXd a = Eigen::MatrixXd::Identity(40, 40);
    counting = false;
    delete v;
    CHECK(newCalls >= 2);
    CHECK(a(0, 0) == 1.0);
    if (TT_COUNTS_MALLOC) CHECK(mallocCalls >= 3);
}
