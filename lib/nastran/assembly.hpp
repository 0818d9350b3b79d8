// Stiffness and mass of a NASTRAN model (issue 15, milestone 2), the
// constraints eliminated, and its own modal solution: line elements
// (Euler–Bernoulli, no transverse shear), lumped mass as NASTRAN by default and
// consistent mass with PARAM COUPMASS > 0, PARAM WTMASS on all mass, rigid
// elements eliminated exactly, SPC/SPC1/SPCADD and PS, AUTOSPC of DOFs without
// stiffness, massless DOFs condensed statically (exact), dense generalized
// eigen solution.
#pragma once
#include <map>
#include <stdexcept>
#include <string>
#include <vector>
#include <Eigen/Dense>
#include "nastran/bulk.hpp"

namespace tt::nastran {

// A model that reads well but cannot be solved (a free structure without
// --keep-rigid, a mechanism): the message says what to do.
struct SolveError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// The full (g-set) matrices: six DOFs per GRID in the order of gridIds (T1 T2
// T3 R1 R2 R3 in basic), mass with WTMASS applied.
struct Assembled {
    std::vector<int> gridIds;
    std::map<int, int> gridIndex;   // GRID id -> position in gridIds
    Eigen::MatrixXd K, M;
};

// Throws BulkError (pointing at the card) for what the assembly cannot do.
Assembled assemble(const Model& m);

struct ModalSolution {
    std::vector<double> eigenvalues;   // ω² (rad²/s²), ascending
    Eigen::MatrixXd shapes;            // g-set shapes (6 per GRID), unit modal mass
    int rigidModes = 0;                // rigid-body modes found (kept or dropped)
    int autospcDofs = 0;               // DOFs constrained by AUTOSPC
    int massless = 0;                  // DOFs condensed out (no mass)
    int masslessMechanisms = 0;        // combinations of them with no stiffness either, dropped
};

// The lowest `modes` modes (0: EIGRL/EIGR ND of METHOD, else all). SPC set:
// case control SPC (none: all SPC cards). Rigid-body modes (ω² below 1e-8 of
// the largest) are kept when keepRigid, else a SolveError.
ModalSolution solveModes(const Model& m, const Assembled& a, int modes, bool keepRigid);

}  // namespace tt::nastran
