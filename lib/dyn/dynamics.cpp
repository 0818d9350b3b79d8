#include "dyn/dynamics.hpp"
#include <cmath>
#include <limits>

namespace tt {

Workspace::Workspace(const Model& m)
    : bodies(m.bodies.size()), wheels(m.wheels.size()), M(m.ns, m.ns), f(m.ns), udot(m.ns), llt(m.ns),
      fG(Eigen::VectorXd::Zero(m.ns)), udotIter(Eigen::VectorXd::Zero(m.ns)) {
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        const Body& b = m.bodies[k];
        if (b.type != BodyType::Flex) continue;
        BodyKin& bk = bodies[k];
        bk.nodes.resize(b.nodes.size());
        for (NodeKin& n : bk.nodes) {
            n.S = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, b.nmodes);
            n.G = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, b.nmodes);
        }
        bk.active.reserve(b.nodes.size());
        bk.isActive.assign(b.nodes.size(), 0);
        bk.E.assign(b.nmodes, Matrix3d::Zero());
        bk.Gown = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, b.nmodes);
        bk.Gsum = Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, b.nmodes);
        bk.fown = Eigen::VectorXd::Zero(b.nmodes);
    }
    M.setZero();
    f.setZero();
    udot.setZero();
}

DofMotion dofMotion(const Model& m, const HingeDof& d, double t, const double* q, const double* u,
                    FuncGen::Side side) {
    DofMotion r;
    if (d.presc < 0) {
        r.q = q[d.q];
        r.qd = u[d.u];
        return r;
    }
    const FuncEval e = m.funcs[d.presc].eval(t, side);
    if (d.prescMode == PrescMode::Pos) {
        r.q = e.v;
        r.qd = e.dv;
        r.qdd = e.ddv;
    } else {
        r.q = q[d.q];
        r.qd = e.v;
        r.qdd = e.dv;
    }
    return r;
}

