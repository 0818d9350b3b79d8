// NASTRAN modes to FLEX-body node data (nastran/body.hpp).
#include "nastran/body.hpp"

#include <cmath>
#include <fmt/format.h>

namespace tt::nastran {

int defaultRootGrid(const Model& m) {
    for (const Spc& s : m.spcs)
        if (s.components == "123456" && m.grids.count(s.grid)) return s.grid;
    for (const auto& [id, g] : m.grids)
        if (g.ps == "123456") return id;
    return 0;
}

namespace {

// The mass matrix must be what NODE cards carry: per-GRID blocks m·I and J.
void checkNodeLumped(const Assembled& a) {
    const int n = int(a.gridIds.size());
    const double scale = std::max(a.M.cwiseAbs().maxCoeff(), 1e-300);
    const double tol = 1e-12 * scale;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const auto blk = a.M.block<6, 6>(6 * i, 6 * j);
            if (i != j && blk.cwiseAbs().maxCoeff() > tol)
                throw SolveError(fmt::format("GRIDs {} and {} are coupled in the mass matrix (consistent mass, "
                                             "COUPMASS): NODE cards carry lumped masses only; the modal-integral "
                                             "cards that would carry it are not made yet",
                                             a.gridIds[i], a.gridIds[j]));
            if (i != j) continue;
            const double m0 = blk(0, 0);
            const bool iso = std::abs(blk(1, 1) - m0) <= tol && std::abs(blk(2, 2) - m0) <= tol &&
                             std::abs(blk(0, 1)) <= tol && std::abs(blk(0, 2)) <= tol && std::abs(blk(1, 2)) <= tol;
            if (!iso || blk.topRightCorner<3, 3>().cwiseAbs().maxCoeff() > tol)
                throw SolveError(fmt::format("the mass at GRID {} is not a point mass with an inertia (consistent "
                                             "mass, a CONM2 offset, CONM1 or CMASS couple its DOFs): NODE cards "
                                             "cannot carry it; the modal-integral cards that would are not made yet",
                                             a.gridIds[i]));
            // A rigid node's inertia obeys the triangle inequality; a CBEAM's lumped
            // torsional inertia alone (no bending part) does not.
            const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(blk.bottomRightCorner<3, 3>()).eigenvalues();
            if (p(2) > p(0) + p(1) + tol)
                throw SolveError(fmt::format("the lumped inertia at GRID {} (principal {:.6g}, {:.6g}, {:.6g}) is not "
                                             "that of a rigid body (a CBEAM's lumped torsional inertia without bending "
                                             "inertia): NODE cards cannot carry it; the modal-integral cards that "
                                             "would are not made yet (a CBAR has no lumped rotational inertia)",
                                             a.gridIds[i], p(0), p(1), p(2)));
        }
}

}  // namespace

tt::flex::BeamModel toFlexModel(const Model& m, const Assembled& a, const ModalSolution& s, int rootGrid) {
    checkNodeLumped(a);
    tt::flex::BeamModel b;
    b.localAxes = Eigen::Matrix3d::Identity();
    Eigen::Vector3d root = Eigen::Vector3d::Zero();
    if (rootGrid) {
        const auto& x = m.grids.at(rootGrid).basic;
        root = {x[0], x[1], x[2]};
    }
    for (size_t g = 0; g < a.gridIds.size(); ++g) {
        const auto& x = m.grids.at(a.gridIds[g]).basic;
        b.nodeIds.push_back(a.gridIds[g]);
        b.position.push_back(Eigen::Vector3d(x[0], x[1], x[2]) - root);
        b.mass.push_back(a.M(6 * g, 6 * g));
        b.inertia.push_back(a.M.block<3, 3>(6 * g + 3, 6 * g + 3));
    }
    for (int k = 0; k < s.shapes.cols(); ++k) {
        tt::flex::Mode mode;
        mode.freqHz = std::sqrt(std::max(s.eigenvalues[k], 0.0)) / (2 * M_PI);
        mode.rigid = s.eigenvalues[k] == 0.0;
        for (size_t g = 0; g < a.gridIds.size(); ++g) {
            mode.phi.push_back(s.shapes.block<3, 1>(6 * g, k));
            mode.psi.push_back(s.shapes.block<3, 1>(6 * g + 3, k));
        }
        b.modes.push_back(mode);
    }
    return b;
}

Eigen::Matrix<double, 6, 6> rigidBodyMass(const Assembled& a, const Model& m) {
    // D: the rigid-body motions about the basic origin, u = t + θ × p.
    const int n = int(a.M.rows());
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, 6);
    for (size_t g = 0; g < a.gridIds.size(); ++g) {
        const auto& x = m.grids.at(a.gridIds[g]).basic;
        d.block<3, 3>(6 * g, 0).setIdentity();
        d.block<3, 3>(6 * g, 3) << 0, x[2], -x[1], -x[2], 0, x[0], x[1], -x[0], 0;
        d.block<3, 3>(6 * g + 3, 3).setIdentity();
    }
    return d.transpose() * a.M * d;
}

std::string massSummary(const Assembled& a, const Model& m) {
    const Eigen::Matrix<double, 6, 6> mr = rigidBodyMass(a, m);
    const double total = mr(0, 0);
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    if (total > 0) c = Eigen::Vector3d(mr(1, 5), mr(2, 3), mr(0, 4)) / total;   // the block MO(t, r) = −m [c×]
    Eigen::Matrix3d cx;
    cx << 0, -c.z(), c.y(), c.z(), 0, -c.x(), -c.y(), c.x(), 0;
    const Eigen::Matrix3d icm = mr.bottomRightCorner<3, 3>() - total * cx.transpose() * cx;
    return fmt::format("$ nastran: total mass {:.7g} (WTMASS applied), centre of mass {:.7g} {:.7g} {:.7g} (basic)\n"
                       "$ nastran: inertia about the centre of mass, basic axes: IXX {:.7g} IYY {:.7g} IZZ {:.7g} "
                       "IXY {:.7g} IXZ {:.7g} IYZ {:.7g}\n",
                       total, c.x(), c.y(), c.z(), icm(0, 0), icm(1, 1), icm(2, 2), icm(0, 1), icm(0, 2), icm(1, 2));
}

}  // namespace tt::nastran
