// NASTRAN bulk-data reader (issue 15, milestone 1): the card formats of the
// NASTRAN Quick Reference Guide (small field, large field GRID*, free field,
// explicit and implicit continuations, $ comments, INCLUDE, BEGIN BULK/ENDDATA)
// and the cards of line-element structural models, read into a checked Model.
// Errors are `file:line:col: error: CARD ID field N (NAME): ... ` as in the
// deck layer; cards we do not know are a warning, or an error when ignoring
// them would change the structure (manual/treeflx.md, "NASTRAN models").
#pragma once
#include <array>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tt::nastran {

struct Loc {
    std::string file;
    int line = 0, col = 0;
};

// A bulk-data error: what() is the full "file:line:col: error: ..." text.
struct BulkError : std::runtime_error {
    Loc loc;
    int card = -1;               // index in Model::cards
    BulkError(const Loc& l, const std::string& message);
};

// One field as typed, with where it starts (text is trimmed, upper case).
struct RawField {
    std::string text;
    Loc loc;
    bool spaced = false;         // a blank inside the value: an error naming the card
};

// One card: its name (without '*'), its data fields in order (field 2 of the
// first line is data[0]; each further line adds eight), and where it starts.
struct RawCard {
    std::string name;
    std::vector<RawField> data;
    Loc loc;
};

// NASTRAN number forms: "1.-3", "2.5900-3", "1.+7", ".5", "1.D0", "-2.E4".
// A real needs a decimal point (as in NASTRAN); nullopt when the text is not one.
std::optional<double> parseNastranReal(std::string_view text);
std::optional<long long> parseNastranInt(std::string_view text);

struct Grid {
    int id = 0, cp = 0, cd = 0;
    std::array<double, 3> x{};   // as typed, in CP
    std::array<double, 3> basic{};   // resolved to the basic system
    std::string ps;              // permanent single-point constraints ("123")
    Loc loc;
    int card = -1;               // index in Model::cards
};

struct Coord {
    int id = 0, rid = 0;
    char type = 'R';             // 'R' rectangular, 'C' cylindrical
    bool byGrids = false;        // CORD1R: three GRIDs instead of three points
    int field = 0;               // CORD1R: 0 for CIDA, 4 for CIDB
    std::array<double, 9> abc{};         // CORD2*: A, B, C in RID
    std::array<int, 3> grids{};          // CORD1R
    // resolved: origin and axes (rows e1, e2, e3) in basic
    std::array<double, 3> origin{};
    std::array<std::array<double, 3>, 3> axes{};
    bool resolved = false;
    Loc loc;
    int card = -1;               // index in Model::cards
};

struct LineElement {           // CBAR, CBEAM, CROD, CONROD
    std::string type;
    int id = 0, pid = 0, ga = 0, gb = 0, g0 = 0;
    std::array<double, 3> v{};   // orientation vector (when g0 == 0)
    bool hasOrientation = false;
    int mid = 0;                 // CONROD only
    double a = 0, j = 0, nsm = 0;   // CONROD only
    Loc loc;
    int card = -1;               // index in Model::cards
};

struct Property {              // PBAR, PBARL, PBEAM, PBEAML, PROD (section at end A)
    std::string type, shape;     // shape for PBARL/PBEAML
    int id = 0, mid = 0;
    double a = 0, i1 = 0, i2 = 0, i12 = 0, j = 0, nsm = 0;
    double k1 = 0, k2 = 0;       // transverse-shear factors (0: no shear flexibility)
    std::vector<double> dims;
    Loc loc;
    int card = -1;               // index in Model::cards
};

struct Material {
    int id = 0;
    double e = 0, g = 0, nu = 0, rho = 0;
    Loc loc;
    int card = -1;               // index in Model::cards
};

struct Conm2 {
    int id = 0, grid = 0, cid = 0;
    double m = 0;
    std::array<double, 3> offset{};
    std::array<double, 6> inertia{};   // I11 I21 I22 I31 I32 I33
    Loc loc;
    int card = -1;               // index in Model::cards
};

struct Conm1 {
    int id = 0, grid = 0, cid = 0;
    std::array<double, 21> m{};        // lower triangle by rows: M11 M21 M22 M31 ...
    Loc loc;
    int card = -1;               // index in Model::cards
};

struct Scalar {                // CMASS1/2, CELAS1/2: value or property, two (GRID, component) ends
    std::string type;
    int id = 0, pid = 0;
    double value = 0;
    bool hasValue = false;
    int g1 = 0, c1 = 0, g2 = 0, c2 = 0;
    Loc loc;
    int card = -1;               // index in Model::cards
};

struct Rigid {                 // RBE2 (one independent GRID) and RBAR
    std::string type;
    int id = 0, gn = 0;
    std::string cm;              // dependent components
    std::vector<int> dependent;
    Loc loc;
    int card = -1;               // index in Model::cards
};

struct Spc {
    int sid = 0, grid = 0;
    std::string components;
    double value = 0;
    Loc loc;
    int card = -1;               // index in Model::cards
    bool inThruRange = false;    // SPC1 G1 THRU G2: GRIDs of the range that do not exist are skipped
};

struct EigenMethod {
    std::string type;            // EIGRL or EIGR
    int sid = 0, nd = 0;
    double v1 = 0, v2 = 0;
    bool hasV1 = false, hasV2 = false;
    Loc loc;
    int card = -1;               // index in Model::cards
};

struct Model {
    std::vector<RawCard> cards;                    // every card as read, in order
    std::map<int, Grid> grids;
    std::map<int, Coord> coords;
    std::map<int, LineElement> elements;
    std::map<int, Property> properties;
    std::map<int, double> pmass, pelas;
    std::map<int, Material> materials;
    std::map<int, Conm2> conm2;
    std::map<int, Conm1> conm1;
    std::map<int, Scalar> scalars;
    std::map<int, Rigid> rigids;
    std::vector<Spc> spcs;
    std::map<int, std::vector<int>> spcadd;
    std::map<int, EigenMethod> eigen;
    std::map<std::string, std::string> params;   // name -> first value (upper case)
    std::optional<int> caseSpc, caseMethod;        // SPC = and METHOD = of case control
    Loc caseSpcLoc, caseMethodLoc;
    std::vector<std::string> warnings;             // "file:line:col: warning: ..."
    std::map<std::string, int> cardCounts;          // cards read, by name

    int coupmass() const;        // PARAM COUPMASS (default -1: lumped)
    double wtmass() const;       // PARAM WTMASS (default 1)
    bool autospc() const;        // PARAM AUTOSPC (default YES)
};

// Reads a NASTRAN input file (executive and case control skipped when it has a
// BEGIN BULK, all bulk data otherwise), checks every reference and throws
// BulkError at the first error.
Model readBulk(const std::string& path);

// Same, from text (`name` stands for the file in messages; INCLUDE is relative
// to the folder of `name`).
Model readBulkText(const std::string& text, const std::string& name);

// "$ nastran: ..." comment lines: GRIDs, elements by type, the cards ignored.
std::string summary(const Model& m);

}  // namespace tt::nastran
