// buildModel: ModelSpec (validated) → Model. Sorts bodies by ID, lays out the
// coordinates and the generalized speeds in the spec's DOF order (§3), and
// derives mass properties and modal matrices (MODE: K = diag(ω²μ), C = diag(2ζωμ)).
#include "dyn/model.hpp"
#include "dyn/dynamics.hpp"
#include "dyn/workspace.hpp"
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <map>

namespace tt {

int Body::nodeIndex(int nodeId) const {
    for (size_t i = 0; i < nodes.size(); ++i)
        if (nodes[i].id == nodeId) return static_cast<int>(i);
    return -1;
}

int Model::bodyIndex(int id) const {
    // buildModel sorts the bodies by ID: a binary search, then a scan for a model built otherwise
    auto it = std::lower_bound(bodies.begin(), bodies.end(), id, [](const Body& b, int v) { return b.id < v; });
    if (it != bodies.end() && it->id == id) return static_cast<int>(it - bodies.begin());
    for (size_t i = 0; i < bodies.size(); ++i)
        if (bodies[i].id == id) return static_cast<int>(i);
    return -1;
}

int Model::funcIndex(int id) const {
    for (size_t i = 0; i < funcIds.size(); ++i)
        if (funcIds[i] == id) return static_cast<int>(i);
    return -1;
}

namespace {

Vector3d vec(const Vec3& v) { return Vector3d(v[0], v[1], v[2]); }

Matrix3d tensor(const Inertia6& i) {
    Matrix3d m;
    m << i.xx, i.xy, i.xz, i.xy, i.yy, i.yz, i.xz, i.yz, i.zz;
    return m;
}

// HFRAME: C_n,P = R(x,φ1) R(y,φ2) R(z,φ3).
Matrix3d hframe(const Vec3& phi) {
    Matrix3d r = axisAngle(Vector3d::UnitX(), phi[0]) * axisAngle(Vector3d::UnitY(), phi[1]) *
                 axisAngle(Vector3d::UnitZ(), phi[2]);
    return r;
}

// The cards of each body or hinge, gathered once: building n bodies is then
// O(n log n) instead of a scan of every card list per body.
struct PerBody {
    std::map<int, std::vector<const NodeSpec*>> nodes;
    std::map<int, std::vector<const AxisSpec*>> hrot, htran;
    std::map<int, std::vector<const HSpringSpec*>> hspring;
    std::map<int, std::vector<const HInitSpec*>> hinit;
    std::map<int, std::vector<const HPrescSpec*>> hpresc;
    std::map<int, std::vector<const HingeSpec*>> hinges;
    explicit PerBody(const ModelSpec& s) {
        for (const NodeSpec& n : s.nodes) nodes[n.body].push_back(&n);
        for (const AxisSpec& a : s.hrot) hrot[a.hinge].push_back(&a);
        for (const AxisSpec& a : s.htran) htran[a.hinge].push_back(&a);
        for (const HSpringSpec& x : s.hspring) hspring[x.hinge].push_back(&x);
        for (const HInitSpec& x : s.hinit) hinit[x.hinge].push_back(&x);
        for (const HPrescSpec& x : s.hpresc) hpresc[x.hinge].push_back(&x);
        for (const HingeSpec& h : s.hinges) hinges[h.id].push_back(&h);
    }
    template <class T>
    static const std::vector<const T*>& of(const std::map<int, std::vector<const T*>>& map, int id) {
        static const std::vector<const T*> none;
        auto it = map.find(id);
        return it == map.end() ? none : it->second;
    }
};

void addNodes(const PerBody& per, int bodyId, std::vector<Node>& nodes) {
    nodes.push_back(Node{});  // node 0: the origin
    for (const NodeSpec* np : PerBody::of(per.nodes, bodyId)) {
        const NodeSpec& n = *np;
        Node node;
        node.id = n.node;
        node.r = vec(n.pos);
        node.mass = n.mass;
        node.J = tensor(n.inertia);
        if (n.node == 0) nodes[0] = node;
        else nodes.push_back(node);
    }
}

// Lays out the modal data of a FLEX body: shapes per node, K, C, modal mass.
void buildModes(const ModelSpec& spec, Body& b, Diagnostics& diags) {
    std::vector<const ModeSpec*> modes;
    for (const ModeSpec& m : spec.modes)
        if (m.body == b.id) modes.push_back(&m);
    std::sort(modes.begin(), modes.end(), [](auto* x, auto* y) { return x->mode < y->mode; });
    b.nmodes = static_cast<int>(modes.size());
    for (Node& n : b.nodes) {
        n.phi = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, b.nmodes);
        n.psi = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, b.nmodes);
    }
    for (const ShapeSpec& s : spec.shapes) {
        if (s.body != b.id) continue;
        const int ni = b.nodeIndex(s.node);
        if (ni < 0 || s.mode < 1 || s.mode > b.nmodes) continue;  // validate reports it
        b.nodes[ni].phi.col(s.mode - 1) = vec(s.u);
        b.nodes[ni].psi.col(s.mode - 1) = vec(s.r);
    }
    // Modal mass M_ηη = Σ_n (m_n φᵀφ + ψᵀ J_n ψ).
    b.Mmodal = Eigen::MatrixXd::Zero(b.nmodes, b.nmodes);
    for (Node& n : b.nodes) {
        b.size = std::max(b.size, n.r.norm());
        b.Mmodal += n.mass * n.phi.transpose() * n.phi + n.psi.transpose() * n.J * n.psi;
        n.moves = !n.phi.isZero(0) || !n.psi.isZero(0);
    }
    b.Kmodal = Eigen::MatrixXd::Zero(b.nmodes, b.nmodes);
    b.Cmodal = Eigen::MatrixXd::Zero(b.nmodes, b.nmodes);
    bool full = false;
    for (const MStiffSpec& s : spec.mstiff) {
        if (s.body != b.id || s.i < 1 || s.j < 1 || s.i > b.nmodes || s.j > b.nmodes) continue;
        full = true;
        b.Kmodal(s.i - 1, s.j - 1) = b.Kmodal(s.j - 1, s.i - 1) = s.k;
        b.Cmodal(s.i - 1, s.j - 1) = b.Cmodal(s.j - 1, s.i - 1) = s.c;
    }
    if (!full) {
        for (int l = 0; l < b.nmodes; ++l) {
            const double w = 2 * M_PI * modes[l]->freq, mu = b.Mmodal(l, l);
            b.Kmodal(l, l) = w * w * mu;
            b.Cmodal(l, l) = 2 * modes[l]->zeta * w * mu;
        }
    }
    for (int i = 0; i < b.nmodes; ++i)
        for (int j = 0; j < i; ++j)
            if (std::abs(b.Mmodal(i, j)) > 1e-6 * std::sqrt(std::abs(b.Mmodal(i, i) * b.Mmodal(j, j))) &&
                !full)
                diags.warning(modes[i]->src.card,
                              fmt::format("BODY {}: modes {} and {} are not orthogonal (modal mass {:.6g}); "
                                          "FREQ and ZETA are then not exact", b.id, j + 1, i + 1, b.Mmodal(i, j)));
    b.eta0.assign(b.nmodes, 0.0);
    b.etad0.assign(b.nmodes, 0.0);
    for (const MInitSpec& m : spec.minit)
        if (m.body == b.id && m.mode >= 1 && m.mode <= b.nmodes) {
            b.eta0[m.mode - 1] = m.eta0;
            b.etad0[m.mode - 1] = m.etad0;
        }
}

