// Number formatting and parsing of deck values (../shared/spec/deck.md §1),
// shared by the deck writer and the other tools that print deck numbers.
#pragma once
#include <optional>
#include <string>
#include <string_view>

namespace tt {

// Shortest text that reads back as exactly `x`, always with a decimal point or
// an exponent: 2500 -> "2500.0", 0.1 -> "0.1", 1e-8 -> "1e-08".
std::string formatReal(double x);

// Integer syntax of §1: optional sign, digits ("12", "-3"). nullopt when the
// text is not an integer or does not fit an int.
std::optional<int> parseInteger(std::string_view text);

enum class RealStatus { Ok, Syntax, NonFinite };

// Real syntax of §1: "1", "1.", "-.5", "2.5E+03", "2.5e3", "2.5D+03".
// NaN, Inf and values overflowing a double are NonFinite.
RealStatus parseReal(std::string_view text, double& value);

}  // namespace tt
