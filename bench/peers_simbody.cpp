// Simbody side of make bench-peers (see peers.hpp).
#include <Simbody.h>
#include "peers.hpp"

using namespace SimTK;

namespace peers {

namespace {

// F and M frames that turn the pin's z axis into link k's axis (z, y, x in turn).
Rotation pinAxis(int k) {
    if (k % 3 == 1) return Rotation(-Pi / 2, XAxis);   // z → y
    if (k % 3 == 2) return Rotation(Pi / 2, YAxis);    // z → x
    return Rotation();
}

}  // namespace

Result simbodyChain(const Chain& c, const std::vector<double>& q, const std::vector<double>& u, double seconds) {
    Result r;
    MultibodySystem sys;
    SimbodyMatterSubsystem matter(sys);
    GeneralForceSubsystem forces(sys);
    Force::UniformGravity gravity(forces, matter, Vec3(0, -9.81, 0));
    // inertia about the body origin: the cm's plus m (|c|² 1 − c cᵀ), c = (0.5, 0, 0)
    const Body::Rigid link(MassProperties(1.0, Vec3(0.5, 0, 0), Inertia(0.01, 0.1 + 0.25, 0.1 + 0.25)));
    std::vector<MobilizedBody> bodies;
    MobilizedBody parent = matter.Ground();
    for (int k = 1; k <= c.n; ++k) {
        const Vec3 at = k == 1 ? Vec3(0) : Vec3(1, 0, 0);
        if (c.sphere) {
            MobilizedBody::Ball b(parent, Transform(at), link, Transform());
            parent = b;
        } else {
            MobilizedBody::Pin b(parent, Transform(pinAxis(k), at), link, Transform(pinAxis(k)));
            parent = b;
        }
        bodies.push_back(parent);
    }
    sys.realizeTopology();
    State s = sys.getDefaultState();
    std::vector<Rotation> rel(c.n);
    for (int k = 0; k < c.n; ++k) {
        if (c.sphere) {
            const Quaternion e(q[4 * k], q[4 * k + 1], q[4 * k + 2], q[4 * k + 3]);
            for (int i = 0; i < 4; ++i) bodies[k].setOneQ(s, i, e[i]);
            rel[k] = Rotation(e);
            // Ball speeds: the angular velocity in the parent-side frame F
            const Vec3 wF = rel[k] * Vec3(u[3 * k], u[3 * k + 1], u[3 * k + 2]);
            for (int i = 0; i < 3; ++i) bodies[k].setOneU(s, i, wF[i]);
        } else {
            bodies[k].setOneQ(s, 0, q[k]);
            bodies[k].setOneU(s, 0, u[k]);
        }
    }
    sys.realize(s, Stage::Acceleration);
    for (int k = 0; k < c.n; ++k) {
        if (c.sphere) {
            // d/dt (R w_M) = R ẇ_M (ω × R w_M = 0): the link-frame rate is Rᵀ u̇
            const Vec3 aF(bodies[k].getOneUDot(s, 0), bodies[k].getOneUDot(s, 1), bodies[k].getOneUDot(s, 2));
            const Vec3 aM = ~rel[k] * aF;
            for (int i = 0; i < 3; ++i) r.udot.push_back(aM[i]);
        } else {
            r.udot.push_back(bodies[k].getOneUDot(s, 0));
        }
    }
    r.nsPerEval = nsPerCall([&] {
        s.updQ();   // invalidates Position and above: a full evaluation
        sys.realize(s, Stage::Acceleration);
    }, seconds);
    r.ok = true;
    return r;
}

}  // namespace peers