// The point-mass integrals of a FLEX body (PointMassIntegrals), once per Model.
void buildIntegrals(Body& b) {
    const int nm = b.nmodes;
    PointMassIntegrals& g = b.integrals;
    g.C1 = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, nm);
    g.B.assign(nm, Matrix3d::Zero());
    g.D.assign(static_cast<size_t>(nm) * nm, Matrix3d::Zero());
    g.H.assign(static_cast<size_t>(nm) * nm, Vector3d::Zero());
    g.Mtrans = Eigen::MatrixXd::Zero(nm, nm);
    for (const Node& n : b.nodes) {
        g.mass += n.mass;
        g.c0 += n.mass * n.r;
        g.P0 += n.mass * n.r * n.r.transpose();
        g.phiMax = std::max(g.phiMax, n.phi.norm());
        if (n.mass == 0) continue;
        for (int l = 0; l < nm; ++l) {
            g.C1.col(l) += n.mass * n.phi.col(l);
            g.B[l] += n.mass * n.phi.col(l) * n.r.transpose();
            for (int k = 0; k < nm; ++k) {
                g.D[l * nm + k] += n.mass * n.phi.col(l) * n.phi.col(k).transpose();
                g.H[l * nm + k] += n.mass * n.phi.col(l).cross(n.phi.col(k));
            }
        }
    }
    for (int l = 0; l < nm; ++l)
        for (int k = 0; k < nm; ++k) g.Mtrans(l, k) = g.D[l * nm + k].trace();
}

