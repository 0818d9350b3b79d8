// Element matrices, assembly, constraint elimination and the dense modal
// solution of a NASTRAN model (nastran/assembly.hpp).
#include "nastran/assembly.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <fmt/format.h>
#include "nastran/fields.hpp"

namespace tt::nastran {

namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Mat12 = Eigen::Matrix<double, 12, 12>;

Vector3d vec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }

struct Section {
    double a = 0, i1 = 0, i2 = 0, j = 0, nsm = 0;
    double k1 = 0, k2 = 0;   // transverse-shear factors, 0: none
};

// PBARL/PBEAML section properties (QRG PBARL figures): ROD r; TUBE ro, ri; BAR b, h.
Section shapeSection(const Property& p, const Model& m) {
    const std::vector<double>& d = p.dims;
    Section s;
    s.nsm = p.nsm;
    if (p.shape == "ROD") {
        s.a = M_PI * d[0] * d[0];
        s.i1 = s.i2 = M_PI * std::pow(d[0], 4) / 4;
        s.j = 2 * s.i1;
        s.k1 = s.k2 = 0.9;   // NASTRAN's shear factor of the ROD section (the shared f06 agrees to its digits)
    } else {
        Fields(m.cards[p.card]).fail(3, fmt::format("section type {} is read but its section properties and shear "
                                                    "factors are not computed yet: give the section as PBAR or PBEAM",
                                                    p.shape));
    }
    return s;
}

Section section(const Property& p, const Model& m) {
    if (p.type == "PBARL" || p.type == "PBEAML") return shapeSection(p, m);
    return {p.a, p.i1, p.i2, p.j, p.nsm, p.k1, p.k2};
}

// Local axes (rows): x along GA→GB, y in the plane of x and the orientation vector v.
Matrix3d localAxes(const Vector3d& axis, const Vector3d& v) {
    const Vector3d x = axis.normalized();
    const Vector3d z = x.cross(v).normalized();
    Matrix3d r;
    r.row(0) = x;
    r.row(1) = z.cross(x);
    r.row(2) = z;
    return r;
}

// Beam in local axes: u1 v1 w1 θx1 θy1 θz1, then end B. phi1, phi2: the
// transverse-shear parameters 12 EI / (K G A L²) of planes 1 and 2 (0: Euler–Bernoulli).
Mat12 beamStiffness(double L, double EA, double GJ, double EI1, double EI2, double phi1, double phi2) {
    Mat12 k = Mat12::Zero();
    auto put = [&](int a, int b, double v) { k(a, b) += v; if (a != b) k(b, a) += v; };
    put(0, 0, EA / L); put(6, 6, EA / L); put(0, 6, -EA / L);
    put(3, 3, GJ / L); put(9, 9, GJ / L); put(3, 9, -GJ / L);
    // plane 1: v (1, 7), θz (5, 11), EI1
    const double a = EI1 / (L * L * L * (1 + phi1));
    put(1, 1, 12 * a); put(7, 7, 12 * a); put(1, 7, -12 * a);
    put(1, 5, 6 * L * a); put(1, 11, 6 * L * a); put(7, 5, -6 * L * a); put(7, 11, -6 * L * a);
    put(5, 5, (4 + phi1) * L * L * a); put(11, 11, (4 + phi1) * L * L * a); put(5, 11, (2 - phi1) * L * L * a);
    // plane 2: w (2, 8), θy (4, 10), EI2 (θy = −dw/dx)
    const double b = EI2 / (L * L * L * (1 + phi2));
    put(2, 2, 12 * b); put(8, 8, 12 * b); put(2, 8, -12 * b);
    put(2, 4, -6 * L * b); put(2, 10, -6 * L * b); put(8, 4, 6 * L * b); put(8, 10, 6 * L * b);
    put(4, 4, (4 + phi2) * L * L * b); put(10, 10, (4 + phi2) * L * L * b); put(4, 10, (2 - phi2) * L * L * b);
    return k;
}

