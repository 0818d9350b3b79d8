// State-space quadruples (A, B, C, D) of controller blocks, with the names of
// their states, inputs and outputs, and the realizations of TF/ZTF/SS/SUM cards.
// Paper Eqs. (31)–(32): ẋ = A x + B u, r = C x + D u (discrete: x_{k+1} = …).
#pragma once
#include <complex>
#include <string>
#include <vector>
#include <Eigen/Dense>
#include "util/diagnostics.hpp"
#include "model/spec.hpp"

namespace tt {

struct Quad {
    Eigen::MatrixXd A, B, C, D;
    std::vector<std::string> stateNames, inputNames, outputNames;
    int nx() const { return static_cast<int>(A.rows()); }
    int nu() const { return static_cast<int>(B.cols()); }
    int ny() const { return static_cast<int>(C.rows()); }
    // Empty quadruple of the given sizes (all zeros).
    static Quad zeros(int nx, int nu, int ny);
};

// TF and ZTF realization, controllable canonical form. With the denominator
// normalized by its leading coefficient, s^n + α1 s^{n-1} + … + αn, and the
// numerator padded to degree n, β0 s^n + … + βn:
//   ẋ_j = x_{j+1} (j < n),  ẋ_n = −αn x_1 − … − α1 x_n + u,
//   y = Σ_i (β_i − β0 α_i) x_{n+1-i} + β0 u,
// so X1 = U/den(s) and X_j = s^{j-1} X1 (z in place of s for ZTF). D = β0 is
// b0/a0 when NNUM = NDEN, else 0. States are named C<id>.X1 … C<id>.Xn.
// Coefficient errors (counts, leading zero, NNUM > NDEN) go to diags.
Quad realizeTF(const TFSpec& tf, Diagnostics& diags);

// SS card: A, B, C, D row by row as given; sizes checked against NX, NU, NY.
Quad realizeSS(const SSSpec& ss, Diagnostics& diags);

// SUM: one input (the sum of everything connected into it), one output, D = [1].
Quad realizeSum(int id);

// Transfer matrix C (sI − A)⁻¹ B + D at the complex point s (for tests and the
// listing; allocates).
Eigen::MatrixXcd transferAt(const Quad& q, std::complex<double> s);

// Listing text: title line, then A, B, C, D with row and column names; rows of
// A and B are labelled dX (continuous) or X(k+1) (discrete).
std::string formatQuad(const Quad& q, const std::string& title, bool discrete = false);

}  // namespace tt
