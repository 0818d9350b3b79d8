// The small expressions of DERIVE cards (manual/deck-reference.md §10): numbers,
// variable names, + - * / ^, parentheses and SQRT EXP LOG ABS SIN COS,
// compiled once to postfix and evaluated per run without allocation.
#pragma once
#include <string>
#include <vector>

namespace tt::campaign {

struct ExprOp {
    enum Kind { Number, Variable, Add, Sub, Mul, Div, Pow, Neg, Func } kind = Number;
    double value = 0;   // Number
    int index = -1;     // Variable: index into the values; Func: which function
};

struct Expr {
    std::vector<ExprOp> ops;   // postfix
};

// Compiles `text`; names are looked up in `names` (upper case). Returns "" or
// what is wrong, with `column` the 0-based offset of the problem in `text`.
std::string compileExpr(const std::string& text, const std::vector<std::string>& names, Expr& out, int& column);

// Value of the expression for the variables' `values`; NaN when undefined.
double evalExpr(const Expr& e, const std::vector<double>& values);

}  // namespace tt::campaign
