// The equations of motion of the tree by Kane's method (paper Eqs. 12–15),
// organized as recursive passes over the bodies (Eqs. 23–25):
//   kinematics        positions, velocities, partial-velocity columns, bias accelerations
//   applyForces       gravity, hinge springs, SPRING/BUSHING connections (+ external loads)
//   compositeInertia  subtree inertias (composite-body recursion)
//   massMatrix        M(q), O(NS·depth)
//   generalizedForces f = Q − Σ partial velocities · inertial bias wrenches
//   solve             M u̇ = f by Cholesky
//   accelerations     actual accelerations and prescribed-DOF driving forces
// Twists are (ω, v_o) with v_o the velocity of the body point at o; wrenches
// (moment about o, force), both in N components. o (Workspace::origin) is a point
// fixed in N for the instant of the evaluation: the hinge point of the first root
// body, so that positions stay small for a model far from the origin of N (every
// position in the Workspace is measured from o; add ws.origin for N coordinates): a twist of a DOF is then
// the partial velocity of every point outboard of it (Eqs. 26–28), and wrenches of a
// subtree simply add.
#pragma once
#include "dyn/model.hpp"
#include "dyn/workspace.hpp"

namespace tt {

// Value, rate and acceleration of a hinge DOF at time t (free DOFs: acceleration 0).
struct DofMotion {
    double q = 0, qd = 0, qdd = 0;
};
DofMotion dofMotion(const Model& m, const HingeDof& d, double t, const double* q, const double* u,
                    FuncGen::Side side = FuncGen::Side::Right);

void kinematics(const Model& m, double t, const double* q, const double* u, Workspace& ws);
// Frame of node `node` of body `body` (-1: body 0); requires kinematics().
// Its position is measured from ws.origin.
FrameKin nodeFrame(const Model& m, const Workspace& ws, const NodeRef& r);
// Adds an applied wrench (about o) to the element carrying node r (nothing for body 0).
void applyWrench(const Model& m, Workspace& ws, const NodeRef& r, const Vector6d& w);
void applyForces(const Model& m, Workspace& ws);
void compositeInertia(const Model& m, Workspace& ws);
void massMatrix(const Model& m, Workspace& ws);
void generalizedForces(const Model& m, Workspace& ws);
// false when M is not positive definite (ws.llt.failedPivot() is the speed
// whose pivot failed) or u̇ is not finite.
bool solveAccelerations(const Model& m, Workspace& ws);
void accelerations(const Model& m, Workspace& ws);
// Wrench each parent exerts on each subtree at the actual accelerations (BodyKin::Wfull).
void subtreeWrenches(const Model& m, Workspace& ws);
// Driving forces of prescribed DOFs (BodyKin::Fdrive) and their power.
void drivingForces(const Model& m, Workspace& ws);
// Geometric stiffness (Model::hasGeomStiff): adds its modal forces ws.fG to the
// solved u̇ (requires solveAccelerations and accelerations; leaves both updated).
// false when the iteration does not converge.
bool geometricStiffness(const Model& m, Workspace& ws);

// The pipeline in stages, as MuJoCo's mj_fwdPosition / mj_fwdActuation /
// mj_fwdAcceleration: fwdPosition, then applyForces and whatever the caller
// applies (devices, controller: applyWrench), then fwdAcceleration. The
// program (sim/simulate.cpp) and evaluateDynamics run these same stages.
struct DynStatus {
    enum class Code {
        Ok,
        NotPositiveDefinite,    // M not positive definite: `speed` is the speed whose pivot failed
        NonFinite,              // M, f or u̇ not finite (the state or a force became NaN or Inf)
        GeomStiffDiverged,      // the geometric-stiffness iteration did not converge
        DeflectionOutOfRange,   // body index `body`: elastic deflection beyond its size
    };
    Code code = Code::Ok;
    int speed = -1;
    int body = -1;
    bool ok() const { return code == Code::Ok; }
};
// The solver behind fwdAcceleration's M u̇ = f (a second one slots in here).
enum class DynSolver { Cholesky };

// Kinematics at (t, q, u) and the range check of modal bodies.
DynStatus fwdPosition(const Model& m, double t, const double* q, const double* u, Workspace& ws);
// After the forces: composite inertias, M, f, the solve, accelerations,
// geometric stiffness and prescribed-DOF driving forces; ws.udot holds u̇.
DynStatus fwdAcceleration(const Model& m, Workspace& ws, DynSolver solver = DynSolver::Cholesky);
// fwdPosition, applyForces, fwdAcceleration: the model's own forces only.
DynStatus forwardDynamics(const Model& m, double t, const double* q, const double* u, Workspace& ws,
                          DynSolver solver = DynSolver::Cholesky);

// forwardDynamics(...).ok(): ws.udot holds u̇.
bool evaluateDynamics(const Model& m, double t, const double* q, const double* u, Workspace& ws);

// q̇ from the speeds (gimbal/translation rates, Euler-parameter rates with a
// norm-restoring term, modal rates, prescribed rates).
void coordinateRates(const Model& m, double t, const double* q, const double* u, double* qdot,
                     FuncGen::Side side = FuncGen::Side::Right);

// The initial coordinates and speeds (HINIT, HQUAT, MINIT, WINIT, prescribed values at t0).
void initialState(const Model& m, double t0, double* q, double* u);

// Whole-system quantities (require kinematics()).
double kineticEnergy(const Model& m, const Workspace& ws);
double potentialEnergy(const Model& m, const Workspace& ws);
Vector3d angularMomentum(const Model& m, const Workspace& ws);   // about O, N components
Vector3d linearMomentum(const Model& m, const Workspace& ws);

}  // namespace tt
