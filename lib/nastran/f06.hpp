// NASTRAN's own modes read from an .f06 (issue 15, milestone 3): the REAL
// EIGENVALUES table and the REAL EIGENVECTOR tables, matched to the GRIDs of
// the bulk data, re-normalized to unit modal mass with the bulk data's mass
// matrix and checked (orthogonality, Rayleigh quotients against the f06
// eigenvalues).
#pragma once
#include <array>
#include <map>
#include <string>
#include <vector>
#include "nastran/assembly.hpp"

namespace tt::nastran {

struct F06Mode {
    int number = 0;
    double eigenvalue = 0;                         // from the vector's header
    std::map<int, std::array<double, 6>> grids;    // T1 T2 T3 R1 R2 R3 per GRID
    Loc loc;                                       // the header line
};

// The eigenvectors of an f06, in mode order; the eigenvalue table's values
// replace the headers' when both are there. BulkError at a malformed line.
std::vector<F06Mode> readF06(const std::string& path);

// Tolerances of the checks.
constexpr double kF06Orthogonality = 1e-6;   // |φiᵀ M φj|, i ≠ j, unit modal mass
constexpr double kF06Rayleigh = 1e-3;        // |φᵀKφ / λ − 1|

// The f06 modes as a ModalSolution of the bulk-data model: every GRID of the
// model must be in every vector (SolveError naming the mode and GRID), the
// rigid-body modes (λ ≈ 0) kept only with keepRigid; the checks above are a
// SolveError naming the mode.
ModalSolution modesFromF06(const Model& m, const Assembled& a, const std::vector<F06Mode>& f06, int modes,
                           bool keepRigid);

}  // namespace tt::nastran
