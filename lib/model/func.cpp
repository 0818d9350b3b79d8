// Function generators (deck.md §5). Every type but CONST is 0 before T0.
#include "model/func.hpp"
#include <algorithm>
#include <cmath>
#include <numbers>

namespace tt {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// True when t lies past the breakpoint b, taking the side into account: the
// right limit counts b itself as past, the left limit does not.
bool past(double t, double b, Func::Side side) {
    return side == Func::Side::Right ? t >= b : t > b;
}
}  // namespace

std::vector<double> naturalSplineM(const std::vector<double>& t, const std::vector<double>& v) {
    const size_t n = t.size();
    std::vector<double> m(n, 0.0);
    if (n < 3) return m;
    // Thomas algorithm on the interior unknowns M_1 … M_{n-2}.
    const size_t k = n - 2;
    std::vector<double> diag(k), upper(k), rhs(k);
    for (size_t j = 0; j < k; ++j) {
        const size_t i = j + 1;
        const double h0 = t[i] - t[i - 1], h1 = t[i + 1] - t[i];
        diag[j] = 2.0 * (h0 + h1);
        upper[j] = h1;
        rhs[j] = 6.0 * ((v[i + 1] - v[i]) / h1 - (v[i] - v[i - 1]) / h0);
    }
    for (size_t j = 1; j < k; ++j) {
        const double lower = t[j + 1] - t[j];   // row j (knot i = j+1) has h_{i-1} below the diagonal
        const double w = lower / diag[j - 1];
        diag[j] -= w * upper[j - 1];
        rhs[j] -= w * rhs[j - 1];
    }
    m[k] = rhs[k - 1] / diag[k - 1];
    for (size_t j = k - 1; j-- > 0;) m[j + 1] = (rhs[j] - upper[j] * m[j + 2]) / diag[j];
    return m;
}

Func::Func(const FuncSpec& s)
    : id_(s.id), type_(s.type), value_(s.value), t0_(s.t0), amp_(s.amp), slope_(s.slope),
      omega_(kTwoPi * s.freq), phase_(s.phase), width_(s.width), duration_(s.duration) {
    if (type_ == FuncType::Table) {
        kt_ = s.tableT;
        kv_ = s.tableV;
        km_ = naturalSplineM(kt_, kv_);
    }
}

FuncEval Func::evalTable(double t, Side side) const {
    const size_t n = kt_.size();
    if (n == 0) return {};
    if (n == 1 || !past(t, kt_.front(), side)) return {kv_.front(), 0, 0};
    if (past(t, kt_.back(), side)) return {kv_.back(), 0, 0};
    // Interval i with t_i <= t < t_{i+1} (right) or t_i < t <= t_{i+1} (left).
    const auto it = side == Side::Right ? std::upper_bound(kt_.begin(), kt_.end(), t)
                                        : std::lower_bound(kt_.begin(), kt_.end(), t);
    size_t i = static_cast<size_t>(it - kt_.begin());
    i = std::clamp<size_t>(i, 1, n - 1) - 1;
    const double h = kt_[i + 1] - kt_[i], a = t - kt_[i], b = kt_[i + 1] - t;
    const double mi = km_[i], mj = km_[i + 1], yi = kv_[i], yj = kv_[i + 1];
    // Natural cubic spline on [t_i, t_{i+1}] in second-derivative form.
    FuncEval e;
    e.v = mi * b * b * b / (6 * h) + mj * a * a * a / (6 * h) + (yi - mi * h * h / 6) * b / h +
          (yj - mj * h * h / 6) * a / h;
    e.dv = -mi * b * b / (2 * h) + mj * a * a / (2 * h) + (yj - yi) / h - (mj - mi) * h / 6;
    e.ddv = mi * b / h + mj * a / h;
    return e;
}

FuncEval Func::eval(double t, Side side) const {
    if (type_ == FuncType::Const) return {value_, 0, 0};
    if (type_ == FuncType::Table) return evalTable(t, side);
    if (!past(t, t0_, side)) return {};
    const double dt = t - t0_;
    switch (type_) {
    case FuncType::Step:
        return {amp_, 0, 0};
    case FuncType::Ramp:
        return {slope_ * dt, slope_, 0};
    case FuncType::Sine: {
        const double th = omega_ * dt + phase_;
        return {amp_ * std::sin(th), amp_ * omega_ * std::cos(th), -amp_ * omega_ * omega_ * std::sin(th)};
    }
    case FuncType::Pulse:
        return past(t, t0_ + width_, side) ? FuncEval{} : FuncEval{amp_, 0, 0};
    case FuncType::Cycloid: {
        if (duration_ <= 0 || past(t, t0_ + duration_, side)) return {amp_, 0, 0};
        // AMP (s − sin(2πs)/2π), s = (t−T0)/DURATION.
        const double s = dt / duration_, d = duration_;
        return {amp_ * (s - std::sin(kTwoPi * s) / kTwoPi), amp_ / d * (1 - std::cos(kTwoPi * s)),
                amp_ / (d * d) * kTwoPi * std::sin(kTwoPi * s)};
    }
    default:
        return {};
    }
}

std::vector<FuncBreak> Func::discontinuities(double t0, double tf) const {
    std::vector<FuncBreak> out;
    auto add = [&](double t, int order) {
        if (t >= t0 && t <= tf) out.push_back({t, order});
    };
    const bool zero = amp_ == 0;
    switch (type_) {
    case FuncType::Const:
        break;
    case FuncType::Step:
        add(t0_, zero ? 3 : 0);
        break;
    case FuncType::Ramp:
        add(t0_, slope_ == 0 ? 3 : 1);
        break;
    case FuncType::Sine: {
        // Jumps from 0 to AMP sin φ, AMP ω cos φ, −AMP ω² sin φ at T0.
        const double sp = std::sin(phase_), cp = std::cos(phase_);
        int order = 3;
        if (!zero && std::abs(sp) > 1e-12) order = 0;
        else if (!zero && omega_ != 0 && std::abs(cp) > 1e-12) order = 1;
        add(t0_, order);
        break;
    }
    case FuncType::Pulse:
        add(t0_, zero ? 3 : 0);
        add(t0_ + width_, zero ? 3 : 0);
        break;
    case FuncType::Cycloid:
        // Value, rate and acceleration are continuous at both ends; the jerk jumps.
        add(t0_, duration_ > 0 || zero ? 3 : 0);
        if (duration_ > 0) add(t0_ + duration_, 3);
        break;
    case FuncType::Table: {
        const size_t n = kt_.size();
        for (size_t i = 0; i < n; ++i) {
            int order = 3;   // interior knots: only the third derivative jumps
            if (n >= 2 && (i == 0 || i + 1 == n)) {
                // Ends: the spline's end slope meets the constant extension.
                const FuncEval inside = eval(kt_[i], i == 0 ? Side::Right : Side::Left);
                double scale = 0;
                for (size_t j = 0; j + 1 < n; ++j)
                    scale = std::max(scale, std::abs((kv_[j + 1] - kv_[j]) / (kt_[j + 1] - kt_[j])));
                order = std::abs(inside.dv) > 1e-12 * scale ? 1 : 3;
            }
            add(kt_[i], order);
        }
        break;
    }
    }
    std::sort(out.begin(), out.end(), [](const FuncBreak& a, const FuncBreak& b) { return a.t < b.t; });
    return out;
}

std::vector<double> Func::breakpoints(double t0, double tf) const {
    std::vector<double> out;
    for (const FuncBreak& b : discontinuities(t0, tf))
        if (out.empty() || out.back() != b.t) out.push_back(b.t);
    return out;
}

}  // namespace tt
