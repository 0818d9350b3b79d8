// Campaigns: a campaign file (a deck that INCLUDEs or holds the base deck, plus
// CAMPAIGN, VARY, DERIVE, CORREL and ROWS cards, manual/deck-reference.md §10) turned into
// one deck per run and a manifest; DERIVE cards set a field from the others (manual/campaigns.md).
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "deck/deck.hpp"
#include "util/diagnostics.hpp"
#include "campaign/expr.hpp"

namespace tt::campaign {

enum class How { List, Lin, Log, Uniform, Normal, TNormal, LogNormal, Discrete, Derived, Rows };

// A ROWS table: correlated sets, one row drawn per run for all its variables.
struct RowTable {
    std::string name;                         // upper case
    std::vector<std::string> columns;         // header names, upper case
    std::vector<std::vector<double>> rows;
};

struct Variable {
    std::string name;        // upper case, the manifest column
    How how = How::List;
    std::vector<double> params;   // LIST values; LIN/LOG a b n; distribution parameters
    std::vector<double> weights;  // DISCRETE weights (params hold the values)
    Expr expr;                    // DERIVE: of the variables above
    int table = -1, column = -1;  // ROWS: the table and the column headed by NAME
    std::string exprText;
    int card = -1;           // index of the varied card in the deck
    int field = -1;          // index of the varied field on that card
    bool integer = false;    // an Int field: values written as integers
    SourceLoc loc;           // the VARY card
    bool grid() const { return how == How::List || how == How::Lin || how == How::Log; }
    int points() const;      // grid points of a LIST/LIN/LOG variable
};

struct Campaign {
    std::string path;
    DeckPtr deck;
    std::uint64_t seed = 0;
    int repeats = 1;                 // CAMPAIGN RUNS: runs per grid point
    std::vector<Variable> vars;
    std::vector<RowTable> tables;
    std::vector<int> normals;        // indices of NORMAL/LOGNORM variables, in order
    std::vector<double> cholesky;    // lower factor of their correlation matrix
    std::vector<char> campaignCard;  // per deck card: a campaign card (left out of run decks)
    int gridCount() const;
    int runCount() const { return gridCount() * repeats; }
};

// Reads and checks a campaign file; errors (file:line:column) go to `diags`.
Campaign readCampaign(const std::string& path, Diagnostics& diags);

// The value of every variable for run `run`, in Campaign::vars order, as the
// text written into the deck (the manifest holds the same text).
std::vector<std::string> runValues(const Campaign& c, int run);

// The deck of one run: the campaign file with its INCLUDEs inlined, the
// campaign cards left out and only the varied fields rewritten.
std::string runDeckText(const Campaign& c, const std::vector<std::string>& values);

// 16 hex digits of the FNV-1a 64-bit hash of `text`.
std::string hashText(const std::string& text);

// Folder of run `run` below the campaign folder: DIR/runs/NNNNN.
std::string runDir(const std::string& dir, int run);

// Reads, checks and simulates nothing: readDeck + buildSpec + validate + model +
// controller checks, exactly as `treetops --check`.
void checkDeckFile(const std::string& path, Diagnostics& diags);

// Writes DIR/runs/NNNNN/deck.dat (checked) and DIR/manifest.csv. A run whose
// deck changed loses its old results. Returns false (diagnostics in `diags`)
// when a run deck fails the checks or a file cannot be written.
bool generate(const Campaign& c, const std::string& dir, Diagnostics& diags);

}  // namespace tt::campaign
