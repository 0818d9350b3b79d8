// Cross-card validation of a ModelSpec (../shared/spec/deck.md): references,
// the tree, duplicate keys, physical ranges, controller signals. Every problem
// goes to `diags` (errors and warnings), pointing at the offending field.
#pragma once
#include <iosfwd>
#include "util/diagnostics.hpp"
#include "model/spec.hpp"

namespace tt {

// Run limits (manual/limits.md §8): what a run may ask for, checked by
// validate() at check time and again by simulate() before it loops.
inline constexpr double kMaxPrintRows = 1e7;     // rows of the time history
inline constexpr double kMaxFixedSteps = 1e9;    // RK4 steps over [T0, TF]
inline constexpr double kMaxSamples = 1e9;       // sample instants of one sampled block or device
// A step, print interval or sample period must be at least this fraction of
// max(|T0|, |TF|), so that adding it to t changes t by many ulps (ε ≈ 2.2e-16).
inline constexpr double kMinRelativeStep = 1e-12;

void validate(const ModelSpec& spec, Diagnostics& diags);

// validate() after buildSpec, whether or not the cards had errors, so that every
// error of a deck is reported (spec §1); what it finds on a line that already
// has an error is left out (a refused field is not judged twice), and so are its
// warnings while the deck has errors.
void validateBuilt(const ModelSpec& spec, Diagnostics& diags);

// `treetops --check`: bodies, hinges, DOF count NS and the tree drawn as text.
void printSummary(const ModelSpec& spec, std::ostream& os);

// What is connected to what: one sentence per sensor (with its lag, noise and
// quantization), actuator (with its jet logic), geometric-stiffness body,
// SPRING, BUSHING and CONNECT, after a blank line and a heading (treeset's
// summary screen, below printSummary's tree).
std::vector<std::string> connectionLines(const ModelSpec& spec);

}  // namespace tt
