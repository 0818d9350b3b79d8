// Workspace: preallocated scratch for one evaluation of the equations of
// motion. Sized once from the Model; the right-hand side allocates nothing.
#pragma once
#include <vector>
#include <Eigen/Dense>
#include "dyn/cholesky.hpp"
#include "dyn/linalg.hpp"
#include "dyn/model.hpp"

namespace tt {

// Kinematics of a frame: orientation C_N,frame, origin position and velocity,
// angular velocity, and the "bias" accelerations (all free u̇ = 0; prescribed
// accelerations included). All vectors in N components.
struct FrameKin {
    Matrix3d R = Matrix3d::Identity();
    Vector3d p = Vector3d::Zero(), v = Vector3d::Zero(), w = Vector3d::Zero();
    Vector3d aB = Vector3d::Zero(), alphaB = Vector3d::Zero();
    Vector6d AJ = Vector6d::Zero();  // spatial acceleration due to u̇ (Plücker at o), after solve
};

struct NodeKin {
    FrameKin f;                          // node frame (deformed)
    Vector3d theta = Vector3d::Zero();   // rotation vector θ_n = Ψ η
    Matrix3d T = Matrix3d::Identity();   // T(θ_n)
    Eigen::Matrix<double, 6, Eigen::Dynamic> S;   // modal columns (twists at o), 6 × NM
    Eigen::Matrix<double, 6, Eigen::Dynamic> G;   // Ic · S
    Matrix6d Ic = Matrix6d::Zero();      // composite inertia of the node and what hangs on it
    Vector6d W = Vector6d::Zero();       // bias wrench of the node and what hangs on it
    Vector6d Wfull = Vector6d::Zero();   // the same with the actual accelerations
    Vector6d Wapplied = Vector6d::Zero(); // applied loads at the node (springs, actuators; not gravity)
};

struct BodyKin {
    FrameKin f;                          // body frame b_k at the hinge point h_k
    Matrix3d RP = Matrix3d::Identity();  // hinge frame P
    Vector3d wP = Vector3d::Zero();
    Eigen::Matrix<double, 6, 6> S;       // free hinge DOF columns (twists at o)
    int nS = 0;
    int uOf[6] = {0, 0, 0, 0, 0, 0};     // speed index of each column
    Matrix6d Ic = Matrix6d::Zero();      // composite inertia of the subtree
    Vector6d W = Vector6d::Zero();       // subtree bias wrench (inertial minus applied)
    Vector6d Wfull = Vector6d::Zero();
    Matrix6d Iself = Matrix6d::Zero();   // own spatial inertia (rigid body)
    Vector6d Wself = Vector6d::Zero();   // own inertial wrench at bias accelerations
    Vector3d rho = Vector3d::Zero();     // rotation of P to b_k (scratch)
    std::vector<NodeKin> nodes;          // FLEX bodies only
    // FLEX, integral form: nodes with kinematics this evaluation (capacity: all
    // nodes, so adding one never allocates) and the point masses' terms:
    std::vector<int> active;
    std::vector<char> isActive;
    Vector3d cEta = Vector3d::Zero();    // Σ m p (b_k)
    Matrix3d P2 = Matrix3d::Zero();      // Σ m p pᵀ (b_k)
    std::vector<Matrix3d> E;             // E_l = Σ m p φ_lᵀ (b_k)
    Matrix6d Iown = Matrix6d::Zero();    // spatial inertia of the point masses
    Vector6d Wown = Vector6d::Zero();    // their bias wrench (gravity included)
    Eigen::Matrix<double, 6, Eigen::Dynamic> Gown;   // Σ Ic_n S_n, 6 × NM
    Eigen::Matrix<double, 6, Eigen::Dynamic> Gsum;   // Gown + active nodes' Ic S
    Eigen::VectorXd fown;                // Σ S_nl · W_n of the point masses
    // FLEX: largest elastic displacement |Φη| of a node; in the integral form an
    // upper bound (phiMax |η|) while that bound is ≤ the body size, exact above.
    double maxDeflection = 0;
    // Hinge coordinates, rates and accelerations in DOF order (prescribed included).
    double q[6] = {0, 0, 0, 0, 0, 0}, qd[6] = {0, 0, 0, 0, 0, 0}, qdd[6] = {0, 0, 0, 0, 0, 0};
    double Qhinge[6] = {0, 0, 0, 0, 0, 0};   // generalized active force on each hinge DOF
    double Fdrive[6] = {0, 0, 0, 0, 0, 0};   // driving force of prescribed DOFs
};

struct WheelKin {
    Vector6d S = Vector6d::Zero();       // spin column
    Vector3d aN = Vector3d::Zero();      // spin axis in N
    Vector3d wr = Vector3d::Zero();      // rotor angular velocity
    Vector6d W = Vector6d::Zero();
    double omega = 0, torque = 0;        // spin Ω and motor torque τ (set by the actuators)
};

struct Workspace {
    explicit Workspace(const Model& m);
    std::vector<BodyKin> bodies;
    std::vector<WheelKin> wheels;
    Eigen::MatrixXd M;                   // NS × NS
    Eigen::VectorXd f;                   // right-hand side, then u̇
    Eigen::VectorXd udot;
    Cholesky llt;                        // M = L Lᵀ, allocation-free for any NS
    double t = 0;
    // The reference point o (N components) that every position above is measured
    // from: the hinge point of the first root body at this instant. Twists and
    // wrenches are about o, which keeps their moment parts small for a model far
    // from the origin of N (a drifting free flier). Add it back for positions in N.
    Vector3d origin = Vector3d::Zero();
    FuncGen::Side side = FuncGen::Side::Right;  // one-sided limit of functions at breakpoints
    const double* q = nullptr;           // the state being evaluated
    const double* u = nullptr;
    double dampingPower = 0;             // power of dampers (≤ 0)
    double appliedPower = 0;             // power of actuators and motors
    double prescribedPower = 0;          // power of the prescribed-motion drives
    // Geometric stiffness (Model::hasGeomStiff): generalized forces on the modes,
    // their power, the iteration's scratch and how many passes the last solve took.
    Eigen::VectorXd fG, udotIter;
    double geomPower = 0;
    int gsIterations = 0;
};

}  // namespace tt