namespace {

bool integralForm(const Model& m, const Body& b) {
    return b.type == BodyType::Flex && !m.flexByNodes;
}

// Deformed frame of a FLEX node from its body frame: u = Φη, R(θ), θ = Ψη (spec §2).
// Also gives θ, T(θ) and the rotation rate θ̇ for the modal columns.
FrameKin flexNodeFrame(const Body& b, const FrameKin& f, const Node& node, const double* q, const double* u,
                       Vector3d& theta, Matrix3d& T, Vector3d& rhoB) {
    Vector3d thetaD = Vector3d::Zero(), vrelB = Vector3d::Zero();
    rhoB = node.r;
    theta.setZero();
    if (node.moves)
        for (int l = 0; l < b.nmodes; ++l) {
            const double eta = q[b.etaQ + l], etad = u[b.etaU + l];
            rhoB += node.phi.col(l) * eta;
            theta += node.psi.col(l) * eta;
            thetaD += node.psi.col(l) * etad;
            vrelB += node.phi.col(l) * etad;
        }
    T = rotationRate(theta);
    const Vector3d rho = f.R * rhoB;
    const Vector3d wrel = f.R * (T * thetaD);
    const Vector3d vrel = f.R * vrelB;
    FrameKin nf;
    nf.R = f.R * rotationVector(theta);
    nf.p = f.p + rho;
    nf.w = f.w + wrel;
    nf.v = f.v + f.w.cross(rho) + vrel;
    nf.alphaB = f.alphaB + f.w.cross(wrel) + f.R * rotationRateDot(theta, thetaD, thetaD);
    nf.aB = f.aB + f.alphaB.cross(rho) + f.w.cross(f.w.cross(rho)) + 2 * f.w.cross(vrel);
    return nf;
}

// Frame of node `n` of body k, from the body frame (rigid) or the node kinematics
// (flex; computed here for a node the integral form left out).
FrameKin bodyNodeFrame(const Model& m, const Workspace& ws, int k, int n) {
    const Body& b = m.bodies[k];
    const BodyKin& bk = ws.bodies[k];
    if (b.type == BodyType::Flex) {
        if (!integralForm(m, b) || bk.isActive[n]) return bk.nodes[n].f;
        Vector3d theta, rhoB;
        Matrix3d T;
        const Node& node = b.nodes[n];
        FrameKin nf = flexNodeFrame(b, bk.f, node, ws.q, ws.u, theta, T, rhoB);
        // acceleration due to u̇ as accelerations() would give it (sensors read it)
        nf.AJ = bk.f.AJ;
        for (int l = 0; l < b.nmodes; ++l) {
            const Vector3d wc = bk.f.R * (T * node.psi.col(l));
            Vector6d S;
            S << wc, bk.f.R * node.phi.col(l) + nf.p.cross(wc);
            nf.AJ += S * ws.udot(b.etaU + l);
        }
        return nf;
    }
    FrameKin f = bk.f;
    const Vector3d rho = bk.f.R * b.nodes[n].r;
    f.p = bk.f.p + rho;
    f.v = bk.f.v + bk.f.w.cross(rho);
    f.aB = bk.f.aB + bk.f.alphaB.cross(rho) + bk.f.w.cross(bk.f.w.cross(rho));
    return f;
}

// Hinge point of a root body in N (from the origin of N).
Vector3d groundPoint(const Model& m, const Body& b) {
    return b.pnode == 0 ? b.hpoint : m.groundNodes[b.pnode].r;
}

FrameKin groundFrame(const Model& m, const Workspace& ws, const Body& b) {
    FrameKin f;
    f.p = groundPoint(m, b) - ws.origin;
    return f;
}

// o: the hinge point h of the first root body (its translations included).
Vector3d referencePoint(const Model& m, double t, const double* q, const double* u, FuncGen::Side side) {
    for (int k : m.order) {
        const Body& b = m.bodies[k];
        if (b.parent >= 0) continue;
        Vector3d o = groundPoint(m, b);
        for (const HingeDof& dof : b.tran) o += b.C_nP * dof.axis * dofMotion(m, dof, t, q, u, side).q;
        return o;
    }
    return Vector3d::Zero();
}

// Hinge k: translations then rotations (spec §3, paper Eqs. 23–25).
void hingeKinematics(const Model& m, int k, double t, const double* q, const double* u, Workspace& ws) {
    const Body& b = m.bodies[k];
    BodyKin& bk = ws.bodies[k];
    const FrameKin P = b.parent < 0 ? groundFrame(m, ws, b) : bodyNodeFrame(m, ws, b.parent, b.pnode);
    bk.RP = P.R * b.C_nP;
    bk.wP = P.w;
    bk.nS = 0;
    const int nr = static_cast<int>(b.rot.size());
    // Translations y along axes g fixed in P: h = P + Σ y g.
    Vector3d d = Vector3d::Zero(), dd = Vector3d::Zero(), aPresc = Vector3d::Zero();
    for (size_t j = 0; j < b.tran.size(); ++j) {
        const HingeDof& dof = b.tran[j];
        const DofMotion mo = dofMotion(m, dof, t, q, u, ws.side);
        const int i = nr + static_cast<int>(j);
        bk.q[i] = mo.q;
        bk.qd[i] = mo.qd;
        bk.qdd[i] = mo.qdd;
        const Vector3d g = bk.RP * dof.axis;
        d += g * mo.q;
        dd += g * mo.qd;
        aPresc += g * mo.qdd;
    }
    FrameKin& f = bk.f;
    f.p = P.p + d;
    f.v = P.v + P.w.cross(d) + dd;
    f.aB = P.aB + P.alphaB.cross(d) + P.w.cross(P.w.cross(d)) + 2 * P.w.cross(dd) + aPresc;
    // Rotations about h.
    Matrix3d R = bk.RP;
    Vector3d w = P.w, alpha = P.alphaB;
    if (b.hingeType == HingeType::Sphere) {
        Eigen::Vector4d e(q[b.qSphere], q[b.qSphere + 1], q[b.qSphere + 2], q[b.qSphere + 3]);
        e.normalize();
        R = bk.RP * eulerToDcm(e(0), e.tail<3>());
        const Vector3d wb(u[b.rot[0].u], u[b.rot[1].u], u[b.rot[2].u]);
        const Vector3d wrel = R * wb;
        w += wrel;
        alpha += w.cross(wrel);
        for (int i = 0; i < 3; ++i) {
            bk.qd[i] = wb(i);
            bk.S.col(bk.nS) = rotationTwist(R.col(i), f.p);
            bk.uOf[bk.nS++] = b.rot[i].u;
        }
    } else {
        for (int i = 0; i < nr; ++i) {
            const HingeDof& dof = b.rot[i];
            const DofMotion mo = dofMotion(m, dof, t, q, u, ws.side);
            bk.q[i] = mo.q;
            bk.qd[i] = mo.qd;
            bk.qdd[i] = mo.qdd;
            const Vector3d a = R * dof.axis;
            // the axis is fixed in the frame left by the rotations before it
            alpha += w.cross(a) * mo.qd + a * mo.qdd;
            w += a * mo.qd;
            R = R * axisAngle(dof.axis, mo.q);
            bk.S.col(bk.nS) = rotationTwist(a, f.p);
            bk.uOf[bk.nS++] = dof.u;
        }
    }
    f.R = R;
    f.w = w;
    f.alphaB = alpha;
    for (size_t j = 0; j < b.tran.size(); ++j) {
        bk.S.col(bk.nS) = translationTwist(bk.RP * b.tran[j].axis);
        bk.uOf[bk.nS++] = b.tran[j].u;
    }
}

// Kinematics and modal columns of one node (Eq. 28, with the finite-rotation rate matrix T).
void oneNodeKinematics(const Body& b, const FrameKin& f, int n, const double* q, const double* u, NodeKin& nk,
                       double& deflection) {
    const Node& node = b.nodes[n];
    Vector3d rhoB;
    nk.f = flexNodeFrame(b, f, node, q, u, nk.theta, nk.T, rhoB);
    deflection = (rhoB - node.r).norm();
    for (int l = 0; l < b.nmodes; ++l) {
        const Vector3d wc = f.R * (nk.T * node.psi.col(l));
        const Vector3d vc = f.R * node.phi.col(l);
        nk.S.col(l) << wc, vc + nk.f.p.cross(wc);
    }
}

// The reference form: every node of a FLEX body.
void allNodeKinematics(const Model& m, int k, const double* q, const double* u, Workspace& ws) {
    const Body& b = m.bodies[k];
    BodyKin& bk = ws.bodies[k];
    bk.maxDeflection = 0;
    for (size_t n = 0; n < b.nodes.size(); ++n) {
        double d = 0;
        oneNodeKinematics(b, bk.f, static_cast<int>(n), q, u, bk.nodes[n], d);
        bk.maxDeflection = std::max(bk.maxDeflection, d);
    }
}

void activateNode(const Model& m, Workspace& ws, int k, int n) {
    BodyKin& bk = ws.bodies[k];
    double d = 0;
    oneNodeKinematics(m.bodies[k], bk.f, n, ws.q, ws.u, bk.nodes[n], d);
    bk.isActive[n] = 1;
    bk.active.push_back(n);   // within the capacity reserved in Workspace
}

// Largest elastic displacement: the bound phiMax |η| while it is ≤ the size
// (all the run checks need), the exact maximum otherwise.
double deflectionMeasure(const Body& b, const double* q) {
    const double bound = b.integrals.phiMax * Eigen::Map<const Eigen::VectorXd>(q + b.etaQ, b.nmodes).norm();
    if (bound <= b.size) return bound;
    double d = 0;
    for (const Node& node : b.nodes) {
        Vector3d x = Vector3d::Zero();
        for (int l = 0; l < b.nmodes; ++l) x += node.phi.col(l) * q[b.etaQ + l];
        d = std::max(d, x.norm());
    }
    return d;
}

// The integral form: the point masses' η-dependent moments (b_k), and the
// kinematics of the nodes that carry something.
void integralKinematics(const Model& m, int k, const double* q, Workspace& ws) {
    const Body& b = m.bodies[k];
    const PointMassIntegrals& g = b.integrals;
    BodyKin& bk = ws.bodies[k];
    const int nm = b.nmodes;
    for (int n : bk.active) bk.isActive[n] = 0;
    bk.active.clear();
    for (int n : b.kinNodes) activateNode(m, ws, k, n);
    bk.maxDeflection = deflectionMeasure(b, q);
    // c = Σ m p = c0 + C1 η;  E_l = Σ m p φ_lᵀ = B_lᵀ + Σ_k η_k D_kl;  P2 = Σ m p pᵀ = P0 + Σ_l η_l (B_l + E_l)
    bk.cEta = g.c0;
    bk.P2 = g.P0;
    for (int l = 0; l < nm; ++l) {
        const double eta = q[b.etaQ + l];
        bk.cEta += g.C1.col(l) * eta;
        Matrix3d E = g.B[l].transpose();
        for (int j = 0; j < nm; ++j) E += q[b.etaQ + j] * g.D[j * nm + l];
        bk.E[l] = E;
    }
    for (int l = 0; l < nm; ++l) bk.P2 += q[b.etaQ + l] * (g.B[l] + bk.E[l]);
}

void wheelKinematics(const Model& m, const double* u, Workspace& ws) {
    for (size_t i = 0; i < m.wheels.size(); ++i) {
        const Wheel& wh = m.wheels[i];
        WheelKin& wk = ws.wheels[i];
        const FrameKin nf = bodyNodeFrame(m, ws, wh.body, wh.node);
        wk.aN = nf.R * wh.axis;
        wk.S = rotationTwist(wk.aN, nf.p);
        wk.omega = u[wh.u];
        wk.wr = nf.w + wk.aN * wk.omega;
        // Inertial wrench of the rotor at bias accelerations (massless, axial inertia J).
        const Vector3d alphaR = nf.alphaB + nf.w.cross(wk.aN) * wk.omega;
        const Vector3d h = wh.J * wk.aN * wk.aN.dot(wk.wr);
        wk.W << wh.J * wk.aN * wk.aN.dot(alphaR) + wk.wr.cross(h), Vector3d::Zero();
    }
}

// Σ m p × φ from E = Σ m p φᵀ.
Vector3d crossOf(const Matrix3d& E) {
    return {E(1, 2) - E(2, 1), E(2, 0) - E(0, 2), E(0, 1) - E(1, 0)};
}

// The point masses of FLEX body k from its integrals (derived here, node by node
// sums Σ m_n (…) of the reference form, with p = r + Φη, v = Φη̇ in b_k):
//   inertia about o    Q = Σ m x xᵀ, x = h + R p:  [tr Q·1 − Q, [s×]; −[s×], m 1]
//   bias acceleration  a_n = a_h + α × p + ω × (ω × p) + 2 ω × v
//   force   Σ m a_n   = m a_h + α × c + ω × (ω × c) + 2 ω × ċ
//   moment  Σ m p × a_n = c × a_h + J α + ω × J ω + 2 (ω tr V − V ω),  J = tr P2·1 − P2,  V = Σ m v pᵀ
//   modal column l     (Σ m p × φ_l, Σ m φ_l),  modal bias  Σ m φ_l · a_n
//     = C1_l·a_h + α·(Σ m p × φ_l) + ωᵀ E_l ω − |ω|² tr E_l + 2 ω · Σ_k η̇_k H_kl.
// Exact for point masses: these terms are at most quadratic in η.
void pointMassInertia(const Model& m, int k, Workspace& ws) {
    const Body& b = m.bodies[k];
    const PointMassIntegrals& g = b.integrals;
    BodyKin& bk = ws.bodies[k];
    const FrameKin& f = bk.f;
    const int nm = b.nmodes;
    const double* etad = ws.u + b.etaU;
    const Matrix3d Rt = f.R.transpose();
    const Vector3d w = Rt * f.w, al = Rt * f.alphaB, a = Rt * f.aB;
    const Vector3d& c = bk.cEta;
    Vector3d cd = Vector3d::Zero();
    Matrix3d V = Matrix3d::Zero();
    for (int l = 0; l < nm; ++l) {
        cd += g.C1.col(l) * etad[l];
        V += etad[l] * bk.E[l].transpose();
    }
    const Matrix3d J = bk.P2.trace() * Matrix3d::Identity() - bk.P2;
    const Vector3d rc = f.R * c;
    const Vector3d sm = g.mass * f.p + rc;
    const Matrix3d Q = g.mass * f.p * f.p.transpose() + f.p * rc.transpose() + rc * f.p.transpose() +
                       f.R * bk.P2 * Rt;
    bk.Iown.topLeftCorner<3, 3>() = Q.trace() * Matrix3d::Identity() - Q;
    bk.Iown.topRightCorner<3, 3>() = skew(sm);
    bk.Iown.bottomLeftCorner<3, 3>() = -skew(sm);
    bk.Iown.bottomRightCorner<3, 3>() = g.mass * Matrix3d::Identity();
    const Vector3d Fb = g.mass * a + al.cross(c) + w.cross(w.cross(c)) + 2 * w.cross(cd);
    const Vector3d Mb = c.cross(a) + J * al + w.cross(J * w) + 2 * (w * V.trace() - V * w);
    const Vector3d F = f.R * Fb;
    bk.Wown << f.p.cross(F) + f.R * Mb, F;
    for (int l = 0; l < nm; ++l) {
        const Matrix3d& E = bk.E[l];
        const Vector3d pxphi = crossOf(E);
        const Vector3d fl = f.R * g.C1.col(l);
        bk.Gown.col(l) << f.p.cross(fl) + f.R * pxphi, fl;
        Vector3d h = Vector3d::Zero();
        for (int j = 0; j < nm; ++j) h += etad[j] * g.H[j * nm + l];
        bk.fown(l) = g.C1.col(l).dot(a) + al.dot(pxphi) + w.dot(E * w) - w.squaredNorm() * E.trace() + 2 * w.dot(h);
    }
}

// Inertial wrench (at bias accelerations) and spatial inertia of each mass element.
void elementInertia(const Model& m, Workspace& ws) {
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        const Body& b = m.bodies[k];
        BodyKin& bk = ws.bodies[k];
        if (b.type == BodyType::Rigid) {
            const FrameKin& f = bk.f;
            const Vector3d rc = f.R * b.cm;
            const Vector3d c = f.p + rc;
            const Matrix3d Ic = f.R * b.Icm * f.R.transpose();
            const Vector3d ac = f.aB + f.alphaB.cross(rc) + f.w.cross(f.w.cross(rc));
            bk.Iself = spatialInertia(b.mass, c, Ic);
            bk.Wself = wrenchAt(c, b.mass * ac, Ic * f.alphaB + f.w.cross(Ic * f.w));
        } else if (integralForm(m, b)) {
            bk.Iself.setZero();
            bk.Wself.setZero();
            pointMassInertia(m, static_cast<int>(k), ws);
            // the carrying nodes: rotary inertia only (their mass is in the integrals)
            for (int n : bk.active) {
                NodeKin& nk = bk.nodes[n];
                const FrameKin& nf = nk.f;
                const Matrix3d J = nf.R * b.nodes[n].J * nf.R.transpose();
                nk.Ic = spatialInertia(0, nf.p, J);
                nk.W << J * nf.alphaB + nf.w.cross(J * nf.w), Vector3d::Zero();
                nk.Wapplied.setZero();
            }
        } else {
            bk.Iself.setZero();
            bk.Wself.setZero();
            for (size_t n = 0; n < b.nodes.size(); ++n) {
                const Node& node = b.nodes[n];
                NodeKin& nk = bk.nodes[n];
                const FrameKin& nf = nk.f;
                const Matrix3d J = nf.R * node.J * nf.R.transpose();
                nk.Ic = spatialInertia(node.mass, nf.p, J);
                nk.W = wrenchAt(nf.p, node.mass * nf.aB, J * nf.alphaB + nf.w.cross(J * nf.w));
                nk.Wapplied.setZero();
            }
        }
    }
    // Rotors join their carrier's element.
    for (size_t i = 0; i < m.wheels.size(); ++i) {
        const Wheel& wh = m.wheels[i];
        const WheelKin& wk = ws.wheels[i];
        Matrix6d Ir = Matrix6d::Zero();
        Ir.topLeftCorner<3, 3>() = wh.J * wk.aN * wk.aN.transpose();
        // the motor torque is internal to the carrier and its rotor: only inertia here
        const Vector6d Wcarrier = ws.wheels[i].W;
        BodyKin& bk = ws.bodies[wh.body];
        if (m.bodies[wh.body].type == BodyType::Rigid) {
            bk.Iself += Ir;
            bk.Wself += Wcarrier;
        } else {
            bk.nodes[wh.node].Ic += Ir;
            bk.nodes[wh.node].W += Wcarrier;
        }
    }
}

}  // namespace

