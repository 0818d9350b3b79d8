#include "campaign/expr.hpp"
#include <cctype>
#include <cmath>
#include <cstdlib>

namespace tt::campaign {
namespace {

const char* const kFunctions[] = {"SQRT", "EXP", "LOG", "ABS", "SIN", "COS"};

// Recursive descent: expr = term {(+|-) term}; term = unary {(*|/) unary};
// unary = - unary | power; power = primary [^ unary]; primary = number | name
// | FUNC ( expr ) | ( expr ).
class Compiler {
public:
    Compiler(const std::string& t, const std::vector<std::string>& n, Expr& e) : text_(t), names_(n), out_(e) {}
    std::string run(int& column) {
        expr();
        skip();
        if (error_.empty() && pos_ < text_.size()) fail("unexpected \"" + text_.substr(pos_, 1) + "\"");
        column = static_cast<int>(errorAt_);
        return error_;
    }

private:
    void skip() { while (pos_ < text_.size() && text_[pos_] == ' ') ++pos_; }
    bool eat(char c) {
        skip();
        if (pos_ < text_.size() && text_[pos_] == c) { ++pos_; return true; }
        return false;
    }
    void fail(const std::string& why) {
        if (error_.empty()) { error_ = why; errorAt_ = pos_; }
    }
    void emit(ExprOp::Kind k, double v = 0, int i = -1) { out_.ops.push_back({k, v, i}); }
    void expr() {
        term();
        while (error_.empty()) {
            if (eat('+')) { term(); emit(ExprOp::Add); }
            else if (eat('-')) { term(); emit(ExprOp::Sub); }
            else return;
        }
    }
    void term() {
        unary();
        while (error_.empty()) {
            if (eat('*')) { unary(); emit(ExprOp::Mul); }
            else if (eat('/')) { unary(); emit(ExprOp::Div); }
            else return;
        }
    }
    void unary() {
        if (eat('-')) { unary(); emit(ExprOp::Neg); return; }
        if (eat('+')) { unary(); return; }
        primary();
        if (error_.empty() && eat('^')) { unary(); emit(ExprOp::Pow); }
    }
    void primary() {
        skip();
        if (pos_ >= text_.size()) return fail("the expression ends too early");
        const char c = text_[pos_];
        if (eat('(')) {
            expr();
            if (error_.empty() && !eat(')')) fail("a ')' is missing");
            return;
        }
        if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') return number();
        if (std::isalpha(static_cast<unsigned char>(c))) return name();
        fail("unexpected \"" + std::string(1, c) + "\"");
    }
    void number() {
        const char* begin = text_.c_str() + pos_;
        char* end = nullptr;
        const double v = std::strtod(begin, &end);
        pos_ += static_cast<size_t>(end - begin);
        emit(ExprOp::Number, v);
    }
    void name() {
        const size_t start = pos_;
        std::string n;
        while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_' || text_[pos_] == '.'))
            n += static_cast<char>(std::toupper(static_cast<unsigned char>(text_[pos_++])));
        for (int f = 0; f < static_cast<int>(std::size(kFunctions)); ++f)
            if (n == kFunctions[f]) {
                if (!eat('(')) return fail(n + " needs its argument in parentheses");
                expr();
                if (error_.empty() && !eat(')')) return fail("a ')' is missing");
                return emit(ExprOp::Func, 0, f);
            }
        for (int i = 0; i < static_cast<int>(names_.size()); ++i)
            if (names_[i] == n) return emit(ExprOp::Variable, 0, i);
        pos_ = start;
        fail("\"" + n + "\" is not a variable declared above (nor SQRT, EXP, LOG, ABS, SIN, COS)");
    }

    const std::string& text_;
    const std::vector<std::string>& names_;
    Expr& out_;
    size_t pos_ = 0, errorAt_ = 0;
    std::string error_;
};

double apply(int f, double x) {
    switch (f) {
    case 0: return std::sqrt(x);
    case 1: return std::exp(x);
    case 2: return std::log(x);
    case 3: return std::abs(x);
    case 4: return std::sin(x);
    default: return std::cos(x);
    }
}

}  // namespace

std::string compileExpr(const std::string& text, const std::vector<std::string>& names, Expr& out, int& column) {
    out.ops.clear();
    std::string why = Compiler(text, names, out).run(column);
    int depth = 0, most = 0;
    for (const ExprOp& op : out.ops) {
        depth += op.kind == ExprOp::Number || op.kind == ExprOp::Variable ? 1 : op.kind == ExprOp::Neg || op.kind == ExprOp::Func ? 0 : -1;
        most = depth > most ? depth : most;
    }
    if (why.empty() && most > 64) why = "the expression is nested too deeply (64 levels at most)";
    return why;
}

double evalExpr(const Expr& e, const std::vector<double>& values) {
    double stack[64];
    int top = 0;
    for (const ExprOp& op : e.ops) {
        if (top >= 64) return std::nan("");
        switch (op.kind) {
        case ExprOp::Number: stack[top++] = op.value; break;
        case ExprOp::Variable: stack[top++] = values[op.index]; break;
        case ExprOp::Neg: stack[top - 1] = -stack[top - 1]; break;
        case ExprOp::Func: stack[top - 1] = apply(op.index, stack[top - 1]); break;
        default: {
            const double b = stack[--top], a = stack[top - 1];
            stack[top - 1] = op.kind == ExprOp::Add ? a + b : op.kind == ExprOp::Sub ? a - b
                           : op.kind == ExprOp::Mul ? a * b : op.kind == ExprOp::Div ? a / b : std::pow(a, b);
        }
        }
    }
    return top == 1 ? stack[0] : std::nan("");
}

}  // namespace tt::campaign
