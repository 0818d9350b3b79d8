// Linearization about the state at TLIN (paper Eqs. 33–39, spec §7–8): central
// differences (the three-point Lagrange fit) of the plant's right-hand side and
// sensor outputs, perturbation h_j = DELTA·max(1, |x_j0|).
#pragma once
#include <complex>
#include <string>
#include <vector>
#include <Eigen/Dense>
#include "model/spec.hpp"
#include "sim/simulate.hpp"

namespace tt {

struct LinearModel {
    double tlin = 0, delta = 1e-6;
    LinearMode mode = LinearMode::Open;
    // Linear state: coordinates z (DOF order; SPHERE: three small angles), speeds x,
    // then the other states (HYDR lags, IGYRO integrals, CLOSED: controller states).
    std::vector<std::string> stateNames, inputNames, outputNames;
    int nz = 0, nx = 0, nother = 0;
    // Paper form: δẋ = Ap δx + Bp δz + Cp δu, δr = Dp δx + Ep δz + Fp δu.
    Eigen::MatrixXd Ap, Bp, Cp, Dp, Ep, Fp;
    // Assembled first-order model ẋ = A x + B u, y = C x + D u over all states.
    Eigen::MatrixXd A, B, C, D;
    double truncationError = 0;   // max |J(h) − J(h/2)| / max(1, max |J|)
    std::string failure;          // non-empty when it could not be computed
};

// Linearizes `plant` at (t, y) with its SimModel's LINEAR settings, on a copy
// of it (inputs set for the LINEAR mode there): `plant` is left as it was.
LinearModel linearize(const Plant& plant, double t, const std::vector<double>& y);

// Frequency response G(j2πf) = C (j2πf I − A)⁻¹ B + D of one input/output pair.
struct FreqResponse {
    std::string input, output;
    std::vector<double> freq;                 // Hz
    std::vector<std::complex<double>> value;
};
std::vector<FreqResponse> frequencyResponses(const ModelSpec& spec, const LinearModel& lm);

// An eigenvalue whose magnitude is at most this fraction of the largest one is a
// rigid-body mode in the .lin table: the central differences (relative error
// about 1e-10) leave a zero eigenvalue, and the ±sqrt of that error for a double
// one, well below it, and no damping ratio is printed for it.
inline constexpr double kRigidEigenvalue = 1e-4;

// PREFIX.lin text: every matrix as a labelled table, eigenvalues sorted by
// frequency with natural frequency (Hz), damping ratio and dominant states,
// and the FREQRESP tables.
std::string linText(const LinearModel& lm, const std::string& title, const std::vector<FreqResponse>& fr = {});
// PREFIX.m: Octave/MATLAB script with A, B, C, D and the name cell arrays.
std::string mText(const LinearModel& lm, const std::string& title);

}  // namespace tt