// Consistent mass (COUPMASS > 0): linear axial and torsion, cubic bending.
Mat12 beamConsistentMass(double L, double mpl, double polar) {
    Mat12 m = Mat12::Zero();
    auto put = [&](int a, int b, double v) { m(a, b) += v; if (a != b) m(b, a) += v; };
    const double c = mpl * L / 6;
    put(0, 0, 2 * c); put(6, 6, 2 * c); put(0, 6, c);
    const double t = polar * L / 6;
    put(3, 3, 2 * t); put(9, 9, 2 * t); put(3, 9, t);
    const double f = mpl * L / 420;
    put(1, 1, 156 * f); put(7, 7, 156 * f); put(1, 7, 54 * f);
    put(1, 5, 22 * L * f); put(1, 11, -13 * L * f); put(7, 5, 13 * L * f); put(7, 11, -22 * L * f);
    put(5, 5, 4 * L * L * f); put(11, 11, 4 * L * L * f); put(5, 11, -3 * L * L * f);
    put(2, 2, 156 * f); put(8, 8, 156 * f); put(2, 8, 54 * f);
    put(2, 4, -22 * L * f); put(2, 10, 13 * L * f); put(8, 4, -13 * L * f); put(8, 10, 22 * L * f);
    put(4, 4, 4 * L * L * f); put(10, 10, 4 * L * L * f); put(4, 10, -3 * L * L * f);
    return m;
}

Mat12 lumpedMass(double L, double mpl, double polar) {
    Mat12 m = Mat12::Zero();
    for (int k : {0, 1, 2, 6, 7, 8}) m(k, k) = mpl * L / 2;
    m(3, 3) = m(9, 9) = polar * L / 2;
    return m;
}

class Assembler {
public:
    Assembler(const Model& m, Assembled& a) : m_(m), a_(a) {}

    void addLine(const LineElement& e) {
        const Vector3d xa = vec(m_.grids.at(e.ga).basic), xb = vec(m_.grids.at(e.gb).basic);
        const double L = (xb - xa).norm();
        Section s;
        double E = 0, G = 0, rho = 0;
        if (e.type == "CONROD") {
            s = {e.a, 0, 0, e.j, e.nsm};
            material(e.mid, E, G, rho);
        } else {
            const Property& p = m_.properties.at(e.pid);
            s = section(p, m_);
            material(p.mid, E, G, rho);
        }
        const bool rod = e.type == "CROD" || e.type == "CONROD";
        Vector3d v = vec(e.v);
        if (e.g0) v = vec(m_.grids.at(e.g0).basic) - xa;
        if (rod) v = std::abs((xb - xa).normalized().x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
        const Matrix3d r = localAxes(xb - xa, v);
        const double mpl = rho * s.a + s.nsm;
        const double phi1 = s.k1 > 0 && G > 0 ? 12 * E * s.i1 / (s.k1 * G * s.a * L * L) : 0.0;
        const double phi2 = s.k2 > 0 && G > 0 ? 12 * E * s.i2 / (s.k2 * G * s.a * L * L) : 0.0;
        const Mat12 k = beamStiffness(L, E * s.a, G * s.j, rod ? 0.0 : E * s.i1, rod ? 0.0 : E * s.i2, phi1, phi2);
        Mat12 mass;
        if (m_.coupmass() > 0) {
            mass = beamConsistentMass(L, mpl, rod ? 0.0 : rho * (s.i1 + s.i2));
            if (rod) {   // a rod's coupled mass is translational only, the same in all three directions
                mass = Mat12::Zero();
                for (int d = 0; d < 3; ++d) {
                    mass(d, d) = mass(d + 6, d + 6) = mpl * L / 3;
                    mass(d, d + 6) = mass(d + 6, d) = mpl * L / 6;
                }
            }
        } else {
            // NASTRAN's lumped mass: translational; a CBEAM's also has its torsional inertia
            mass = lumpedMass(L, mpl, e.type == "CBEAM" ? rho * s.j : 0.0);
        }
        Mat12 t = Mat12::Zero();
        for (int b = 0; b < 4; ++b) t.block<3, 3>(3 * b, 3 * b) = r;
        scatter(e.ga, e.gb, t.transpose() * k * t, t.transpose() * mass * t);
    }

    void addConm2(const Conm2& c) {
        Matrix3d rot = Matrix3d::Identity();   // CID axes (rows) in basic
        if (c.cid) rot = axes(m_.coords.at(c.cid));
        const Vector3d off = rot.transpose() * vec(c.offset);
        const auto& i = c.inertia;
        Matrix3d j;   // NASTRAN: off-diagonal terms entered with their sign reversed (QRG CONM2)
        j << i[0], -i[1], -i[3], -i[1], i[2], -i[4], -i[3], -i[4], i[5];
        const Matrix3d jb = rot.transpose() * j * rot;
        Matrix3d sk;
        sk << 0, -off.z(), off.y(), off.z(), 0, -off.x(), -off.y(), off.x(), 0;
        Eigen::Matrix<double, 6, 6> mm;
        mm.topLeftCorner<3, 3>() = c.m * Matrix3d::Identity();
        mm.topRightCorner<3, 3>() = -c.m * sk;
        mm.bottomLeftCorner<3, 3>() = c.m * sk;
        mm.bottomRightCorner<3, 3>() = jb - c.m * sk * sk;
        a_.M.block<6, 6>(6 * index(c.grid), 6 * index(c.grid)) += mm;
    }

    void addConm1(const Conm1& c) {
        Eigen::Matrix<double, 6, 6> mm;
        int k = 0;
        for (int r = 0; r < 6; ++r)
            for (int q = 0; q <= r; ++q) mm(r, q) = mm(q, r) = c.m[k++];
        Eigen::Matrix<double, 6, 6> t = Eigen::Matrix<double, 6, 6>::Identity();
        if (c.cid) {
            const Matrix3d rot = axes(m_.coords.at(c.cid));
            t.topLeftCorner<3, 3>() = rot;
            t.bottomRightCorner<3, 3>() = rot;
        }
        a_.M.block<6, 6>(6 * index(c.grid), 6 * index(c.grid)) += t.transpose() * mm * t;
    }

    void addScalar(const Scalar& s) {
        const bool mass = s.type.rfind("CMASS", 0) == 0;
        const double v = s.hasValue ? s.value : (mass ? m_.pmass.at(s.pid) : m_.pelas.at(s.pid));
        MatrixXd& into = mass ? a_.M : a_.K;
        const int d1 = s.g1 ? 6 * index(s.g1) + s.c1 - 1 : -1, d2 = s.g2 ? 6 * index(s.g2) + s.c2 - 1 : -1;
        if (d1 >= 0) into(d1, d1) += v;
        if (d2 >= 0) into(d2, d2) += v;
        if (d1 >= 0 && d2 >= 0) { into(d1, d2) -= v; into(d2, d1) -= v; }
    }

    int index(int grid) const { return a_.gridIndex.at(grid); }

private:
    void material(int mid, double& E, double& G, double& rho) const {
        const Material& mat = m_.materials.at(mid);
        E = mat.e;
        G = mat.g;
        rho = mat.rho;
    }
    static Matrix3d axes(const Coord& c) {
        Matrix3d r;
        for (int i = 0; i < 3; ++i) r.row(i) = vec(c.axes[i]);
        return r;
    }
    void scatter(int ga, int gb, const Mat12& k, const Mat12& mass) {
        const int ia = 6 * index(ga), ib = 6 * index(gb);
        const int at[2] = {ia, ib};
        for (int p = 0; p < 2; ++p)
            for (int q = 0; q < 2; ++q) {
                a_.K.block<6, 6>(at[p], at[q]) += k.block<6, 6>(6 * p, 6 * q);
                a_.M.block<6, 6>(at[p], at[q]) += mass.block<6, 6>(6 * p, 6 * q);
            }
    }
    const Model& m_;
    Assembled& a_;
};

}  // namespace

