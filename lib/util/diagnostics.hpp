// Source locations and the error/warning list shared by the deck reader,
// the validator and the programs. Messages print as `file:line:column: error: …`.
#pragma once
#include <string>
#include <vector>
#include <iosfwd>

namespace tt {

struct SourceLoc {
    std::string file;   // path as given (relative to cwd) of the file holding the text
    int line = 0;       // 1-based; 0 = unknown
    int column = 0;     // 1-based first column of the field (1 for a whole card)
};

enum class Severity { Error, Warning, Note };

// What a diagnostic is about, so tools find the card and field of an error
// without reading its message: card "NODE", key "1 2" (its key fields as
// written, upper-cased), field 1 (0-based; -1 = the whole card or none).
// The field's name is fieldName(*findCardDef(card), field) (deck/cards.hpp).
struct Subject {
    std::string card;   // "" when the diagnostic is about no one card
    std::string key;
    int field = -1;
    bool operator==(const Subject&) const = default;
};

struct Diagnostic {
    Severity severity = Severity::Error;
    SourceLoc loc;
    std::string message;
    Subject subject = {};
    std::string format() const;  // "file:line:column: error: message"
};

// Collects diagnostics; stops recording errors after `maxErrors` (the spec's 50)
// but keeps counting them.
class Diagnostics {
public:
    explicit Diagnostics(int maxErrors = 50) : maxErrors_(maxErrors) {}
    void error(const SourceLoc& loc, std::string message, Subject subject = {});
    void warning(const SourceLoc& loc, std::string message, Subject subject = {});
    void note(const SourceLoc& loc, std::string message, Subject subject = {});
    bool hasErrors() const { return errorCount_ > 0; }
    int errorCount() const { return errorCount_; }
    int warningCount() const { return warningCount_; }
    const std::vector<Diagnostic>& all() const { return list_; }
    // Writes every diagnostic in order of file/line/column (stable), and a
    // line "N errors not shown" when the limit cut the list.
    void print(std::ostream& os) const;
    void merge(const Diagnostics& other);
private:
    int maxErrors_;
    int errorCount_ = 0;
    int warningCount_ = 0;
    std::vector<Diagnostic> list_;
};

// The candidate nearest to `name` (edit distance, ignoring case, a swap of two
// neighbours counting 1) when it is close enough to be a typo — at most 1 edit
// for names of up to 4 characters, 2 for longer ones — else "".
std::string nearestName(const std::string& name, const std::vector<std::string>& candidates);

// `; did you mean "X"?` for nearestName, or "".
std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace tt