// Nodes of FLEX bodies whose kinematics every evaluation needs (Body::kinNodes).
void markKinematicNodes(Model& m) {
    std::vector<std::vector<char>> mark(m.bodies.size());
    for (size_t k = 0; k < m.bodies.size(); ++k) mark[k].assign(m.bodies[k].nodes.size(), 0);
    auto use = [&](const NodeRef& r) {
        if (r.body >= 0 && r.node >= 0) mark[r.body][r.node] = 1;
    };
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        const Body& b = m.bodies[k];
        if (b.parent >= 0) use({b.parent, b.pnode});
        for (size_t n = 0; n < b.nodes.size(); ++n)
            if (!b.nodes[n].J.isZero(0)) mark[k][n] = 1;
        for (const Body::GsNode& gn : b.gsNodes) mark[k][gn.node] = 1;
    }
    for (const Wheel& w : m.wheels) use({w.body, w.node});
    for (const SpringElem& e : m.springs) { use(e.a); use(e.b); }
    for (const BushingElem& e : m.bushings) { use(e.a); use(e.b); }
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        Body& b = m.bodies[k];
        if (b.type != BodyType::Flex) continue;
        for (size_t n = 0; n < b.nodes.size(); ++n)
            if (mark[k][n]) b.kinNodes.push_back(static_cast<int>(n));
    }
}

// GSTIFF entries (I, J) = (J, I); GEOMSTIF OFF leaves the body conventional.
void buildGeometricStiffness(const ModelSpec& spec, Body& b) {
    const int nm = b.nmodes;
    bool any = false;
    for (const GStiffSpec& g : spec.gstiff) {
        if (g.body != b.id || g.i < 1 || g.j < 1 || g.i > nm || g.j > nm) continue;
        Eigen::MatrixXd* G = nullptr;
        const int load = static_cast<int>(g.load);
        if (!isPointLoad(g.load)) {
            G = &b.gsInertia[load];
        } else {
            const int ni = b.nodeIndex(g.node);
            if (ni < 0) continue;
            auto it = std::find_if(b.gsNodes.begin(), b.gsNodes.end(), [&](const Body::GsNode& n) { return n.node == ni; });
            if (it == b.gsNodes.end()) {
                b.gsNodes.push_back({ni, {}});
                it = b.gsNodes.end() - 1;
            }
            G = &it->G[load - kGsInertiaLoads];
        }
        if (G->size() == 0) *G = Eigen::MatrixXd::Zero(nm, nm);
        (*G)(g.i - 1, g.j - 1) = (*G)(g.j - 1, g.i - 1) = g.value;
        any = true;
    }
    b.geomStiff = any;
    for (const GeomStiffSpec& s : spec.geomstif)
        if (s.body == b.id && !s.on) b.geomStiff = false;
}

