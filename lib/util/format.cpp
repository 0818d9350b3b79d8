#include "util/format.hpp"
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>

namespace tt {

std::string formatReal(double x) {
    // fmt's "{}" prints the shortest digits that round-trip (§1 "Writing").
    std::string s = fmt::format("{}", x);
    if (s.find_first_of(".eE") == std::string::npos && s.find_first_of("0123456789") != std::string::npos)
        s += ".0";
    return s;
}

std::optional<int> parseInteger(std::string_view text) {
    std::string_view digits = text;
    if (!digits.empty() && (digits[0] == '+' || digits[0] == '-')) digits.remove_prefix(1);
    if (digits.empty()) return std::nullopt;
    for (char c : digits)
        if (!std::isdigit(static_cast<unsigned char>(c))) return std::nullopt;
    // from_chars does not take a leading '+'.
    std::string_view body = text[0] == '+' ? text.substr(1) : text;
    int value = 0;
    std::from_chars_result r = std::from_chars(body.data(), body.data() + body.size(), value);
    if (r.ec != std::errc() || r.ptr != body.data() + body.size()) return std::nullopt;
    return value;
}

namespace {

bool isNonFiniteWord(std::string_view t) {
    std::string s;
    for (char c : t) s += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.erase(0, 1);
    return s.rfind("nan", 0) == 0 || s.rfind("inf", 0) == 0;
}

// Checks the §1 real grammar: [sign] (digits [. [digits]] | . digits) [exp],
// exp = (E|e|D|d) [sign] digits.
bool matchesRealGrammar(std::string_view t) {
    size_t i = 0, n = t.size();
    auto digitsAt = [&](size_t& k) {
        size_t start = k;
        while (k < n && std::isdigit(static_cast<unsigned char>(t[k]))) ++k;
        return k - start;
    };
    if (i < n && (t[i] == '+' || t[i] == '-')) ++i;
    size_t intDigits = digitsAt(i);
    size_t fracDigits = 0;
    if (i < n && t[i] == '.') {
        ++i;
        fracDigits = digitsAt(i);
    }
    if (intDigits + fracDigits == 0) return false;
    if (i < n && (t[i] == 'E' || t[i] == 'e' || t[i] == 'D' || t[i] == 'd')) {
        ++i;
        if (i < n && (t[i] == '+' || t[i] == '-')) ++i;
        if (digitsAt(i) == 0) return false;
    }
    return i == n;
}

}  // namespace

RealStatus parseReal(std::string_view text, double& value) {
    if (isNonFiniteWord(text)) return RealStatus::NonFinite;
    if (!matchesRealGrammar(text)) return RealStatus::Syntax;
    // Fortran 'D' exponents read as 'E'.
    std::string s(text);
    for (char& c : s)
        if (c == 'D' || c == 'd') c = 'E';
    errno = 0;
    char* end = nullptr;
    double v = std::strtod(s.c_str(), &end);
    if (!std::isfinite(v)) return RealStatus::NonFinite;
    value = v;
    return RealStatus::Ok;
}

}  // namespace tt
