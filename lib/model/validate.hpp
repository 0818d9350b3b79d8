// Cross-card validation of a ModelSpec (../shared/spec/deck.md): references,
// the tree, duplicate keys, physical ranges, controller signals. Every problem
// goes to `diags` (errors and warnings), pointing at the offending field.
#pragma once
#include <iosfwd>
#include "deck/diagnostics.hpp"
#include "model/spec.hpp"

namespace tt {

void validate(const ModelSpec& spec, Diagnostics& diags);

// validate() after buildSpec, whether or not the cards had errors, so that every
// error of a deck is reported (spec §1); what it finds on a line that already
// has an error is left out (a refused field is not judged twice), and so are its
// warnings while the deck has errors.
void validateBuilt(const ModelSpec& spec, Diagnostics& diags);

// `treetops --check`: bodies, hinges, DOF count NS and the tree drawn as text.
void printSummary(const ModelSpec& spec, std::ostream& os);

}  // namespace tt