void buildHinge(const ModelSpec& spec, const PerBody& per, Body& b) {
    for (const HingeSpec* h : PerBody::of(per.hinges, b.id)) b.hingeType = h->type;
    for (const HFrameSpec& f : spec.hframe)
        if (f.hinge == b.id) b.C_nP = hframe(f.phi);
    for (const HPointSpec& p : spec.hpoint)
        if (p.hinge == b.id) b.hpoint = vec(p.pos);
    for (const HQuatSpec& q : spec.hquat)
        if (q.hinge == b.id) {
            b.quat0 = Eigen::Vector4d(q.e[0], q.e[1], q.e[2], q.e[3]);
            b.quat0.normalize();
        }
    if (b.hingeType == HingeType::Sphere) {
        b.rot.resize(3);
        for (int i = 0; i < 3; ++i) b.rot[i].axis = Vector3d::Unit(i);
    } else {
        for (const AxisSpec* a : PerBody::of(per.hrot, b.id)) b.rot.push_back(HingeDof{true, vec(a->axis).normalized()});
    }
    for (const AxisSpec* a : PerBody::of(per.htran, b.id)) b.tran.push_back(HingeDof{false, vec(a->axis).normalized()});
    auto dof = [&](int i) -> HingeDof* {
        const int nr = static_cast<int>(b.rot.size());
        if (i >= 1 && i <= nr) return &b.rot[i - 1];
        if (i > nr && i <= nr + static_cast<int>(b.tran.size())) return &b.tran[i - nr - 1];
        return nullptr;
    };
    for (const HSpringSpec* sp : PerBody::of(per.hspring, b.id))
        if (HingeDof* d = dof(sp->dof)) {
            d->spring = true;
            d->k = sp->k;
            d->c = sp->c;
            d->q0 = sp->q0;
        }
    for (const HInitSpec* sp : PerBody::of(per.hinit, b.id))
        if (HingeDof* d = dof(sp->dof)) {
            d->qInit = sp->q0.value_or(0.0);
            d->uInit = sp->u0.value_or(0.0);
        }
    for (const HPrescSpec* sp : PerBody::of(per.hpresc, b.id))
        if (HingeDof* d = dof(sp->dof)) {
            d->presc = sp->func;  // FUNC ID for now; mapped to an index below
            d->prescMode = sp->mode;
        }
}

// Coordinates and speeds in the spec's DOF order (§3): ascending body ID;
// rotations, translations, modes, wheel spins.
void layoutDofs(Model& m) {
    int nq = 0, ns = 0;
    for (Body& b : m.bodies) {
        const std::string h = fmt::format("H{}", b.id);
        if (b.hingeType == HingeType::Sphere) {
            b.qSphere = nq;
            for (int i = 0; i < 4; ++i) m.coordNames.push_back(fmt::format("{}.E{}", h, i));
            nq += 4;
            for (int i = 0; i < 3; ++i) b.rot[i].q = b.qSphere;
        }
        int i = 1;
        for (HingeDof& d : b.rot) {
            if (b.hingeType == HingeType::Gimbal) {
                d.q = nq++;
                m.coordNames.push_back(fmt::format("{}.Q{}", h, i));
            }
            if (d.presc < 0) {
                d.u = ns++;
                m.speedNames.push_back(fmt::format("{}.U{}", h, i));
            }
            ++i;
        }
        for (HingeDof& d : b.tran) {
            d.q = nq++;
            m.coordNames.push_back(fmt::format("{}.Q{}", h, i));
            if (d.presc < 0) {
                d.u = ns++;
                m.speedNames.push_back(fmt::format("{}.U{}", h, i));
            }
            ++i;
        }
        if (b.nmodes > 0) {
            b.etaQ = nq;
            b.etaU = ns;
            for (int l = 1; l <= b.nmodes; ++l) {
                m.coordNames.push_back(fmt::format("E{}.{}", b.id, l));
                m.speedNames.push_back(fmt::format("ED{}.{}", b.id, l));
            }
            nq += b.nmodes;
            ns += b.nmodes;
        }
        for (int w : b.wheels) {
            m.wheels[w].u = ns++;
            m.speedNames.push_back(fmt::format("A{}.W", m.wheels[w].actuator));
        }
    }
    m.nq = nq;
    m.ns = ns;
}

