#include "lin/linearize.hpp"
#include <algorithm>
#include <cmath>
#include <complex>
#include <fmt/format.h>
#include "util/format.hpp"

namespace tt {

namespace {

// How one linear state maps onto the nonlinear state vector y.
struct LinState {
    enum Kind { Coord, SphereAngle, Speed, Other } kind = Coord;
    int index = 0;   // y index (Coord, Speed, Other); body index (SphereAngle)
    int axis = 0;    // SphereAngle: 0..2
    std::string name;
};

Eigen::Vector4d quatMul(const Eigen::Vector4d& a, const Eigen::Vector4d& b) {
    const Vector3d av = a.tail<3>(), bv = b.tail<3>();
    Eigen::Vector4d r;
    r(0) = a(0) * b(0) - av.dot(bv);
    r.tail<3>() = a(0) * bv + b(0) * av + av.cross(bv);
    return r;
}

std::vector<LinState> linearStates(const Model& m, const Plant& plant, LinearMode mode) {
    std::vector<LinState> s;
    const StateLayout& L = plant.layout();
    // coordinates in DOF order (prescribed ones are functions of time, not states)
    for (size_t k = 0; k < m.bodies.size(); ++k) {
        const Body& b = m.bodies[k];
        int i = 1;
        for (const std::vector<HingeDof>* dofs : {&b.rot, &b.tran})
            for (const HingeDof& d : *dofs) {
                const std::string name = fmt::format("H{}.Q{}", b.id, i++);
                if (d.u < 0) continue;
                if (b.hingeType == HingeType::Sphere && d.rotation)
                    s.push_back({LinState::SphereAngle, static_cast<int>(k), i - 2, name});
                else s.push_back({LinState::Coord, d.q, 0, name});
            }
        for (int l = 0; l < b.nmodes; ++l) s.push_back({LinState::Coord, b.etaQ + l, 0, fmt::format("E{}.{}", b.id, l + 1)});
    }
    for (int i = 0; i < m.ns; ++i) s.push_back({LinState::Speed, L.nq + i, 0, m.speedNames[i]});
    for (int i = 0; i < L.nDev; ++i) s.push_back({LinState::Other, L.iDev + i, 0, plant.devices().stateNames[i]});
    if (mode == LinearMode::Closed)
        for (int i = 0; i < L.nCtrl; ++i) s.push_back({LinState::Other, L.iCtrl + i, 0, plant.controllerStateNames()[i]});
    return s;
}

// y0 with the linear state perturbed by dx (and nothing else).
void perturb(const Model& m, const std::vector<LinState>& ls, const std::vector<double>& y0, int j, double h,
             std::vector<double>& y) {
    y = y0;
    const LinState& s = ls[j];
    if (s.kind != LinState::SphereAngle) {
        y[s.index] += h;
        return;
    }
    // C_P,b = C_P,b0 R(δθ): quaternion E0 ⊗ q(δθ), δθ about b_k's axes
    const int q0 = m.bodies[s.index].qSphere;
    Eigen::Vector4d e(y0[q0], y0[q0 + 1], y0[q0 + 2], y0[q0 + 3]);
    e.normalize();
    Eigen::Vector4d dq(std::cos(h / 2), 0, 0, 0);
    dq(1 + s.axis) = std::sin(h / 2);
    const Eigen::Vector4d r = quatMul(e, dq);
    for (int c = 0; c < 4; ++c) y[q0 + c] = r(c);
}

struct Evaluator {
    const Model& m;
    Plant& plant;
    const std::vector<LinState>& ls;
    double t;
    std::vector<double> dydt;
    bool ok = true;
    // Derivatives of the non-sphere linear states and the sensor outputs at y.
    void at(const std::vector<double>& y, Eigen::VectorXd& f, Eigen::VectorXd& r) {
        if (!plant.rhs(t, y.data(), dydt.data())) ok = false;
        for (size_t i = 0; i < ls.size(); ++i) f(i) = ls[i].kind == LinState::SphereAngle ? 0.0 : dydt[ls[i].index];
        for (size_t i = 0; i < plant.sensorOutputs().size(); ++i) r(i) = plant.sensorOutputs()[i];
    }
};

// Jacobians [∂f/∂x ∂f/∂u] and [∂r/∂x ∂r/∂u] by central differences with scale `scale`.
void jacobians(Evaluator& ev, const std::vector<double>& y0, const std::vector<double>& u0, double delta,
               Eigen::MatrixXd& J, Eigen::MatrixXd& Jr) {
    const int n = static_cast<int>(ev.ls.size()), m = static_cast<int>(u0.size());
    const int p = static_cast<int>(ev.plant.sensorOutputs().size());
    J = Eigen::MatrixXd::Zero(n, n + m);
    Jr = Eigen::MatrixXd::Zero(p, n + m);
    Eigen::VectorXd fp(n), fm(n), rp(p), rm(p);
    std::vector<double> y;
    for (int j = 0; j < n; ++j) {
        const double x0 = ev.ls[j].kind == LinState::SphereAngle ? 0.0 : y0[ev.ls[j].index];
        const double h = delta * std::max(1.0, std::abs(x0));
        perturb(ev.m, ev.ls, y0, j, h, y);
        ev.at(y, fp, rp);
        perturb(ev.m, ev.ls, y0, j, -h, y);
        ev.at(y, fm, rm);
        J.col(j) = (fp - fm) / (2 * h);
        Jr.col(j) = (rp - rm) / (2 * h);
    }
    for (int j = 0; j < m; ++j) {
        const double h = delta * std::max(1.0, std::abs(u0[j]));
        ev.plant.commandInput = u0;
        ev.plant.commandInput[j] += h;
        ev.at(y0, fp, rp);
        ev.plant.commandInput[j] = u0[j] - h;
        ev.at(y0, fm, rm);
        ev.plant.commandInput = u0;
        J.col(n + j) = (fp - fm) / (2 * h);
        Jr.col(n + j) = (rp - rm) / (2 * h);
    }
}

}  // namespace

LinearModel linearize(const Plant& live, double t, const std::vector<double>& y0) {
    // Its own copy: the perturbed evaluations, the input switches and a failure
    // stay in it, and the live run goes on from exactly where it was.
    Plant plant = live;
    LinearModel lm;
    const Model& m = plant.model();
    if (const std::optional<LinearSpec>& linear = plant.simModel().linear) {
        lm.delta = linear->delta;
        lm.mode = linear->mode;
    }
    lm.tlin = t;
    const std::vector<LinState> ls = linearStates(m, plant, lm.mode);
    for (const LinState& s : ls) {
        lm.stateNames.push_back(s.name);
        if (s.kind == LinState::Coord || s.kind == LinState::SphereAngle) ++lm.nz;
        else if (s.kind == LinState::Speed) ++lm.nx;
        else ++lm.nother;
    }
    const Devices& dev = plant.devices();
    for (const ActuatorDef& a : dev.actuators) lm.inputNames.push_back(fmt::format("A{}", a.id));
    for (const SensorDef& s : dev.sensors) lm.outputNames.push_back(fmt::format("S{}", s.id));

    // Nominal inputs: OPEN: the commands at TLIN (0 without a controller); CLOSED: no disturbance.
    plant.side = FuncGen::Side::Right;
    plant.evaluate(t, y0.data());
    std::vector<double> u0(dev.actuators.size(), 0.0);
    plant.inputMode = lm.mode == LinearMode::Open ? Plant::InputMode::Open : Plant::InputMode::Closed;
    plant.setUnsaturated(true);
    plant.commandInput = u0;
    Evaluator ev{m, plant, ls, t, std::vector<double>(plant.layout().n), true};
    Eigen::MatrixXd J, Jr, J2, Jr2;
    jacobians(ev, y0, u0, lm.delta, J, Jr);
    jacobians(ev, y0, u0, lm.delta / 2, J2, Jr2);
    if (!ev.ok || !J.allFinite() || !Jr.allFinite())
        lm.failure = fmt::format("{} (DELTA = {:g}: a smaller DELTA keeps the perturbed states nearer the nominal one)",
                                 plant.failure.empty() ? "the right-hand side is not finite near the nominal state"
                                                       : "a perturbed evaluation failed: " + plant.failure,
                                 lm.delta);
    if (!lm.failure.empty()) return lm;
    const double scale = std::max({1.0, J.cwiseAbs().maxCoeff(), Jr.size() ? Jr.cwiseAbs().maxCoeff() : 0.0});
    lm.truncationError = std::max((J - J2).cwiseAbs().maxCoeff(), Jr.size() ? (Jr - Jr2).cwiseAbs().maxCoeff() : 0.0) / scale;

    // SPHERE angle rows: δθ̇ = δω − ω₀ × δθ (spec §8).
    const int n = static_cast<int>(ls.size());
    for (int i = 0; i < n; ++i) {
        if (ls[i].kind != LinState::SphereAngle) continue;
        const Body& b = m.bodies[ls[i].index];
        const Vector3d w0(y0[plant.layout().nq + b.rot[0].u], y0[plant.layout().nq + b.rot[1].u],
                          y0[plant.layout().nq + b.rot[2].u]);
        J.row(i).setZero();
        const Matrix3d wx = skew(w0);
        for (int j = 0; j < n; ++j) {
            if (ls[j].kind == LinState::SphereAngle && ls[j].index == ls[i].index) J(i, j) = -wx(ls[i].axis, ls[j].axis);
            if (ls[j].kind == LinState::Speed && ls[j].index == plant.layout().nq + b.rot[ls[i].axis].u) J(i, j) = 1;
        }
    }
    const int nu = static_cast<int>(u0.size());
    lm.A = J.leftCols(n);
    lm.B = J.rightCols(nu);
    lm.C = Jr.leftCols(n);
    lm.D = Jr.rightCols(nu);
    // paper blocks: speeds rows; columns speeds (x), coordinates (z), inputs (u)
    lm.Ap = lm.A.block(lm.nz, lm.nz, lm.nx, lm.nx);
    lm.Bp = lm.A.block(lm.nz, 0, lm.nx, lm.nz);
    lm.Cp = lm.B.middleRows(lm.nz, lm.nx);
    lm.Dp = lm.C.middleCols(lm.nz, lm.nx);
    lm.Ep = lm.C.leftCols(lm.nz);
    lm.Fp = lm.D;
    return lm;
}

namespace {

std::string table(const std::string& title, const Eigen::MatrixXd& M, const std::vector<std::string>& rows,
                  const std::vector<std::string>& cols) {
    std::string s = fmt::format("{} ({} x {})\n", title, M.rows(), M.cols());
    if (M.rows() == 0 || M.cols() == 0) return s + "  (empty)\n\n";
    const int per = 5;
    for (int c0 = 0; c0 < M.cols(); c0 += per) {
        const int c1 = std::min<int>(M.cols(), c0 + per);
        s += fmt::format("{:>12}", "");
        for (int c = c0; c < c1; ++c) s += fmt::format("{:>14}", cols[c]);
        s += "\n";
        for (int r = 0; r < M.rows(); ++r) {
            s += fmt::format("{:>12}", rows[r]);
            for (int c = c0; c < c1; ++c) s += fmt::format("{:>14.6e}", M(r, c));
            s += "\n";
        }
    }
    return s + "\n";
}

std::vector<std::string> slice(const std::vector<std::string>& v, int from, int count) {
    return std::vector<std::string>(v.begin() + from, v.begin() + from + count);
}

}  // namespace

std::vector<FreqResponse> frequencyResponses(const ModelSpec& spec, const LinearModel& lm) {
    std::vector<FreqResponse> out;
    for (const FreqRespSpec& f : spec.freqresp) {
        FreqResponse r;
        r.input = fmt::format("A{}", f.input.id);
        r.output = fmt::format("S{}", f.output.id);
        const auto in = std::find(lm.inputNames.begin(), lm.inputNames.end(), r.input);
        const auto ou = std::find(lm.outputNames.begin(), lm.outputNames.end(), r.output);
        if (in == lm.inputNames.end() || ou == lm.outputNames.end() || !lm.failure.empty()) continue;
        const int j = static_cast<int>(in - lm.inputNames.begin()), i = static_cast<int>(ou - lm.outputNames.begin());
        const int n = static_cast<int>(lm.A.rows());
        const Eigen::MatrixXcd A = lm.A.cast<std::complex<double>>();
        const Eigen::VectorXcd b = lm.B.col(j).cast<std::complex<double>>();
        for (int k = 0; k < f.npts; ++k) {
            // log-spaced from FMIN to FMAX
            const double hz = f.fmin * std::pow(f.fmax / f.fmin, static_cast<double>(k) / (f.npts - 1));
            const std::complex<double> s(0, 2 * M_PI * hz);
            std::complex<double> g = lm.D(i, j);
            if (n > 0) {
                const Eigen::MatrixXcd sI_A = s * Eigen::MatrixXcd::Identity(n, n) - A;
                const Eigen::VectorXcd x = sI_A.partialPivLu().solve(b);
                g += (lm.C.row(i).cast<std::complex<double>>() * x)(0);
            }
            r.freq.push_back(hz);
            r.value.push_back(g);
        }
        out.push_back(std::move(r));
    }
    return out;
}

std::string linText(const LinearModel& lm, const std::string& title, const std::vector<FreqResponse>& fr) {
    std::string s = fmt::format("TREETOPS linear model  {}\n", title);
    s += fmt::format("linearized at t = {} ({} loop), relative perturbation DELTA = {}\n", formatReal(lm.tlin),
                     lm.mode == LinearMode::Open ? "OPEN" : "CLOSED", formatReal(lm.delta));
    if (!lm.failure.empty()) return s + "LINEARIZATION FAILED: " + lm.failure + "\n";
    s += fmt::format("truncation error estimate (DELTA vs DELTA/2): {:.3e}\n", lm.truncationError);
    s += fmt::format("states: {} coordinates, {} speeds, {} other; {} inputs, {} outputs\n\n", lm.nz, lm.nx, lm.nother,
                     lm.inputNames.size(), lm.outputNames.size());
    const std::vector<std::string> z = slice(lm.stateNames, 0, lm.nz), x = slice(lm.stateNames, lm.nz, lm.nx);
    s += "Paper form (Eqs. 36-37): dx' = Ap dx + Bp dz + Cp du, dr = Dp dx + Ep dz + Fp du\n\n";
    s += table("Ap = df_x/dx_p", lm.Ap, x, x);
    s += table("Bp = df_x/dz_p", lm.Bp, x, z);
    s += table("Cp = df_x/du_p", lm.Cp, x, lm.inputNames);
    s += table("Dp = df_r/dx_p", lm.Dp, lm.outputNames, x);
    s += table("Ep = df_r/dz_p", lm.Ep, lm.outputNames, z);
    s += table("Fp = df_r/du_p", lm.Fp, lm.outputNames, lm.inputNames);
    s += "First-order form: x' = A x + B u, y = C x + D u\n\n";
    s += table("A", lm.A, lm.stateNames, lm.stateNames);
    s += table("B", lm.B, lm.stateNames, lm.inputNames);
    s += table("C", lm.C, lm.outputNames, lm.stateNames);
    s += table("D", lm.D, lm.outputNames, lm.inputNames);
    // Eigenvalues sorted by frequency.
    if (lm.A.rows() > 0) {
        Eigen::EigenSolver<Eigen::MatrixXd> es(lm.A);
        struct Ev {
            std::complex<double> l;
            Eigen::VectorXcd v;
        };
        std::vector<Ev> evs;
        for (int i = 0; i < lm.A.rows(); ++i) evs.push_back({es.eigenvalues()(i), es.eigenvectors().col(i)});
        std::sort(evs.begin(), evs.end(), [](const Ev& a, const Ev& b) {
            if (std::abs(a.l) != std::abs(b.l)) return std::abs(a.l) < std::abs(b.l);
            return a.l.imag() < b.l.imag();
        });
        // rigid-body (free) modes: |λ| at most kRigidEigenvalue of the largest |λ|; the
        // differences leave them at round-off size, where a damping ratio is noise
        const double largest = std::abs(evs.back().l);
        s += "Eigenvalues (sorted by frequency; \"rigid\": a rigid-body mode, |lambda| <= "
             + fmt::format("{:g}", kRigidEigenvalue) + " x the largest |lambda|)\n";
        s += fmt::format("{:>4}{:>15}{:>15}{:>13}{:>11}  {}\n", "#", "real", "imag", "freq (Hz)", "damping", "dominant states");
        for (size_t i = 0; i < evs.size(); ++i) {
            const double wn = std::abs(evs[i].l);
            const bool rigid = wn <= kRigidEigenvalue * largest;
            const double zeta = wn > 0 ? -evs[i].l.real() / wn : 0.0;
            std::vector<int> idx(evs[i].v.size());
            for (size_t k = 0; k < idx.size(); ++k) idx[k] = static_cast<int>(k);
            std::sort(idx.begin(), idx.end(), [&](int a, int b) { return std::abs(evs[i].v(a)) > std::abs(evs[i].v(b)); });
            std::string dom;
            for (size_t k = 0; k < std::min<size_t>(3, idx.size()); ++k) dom += (k ? " " : "") + lm.stateNames[idx[k]];
            if (rigid)
                s += fmt::format("{:>4}{:>15.6e}{:>15.6e}{:>13}{:>11}  {}\n", i + 1, evs[i].l.real(), evs[i].l.imag(), 0,
                                 "rigid", dom);
            else
                s += fmt::format("{:>4}{:>15.6e}{:>15.6e}{:>13.6g}{:>11.4g}  {}\n", i + 1, evs[i].l.real(),
                                 evs[i].l.imag(), wn / (2 * M_PI), zeta, dom);
        }
    }
    for (const FreqResponse& r : fr) {
        s += fmt::format("\nFrequency response {} -> {} (G = C (sI - A)^-1 B + D, s = j 2 pi f)\n", r.input, r.output);
        s += fmt::format("{:>14}{:>16}{:>12}{:>12}{:>16}{:>16}\n", "freq (Hz)", "magnitude", "dB", "phase deg", "real", "imag");
        for (size_t k = 0; k < r.freq.size(); ++k) {
            const double mag = std::abs(r.value[k]);
            s += fmt::format("{:>14.6e}{:>16.6e}{:>12.4f}{:>12.4f}{:>16.6e}{:>16.6e}\n", r.freq[k], mag,
                             20 * std::log10(mag), std::arg(r.value[k]) * 180 / M_PI, r.value[k].real(), r.value[k].imag());
        }
    }
    return s;
}

namespace {

std::string literal(const Eigen::MatrixXd& M) {
    std::string s = "[";
    for (int r = 0; r < M.rows(); ++r) {
        for (int c = 0; c < M.cols(); ++c) s += (c ? " " : "") + formatReal(M(r, c));
        s += r + 1 < M.rows() ? ";\n     " : "";
    }
    return s + "]";
}

std::string cells(const std::vector<std::string>& v) {
    std::string s = "{";
    for (size_t i = 0; i < v.size(); ++i) s += (i ? "; '" : "'") + v[i] + "'";
    return s + "}";
}

}  // namespace

std::string mText(const LinearModel& lm, const std::string& title) {
    std::string s = fmt::format("% TREETOPS linear model: {}\n% linearized at t = {} ({} loop)\n", title,
                                formatReal(lm.tlin), lm.mode == LinearMode::Open ? "OPEN" : "CLOSED");
    auto mat = [&](const char* name, const Eigen::MatrixXd& M) {
        if (M.rows() == 0 || M.cols() == 0) return fmt::format("{} = zeros({}, {});\n", name, M.rows(), M.cols());
        return fmt::format("{} = {};\n", name, literal(M));
    };
    s += mat("A", lm.A) + mat("B", lm.B) + mat("C", lm.C) + mat("D", lm.D);
    s += "StateName = " + cells(lm.stateNames) + ";\n";
    s += "InputName = " + cells(lm.inputNames) + ";\n";
    s += "OutputName = " + cells(lm.outputNames) + ";\n";
    return s;
}

}  // namespace tt