FrameKin nodeFrame(const Model& m, const Workspace& ws, const NodeRef& r) {
    if (r.body < 0) {
        FrameKin f;
        f.p = m.groundNodes[r.node].r - ws.origin;
        return f;
    }
    return bodyNodeFrame(m, ws, r.body, r.node);
}

void applyWrench(const Model& m, Workspace& ws, const NodeRef& r, const Vector6d& w) {
    if (r.body < 0) return;
    BodyKin& bk = ws.bodies[r.body];
    if (m.bodies[r.body].type == BodyType::Rigid) {
        bk.Wself -= w;
    } else {
        // a load at a node the integral form left out (an actuator): its kinematics now
        if (integralForm(m, m.bodies[r.body]) && !bk.isActive[r.node]) {
            activateNode(m, ws, r.body, r.node);
            NodeKin& nk = bk.nodes[r.node];
            nk.Ic.setZero();   // not in kinNodes: no rotary inertia
            nk.W.setZero();
            nk.Wapplied.setZero();
        }
        bk.nodes[r.node].W -= w;
        bk.nodes[r.node].Wapplied += w;
    }
}

void kinematics(const Model& m, double t, const double* q, const double* u, Workspace& ws) {
    ws.t = t;
    ws.q = q;
    ws.u = u;
    ws.origin = referencePoint(m, t, q, u, ws.side);
    for (int k : m.order) {
        hingeKinematics(m, k, t, q, u, ws);
        if (integralForm(m, m.bodies[k])) integralKinematics(m, k, q, ws);
        else if (m.bodies[k].type == BodyType::Flex) allNodeKinematics(m, k, q, u, ws);
    }
    wheelKinematics(m, u, ws);
    elementInertia(m, ws);
}