Assembled assemble(const Model& m) {
    Assembled a;
    for (const auto& [id, g] : m.grids) {
        if (g.cd != 0)
            Fields(m.cards[g.card]).fail(5, "a displacement coordinate system (CD) is read but not used in the "
                                            "solution yet: leave CD blank (DOFs in basic)");
        a.gridIndex[id] = int(a.gridIds.size());
        a.gridIds.push_back(id);
    }
    const int n = 6 * int(a.gridIds.size());
    a.K = MatrixXd::Zero(n, n);
    a.M = MatrixXd::Zero(n, n);
    Assembler as(m, a);
    for (const auto& [id, e] : m.elements) as.addLine(e);
    for (const auto& [id, c] : m.conm2) as.addConm2(c);
    for (const auto& [id, c] : m.conm1) as.addConm1(c);
    for (const auto& [id, s] : m.scalars) as.addScalar(s);
    a.M *= m.wtmass();
    return a;
}

namespace {

// The SPC sets that apply: case control SPC (through SPCADD), else all of them.
std::set<int> activeSpcSets(const Model& m) {
    std::set<int> sets;
    if (!m.caseSpc) {
        for (const Spc& s : m.spcs) sets.insert(s.sid);
        return sets;
    }
    const auto add = m.spcadd.find(*m.caseSpc);
    if (add == m.spcadd.end()) sets.insert(*m.caseSpc);
    else sets.insert(add->second.begin(), add->second.end());
    return sets;
}

// Rigid elements in an order where each one's independent GRID is final
// (made dependent, if at all, by an element already processed): chains of
// RBE2/RBAR in any card order; a cycle is an error.
std::vector<const Rigid*> rigidOrder(const Model& m) {
    std::vector<const Rigid*> left, done;
    for (const auto& [id, r] : m.rigids) left.push_back(&r);
    while (!left.empty()) {
        std::vector<const Rigid*> next;
        for (const Rigid* r : left) {
            bool waits = false;
            for (const Rigid* o : left)
                if (o != r && std::find(o->dependent.begin(), o->dependent.end(), r->gn) != o->dependent.end())
                    waits = true;
            (waits ? next : done).push_back(r);
        }
        if (next.size() == left.size())
            Fields(m.cards[left.front()->card]).fail(1, "rigid elements make each other's GRIDs dependent in a cycle: "
                                                       "some GRID must stay independent");
        left = next;
    }
    return done;
}

// g-set → independent set: u_g = T u_n (rigid elements); columns of T are the independent DOFs.
MatrixXd rigidTransform(const Model& m, const Assembled& a, std::vector<bool>& dependent) {
    const int n = int(a.K.rows());
    dependent.assign(n, false);
    MatrixXd t = MatrixXd::Identity(n, n);
    for (const Rigid* rp : rigidOrder(m)) {
        const Rigid& r = *rp;
        const int gi = a.gridIndex.at(r.gn);
        const Vector3d xn = vec(m.grids.at(r.gn).basic);
        for (int g : r.dependent) {
            const int di = a.gridIndex.at(g);
            const Vector3d d = vec(m.grids.at(g).basic) - xn;
            // translation: u_d = u_n + θ_n × d ; rotation: θ_d = θ_n
            Eigen::Matrix<double, 6, 6> row = Eigen::Matrix<double, 6, 6>::Identity();
            row.topRightCorner<3, 3>() << 0, d.z(), -d.y(), -d.z(), 0, d.x(), d.y(), -d.x(), 0;
            for (char c : r.cm) {
                const int k = c - '1';
                t.row(6 * di + k).setZero();
                for (int q = 0; q < 6; ++q) t.row(6 * di + k) += row(k, q) * t.row(6 * gi + q);
                dependent[6 * di + k] = true;
            }
        }
    }
    return t;
}

}  // namespace

