// The eigenvalue and eigenvector tables of a NASTRAN .f06 (nastran/f06.hpp).
#include "nastran/f06.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <fmt/format.h>

namespace tt::nastran {

namespace {

bool contains(const std::string& line, const char* text) { return line.find(text) != std::string::npos; }

// Fortran-printed numbers: "1.500483E-18", "0.0", "-3.3E-03".
bool parseF06Real(const std::string& t, double& v) {
    char* end = nullptr;
    v = std::strtod(t.c_str(), &end);
    return end == t.c_str() + t.size() && std::isfinite(v);
}

std::vector<std::string> words(const std::string& line) {
    std::istringstream ss(line);
    std::vector<std::string> w;
    for (std::string s; ss >> s;) w.push_back(s);
    return w;
}

}  // namespace

std::vector<F06Mode> readF06(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw BulkError({path, 1, 1}, "cannot read this f06 file (check the name and its permissions)");
    std::vector<F06Mode> modes;
    std::map<int, double> table;   // mode -> eigenvalue of the REAL EIGENVALUES table
    enum class State { None, Table, Vector } state = State::None;
    double headerEigenvalue = 0;
    F06Mode* current = nullptr;
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const Loc loc{path, n, 1};
        if (contains(line, "R E A L   E I G E N V A L U E S")) { state = State::Table; continue; }
        if (const std::vector<std::string> w = words(line); w.size() >= 2 && w[0] == "EIGENVALUE" && w[1] == "=") {
            if (w.size() < 3 || !parseF06Real(w[2], headerEigenvalue))
                throw BulkError(loc, "EIGENVALUE = : expected a number after \"=\"");
            continue;
        }
        if (contains(line, "R E A L   E I G E N V E C T O R   N O .")) {
            const std::vector<std::string> w = words(line.substr(line.find("N O .") + 5));
            const auto no = w.empty() ? std::nullopt : parseNastranInt(w[0]);
            if (!no) throw BulkError(loc, "REAL EIGENVECTOR NO. : expected the mode number");
            if (modes.empty() || modes.back().number != int(*no)) {   // else: the same table on a new page
                modes.push_back({int(*no), headerEigenvalue, {}, loc});
            }
            current = &modes.back();
            state = State::Vector;
            continue;
        }
        if (!line.empty() && line[0] == '1') { if (state == State::Vector) state = State::None; continue; }   // new page
        const std::vector<std::string> w = words(line);
        if (state == State::Table && w.size() == 7) {
            const auto mode = parseNastranInt(w[0]);
            double lam = 0;
            if (mode && parseF06Real(w[2], lam)) table[int(*mode)] = lam;
            continue;
        }
        if (state == State::Vector && w.size() >= 2 && parseNastranInt(w[0])) {
            if (w[1] != "G") {
                if (w[1] == "S") throw BulkError(loc, "a scalar point in the eigenvector: not supported");
                continue;
            }
            if (w.size() != 8) throw BulkError({path, n, int(line.find(w[1])) + 1}, fmt::format("GRID {}: expected six values T1 T2 T3 R1 R2 R3", w[0]));
            std::array<double, 6> v{};
            for (int k = 0; k < 6; ++k)
                if (!parseF06Real(w[2 + k], v[k]))
                    throw BulkError({path, n, int(line.find(w[2 + k])) + 1},
                                    fmt::format("GRID {}: \"{}\" is not a number", w[0], w[2 + k]));
            if (!current->grids.emplace(int(*parseNastranInt(w[0])), v).second)
                throw BulkError(loc, fmt::format("mode {}: GRID {} printed twice", current->number, w[0]));
        }
    }
    for (F06Mode& m : modes)
        if (table.count(m.number)) m.eigenvalue = table.at(m.number);
    if (modes.empty())
        throw BulkError({path, 1, 1}, "no REAL EIGENVECTOR table (run NASTRAN with DISP = ALL in case control, SOL 103)");
    return modes;
}

ModalSolution modesFromF06(const Model& m, const Assembled& a, const std::vector<F06Mode>& f06, int modes,
                           bool keepRigid) {
    ModalSolution sol;
    const int n = int(a.K.rows());
    const double top = std::max(std::abs(f06.back().eigenvalue), 1e-300);
    std::vector<const F06Mode*> used;
    for (const F06Mode& f : f06) {
        const bool rigid = std::abs(f.eigenvalue) <= 1e-8 * top;
        if (rigid) {
            ++sol.rigidModes;
            if (!keepRigid) continue;
        }
        if (modes > 0 && int(used.size()) >= modes) break;
        used.push_back(&f);
    }
    sol.shapes = Eigen::MatrixXd::Zero(n, used.size());
    for (size_t j = 0; j < used.size(); ++j) {
        const F06Mode& f = *used[j];
        for (const auto& [id, g] : m.grids) {
            const auto it = f.grids.find(id);
            if (it == f.grids.end())
                throw SolveError(fmt::format("{}:{}: mode {}: GRID {} of the bulk data is not in the eigenvector (is the "
                                             "f06 of this model?)", f.loc.file, f.loc.line, f.number, id));
            for (int k = 0; k < 6; ++k) sol.shapes(6 * a.gridIndex.at(id) + k, j) = it->second[k];
        }
        for (const auto& [id, g] : f.grids)
            if (!m.grids.count(id))
                throw SolveError(fmt::format("{}:{}: mode {}: GRID {} is not in the bulk data (is the f06 of this "
                                             "model?)", f.loc.file, f.loc.line, f.number, id));
        const double mm = sol.shapes.col(j).dot(a.M * sol.shapes.col(j));
        if (!(mm > 0)) throw SolveError(fmt::format("mode {}: zero modal mass with the bulk data's mass", f.number));
        sol.shapes.col(j) /= std::sqrt(mm);
        const double rq = sol.shapes.col(j).dot(a.K * sol.shapes.col(j));
        const bool rigid = std::abs(f.eigenvalue) <= 1e-8 * top;
        const double err = rigid ? std::abs(rq) / top : std::abs(rq / f.eigenvalue - 1);
        if (err > kF06Rayleigh)
            throw SolveError(fmt::format("{}:{}: mode {}: the Rayleigh quotient with the bulk data's matrices is {:.7g}, "
                                         "the f06 eigenvalue {:.7g} (relative difference {:.2g}, tolerance {:g}): the "
                                         "f06 is not of this model, or the model uses what treeflx does not",
                                         f.loc.file, f.loc.line, f.number, rq, f.eigenvalue, err, kF06Rayleigh));
        sol.eigenvalues.push_back(rigid ? 0.0 : f.eigenvalue);
    }
    const Eigen::MatrixXd g = sol.shapes.transpose() * a.M * sol.shapes;
    for (int i = 0; i < g.rows(); ++i)
        for (int j = 0; j < i; ++j)
            if (std::abs(g(i, j)) > kF06Orthogonality)
                throw SolveError(fmt::format("modes {} and {} of the f06 are not orthogonal with the bulk data's mass "
                                             "matrix (φiᵀMφj = {:.2g}, tolerance {:g})", used[j]->number,
                                             used[i]->number, g(i, j), kF06Orthogonality));
    if (sol.rigidModes > 0 && !keepRigid)
        throw SolveError(fmt::format("the f06 has {} rigid-body mode(s): give --keep-rigid to use them, or constrain "
                                     "the model", sol.rigidModes));
    return sol;
}

}  // namespace tt::nastran
