// One case of a campaign run as a child `treetops` process, into its own
// folder, atomically (manual/campaigns.md "Running cases"), and the status of
// every case, whichever executor ran it.
#pragma once
#include <string>
#include <vector>

namespace tt::campaign {

enum class CaseState { Missing, Ok, Physics, Infra };

struct CaseStatus {
    CaseState state = CaseState::Missing;
    std::string why;     // physics or infrastructure failure: the cause
};

// Runs case `run` of campaign folder `dir` with the program `treetops`, killing
// it after `timeout` seconds (0 = none). A complete case (ok or physics failure)
// ends in DIR/runs/NNNNN/out (renamed from a temporary folder); an
// infrastructure failure leaves only DIR/runs/NNNNN/infra.txt. A case already
// complete is not run again.
CaseStatus runCase(const std::string& dir, int run, const std::string& treetops, double timeout, bool& alreadyDone);

// What the folder says about case `run`.
CaseStatus caseStatus(const std::string& dir, int run);

// Number of runs in DIR/manifest.csv, -1 when there is none.
int manifestRuns(const std::string& dir);

// Runs `argv` (argv[0] searched on PATH) without a shell and waits; its exit
// status, or -1 when it could not start.
int spawnAndWait(const std::vector<std::string>& argv);

const char* stateName(CaseState s);

}  // namespace tt::campaign