ModalSolution solveModes(const Model& m, const Assembled& a, int modes, bool keepRigid) {
    ModalSolution sol;
    const int n = int(a.K.rows());
    std::vector<bool> removed;
    const MatrixXd t = rigidTransform(m, a, removed);
    // Single-point constraints: PS and the active SPC sets.
    const std::set<int> sets = activeSpcSets(m);
    auto constrain = [&](int grid, const std::string& comps) {
        const auto it = a.gridIndex.find(grid);
        if (it == a.gridIndex.end()) return;
        for (char c : comps) removed[6 * it->second + (c - '1')] = true;
    };
    for (const auto& [id, g] : m.grids) constrain(id, g.ps);
    for (const Spc& s : m.spcs)
        if (sets.count(s.sid)) constrain(s.grid, s.components);
    std::vector<int> keep;
    for (int i = 0; i < n; ++i)
        if (!removed[i]) keep.push_back(i);
    MatrixXd tk(n, keep.size());
    for (size_t j = 0; j < keep.size(); ++j) tk.col(j) = t.col(keep[j]);
    MatrixXd K = tk.transpose() * a.K * tk, M = tk.transpose() * a.M * tk;
    // AUTOSPC: DOFs without stiffness (a zero row) and without mass are constrained;
    // with mass and no stiffness they would be a spurious zero mode.
    const double kscale = K.cwiseAbs().maxCoeff() > 0 ? K.cwiseAbs().maxCoeff() : 1.0;
    std::vector<int> live;
    for (int i = 0; i < int(K.rows()); ++i) {
        if (K.row(i).cwiseAbs().maxCoeff() > 1e-12 * kscale || !m.autospc()) live.push_back(i);
        else ++sol.autospcDofs;
    }
    MatrixXd basis(n, live.size());
    MatrixXd Kl(live.size(), live.size()), Ml(live.size(), live.size());
    for (size_t j = 0; j < live.size(); ++j) {
        basis.col(j) = tk.col(live[j]);
        for (size_t i = 0; i < live.size(); ++i) {
            Kl(i, j) = K(live[i], live[j]);
            Ml(i, j) = M(live[i], live[j]);
        }
    }
    // Massless DOFs (a zero mass row) condensed statically.
    const double mscale = Ml.size() && Ml.cwiseAbs().maxCoeff() > 0 ? Ml.cwiseAbs().maxCoeff() : 1.0;
    std::vector<int> ma, mo;
    for (int i = 0; i < int(Ml.rows()); ++i) (Ml.row(i).cwiseAbs().maxCoeff() > 1e-14 * mscale ? ma : mo).push_back(i);
    sol.massless = int(mo.size());
    if (ma.empty()) throw SolveError("the model has no mass (give MAT1 RHO, CONM2 or CMASS): no modes");
    auto sub = [](const MatrixXd& x, const std::vector<int>& r, const std::vector<int>& c) {
        MatrixXd y(r.size(), c.size());
        for (size_t i = 0; i < r.size(); ++i)
            for (size_t j = 0; j < c.size(); ++j) y(i, j) = x(r[i], c[j]);
        return y;
    };
    MatrixXd recover = MatrixXd::Zero(Ml.rows(), ma.size());   // DOFs (live) from the a-set
    for (size_t i = 0; i < ma.size(); ++i) recover(ma[i], i) = 1;
    MatrixXd Kaa = sub(Kl, ma, ma), Maa = sub(Ml, ma, ma);
    if (!mo.empty()) {
        const MatrixXd Koo = sub(Kl, mo, mo), Koa = sub(Kl, mo, ma);
        // Pseudo-inverse: a combination of massless DOFs without stiffness (the spin of a
        // straight lumped-mass bar about its axis) carries no energy and is dropped.
        const Eigen::SelfAdjointEigenSolver<MatrixXd> eo(Koo);
        const Eigen::VectorXd d = eo.eigenvalues();
        const double dmax = std::max(d.cwiseAbs().maxCoeff(), 1e-300);
        Eigen::VectorXd inv = Eigen::VectorXd::Zero(d.size());
        for (int i = 0; i < d.size(); ++i) {
            if (d(i) < -1e-10 * dmax)
                throw SolveError("the stiffness matrix is not positive (check the material and section values)");
            if (d(i) > 1e-12 * dmax) inv(i) = 1 / d(i);
            else ++sol.masslessMechanisms;
        }
        const MatrixXd g = -(eo.eigenvectors() * inv.asDiagonal() * eo.eigenvectors().transpose()) * Koa;
        Kaa += Koa.transpose() * g;
        for (size_t i = 0; i < mo.size(); ++i) recover.row(mo[i]) = g.row(i);
    }
    const Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXd> es(Kaa, Maa);
    if (es.info() != Eigen::Success)
        throw SolveError("the eigen solution failed (the mass matrix is not positive definite: check negative masses)");
    const Eigen::VectorXd lam = es.eigenvalues();
    const double top = std::max(std::abs(lam.maxCoeff()), 1e-300);
    int wanted = modes;
    if (wanted <= 0 && m.caseMethod && m.eigen.count(*m.caseMethod)) wanted = m.eigen.at(*m.caseMethod).nd;
    if (wanted <= 0) wanted = int(lam.size());
    for (int i = 0; i < lam.size(); ++i) {
        const bool rigid = std::abs(lam(i)) <= 1e-11 * top;   // rounding of λ is about 1e-16 of the top
        if (!rigid && lam(i) < 0)
            throw SolveError(fmt::format("a negative eigenvalue ({:.6g}): the stiffness is not positive (check the "
                                         "material and section values)", lam(i)));
        if (rigid) {
            ++sol.rigidModes;
            if (!keepRigid) continue;
        }
        if (int(sol.eigenvalues.size()) >= wanted) continue;
        sol.eigenvalues.push_back(rigid ? 0.0 : lam(i));
        const Eigen::VectorXd phi = basis * (recover * es.eigenvectors().col(i));
        sol.shapes.conservativeResize(n, sol.shapes.cols() + 1);
        sol.shapes.col(sol.shapes.cols() - 1) = phi / std::sqrt(phi.dot(a.M * phi));
    }
    if (sol.rigidModes > 0 && !keepRigid)
        throw SolveError(fmt::format("the structure has {} rigid-body mode(s) (it is free or partly free): constrain it "
                                     "with SPC cards (and case control SPC =) or give --keep-rigid", sol.rigidModes));
    return sol;
}

}  // namespace tt::nastran