NodeRef nodeRef(const Model& m, int bodyId, int nodeId) {
    NodeRef r;
    if (bodyId == 0) {
        r.body = -1;
        for (size_t i = 0; i < m.groundNodes.size(); ++i)
            if (m.groundNodes[i].id == nodeId) r.node = static_cast<int>(i);
        return r;
    }
    r.body = m.bodyIndex(bodyId);
    r.node = r.body >= 0 ? m.bodies[r.body].nodeIndex(nodeId) : -1;
    return r;
}

}  // namespace

NodeRef findNode(const Model& m, int bodyId, int nodeId) { return nodeRef(m, bodyId, nodeId); }

Model buildModel(const ModelSpec& spec, Diagnostics& diags) {
    Model m;
    m.title = spec.title;
    // TREETOPS_FLEXFORM=NODES: FLEX bodies in the node-by-node reference form
    // (manual/theory.md §8); unset or anything else: the modal-integral form.
    const char* form = std::getenv("TREETOPS_FLEXFORM");
    m.flexByNodes = form != nullptr && std::string(form) == "NODES";
    const PerBody per(spec);
    addNodes(per, 0, m.groundNodes);
    std::vector<const BodySpec*> bodies;
    for (const BodySpec& b : spec.bodies) bodies.push_back(&b);
    std::sort(bodies.begin(), bodies.end(), [](auto* x, auto* y) { return x->id < y->id; });
    for (const BodySpec* bs : bodies) {
        Body b;
        b.id = bs->id;
        b.type = bs->type;
        b.mass = bs->mass;
        b.cm = vec(bs->cm);
        b.Icm = tensor(bs->inertia);
        addNodes(per, b.id, b.nodes);
        m.bodies.push_back(std::move(b));
    }
    // Functions, ascending ID.
    std::vector<const FuncSpec*> funcs;
    for (const FuncSpec& f : spec.funcs) funcs.push_back(&f);
    std::sort(funcs.begin(), funcs.end(), [](auto* x, auto* y) { return x->id < y->id; });
    for (const FuncSpec* f : funcs) {
        m.funcs.emplace_back(*f);
        m.funcIds.push_back(f->id);
    }
    for (Body& b : m.bodies) {
        if (b.type == BodyType::Flex) {
            buildModes(spec, b, diags);
            buildIntegrals(b);
            buildGeometricStiffness(spec, b);
        } else {
            for (Node& n : b.nodes) {
                n.phi.resize(3, 0);
                n.psi.resize(3, 0);
            }
        }
        buildHinge(spec, per, b);
        for (std::vector<HingeDof>* dofs : {&b.rot, &b.tran})
            for (HingeDof& d : *dofs)
                if (d.presc >= 0) {
                    d.presc = m.funcIndex(d.presc);
                    m.hasPrescribed = true;
                }
    }
    // Topology c(k): parent body index and the parent node.
    for (Body& b : m.bodies) {
        for (const HingeSpec* hp : PerBody::of(per.hinges, b.id)) {
            const HingeSpec& h = *hp;
            NodeRef r = nodeRef(m, h.parent, h.pnode);
            b.parent = r.body;
            b.pnode = std::max(0, r.node);
        }
    }
    for (size_t i = 0; i < m.bodies.size(); ++i)
        if (m.bodies[i].parent >= 0) m.bodies[m.bodies[i].parent].children.push_back(static_cast<int>(i));
    // Order: parents before children (breadth-first from the inertial frame).
    for (size_t i = 0; i < m.bodies.size(); ++i)
        if (m.bodies[i].parent < 0) m.order.push_back(static_cast<int>(i));
    for (size_t k = 0; k < m.order.size(); ++k)
        for (int c : m.bodies[m.order[k]].children) m.order.push_back(c);
    // Momentum wheels: the spin inertia moves out of the carrier into the rotor.
    std::vector<const ActuatorSpec*> acts;
    for (const ActuatorSpec& a : spec.actuators) acts.push_back(&a);
    std::sort(acts.begin(), acts.end(), [](auto* x, auto* y) { return x->id < y->id; });
    for (const ActuatorSpec* a : acts) {
        if (a->type != ActuatorType::Wheel) continue;
        NodeRef r = nodeRef(m, a->body, a->node);
        if (r.body < 0 || r.node < 0) continue;
        Wheel w;
        w.actuator = a->id;
        w.body = r.body;
        w.node = r.node;
        w.axis = vec(a->axis).normalized();
        w.J = a->param;
        for (const WInitSpec& wi : spec.winit)
            if (wi.actuator == a->id) w.omega0 = wi.omega0;
        Body& b = m.bodies[r.body];
        const Matrix3d Jw = w.J * w.axis * w.axis.transpose();
        if (b.type == BodyType::Rigid) b.Icm -= Jw;   // parallel axis terms unchanged: rotor is massless
        else b.nodes[r.node].J -= Jw;
        b.wheels.push_back(static_cast<int>(m.wheels.size()));
        m.wheels.push_back(w);
    }
    for (const SpringSpec& s : spec.springs) {
        SpringElem e;
        e.id = s.id;
        e.a = nodeRef(m, s.body1, s.node1);
        e.b = nodeRef(m, s.body2, s.node2);
        e.k = s.k;
        e.c = s.c;
        e.l0 = s.l0.value_or(-1.0);   // < 0: the initial distance, set by initialState
        m.springs.push_back(e);
    }
    for (const BushingSpec& s : spec.bushings) {
        BushingElem e;
        e.id = s.id;
        e.a = nodeRef(m, s.body1, s.node1);
        e.b = nodeRef(m, s.body2, s.node2);
        e.k = vec(s.k);
        e.kr = vec(s.kr);
        e.c = vec(s.c);
        e.cr = vec(s.cr);
        m.bushings.push_back(e);
    }
    markKinematicNodes(m);
    if (spec.gravity) m.gravity = vec(spec.gravity->g);
    layoutDofs(m);
    // Geometric stiffness: its loads depend on u̇ when a free speed moves the body
    // frame (a free hinge DOF or a mode anywhere inboard) or when it has node loads.
    for (const Body& b : m.bodies) {
        if (!b.geomStiff) continue;
        m.hasGeomStiff = true;
        if (!b.gsNodes.empty()) m.gsIterate = true;
        for (int j = m.bodyIndex(b.id); j >= 0; j = m.bodies[j].parent) {
            const Body& a = m.bodies[j];
            for (const std::vector<HingeDof>* dofs : {&a.rot, &a.tran})
                for (const HingeDof& d : *dofs) m.gsIterate = m.gsIterate || d.u >= 0;
            if (j != m.bodyIndex(b.id) && a.nmodes > 0) m.gsIterate = true;
        }
    }
    // SPRING L0 blank: the distance between its nodes in the initial state (spec §4)
    bool needL0 = false;
    for (const SpringElem& e : m.springs) needL0 = needL0 || e.l0 < 0;
    if (needL0) {
        const double t0 = spec.time ? spec.time->t0 : 0.0;
        std::vector<double> q(m.nq), u(m.ns);
        initialState(m, t0, q.data(), u.data());
        Workspace ws(m);
        kinematics(m, t0, q.data(), u.data(), ws);
        for (SpringElem& e : m.springs)
            if (e.l0 < 0) e.l0 = (nodeFrame(m, ws, e.b).p - nodeFrame(m, ws, e.a).p).norm();
    }
    return m;
}

}  // namespace tt
