// Lines of a NASTRAN input file to raw cards (sections, INCLUDE, field
// formats, continuations); used by the bulk-data reader (nastran/bulk.hpp).
#pragma once
#include <optional>
#include <string>
#include <vector>
#include "nastran/bulk.hpp"

namespace tt::nastran {

// SPC = and METHOD = of case control.
struct CaseControl {
    std::optional<int> spc, method;
    Loc spcLoc, methodLoc;
};

std::vector<RawCard> lexBulk(const std::string& text, const std::string& name, CaseControl& cc);
std::vector<RawCard> lexBulkFile(const std::string& path, CaseControl& cc);

}  // namespace tt::nastran
