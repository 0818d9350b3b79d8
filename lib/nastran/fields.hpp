// Typed, checked access to the fields of a raw NASTRAN card, errors naming
// the card, its id and the field (private to lib/nastran).
#pragma once
#include <string>
#include <vector>
#include <fmt/format.h>
#include "nastran/bulk.hpp"

namespace tt::nastran {

// The QRG names of a card's data fields (field 2 of line 1 first).
const std::vector<const char*>& fieldNames(const std::string& card);

// Typed access to the fields of one card; errors name the card, its id and the field.
class Fields {
public:
    explicit Fields(const RawCard& c) : c_(c), names_(fieldNames(c.name)) {
        for (size_t i = 0; i < c.data.size(); ++i)
            if (c.data[i].spaced)
                fail(i, fmt::format("\"{}\" has a blank inside it: one value per field (small field: 8 columns, "
                                    "large field: 16)", c.data[i].text));
    }

    bool blank(size_t i) const { return i >= c_.data.size() || c_.data[i].text.empty(); }
    const std::string& text(size_t i) const { static const std::string none; return i < c_.data.size() ? c_.data[i].text : none; }
    Loc loc(size_t i) const { return i < c_.data.size() ? c_.data[i].loc : c_.loc; }
    size_t size() const { return c_.data.size(); }

    long long integer(size_t i) const {
        if (blank(i)) fail(i, "missing (an integer is required)");
        const auto v = parseNastranInt(text(i));
        if (!v) fail(i, fmt::format("expected an integer, got \"{}\"", text(i)));
        return *v;
    }
    long long integer(size_t i, long long dflt) const { return blank(i) ? dflt : integer(i); }
    int id(size_t i) const {
        const long long v = integer(i);
        if (v <= 0 || v > 99999999) fail(i, fmt::format("must be a positive integer below 100000000, got {}", v));
        return int(v);
    }
    int ref(size_t i, int dflt = 0) const {
        if (blank(i)) return dflt;
        const long long v = integer(i);
        if (v < 0 || v > 99999999) fail(i, fmt::format("must be 0 or a positive integer, got {}", v));
        return int(v);
    }
    double real(size_t i) const {
        if (blank(i)) fail(i, "missing (a real number is required)");
        const auto v = parseNastranReal(text(i));
        if (!v) {
            if (parseNastranInt(text(i)))
                fail(i, fmt::format("expected a real number, got the integer \"{}\" (NASTRAN reals have a decimal point: "
                                    "\"{}.\")", text(i), text(i)));
            fail(i, fmt::format("expected a real number, got \"{}\"", text(i)));
        }
        return *v;
    }
    double real(size_t i, double dflt) const { return blank(i) ? dflt : real(i); }
    // Component list such as "123456": digits 1-6, each once (0 allowed as "scalar point").
    std::string components(size_t i, bool required = true) const {
        if (blank(i)) {
            if (required) fail(i, "missing (components such as 123456 are required)");
            return "";
        }
        std::string t = text(i), seen;
        for (char ch : t) {
            if (ch < '1' || ch > '6') fail(i, fmt::format("expected components made of the digits 1 to 6, got \"{}\"", t));
            if (seen.find(ch) != std::string::npos) fail(i, fmt::format("component {} given twice in \"{}\"", ch, t));
            seen += ch;
        }
        return seen;
    }
    int component(size_t i) const {
        const long long v = integer(i);
        if (v < 0 || v > 6) fail(i, fmt::format("expected one component 1 to 6 (0 for a scalar point), got {}", v));
        return int(v);
    }
    void noMore(size_t n) const {
        for (size_t i = n; i < size(); ++i)
            if (!blank(i)) fail(i, fmt::format("unexpected value \"{}\" ({} has {} fields)", text(i), c_.name, n));
    }
    // Fields that change the structure and that we do not implement: an error, clearly.
    void unsupported(size_t i, const std::string& what) const {
        if (!blank(i)) fail(i, fmt::format("{} is not supported by treeflx; leave the field blank", what));
    }
    std::string fieldName(size_t i) const {
        const std::string n = i < names_.size() ? names_[i] : "";
        return fmt::format("field {}{}", i % 8 + 2, n.empty() ? std::string() : " (" + n + ")");
    }
    [[noreturn]] void fail(size_t i, const std::string& msg) const {
        std::string head = c_.name;
        if (i != 0 && !blank(0)) head += " " + text(0);
        const std::string line = i >= 8 ? fmt::format(" of continuation {}", i / 8) : "";
        throw BulkError(loc(i), fmt::format("{}: {}{}: {}", head, fieldName(i), line, msg));
    }
    [[noreturn]] void failCard(const std::string& msg) const {
        throw BulkError(c_.loc, fmt::format("{}{}: {}", c_.name, blank(0) ? "" : " " + text(0), msg));
    }

private:
    const RawCard& c_;
    std::vector<const char*> names_;
};

}  // namespace tt::nastran
