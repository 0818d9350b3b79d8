// Simbody side of make bench-peers (see peers.hpp).
#include <Simbody.h>
#include "peers.hpp"

using namespace SimTK;

namespace peers {

namespace {

// F and M frames that turn the pin's z axis into the body's axis.
Rotation pinAxis(int axis) {
    if (axis == 1) return Rotation(-Pi / 2, XAxis);   // z → y
    if (axis == 0) return Rotation(Pi / 2, YAxis);    // z → x
    return Rotation();
}

}  // namespace

Result simbodyTree(const Tree& t, const std::vector<BodyState>& x, double seconds) {
    Result r;
    MultibodySystem sys;
    SimbodyMatterSubsystem matter(sys);
    GeneralForceSubsystem forces(sys);
    Force::UniformGravity gravity(forces, matter, Vec3(0, -9.81, 0));
    std::vector<MobilizedBody> mb;
    for (const TreeBody& b : t.bodies) {
        const Vec3 c(b.cm[0], b.cm[1], b.cm[2]);
        // inertia about the body origin: the cm's plus m (|c|² 1 − c cᵀ)
        const Inertia I = Inertia(b.I[0], b.I[1], b.I[2]) + Inertia::pointMassAt(c, b.m);
        const Body::Rigid body(MassProperties(b.m, c, I));
        MobilizedBody parent = b.parent < 0 ? MobilizedBody(matter.Ground()) : mb[b.parent];
        const Vec3 at(b.at[0], b.at[1], b.at[2]);
        if (b.joint == Joint::Pin) mb.push_back(MobilizedBody::Pin(parent, Transform(pinAxis(b.axis), at), body,
                                                                   Transform(pinAxis(b.axis))));
        else if (b.joint == Joint::Ball) mb.push_back(MobilizedBody::Ball(parent, Transform(at), body, Transform()));
        else mb.push_back(MobilizedBody::Free(parent, Transform(at), body, Transform()));
    }
    sys.realizeTopology();
    State s = sys.getDefaultState();
    std::vector<Rotation> rel(t.bodies.size());
    for (size_t k = 0; k < t.bodies.size(); ++k) {
        const BodyState& xs = x[k];
        if (t.bodies[k].joint == Joint::Pin) {
            mb[k].setOneQ(s, 0, xs.q);
            mb[k].setOneU(s, 0, xs.u);
            continue;
        }
        const Quaternion e(xs.e[0], xs.e[1], xs.e[2], xs.e[3]);
        for (int i = 0; i < 4; ++i) mb[k].setOneQ(s, i, e[i]);
        rel[k] = Rotation(e);
        // Ball and Free speeds: the angular velocity in the parent-side frame F
        const Vec3 wF = rel[k] * Vec3(xs.w[0], xs.w[1], xs.w[2]);
        for (int i = 0; i < 3; ++i) mb[k].setOneU(s, i, wF[i]);
        if (t.bodies[k].joint == Joint::Free)
            for (int i = 0; i < 3; ++i) {
                mb[k].setOneQ(s, 4 + i, xs.p[i] - t.bodies[k].at[i]);
                mb[k].setOneU(s, 3 + i, xs.v[i]);
            }
    }
    sys.realize(s, Stage::Acceleration);
    for (size_t k = 0; k < t.bodies.size(); ++k) {
        if (t.bodies[k].joint == Joint::Pin) {
            r.udot.push_back(mb[k].getOneUDot(s, 0));
            continue;
        }
        // d/dt (R w_B) = R ẇ_B (ω × R w_B = 0): the body-frame rate is Rᵀ u̇
        const Vec3 aF(mb[k].getOneUDot(s, 0), mb[k].getOneUDot(s, 1), mb[k].getOneUDot(s, 2));
        const Vec3 aB = ~rel[k] * aF;
        for (int i = 0; i < 3; ++i) r.udot.push_back(aB[i]);
        if (t.bodies[k].joint == Joint::Free)
            for (int i = 0; i < 3; ++i) r.udot.push_back(mb[k].getOneUDot(s, 3 + i));
    }
    r.nsPerEval = nsPerCall([&] {
        s.updQ();   // invalidates Position and above: a full evaluation
        sys.realize(s, Stage::Acceleration);
    }, seconds);
    r.ok = true;
    return r;
}

}  // namespace peers
