#include "sim/report.hpp"
#include <fmt/format.h>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include "util/format.hpp"
#include "model/validate.hpp"

namespace tt {

std::string csvHeader(const std::vector<std::string>& names) {
    std::string s = "TIME";
    for (const std::string& n : names) s += "," + n;
    return s + '\n';
}

std::string csvRow(double t, const std::vector<double>& row) {
    std::string s = formatReal(t);
    for (double v : row) s += "," + formatReal(v);
    return s + '\n';
}

std::string csvIncomplete(const History& h) {
    return h.complete ? std::string() : fmt::format("# incomplete: t={}: {}\n", formatReal(h.failTime), h.failCause);
}

std::string csvText(const History& h) {
    std::string s = csvHeader(h.names);
    for (size_t r = 0; r < h.times.size(); ++r) s += csvRow(h.times[r], h.rows[r]);
    return s + csvIncomplete(h);
}

namespace {

std::string rule(char c = '-') { return std::string(79, c) + "\n"; }

std::string deckEcho(const Deck& deck) {
    std::string s = rule('=') + "DECK ECHO\n" + rule('=');
    for (const DeckFile& f : deck.files) {
        s += fmt::format("file {}\n", f.path);
        for (const Line& l : f.lines) s += fmt::format("{:5d}| {}\n", l.number, l.text);
    }
    return s;
}

std::string matrixRow(const Matrix3d& m, int r) {
    return fmt::format("{:>14.6e}{:>14.6e}{:>14.6e}", m(r, 0), m(r, 1), m(r, 2));
}

}  // namespace

ModalIntegrals modalIntegrals(const Model& m, const Body& b) {
    ModalIntegrals mi;
    const int nm = b.nmodes;
    mi.p.assign(nm, Vector3d::Zero());
    mi.h.assign(nm, Vector3d::Zero());
    mi.N.assign(nm, Matrix3d::Zero());
    mi.Mee = Eigen::MatrixXd::Zero(nm, nm);
    // the node inertias as the deck gives them: a wheel's spin inertia back in
    std::vector<Matrix3d> J;
    for (const Node& n : b.nodes) J.push_back(n.J);
    for (int w : b.wheels) {
        const Wheel& wh = m.wheels[static_cast<size_t>(w)];
        J[static_cast<size_t>(wh.node)] += wh.J * wh.axis * wh.axis.transpose();
    }
    Vector3d first = Vector3d::Zero();
    for (size_t i = 0; i < b.nodes.size(); ++i) {
        const Node& n = b.nodes[i];
        mi.mass += n.mass;
        first += n.mass * n.r;
        mi.Ih += n.mass * (n.r.squaredNorm() * Matrix3d::Identity() - n.r * n.r.transpose()) + J[i];
        for (int l = 0; l < nm; ++l) {
            const Vector3d phi = n.phi.col(l), psi = n.psi.col(l);
            mi.p[l] += n.mass * phi;
            mi.h[l] += n.r.cross(n.mass * phi) + J[i] * psi;
            mi.N[l] += n.mass * (n.r.dot(phi) * Matrix3d::Identity() - n.r * phi.transpose()) + skew(psi) * J[i];
        }
        if (nm > 0) mi.Mee += n.mass * n.phi.transpose() * n.phi + n.psi.transpose() * J[i] * n.psi;
    }
    if (mi.mass > 0) mi.cm = first / mi.mass;
    return mi;
}

namespace {

std::string vectorText(const Vector3d& v) { return fmt::format("({:.6e}, {:.6e}, {:.6e})", v.x(), v.y(), v.z()); }

// The table of a FLEX body's modal integrals (paper Eqs. 16-22).
std::string modalIntegralText(const ModalIntegrals& mi) {
    std::string s = "    modal integrals (paper Eqs. 16-22): sums over the nodes n (mass m_n, undeformed position\n"
                    "    r_n, inertia J_n about the node, shapes phi_ln, psi_ln), at eta = 0, about the origin h_k:\n";
    s += fmt::format("      mass m = sum m_n                        {:.6e}\n", mi.mass);
    s += fmt::format("      mass centre sum m_n r_n / m             {}\n", vectorText(mi.cm));
    s += "      inertia about h_k (undeformed) I^hk = sum [m_n (|r_n|^2 U - r_n r_n^T) + J_n]:\n";
    for (int r = 0; r < 3; ++r) s += "      " + matrixRow(mi.Ih, r) + "\n";
    s += "      per mode l: int phi_l dm = sum m_n phi_ln, linear momentum per unit eta-dot_l (times\n"
         "      eta_l / m: the mass-centre shift of Eq. 22); h_l = sum (r_n x m_n phi_ln + J_n psi_ln),\n"
         "      angular momentum about h_k per unit eta-dot_l (Eq. 18); N_l = sum [m_n ((r_n . phi_ln) U\n"
         "      - r_n phi_ln^T) + [psi_ln x] J_n] (Eq. 19), M_l = N_l^T (Eq. 20), N_l + M_l = dI^hk/deta_l:\n";
    for (size_t l = 0; l < mi.p.size(); ++l) {
        s += fmt::format("      mode {:2d}  int phi_l dm {}\n", l + 1, vectorText(mi.p[l]));
        s += fmt::format("               h_l          {}\n", vectorText(mi.h[l]));
        s += "               N_l";
        for (int r = 0; r < 3; ++r) s += (r == 0 ? "          " : "                            ") + matrixRow(mi.N[l], r) + "\n";
    }
    s += "      modal mass matrix M_etaeta = sum (m_n phi_kn . phi_ln + psi_kn . J_n psi_ln), row k:\n";
    for (Eigen::Index k = 0; k < mi.Mee.rows(); ++k) {
        s += fmt::format("      {:4d}  ", k + 1);
        for (Eigen::Index l = 0; l < mi.Mee.cols(); ++l) s += fmt::format("{:>14.6e}", mi.Mee(k, l));
        s += "\n";
    }
    return s;
}

}  // namespace

std::string modelDataText(const Model& m) {
    std::string s = rule('=') + "DERIVED MODEL DATA\n" + rule('=');
    s += fmt::format("Number of bodies NB = {}, degrees of freedom NS = {}, coordinates = {}\n\n",
                     m.bodies.size(), m.ns, m.nq);
    s += "DOF map (generalized speeds in order):\n";
    for (size_t i = 0; i < m.speedNames.size(); ++i) s += fmt::format("  {:4d}  {}\n", i + 1, m.speedNames[i]);
    s += "Coordinates in order:\n";
    for (size_t i = 0; i < m.coordNames.size(); ++i) s += fmt::format("  {:4d}  {}\n", i + 1, m.coordNames[i]);
    s += "\nBodies:\n";
    for (const Body& b : m.bodies) {
        s += fmt::format("  BODY {} ({}), hinge to {}{}\n", b.id, b.type == BodyType::Rigid ? "RIGID" : "FLEX",
                         b.parent < 0 ? std::string("N") : fmt::format("body {}", m.bodies[b.parent].id),
                         b.pnode > 0 ? fmt::format(" node {}", b.parent < 0 ? m.groundNodes[b.pnode].id
                                                                          : m.bodies[b.parent].nodes[b.pnode].id)
                                     : std::string(""));
        double mass = b.mass;
        Vector3d cm = b.cm;
        Matrix3d I = b.Icm;
        // a wheel counts in its carrier's mass properties as if it did not spin (spec §5)
        for (int w : b.wheels)
            if (b.type == BodyType::Rigid) I += m.wheels[w].J * m.wheels[w].axis * m.wheels[w].axis.transpose();
        ModalIntegrals mi;
        if (b.type == BodyType::Flex) {
            mi = modalIntegrals(m, b);
            mass = mi.mass;
            cm = mi.cm;
            I = mi.Ih - mass * (cm.squaredNorm() * Matrix3d::Identity() - cm * cm.transpose());
        }
        s += fmt::format("    mass {:.6e}  centre of mass ({:.6e}, {:.6e}, {:.6e})\n", mass, cm.x(), cm.y(), cm.z());
        s += "    inertia about the centre of mass:\n";
        for (int r = 0; r < 3; ++r) s += "    " + matrixRow(I, r) + "\n";
        if (b.type == BodyType::Flex && b.nmodes > 0) {
            s += fmt::format("    {} modes; modal mass, stiffness and damping (diagonals):\n", b.nmodes);
            for (int l = 0; l < b.nmodes; ++l)
                s += fmt::format("      mode {:2d}  mu {:>14.6e}  K {:>14.6e}  C {:>14.6e}  f {:>12.6g} Hz\n", l + 1,
                                 b.Mmodal(l, l), b.Kmodal(l, l), b.Cmodal(l, l),
                                 std::sqrt(std::max(0.0, b.Kmodal(l, l) / b.Mmodal(l, l))) / (2 * M_PI));
            for (const Node& n : b.nodes)
                if (n.id == 0 && n.moves) s += "    warning: a mode moves the body origin (node 0)\n";
        }
        if (b.type == BodyType::Flex) s += modalIntegralText(mi);
    }
    return s;
}

namespace {

constexpr size_t kColumnsPerTable = 5;

// The TIME HISTORIES tables, five columns each, of the rows `visit` hands
// over (it is called once per table); false when visit fails.
bool tables(const History& h, const RowVisitor& visit, const TextSink& out) {
    out(rule('=') + "TIME HISTORIES\n" + rule('='));
    std::string line;
    for (size_t c0 = 0; c0 < h.names.size(); c0 += kColumnsPerTable) {
        const size_t c1 = std::min(h.names.size(), c0 + kColumnsPerTable);
        line = fmt::format("{:>14}", "TIME");
        for (size_t c = c0; c < c1; ++c) line += fmt::format("{:>14}", h.names[c]);
        out(line + "\n");
        const bool ok = visit([&](double t, const std::vector<double>& row) {
            line = fmt::format("{:>14.6e}", t);
            for (size_t c = c0; c < c1 && c < row.size(); ++c) line += fmt::format("{:>14.6e}", row[c]);
            line += '\n';
            out(line);
        });
        if (!ok) return false;
        out("\n");
    }
    if (!h.complete) out(fmt::format("*** SIMULATION INCOMPLETE: stopped at t = {}: {}\n", formatReal(h.failTime), h.failCause));
    return true;
}

}  // namespace

std::string listingHead(const Deck& deck, const ModelSpec& spec, const Model& m, const std::string& controllerListing,
                        const std::string& extra, const std::string& warnings) {
    std::string s = rule('=') + fmt::format("TREETOPS  {}\n", spec.title) + rule('=');
    s += deckEcho(deck);
    if (!warnings.empty()) s += rule('=') + "WARNINGS\n" + rule('=') + warnings;
    std::ostringstream summary;
    printSummary(spec, summary);
    s += rule('=') + "MODEL SUMMARY\n" + rule('=') + summary.str();
    s += modelDataText(m);
    if (!controllerListing.empty())
        s += rule('=') + "CONTROLLER (linear blocks reduced to quadruples, Eqs. 31-32)\n" + rule('=') + controllerListing + "\n";
    return s + extra;
}

std::string listingText(const Deck& deck, const ModelSpec& spec, const Model& m, const History& h,
                        const std::string& extra, const std::string& warnings) {
    std::string s = listingHead(deck, spec, m, h.controllerListing, extra, warnings);
    tables(h, historyRows(h), [&](std::string_view text) { s += text; });
    return s;
}

RowVisitor historyRows(const History& h) {
    return [&h](const std::function<void(double, const std::vector<double>&)>& each) {
        for (size_t r = 0; r < h.times.size(); ++r) each(h.times[r], h.rows[r]);
        return true;
    };
}

RowVisitor csvRows(const std::string& csvPath, size_t ncolumns) {
    return [csvPath, ncolumns](const std::function<void(double, const std::vector<double>&)>& each) {
        std::ifstream in(csvPath, std::ios::binary);
        if (!in) return false;
        std::string line;
        std::vector<double> row(ncolumns);
        std::getline(in, line);   // the header
        while (std::getline(in, line)) {
            if (line.empty() || line[0] == '#') continue;
            const char* p = line.c_str();
            char* end = nullptr;
            const double t = std::strtod(p, &end);
            for (size_t c = 0; c < ncolumns; ++c) {
                p = *end == ',' ? end + 1 : end;
                row[c] = std::strtod(p, &end);
            }
            each(t, row);
        }
        return !in.bad();
    };
}

bool writeTables(const History& h, const RowVisitor& rows, const TextSink& out) { return tables(h, rows, out); }

}  // namespace tt
