// Model: the constant description of a tree built once from a validated
// ModelSpec (topology c(k), DOF maps, mass properties, modal data). Algorithms
// take (const Model&, state, Workspace&); the model never changes after build.
#pragma once
#include <array>
#include <string>
#include <vector>
#include <Eigen/Dense>
#include "dyn/linalg.hpp"
#include "model/spec.hpp"
#include "model/func.hpp"

namespace tt {

// One hinge degree of freedom (rotations first, then translations; spec §3).
struct HingeDof {
    bool rotation = true;
    Vector3d axis = Vector3d::UnitZ();  // unit; GIMBAL rotation: in the frame left by the
                                        // rotations before it; translation: in P
    int q = -1;                          // index of its coordinate in the state (SPHERE: E0)
    int u = -1;                          // index of its generalized speed, -1 when prescribed
    // Prescribed motion (HPRESC): function index into Model::funcs, or -1.
    int presc = -1;
    PrescMode prescMode = PrescMode::Pos;
    // HSPRING on this DOF.
    double k = 0, c = 0, q0 = 0;
    bool spring = false;
    double qInit = 0, uInit = 0;         // HINIT
};

// A node of a body; on a FLEX body it carries lumped mass and modal shapes.
struct Node {
    int id = 0;
    Vector3d r = Vector3d::Zero();       // undeformed position in b_k
    double mass = 0;
    Matrix3d J = Matrix3d::Zero();       // inertia about the node, node frame
    Eigen::Matrix<double, 3, Eigen::Dynamic> phi, psi;  // translation / rotation per mode (b_k)
    bool moves = false;                  // some mode moves it
};

// A momentum wheel (ACTUATOR WHEEL): its spin Ω is a generalized speed.
struct Wheel {
    int actuator = 0;                    // actuator ID
    int body = 0, node = 0;              // body index, node index
    Vector3d axis = Vector3d::UnitZ();   // unit, node frame
    double J = 0;                        // spin inertia
    int u = -1;                          // index of Ω in the speeds
    double omega0 = 0;
};

// Time-invariant integrals of the point masses m_n of a FLEX body (b_k
// components; paper Eqs. 16–22 in the invariant form, see manual/theory.md):
// with p_n = r_n + Φ_n η, every point-mass term of the equations of motion is a
// polynomial of degree ≤ 2 in η built from these, so its cost is O(modes²) and
// does not depend on the number of nodes. Rotary node inertia is not in them.
struct PointMassIntegrals {
    double mass = 0;                             // Σ m
    Vector3d c0 = Vector3d::Zero();              // Σ m r
    Matrix3d P0 = Matrix3d::Zero();              // Σ m r rᵀ
    Eigen::Matrix<double, 3, Eigen::Dynamic> C1; // column l: Σ m φ_l
    std::vector<Matrix3d> B;                     // B_l = Σ m φ_l rᵀ
    std::vector<Matrix3d> D;                     // D_lk = Σ m φ_l φ_kᵀ, index l·nm + k
    std::vector<Vector3d> H;                     // H_kl = Σ m φ_k × φ_l, index k·nm + l
    Eigen::MatrixXd Mtrans;                      // Σ m φ_lᵀ φ_k = tr D_lk
    double phiMax = 0;                           // max_n ‖Φ_n‖_F: |Φ_n η| ≤ phiMax |η|
};

struct Body {
    int id = 0;
    BodyType type = BodyType::Rigid;
    int parent = -1;                     // body index of c(k), -1 for the inertial frame
    int pnode = 0;                       // node index in the parent's node list (or ground node)
    HingeType hingeType = HingeType::Gimbal;
    Matrix3d C_nP = Matrix3d::Identity(); // HFRAME: hinge frame P relative to the node frame
    Vector3d hpoint = Vector3d::Zero();  // HPOINT (parent 0, pnode 0)
    std::vector<HingeDof> rot, tran;
    Eigen::Vector4d quat0{1, 0, 0, 0};   // HQUAT (SPHERE)
    int qSphere = -1;                    // SPHERE: index of E0 (E1..E3 follow)
    // Rigid mass properties (a FLEX body has its mass in its nodes).
    double mass = 0;
    Vector3d cm = Vector3d::Zero();
    Matrix3d Icm = Matrix3d::Zero();
    std::vector<Node> nodes;             // nodes[0] is node 0 (the origin)
    // Modes (FLEX): coordinates η at q index etaQ.., rates at u index etaU..
    int nmodes = 0, etaQ = -1, etaU = -1;
    double size = 0;                     // FLEX: largest node distance from the origin (m)
    Eigen::MatrixXd Kmodal, Cmodal, Mmodal;   // modal stiffness, damping, mass (undeformed)
    std::vector<double> eta0, etad0;
    // Geometric stiffness (extension; GSTIFF, GEOMSTIF): nm × nm modal matrices for
    // the unit inertia loads AX…WZX (gsInertia[i] empty when the deck gives none) and
    // for unit forces and moments FX…MZ at some nodes. The generalized force on the
    // modes is −Σ_i c_i G_i η with the load coefficients c_i of the actual motion.
    bool geomStiff = false;
    std::array<Eigen::MatrixXd, kGsInertiaLoads> gsInertia;
    struct GsNode {
        int node = 0;                          // node index
        std::array<Eigen::MatrixXd, 6> G;      // FX, FY, FZ, MX, MY, MZ (empty: none)
    };
    std::vector<GsNode> gsNodes;
    std::vector<int> wheels;             // indices into Model::wheels
    std::vector<int> children;           // body indices
    // FLEX, integral form: the point masses as integrals, and the nodes whose
    // kinematics every evaluation needs (rotary inertia, child hinge, wheel,
    // SPRING/BUSHING end, GSTIFF point load). Others are computed on demand.
    PointMassIntegrals integrals;
    std::vector<int> kinNodes;
    int nodeIndex(int nodeId) const;     // -1 when absent
    // DOF i of the hinge (1-based: rotations, then translations); nullptr when absent.
    const HingeDof* dof(int i) const {
        const int nr = static_cast<int>(rot.size());
        if (i >= 1 && i <= nr) return &rot[i - 1];
        if (i > nr && i <= nr + static_cast<int>(tran.size())) return &tran[i - nr - 1];
        return nullptr;
    }
};

// Where a point force or torque is applied / a sensor is mounted.
struct NodeRef {
    int body = -1;                       // body index, -1 = inertial frame (body 0)
    int node = 0;                        // node index
};

struct SpringElem {
    int id = 0;
    NodeRef a, b;
    double k = 0, c = 0, l0 = 0;
};

struct BushingElem {
    int id = 0;
    NodeRef a, b;
    Vector3d k = Vector3d::Zero(), kr = Vector3d::Zero(), c = Vector3d::Zero(), cr = Vector3d::Zero();
};

struct Model {
    std::string title;
    std::vector<Body> bodies;            // ascending body ID
    std::vector<int> order;              // parents before children
    std::vector<Node> groundNodes;       // nodes of body 0 (index 0 = origin of N)
    std::vector<Wheel> wheels;
    std::vector<SpringElem> springs;
    std::vector<BushingElem> bushings;
    std::vector<FuncGen> funcs;            // ascending FUNC ID
    std::vector<int> funcIds;
    Vector3d gravity = Vector3d::Zero();
    bool hasPrescribed = false;
    // FLEX bodies node by node (the reference form) instead of by modal integrals.
    bool flexByNodes = false;
    bool hasGeomStiff = false;           // some body has its geometric stiffness on
    // The load coefficients depend on u̇ (a free DOF inboard of a body with geometric
    // stiffness, or loads at its nodes): the solve iterates (see geometricStiffness).
    bool gsIterate = false;
    int nq = 0;                          // number of coordinates (SPHERE: 4 each)
    int ns = 0;                          // NS: number of generalized speeds
    // Names of the speeds in DOF order (H<k>.U<i>, ED<b>.<l>, A<id>.W).
    std::vector<std::string> speedNames;
    std::vector<std::string> coordNames;
    int bodyIndex(int id) const;         // -1 when absent
    int funcIndex(int id) const;
};

// Builds the model from a validated spec. Problems only visible here (e.g. an
// inertia that becomes indefinite when a wheel's spin inertia is taken out)
// go to diags.
Model buildModel(const ModelSpec& spec, Diagnostics& diags);

// Body 0 (the inertial frame) maps to body -1; unknown nodes to node -1.
NodeRef findNode(const Model& m, int bodyId, int nodeId);

}  // namespace tt