namespace {

void gravityForces(const Model& m, Workspace& ws) {
    if (m.gravity.isZero(0)) return;
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        const Body& b = m.bodies[k];
        BodyKin& bk = ws.bodies[k];
        if (b.type == BodyType::Rigid) {
            const Vector3d c = bk.f.p + bk.f.R * b.cm;
            bk.Wself -= wrenchAt(c, b.mass * m.gravity, Vector3d::Zero());
        } else if (integralForm(m, b)) {
            // Σ m_n g at x_n: m g at the first moment s = m h + R c
            const Vector3d sm = b.integrals.mass * bk.f.p + bk.f.R * bk.cEta;
            bk.Wown -= wrenchAt(Vector3d::Zero(), b.integrals.mass * m.gravity, Vector3d::Zero());
            bk.Wown.head<3>() -= sm.cross(m.gravity);
            bk.fown.noalias() -= b.integrals.C1.transpose() * (bk.f.R.transpose() * m.gravity);
        } else {
            for (size_t n = 0; n < b.nodes.size(); ++n)
                bk.nodes[n].W -= wrenchAt(bk.nodes[n].f.p, b.nodes[n].mass * m.gravity, Vector3d::Zero());
        }
    }
}

// HSPRING: −K(q − Q0) − C u on its DOF only.
void hingeSpringForces(const Model& m, Workspace& ws) {
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        const Body& b = m.bodies[k];
        BodyKin& bk = ws.bodies[k];
        const int nr = static_cast<int>(b.rot.size());
        for (int i = 0; i < nr + static_cast<int>(b.tran.size()); ++i) {
            const HingeDof& d = i < nr ? b.rot[i] : b.tran[i - nr];
            bk.Qhinge[i] = 0;
            if (!d.spring) continue;
            bk.Qhinge[i] = -d.k * (bk.q[i] - d.q0) - d.c * bk.qd[i];
            ws.dampingPower -= d.c * bk.qd[i] * bk.qd[i];
        }
    }
}

// SPRING: force on node 2 −(K(ℓ − L0) + C ℓ̇) e, the opposite on node 1 (spec §4).
void springForces(const Model& m, Workspace& ws) {
    for (const SpringElem& s : m.springs) {
        const FrameKin a = nodeFrame(m, ws, s.a), b = nodeFrame(m, ws, s.b);
        const Vector3d d = b.p - a.p;
        const double len = d.norm();
        if (len == 0) continue;
        const Vector3d e = d / len;
        const double ldot = e.dot(b.v - a.v);
        const double tension = s.k * (len - s.l0) + s.c * ldot;
        const Vector3d F = -tension * e;
        ws.dampingPower -= s.c * ldot * ldot;
        applyWrench(m, ws, s.b, wrenchAt(b.p, F, Vector3d::Zero()));
        applyWrench(m, ws, s.a, wrenchAt(a.p, -F, Vector3d::Zero()));
    }
}

// Rotation vector of a rotation matrix (angle in [0, π]).
Vector3d rotationVectorOf(const Matrix3d& c) {
    const Eigen::AngleAxisd aa(c);
    return aa.axis() * aa.angle();
}

