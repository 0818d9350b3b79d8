#include "util/diagnostics.hpp"
#include <algorithm>
#include <cctype>
#include <ostream>

namespace tt {

std::string Diagnostic::format() const {
    const char* kind = severity == Severity::Error ? "error"
                     : severity == Severity::Warning ? "warning" : "note";
    std::string s;
    if (!loc.file.empty()) {
        s += loc.file;
        s += ':';
        s += std::to_string(loc.line);
        s += ':';
        s += std::to_string(loc.column);
        s += ": ";
    }
    s += kind;
    s += ": ";
    s += message;
    return s;
}

void Diagnostics::error(const SourceLoc& loc, std::string message, Subject subject) {
    ++errorCount_;
    if (errorCount_ <= maxErrors_)
        list_.push_back({Severity::Error, loc, std::move(message), std::move(subject)});
}

void Diagnostics::warning(const SourceLoc& loc, std::string message, Subject subject) {
    ++warningCount_;
    list_.push_back({Severity::Warning, loc, std::move(message), std::move(subject)});
}

void Diagnostics::note(const SourceLoc& loc, std::string message, Subject subject) {
    list_.push_back({Severity::Note, loc, std::move(message), std::move(subject)});
}

void Diagnostics::merge(const Diagnostics& other) {
    for (const Diagnostic& d : other.list_) {
        if (d.severity == Severity::Error) error(d.loc, d.message, d.subject);
        else if (d.severity == Severity::Warning) warning(d.loc, d.message, d.subject);
        else note(d.loc, d.message, d.subject);
    }
    errorCount_ += std::max(0, other.errorCount_ - static_cast<int>(std::count_if(
        other.list_.begin(), other.list_.end(),
        [](const Diagnostic& d) { return d.severity == Severity::Error; })));
}

void Diagnostics::print(std::ostream& os) const {
    std::vector<Diagnostic> sorted = list_;
    std::stable_sort(sorted.begin(), sorted.end(), [](const Diagnostic& a, const Diagnostic& b) {
        if (a.loc.file != b.loc.file) return false;  // keep file order as reported
        if (a.loc.line != b.loc.line) return a.loc.line < b.loc.line;
        return a.loc.column < b.loc.column;
    });
    for (const Diagnostic& d : sorted) os << d.format() << '\n';
    if (errorCount_ > maxErrors_)
        os << "note: " << (errorCount_ - maxErrors_) << " more errors not shown\n";
}

namespace {

// Optimal string alignment distance, case-insensitive.
size_t editDistance(const std::string& a, const std::string& b) {
    auto up = [](char c) { return static_cast<char>(std::toupper(static_cast<unsigned char>(c))); };
    const size_t n = a.size(), m = b.size();
    std::vector<std::vector<size_t>> d(n + 1, std::vector<size_t>(m + 1));
    for (size_t i = 0; i <= n; ++i) d[i][0] = i;
    for (size_t j = 0; j <= m; ++j) d[0][j] = j;
    for (size_t i = 1; i <= n; ++i)
        for (size_t j = 1; j <= m; ++j) {
            const size_t cost = up(a[i - 1]) == up(b[j - 1]) ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && up(a[i - 1]) == up(b[j - 2]) && up(a[i - 2]) == up(b[j - 1]))
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

}  // namespace

std::string nearestName(const std::string& name, const std::vector<std::string>& candidates) {
    if (name.empty() || name.size() > 40) return "";   // a long line is not a typo of a name
    const size_t limit = name.size() <= 4 ? 1 : 2;
    std::string best;
    size_t bestDistance = limit + 1;
    for (const std::string& c : candidates) {
        const size_t dist = editDistance(name, c);
        if (dist < bestDistance && dist > 0) {
            best = c;
            bestDistance = dist;
        }
    }
    return best;
}

std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates) {
    const std::string best = nearestName(name, candidates);
    return best.empty() ? std::string() : "; did you mean \"" + best + "\"?";
}

}  // namespace tt
