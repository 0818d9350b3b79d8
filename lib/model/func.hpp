// Function generators of FUNC cards (../shared/spec/deck.md §5): value and exact
// first and second time derivatives, plus the breakpoints where the integrator
// must stop and restart. Built once from a FuncSpec; evaluation allocates nothing.
#pragma once
#include <vector>
#include "model/spec.hpp"

namespace tt {

struct FuncEval {
    double v = 0, dv = 0, ddv = 0;   // f(t), f'(t), f''(t)
};

// A time at which the function or one of its first derivatives may jump.
struct FuncBreak {
    double t = 0;
    int order = 0;   // lowest derivative order that jumps there (0 value, 1 rate,
                     // 2 acceleration, 3 only higher derivatives)
};

// TABLE has no T0: before its first knot it holds the first value, after the
// last knot the last value.
// One FUNC card, evaluated: `Func f(spec); FuncEval e = f.eval(t);`.
class Func {
public:
    // Which one-sided limit eval returns at a breakpoint.
    enum class Side { Right, Left };

    Func() = default;
    explicit Func(const FuncSpec& spec);

    int id() const { return id_; }
    FuncType type() const { return type_; }

    // Value and derivatives at t. At a breakpoint the default is the right limit
    // (PULSE is AMP on [T0, T0+WIDTH), STEP is AMP at T0); Side::Left gives the
    // limit from below, for an integrator stage that ends exactly on a breakpoint.
    FuncEval eval(double t, Side side = Side::Right) const;

    // Sorted times in the closed interval [t0, tf] where the function or a
    // derivative is discontinuous: T0, T0+WIDTH, T0+DURATION, every TABLE knot.
    // CONST has none.
    std::vector<double> breakpoints(double t0, double tf) const;

    // The same times with the order of the jump (from comparing both one-sided
    // limits); the validator uses it for HPRESC (POS needs order >= 2, RATE >= 1).
    std::vector<FuncBreak> discontinuities(double t0, double tf) const;

private:
    FuncEval evalTable(double t, Side side) const;

    int id_ = 0;
    FuncType type_ = FuncType::Const;
    double value_ = 0, t0_ = 0, amp_ = 0, slope_ = 0, omega_ = 0, phase_ = 0;
    double width_ = 0, duration_ = 0;
    // TABLE: knots, values and the natural spline's second derivatives M_i.
    std::vector<double> kt_, kv_, km_;
};

// Natural cubic spline second derivatives M_i at the knots (M_0 = M_{n-1} = 0),
// from the tridiagonal system h_{i-1} M_{i-1} + 2(h_{i-1}+h_i) M_i + h_i M_{i+1}
// = 6 (Δ_i − Δ_{i-1}), Δ_i = (v_{i+1}−v_i)/h_i. Two points give M = 0 (linear).
std::vector<double> naturalSplineM(const std::vector<double>& t, const std::vector<double>& v);

using FuncGen = Func;   // the name used in the first drafts

}  // namespace tt