// BUSHING (spec §4): F = −(K d + C ḋ), T = −T(θ)⁻ᵀ K_r θ − C_r ω_rel on node 2,
// the opposite wrench on node 1; everything in node 1's frame.
void bushingForces(const Model& m, Workspace& ws) {
    for (const BushingElem& s : m.bushings) {
        const FrameKin a = nodeFrame(m, ws, s.a), b = nodeFrame(m, ws, s.b);
        const Matrix3d Ra = a.R;
        const Vector3d d = Ra.transpose() * (b.p - a.p);
        const Vector3d dd = Ra.transpose() * (b.v - a.v - a.w.cross(b.p - a.p));
        const Vector3d theta = rotationVectorOf(Ra.transpose() * b.R);
        const Vector3d wrel = Ra.transpose() * (b.w - a.w);
        const Vector3d Fd = -(s.c.cwiseProduct(dd));
        const Vector3d F = -(s.k.cwiseProduct(d)) + Fd;
        const Vector3d Td = -(s.cr.cwiseProduct(wrel));
        const Vector3d T = -rotationRate(theta).transpose().lu().solve(s.kr.cwiseProduct(theta)) + Td;
        ws.dampingPower += Fd.dot(dd) + Td.dot(wrel);
        const Vector6d W2 = wrenchAt(b.p, Ra * F, Ra * T);
        applyWrench(m, ws, s.b, W2);
        applyWrench(m, ws, s.a, -W2);
    }
}

}  // namespace

void applyForces(const Model& m, Workspace& ws) {
    ws.dampingPower = 0;
    gravityForces(m, ws);
    hingeSpringForces(m, ws);
    springForces(m, ws);
    bushingForces(m, ws);
}

// Subtree sums, outboard bodies first (composite-body recursion).
void compositeInertia(const Model& m, Workspace& ws) {
    for (auto it = m.order.rbegin(); it != m.order.rend(); ++it) {
        const int k = *it;
        const Body& b = m.bodies[k];
        BodyKin& bk = ws.bodies[k];
        if (b.type == BodyType::Rigid) {
            bk.Ic = bk.Iself;
            bk.W = bk.Wself;
            for (int c : b.children) {
                bk.Ic += ws.bodies[c].Ic;
                bk.W += ws.bodies[c].W;
            }
        } else {
            // node element n collects the bodies hanging on it
            for (int c : b.children) {
                NodeKin& nk = bk.nodes[m.bodies[c].pnode];
                nk.Ic += ws.bodies[c].Ic;
                nk.W += ws.bodies[c].W;
            }
            if (integralForm(m, b)) {
                bk.Ic = bk.Iown;
                bk.W = bk.Wown;
                for (int n : bk.active) {
                    bk.Ic += bk.nodes[n].Ic;
                    bk.W += bk.nodes[n].W;
                }
            } else {
                bk.Ic.setZero();
                bk.W.setZero();
                for (const NodeKin& nk : bk.nodes) {
                    bk.Ic += nk.Ic;
                    bk.W += nk.W;
                }
            }
        }
    }
}

namespace {

// M(row, col) = M(col, row) = F·S for every free DOF between the attachment
// (body j, node n) and the inertial frame.
void fillUpward(const Model& m, Workspace& ws, int j, int n, const Vector6d& F, int row) {
    while (j >= 0) {
        const Body& b = m.bodies[j];
        const BodyKin& bk = ws.bodies[j];
        if (b.type == BodyType::Flex) {
            const NodeKin& nk = bk.nodes[n];
            for (int l = 0; l < b.nmodes; ++l) {
                const double v = nk.S.col(l).dot(F);
                ws.M(row, b.etaU + l) = v;
                ws.M(b.etaU + l, row) = v;
            }
        }
        for (int i = 0; i < bk.nS; ++i) {
            if (bk.uOf[i] < 0) continue;
            const double v = bk.S.col(i).dot(F);
            ws.M(row, bk.uOf[i]) = v;
            ws.M(bk.uOf[i], row) = v;
        }
        n = b.pnode;
        j = b.parent;
    }
}

}  // namespace

void massMatrix(const Model& m, Workspace& ws) {
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        const Body& b = m.bodies[k];
        BodyKin& bk = ws.bodies[k];
        // Hinge DOFs: every one of them carries the whole subtree.
        for (int i = 0; i < bk.nS; ++i) {
            if (bk.uOf[i] < 0) continue;
            const Vector6d F = bk.Ic * bk.S.col(i);
            for (int i2 = 0; i2 < bk.nS; ++i2)
                if (bk.uOf[i2] >= 0) ws.M(bk.uOf[i], bk.uOf[i2]) = bk.S.col(i2).dot(F);
            fillUpward(m, ws, b.parent, b.pnode, F, bk.uOf[i]);
        }
        // Modal DOFs: node n contributes its column with its own composite inertia.
        if (b.type == BodyType::Flex && b.nmodes > 0) {
            const int nm = b.nmodes;
            Eigen::Matrix<double, 6, Eigen::Dynamic>& Fsum = bk.Gsum;
            if (integralForm(m, b)) {
                ws.M.block(b.etaU, b.etaU, nm, nm) = b.integrals.Mtrans;
                Fsum = bk.Gown;
                for (int n : bk.active) {
                    NodeKin& nk = bk.nodes[n];
                    nk.G.noalias() = nk.Ic * nk.S;
                    ws.M.block(b.etaU, b.etaU, nm, nm).noalias() += nk.S.transpose() * nk.G;
                    Fsum += nk.G;
                }
            } else {
                ws.M.block(b.etaU, b.etaU, nm, nm).setZero();
                Fsum.setZero();
                for (size_t n = 0; n < bk.nodes.size(); ++n) {
                    NodeKin& nk = bk.nodes[n];
                    nk.G.noalias() = nk.Ic * nk.S;
                    ws.M.block(b.etaU, b.etaU, nm, nm).noalias() += nk.S.transpose() * nk.G;
                    Fsum += nk.G;
                }
            }
            for (int l = 0; l < nm; ++l) {
                const Vector6d F = Fsum.col(l);
                for (int i = 0; i < bk.nS; ++i) {
                    if (bk.uOf[i] < 0) continue;
                    const double v = bk.S.col(i).dot(F);
                    ws.M(b.etaU + l, bk.uOf[i]) = v;
                    ws.M(bk.uOf[i], b.etaU + l) = v;
                }
                fillUpward(m, ws, b.parent, b.pnode, F, b.etaU + l);
            }
        }
    }
    for (size_t i = 0; i < m.wheels.size(); ++i) {
        const Wheel& wh = m.wheels[i];
        const WheelKin& wk = ws.wheels[i];
        ws.M(wh.u, wh.u) = wh.J;
        Vector6d F;
        F << wh.J * wk.aN, Vector3d::Zero();
        fillUpward(m, ws, wh.body, wh.node, F, wh.u);
    }
}

