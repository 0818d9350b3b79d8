// Writers of the simulation outputs (spec §8): the .csv time history and the
// .out listing (deck echo, derived model data, DOF map, time-history tables).
#pragma once
#include <functional>
#include <string>
#include <string_view>
#include <vector>
#include "deck/document.hpp"
#include "dyn/model.hpp"
#include "model/spec.hpp"
#include "sim/simulate.hpp"

namespace tt {

// Header `TIME,` + names; one row per print time in shortest round-trip form;
// a failed run ends with `# incomplete: t=<t>: <cause>`.
std::string csvText(const History& h);
// Its parts, for writers that stream rows as they are computed: the header
// line, one row, and the `# incomplete` line ("" for a complete run).
std::string csvHeader(const std::vector<std::string>& names);
std::string csvRow(double t, const std::vector<double>& row);
std::string csvIncomplete(const History& h);

// The modal integrals of a FLEX body, undeformed (η = 0), as sums over its
// lumped nodes n (mass m_n, position r_n, inertia J_n about the node, shapes
// φ_ℓn, ψ_ℓn); a wheel at a node counts as if it did not spin (spec §5). Names
// as in the paper (Eqs. 16–22):
//   mass     m = Σ m_n,   cm = Σ m_n r_n / m
//   Ih       I^{h_k} = Σ [m_n (|r_n|² U − r_n r_nᵀ) + J_n], inertia about h_k
//   p[ℓ]     ∫ φ_ℓ dm = Σ m_n φ_ℓn (linear momentum per unit η̇_ℓ; m times the
//            mass-centre shift per unit η_ℓ of Eq. 22; unnamed in the paper)
//   h[ℓ]     h_ℓ = Σ (r_n × m_n φ_ℓn + J_n ψ_ℓn) (Eq. 18: angular momentum about
//            h_k per unit η̇_ℓ)
//   N[ℓ]     N_ℓ = Σ [m_n ((r_n·φ_ℓn) U − r_n φ_ℓnᵀ) + [ψ_ℓn×] J_n] (Eq. 19);
//            M_ℓ of Eq. 20 is N_ℓᵀ, and N_ℓ + M_ℓ = ∂I^{h_k}/∂η_ℓ
//   Mee      M_ηη = Σ (m_n φ_kn·φ_ℓn + ψ_kn·J_n ψ_ℓn), the modal mass matrix
struct ModalIntegrals {
    double mass = 0;
    Vector3d cm = Vector3d::Zero();
    Matrix3d Ih = Matrix3d::Zero();
    std::vector<Vector3d> p, h;
    std::vector<Matrix3d> N;
    Eigen::MatrixXd Mee;
};
ModalIntegrals modalIntegrals(const Model& m, const Body& b);

// Derived model data: NS, DOF map, mass properties, modal data of FLEX bodies
// (modal frequencies, the modal integrals above).
std::string modelDataText(const Model& m);

// The whole listing; `warnings` (the deck's warnings, one per line as on stderr)
// get a section after the deck echo.
std::string listingText(const Deck& deck, const ModelSpec& spec, const Model& m, const History& h,
                        const std::string& extra = "", const std::string& warnings = "");

// The listing in parts, for a writer that does not hold the rows in memory
// (treetops): the head (everything before the TIME HISTORIES), then the
// tables, whose rows a RowVisitor hands over once per table of five columns.
std::string listingHead(const Deck& deck, const ModelSpec& spec, const Model& m, const std::string& controllerListing,
                        const std::string& extra = "", const std::string& warnings = "");
using RowVisitor = std::function<bool(const std::function<void(double, const std::vector<double>&)>&)>;
using TextSink = std::function<void(std::string_view)>;
RowVisitor historyRows(const History& h);                         // the rows held in h
RowVisitor csvRows(const std::string& csvPath, size_t ncolumns);   // re-read from a .csv as csvText writes it
// The TIME HISTORIES section (h gives the names and completion); false when
// the rows cannot be read.
bool writeTables(const History& h, const RowVisitor& rows, const TextSink& out);

}  // namespace tt
