// A NASTRAN model's modes as the NODE/MODE/SHAPE data of a FLEX body (the
// form treeflx writes for its beam, lib/flex): one node per GRID, its mass
// and inertia the GRID's blocks of the mass matrix, positions from the root
// GRID in the basic axes. Exact only for a mass matrix that is block-diagonal
// by GRID with an isotropic translational block and no translation-rotation
// coupling (lumped mass, CONM2 without offset); anything else needs the
// modal-integral cards (issue 15 item 4, not yet) and is a SolveError.
#pragma once
#include "flex/beam.hpp"
#include "nastran/assembly.hpp"

namespace tt::nastran {

// The constrained GRID (all six components by SPC/PS), when there is one.
int defaultRootGrid(const Model& m);

tt::flex::BeamModel toFlexModel(const Model& m, const Assembled& a, const ModalSolution& s, int rootGrid);

// The rigid-body mass matrix about the basic origin, Dᵀ M D (NASTRAN's grid
// point weight generator "MO" with reference point 0).
Eigen::Matrix<double, 6, 6> rigidBodyMass(const Assembled& a, const Model& m);

// "$ nastran: ..." lines: total mass and centre of mass in basic (as NASTRAN's
// grid point weight generator about the basic origin).
std::string massSummary(const Assembled& a, const Model& m);

}  // namespace tt::nastran