void generalizedForces(const Model& m, Workspace& ws) {
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        const Body& b = m.bodies[k];
        const BodyKin& bk = ws.bodies[k];
        for (int i = 0; i < bk.nS; ++i)
            if (bk.uOf[i] >= 0) ws.f(bk.uOf[i]) = -bk.S.col(i).dot(bk.W);
        const int nr = static_cast<int>(b.rot.size());
        for (int i = 0; i < nr + static_cast<int>(b.tran.size()); ++i) {
            const HingeDof& d = i < nr ? b.rot[i] : b.tran[i - nr];
            if (d.u >= 0) ws.f(d.u) += bk.Qhinge[i];
        }
        if (b.type == BodyType::Flex && b.nmodes > 0) {
            const int nm = b.nmodes;
            // modal stiffness and damping: −K η − C η̇
            Eigen::Map<const Eigen::VectorXd> eta(ws.q + b.etaQ, nm), etad(ws.u + b.etaU, nm);
            for (int l = 0; l < nm; ++l) {
                const double damping = b.Cmodal.row(l).dot(etad);
                double s = -b.Kmodal.row(l).dot(eta) - damping;
                if (integralForm(m, b)) {
                    s -= bk.fown(l);
                    for (int n : bk.active) s -= bk.nodes[n].S.col(l).dot(bk.nodes[n].W);
                } else {
                    for (const NodeKin& nk : bk.nodes) s -= nk.S.col(l).dot(nk.W);
                }
                ws.f(b.etaU + l) = s;
                ws.dampingPower -= etad(l) * damping;
            }
        }
    }
    for (size_t i = 0; i < m.wheels.size(); ++i) {
        const WheelKin& wk = ws.wheels[i];
        ws.f(m.wheels[i].u) = -wk.S.dot(wk.W);
    }
}

bool solveAccelerations(const Model& m, Workspace& ws) {
    if (m.ns == 0) return true;
    ws.llt.compute(ws.M);
    if (ws.llt.info() != Eigen::Success) return false;
    ws.udot = ws.f;
    ws.llt.solveInPlace(ws.udot);
    return ws.udot.allFinite();
}

// Spatial accelerations due to u̇, and the driving forces of prescribed DOFs.
void accelerations(const Model& m, Workspace& ws) {
    for (int k : m.order) {
        const Body& b = m.bodies[k];
        BodyKin& bk = ws.bodies[k];
        Vector6d A = Vector6d::Zero();
        if (b.parent >= 0) {
            const BodyKin& pk = ws.bodies[b.parent];
            A = m.bodies[b.parent].type == BodyType::Flex ? pk.nodes[b.pnode].f.AJ : pk.f.AJ;
        }
        for (int i = 0; i < bk.nS; ++i)
            if (bk.uOf[i] >= 0) A += bk.S.col(i) * ws.udot(bk.uOf[i]);
        bk.f.AJ = A;
        auto nodeAcceleration = [&](NodeKin& nk) {
            nk.f.AJ = A;
            for (int l = 0; l < b.nmodes; ++l) nk.f.AJ += nk.S.col(l) * ws.udot(b.etaU + l);
        };
        if (integralForm(m, b)) {
            for (int n : bk.active) nodeAcceleration(bk.nodes[n]);
        } else if (b.type == BodyType::Flex) {
            for (NodeKin& nk : bk.nodes) nodeAcceleration(nk);
        }
    }
}

// Wrenches with the actual accelerations, subtree sums: Wfull of body k is the
// wrench its parent exerts on the subtree of k (Newton–Euler of the subtree).
void subtreeWrenches(const Model& m, Workspace& ws) {
    for (auto it = m.order.rbegin(); it != m.order.rend(); ++it) {
        const int k = *it;
        const Body& b = m.bodies[k];
        BodyKin& bk = ws.bodies[k];
        if (b.type == BodyType::Rigid) {
            bk.Wfull = bk.W + bk.Iself * bk.f.AJ;
            for (int c : b.children) bk.Wfull += ws.bodies[c].Wfull - ws.bodies[c].W;
        } else {
            bk.Wfull = bk.W;
            if (integralForm(m, b)) {
                bk.Wfull += bk.Iown * bk.f.AJ;
                for (int l = 0; l < b.nmodes; ++l) bk.Wfull += bk.Gown.col(l) * ws.udot(b.etaU + l);
                for (int n : bk.active) bk.Wfull += bk.nodes[n].Ic * bk.nodes[n].f.AJ;
            } else {
                for (NodeKin& nk : bk.nodes) bk.Wfull += nk.Ic * nk.f.AJ;
            }
            // nk.Ic holds the children's composites too: take their own sums instead
            for (int c : b.children) {
                const NodeKin& nk = bk.nodes[m.bodies[c].pnode];
                bk.Wfull += (ws.bodies[c].Wfull - ws.bodies[c].W) - ws.bodies[c].Ic * nk.f.AJ;
            }
        }
        // rotors spin up relative to their carrier
        for (int w : b.wheels)
            bk.Wfull.head<3>() += m.wheels[w].J * ws.wheels[w].aN * ws.udot(m.wheels[w].u);
    }
}

// The generalized force each prescribed DOF needs: F = S·W − Q (its HSPRING adds to it).
void drivingForces(const Model& m, Workspace& ws) {
    ws.prescribedPower = 0;
    subtreeWrenches(m, ws);
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        BodyKin& bk = ws.bodies[k];
        for (int i = 0; i < bk.nS; ++i) {
            bk.Fdrive[i] = 0;
            if (bk.uOf[i] >= 0) continue;
            bk.Fdrive[i] = bk.S.col(i).dot(bk.Wfull) - bk.Qhinge[i];
            ws.prescribedPower += bk.Fdrive[i] * bk.qd[i];
        }
    }
}

namespace {

// Load coefficients of the unit inertia loads AX…WZX for body k at the actual
// accelerations (b_k components): a − g of the origin, α, and ω_i ω_j.
std::array<double, kGsInertiaLoads> inertiaLoadCoefficients(const Model& m, const BodyKin& bk) {
    const FrameKin& f = bk.f;
    const Vector3d alpha = f.alphaB + f.AJ.head<3>();
    const Vector3d a = f.aB + f.AJ.tail<3>() + f.AJ.head<3>().cross(f.p);
    const Vector3d ab = f.R.transpose() * (a - m.gravity);
    const Vector3d alb = f.R.transpose() * alpha;
    const Vector3d w = f.R.transpose() * f.w;
    return {ab(0), ab(1), ab(2), alb(0), alb(1), alb(2),
            w(0) * w(0), w(1) * w(1), w(2) * w(2), w(0) * w(1), w(1) * w(2), w(2) * w(0)};
}

// The force and moment (about the node) that act on body k at node n from
// outside the body: the hinge loads of the bodies hanging there and the applied
// loads at the node, in b_k components (FX, FY, FZ, MX, MY, MZ).
Vector6d nodeLoad(const Model& m, const Workspace& ws, int k, int n) {
    const BodyKin& bk = ws.bodies[k];
    const NodeKin& nk = bk.nodes[n];
    Vector6d W = nk.Wapplied;
    for (int c : m.bodies[k].children)
        if (m.bodies[c].pnode == n) W -= ws.bodies[c].Wfull;   // the child pushes back
    const Vector3d F = W.tail<3>();
    const Vector3d Mn = W.head<3>() - nk.f.p.cross(F);
    Vector6d out;
    out << bk.f.R.transpose() * F, bk.f.R.transpose() * Mn;
    return out;
}

// f_G = −Σ_i c_i G_i η on the modes of every body with geometric stiffness.
void geometricForces(const Model& m, Workspace& ws) {
    ws.geomPower = 0;
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        const Body& b = m.bodies[k];
        if (!b.geomStiff) continue;
        const int nm = b.nmodes;
        Eigen::Map<const Eigen::VectorXd> eta(ws.q + b.etaQ, nm), etad(ws.u + b.etaU, nm);
        auto fG = ws.fG.segment(b.etaU, nm);
        fG.setZero();
        const std::array<double, kGsInertiaLoads> c = inertiaLoadCoefficients(m, ws.bodies[k]);
        for (int i = 0; i < kGsInertiaLoads; ++i)
            if (b.gsInertia[i].size() > 0) fG.noalias() -= c[i] * (b.gsInertia[i] * eta);
        for (const Body::GsNode& gn : b.gsNodes) {
            const Vector6d load = nodeLoad(m, ws, static_cast<int>(k), gn.node);
            for (int i = 0; i < 6; ++i)
                if (gn.G[i].size() > 0) fG.noalias() -= load(i) * (gn.G[i] * eta);
        }
        ws.geomPower += fG.dot(etad);
    }
}

}  // namespace

// Geometric stiffness (extension; manual/geometric-stiffness.md): the modal forces
// −Σ c_i G_i η depend on the accelerations through the load coefficients c_i. With
// the Cholesky factor of M kept, u̇ = M⁻¹(f + f_G(u̇)) is iterated from the
// conventional u̇ until it stops changing; the map is a contraction of the order of
// the elastic deflection (G η is small next to M). When the loads do not depend on
// u̇ (prescribed motion inboard, no node loads) one pass is exact.
bool geometricStiffness(const Model& m, Workspace& ws) {
    constexpr int kMaxPasses = 60;
    double prevChange = std::numeric_limits<double>::infinity();
    for (ws.gsIterations = 1; ws.gsIterations <= kMaxPasses; ++ws.gsIterations) {
        if (m.gsIterate) subtreeWrenches(m, ws);
        geometricForces(m, ws);
        ws.udotIter = ws.f + ws.fG;
        ws.llt.solveInPlace(ws.udotIter);
        const double change = (ws.udotIter - ws.udot).lpNorm<Eigen::Infinity>();
        const double scale = ws.udotIter.lpNorm<Eigen::Infinity>();
        ws.udot.swap(ws.udotIter);
        accelerations(m, ws);
        if (!ws.udot.allFinite()) return false;
        if (!m.gsIterate || change <= 4 * std::numeric_limits<double>::epsilon() * scale) return true;
        // at the level of rounding the change stops shrinking: converged
        if (change >= prevChange && change <= 1e-10 * scale) return true;
        prevChange = change;
    }
    return false;
}

DynStatus fwdPosition(const Model& m, double t, const double* q, const double* u, Workspace& ws) {
    kinematics(m, t, q, u, ws);
    // A modal model deflected beyond the size of its body has left its range (a
    // diverging run would otherwise crawl on until the state overflows).
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        const Body& b = m.bodies[k];
        if (b.nmodes > 0 && b.size > 0 && ws.bodies[k].maxDeflection > b.size)
            return {DynStatus::Code::DeflectionOutOfRange, -1, static_cast<int>(k)};
    }
    return {};
}

namespace {

DynStatus solveWith(const Model& m, Workspace& ws, DynSolver solver) {
    switch (solver) {
    case DynSolver::Cholesky:
        if (solveAccelerations(m, ws)) return {};
        if (ws.llt.status() == Cholesky::Status::NotPositive)
            return {DynStatus::Code::NotPositiveDefinite, static_cast<int>(ws.llt.failedPivot()), -1};
        return {DynStatus::Code::NonFinite, -1, -1};
    }
    return {DynStatus::Code::NonFinite, -1, -1};
}

}  // namespace

DynStatus fwdAcceleration(const Model& m, Workspace& ws, DynSolver solver) {
    compositeInertia(m, ws);
    massMatrix(m, ws);
    generalizedForces(m, ws);
    if (DynStatus s = solveWith(m, ws, solver); !s.ok()) return s;
    accelerations(m, ws);
    if (m.hasGeomStiff && !geometricStiffness(m, ws)) return {DynStatus::Code::GeomStiffDiverged, -1, -1};
    if (m.hasPrescribed) drivingForces(m, ws);
    return {};
}

DynStatus forwardDynamics(const Model& m, double t, const double* q, const double* u, Workspace& ws,
                          DynSolver solver) {
    if (DynStatus s = fwdPosition(m, t, q, u, ws); !s.ok()) return s;
    applyForces(m, ws);
    return fwdAcceleration(m, ws, solver);
}

bool evaluateDynamics(const Model& m, double t, const double* q, const double* u, Workspace& ws) {
    return forwardDynamics(m, t, q, u, ws).ok();
}

void coordinateRates(const Model& m, double t, const double* q, const double* u, double* qdot,
                     FuncGen::Side side) {
    for (const Body& b : m.bodies) {
        for (const std::vector<HingeDof>* dofs : {&b.rot, &b.tran})
            for (const HingeDof& d : *dofs) {
                if (b.hingeType == HingeType::Sphere && d.rotation) continue;
                qdot[d.q] = dofMotion(m, d, t, q, u, side).qd;
            }
        if (b.hingeType == HingeType::Sphere) {
            const double* e = q + b.qSphere;
            const Vector3d w(u[b.rot[0].u], u[b.rot[1].u], u[b.rot[2].u]);
            const Vector3d ev(e[1], e[2], e[3]);
            // Ė0 = −½ e·ω, ė = ½(E0 ω + e × ω); the last term pulls |E| back to 1.
            const double drift = 1.0 - (e[0] * e[0] + ev.squaredNorm());
            qdot[b.qSphere] = -0.5 * ev.dot(w) + drift * e[0];
            const Vector3d edot = 0.5 * (e[0] * w + ev.cross(w)) + drift * ev;
            for (int i = 0; i < 3; ++i) qdot[b.qSphere + 1 + i] = edot(i);
        }
        for (int l = 0; l < b.nmodes; ++l) qdot[b.etaQ + l] = u[b.etaU + l];
    }
}

void initialState(const Model& m, double t0, double* q, double* u) {
    for (int i = 0; i < m.nq; ++i) q[i] = 0;
    for (int i = 0; i < m.ns; ++i) u[i] = 0;
    for (const Body& b : m.bodies) {
        for (const std::vector<HingeDof>* dofs : {&b.rot, &b.tran})
            for (const HingeDof& d : *dofs) {
                const bool sphereRot = b.hingeType == HingeType::Sphere && d.rotation;
                if (!sphereRot) {
                    if (d.presc >= 0 && d.prescMode == PrescMode::Pos) q[d.q] = m.funcs[d.presc].eval(t0).v;
                    else q[d.q] = d.qInit;
                }
                if (d.u >= 0) u[d.u] = d.uInit;
            }
        if (b.hingeType == HingeType::Sphere)
            for (int i = 0; i < 4; ++i) q[b.qSphere + i] = b.quat0(i);
        for (int l = 0; l < b.nmodes; ++l) {
            q[b.etaQ + l] = b.eta0[l];
            u[b.etaU + l] = b.etad0[l];
        }
    }
    for (const Wheel& w : m.wheels) u[w.u] = w.omega0;
}

double kineticEnergy(const Model& m, const Workspace& ws) {
    double T = 0;
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        const Body& b = m.bodies[k];
        const BodyKin& bk = ws.bodies[k];
        if (b.type == BodyType::Rigid) {
            const Vector3d rc = bk.f.R * b.cm;
            const Vector3d vc = bk.f.v + bk.f.w.cross(rc);
            const Matrix3d Ic = bk.f.R * b.Icm * bk.f.R.transpose();
            T += 0.5 * b.mass * vc.squaredNorm() + 0.5 * bk.f.w.dot(Ic * bk.f.w);
        } else {
            for (size_t n = 0; n < b.nodes.size(); ++n) {
                const FrameKin nf = bodyNodeFrame(m, ws, static_cast<int>(k), static_cast<int>(n));
                const Matrix3d J = nf.R * b.nodes[n].J * nf.R.transpose();
                T += 0.5 * b.nodes[n].mass * nf.v.squaredNorm() + 0.5 * nf.w.dot(J * nf.w);
            }
        }
    }
    for (size_t i = 0; i < m.wheels.size(); ++i) {
        const WheelKin& wk = ws.wheels[i];
        const double s = wk.aN.dot(wk.wr);
        // the carrier already holds the rotor's inertia except J about the axis
        T += 0.5 * m.wheels[i].J * s * s;
    }
    return T;
}

double potentialEnergy(const Model& m, const Workspace& ws) {
    double V = 0;
    const double go = m.gravity.dot(ws.origin);
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        const Body& b = m.bodies[k];
        const BodyKin& bk = ws.bodies[k];
        // −m g·(o + r): positions are measured from o
        if (b.type == BodyType::Rigid) {
            V -= b.mass * (m.gravity.dot(bk.f.p + bk.f.R * b.cm) + go);
        } else {
            for (size_t n = 0; n < b.nodes.size(); ++n)
                V -= b.nodes[n].mass *
                     (m.gravity.dot(bodyNodeFrame(m, ws, static_cast<int>(k), static_cast<int>(n)).p) + go);
        }
        const int nr = static_cast<int>(b.rot.size());
        for (int i = 0; i < nr + static_cast<int>(b.tran.size()); ++i) {
            const HingeDof& d = i < nr ? b.rot[i] : b.tran[i - nr];
            if (d.spring) V += 0.5 * d.k * (bk.q[i] - d.q0) * (bk.q[i] - d.q0);
        }
        // strain energy ½ ηᵀ K η
        for (int i = 0; i < b.nmodes; ++i)
            for (int j = 0; j < b.nmodes; ++j) V += 0.5 * ws.q[b.etaQ + i] * b.Kmodal(i, j) * ws.q[b.etaQ + j];
    }
    for (const SpringElem& s : m.springs) {
        const double len = (nodeFrame(m, ws, s.b).p - nodeFrame(m, ws, s.a).p).norm();
        V += 0.5 * s.k * (len - s.l0) * (len - s.l0);
    }
    for (const BushingElem& s : m.bushings) {
        const FrameKin a = nodeFrame(m, ws, s.a), b = nodeFrame(m, ws, s.b);
        const Vector3d d = a.R.transpose() * (b.p - a.p);
        const Vector3d theta = rotationVectorOf(a.R.transpose() * b.R);
        V += 0.5 * d.dot(s.k.cwiseProduct(d)) + 0.5 * theta.dot(s.kr.cwiseProduct(theta));
    }
    return V;
}

Vector3d angularMomentum(const Model& m, const Workspace& ws) {
    Vector3d H = Vector3d::Zero();
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        const Body& b = m.bodies[k];
        const BodyKin& bk = ws.bodies[k];
        if (b.type == BodyType::Rigid) {
            const Vector3d c = bk.f.p + bk.f.R * b.cm;
            const Vector3d vc = bk.f.v + bk.f.w.cross(c - bk.f.p);
            const Matrix3d Ic = bk.f.R * b.Icm * bk.f.R.transpose();
            H += c.cross(b.mass * vc) + Ic * bk.f.w;
        } else {
            for (size_t n = 0; n < b.nodes.size(); ++n) {
                const FrameKin nf = bodyNodeFrame(m, ws, static_cast<int>(k), static_cast<int>(n));
                const Matrix3d J = nf.R * b.nodes[n].J * nf.R.transpose();
                H += nf.p.cross(b.nodes[n].mass * nf.v) + J * nf.w;
            }
        }
    }
    for (size_t i = 0; i < m.wheels.size(); ++i) {
        const WheelKin& wk = ws.wheels[i];
        H += m.wheels[i].J * wk.aN * wk.aN.dot(wk.wr);
    }
    // about o so far: H_O = H_o + o × P
    return H + ws.origin.cross(linearMomentum(m, ws));
}

Vector3d linearMomentum(const Model& m, const Workspace& ws) {
    Vector3d P = Vector3d::Zero();
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        const Body& b = m.bodies[k];
        const BodyKin& bk = ws.bodies[k];
        if (b.type == BodyType::Rigid) {
            P += b.mass * (bk.f.v + bk.f.w.cross(bk.f.R * b.cm));
        } else {
            for (size_t n = 0; n < b.nodes.size(); ++n)
                P += b.nodes[n].mass * bodyNodeFrame(m, ws, static_cast<int>(k), static_cast<int>(n)).v;
        }
    }
    return P;
}

}  // namespace tt
