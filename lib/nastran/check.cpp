// The references of a NASTRAN model checked after all cards are read, and the
// coordinate systems and GRID positions resolved to the basic system (a
// coordinate-system cycle is an error naming the card that closes it).
#include <algorithm>
#include <cmath>
#include <set>
#include <fmt/format.h>
#include "nastran/fields.hpp"

namespace tt::nastran {

namespace {

using V3 = std::array<double, 3>;

V3 sub(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
V3 cross(const V3& a, const V3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
V3 scale(const V3& a, double s) { return {a[0] * s, a[1] * s, a[2] * s}; }
double norm(const V3& a) { return std::sqrt(dot(a, a)); }

class Resolver {
public:
    explicit Resolver(Model& m) : m_(m) {}

    // Point given in system `cid` (cylindrical: r, theta in degrees, z) to basic.
    V3 toBasic(int cid, const V3& x, const Fields& f, size_t cidField) {
        if (cid == 0) return x;
        const Coord& c = coord(cid, f, cidField);
        V3 local = x;
        if (c.type == 'C') {
            const double th = x[1] * M_PI / 180.0;
            local = {x[0] * std::cos(th), x[0] * std::sin(th), x[2]};
        }
        V3 out = c.origin;
        for (int k = 0; k < 3; ++k)
            for (int r = 0; r < 3; ++r) out[r] += local[k] * c.axes[k][r];
        return out;
    }

    const Coord& coord(int cid, const Fields& f, size_t cidField) {
        const auto it = m_.coords.find(cid);
        if (it == m_.coords.end())
            f.fail(cidField, fmt::format("coordinate system {} is not defined (no CORD1R, CORD2R or CORD2C {})", cid, cid));
        resolveCoord(it->second);
        return it->second;
    }

    const V3& gridBasic(int gid, const Fields& f, size_t field) {
        const auto it = m_.grids.find(gid);
        if (it == m_.grids.end()) f.fail(field, fmt::format("GRID {} is not defined", gid));
        resolveGrid(it->second);
        return it->second.basic;
    }

    void resolveGrid(Grid& g) {
        if (doneGrids_.count(g.id)) return;
        if (!visitingGrids_.insert(g.id).second)
            Fields(m_.cards[g.card]).fail(1, fmt::format("coordinate systems and GRIDs refer to each other in a cycle "
                                                         "through GRID {}: break the cycle", g.id));
        const Fields f(m_.cards[g.card]);
        g.basic = toBasic(g.cp, g.x, f, 1);
        if (g.cd) coord(g.cd, f, 5);
        visitingGrids_.erase(g.id);
        doneGrids_.insert(g.id);
    }

private:
    void resolveCoord(Coord& c) {
        if (c.resolved) return;
        const Fields f(m_.cards[c.card]);
        const size_t idField = size_t(c.field);
        if (!visitingCoords_.insert(c.id).second)
            f.fail(idField + 1, fmt::format("coordinate system {} is defined through itself (a cycle "
                                                             "of RID or GRID references): break the cycle", c.id));
        V3 a, b, p;
        if (c.byGrids) {
            a = gridBasic(c.grids[0], f, idField + 1);
            b = gridBasic(c.grids[1], f, idField + 2);
            p = gridBasic(c.grids[2], f, idField + 3);
        } else {
            a = toBasic(c.rid, {c.abc[0], c.abc[1], c.abc[2]}, f, 1);
            b = toBasic(c.rid, {c.abc[3], c.abc[4], c.abc[5]}, f, 1);
            p = toBasic(c.rid, {c.abc[6], c.abc[7], c.abc[8]}, f, 1);
        }
        const V3 z = sub(b, a);
        const V3 y = cross(z, sub(p, a));
        const double scaleLen = std::max({norm(z), norm(sub(p, a)), 1e-300});
        if (norm(z) <= 1e-12 * scaleLen || norm(y) <= 1e-12 * scaleLen * scaleLen)
            f.failCard(fmt::format("coordinate system {}: the three points are {} (A and B must differ and C must be "
                                   "off the line AB)", c.id, norm(z) <= 1e-12 * scaleLen ? "degenerate" : "on one line"));
        const V3 e3 = scale(z, 1 / norm(z));
        const V3 e2 = scale(y, 1 / norm(y));
        c.origin = a;
        c.axes = {cross(e2, e3), e2, e3};
        c.resolved = true;
        visitingCoords_.erase(c.id);
    }

    Model& m_;
    std::set<int> visitingCoords_, visitingGrids_, doneGrids_;
};

const Property& property(const Model& m, const LineElement& e, const Fields& f) {
    const auto it = m.properties.find(e.pid);
    if (it == m.properties.end()) f.fail(1, fmt::format("property {} is not defined", e.pid));
    const std::string& t = it->second.type;
    const bool ok = e.type == "CBAR"    ? (t == "PBAR" || t == "PBARL")
                    : e.type == "CBEAM" ? (t == "PBEAM" || t == "PBEAML")
                                        : t == "PROD";
    if (!ok)
        f.fail(1, fmt::format("property {} is a {} (at {}:{}), which a {} cannot use", e.pid, t, it->second.loc.file,
                              it->second.loc.line, e.type));
    return it->second;
}

void material(const Model& m, int mid, const Fields& f, size_t field, const std::string& who) {
    if (!m.materials.count(mid)) f.fail(field, fmt::format("{}material {} is not defined (no MAT1 {})", who, mid, mid));
}

void checkElement(const Model& m, const LineElement& e, Resolver& r) {
    const Fields f(m.cards[e.card]);
    const bool conrod = e.type == "CONROD";
    const V3 a = r.gridBasic(e.ga, f, conrod ? 1 : 2);
    const V3 b = r.gridBasic(e.gb, f, conrod ? 2 : 3);
    const V3 axis = sub(b, a);
    if (norm(axis) == 0) f.fail(conrod ? 2 : 3, fmt::format("GRIDs {} and {} are at the same place (zero length)", e.ga, e.gb));
    if (conrod) { material(m, e.mid, f, 3, ""); return; }
    const Property& p = property(m, e, f);
    const Fields pf(m.cards[p.card]);
    material(m, p.mid, pf, 1, "");
    if (e.type == "CROD") return;
    V3 v = e.v;
    if (e.g0) {
        if (e.g0 == e.ga || e.g0 == e.gb) f.fail(4, "G0 must differ from GA and GB");
        v = sub(r.gridBasic(e.g0, f, 4), a);
    } else if (!e.hasOrientation) {
        f.fail(4, "missing: the orientation vector (X1, X2, X3) or a GRID G0 is required");
    }
    if (norm(cross(axis, v)) <= 1e-9 * norm(axis) * norm(v))
        f.fail(4, "the orientation vector is parallel to the element axis (or zero): it must give the element's plane 1");
}

void checkGridRef(const Model& m, int gid, const Fields& f, size_t field) {
    if (!m.grids.count(gid)) f.fail(field, fmt::format("GRID {} is not defined", gid));
}

void checkMasses(const Model& m, Resolver& r) {
    for (const auto& [id, k] : m.conm2) {
        const Fields f(m.cards[k.card]);
        checkGridRef(m, k.grid, f, 1);
        if (k.cid) r.coord(k.cid, f, 2);
    }
    for (const auto& [id, k] : m.conm1) {
        const Fields f(m.cards[k.card]);
        checkGridRef(m, k.grid, f, 1);
        if (k.cid) r.coord(k.cid, f, 2);
    }
    for (const auto& [id, s] : m.scalars) {
        const Fields f(m.cards[s.card]);
        if (s.g1) checkGridRef(m, s.g1, f, 2);
        if (s.g2) checkGridRef(m, s.g2, f, 4);
        if (s.hasValue) continue;
        const bool mass = s.type == "CMASS1";
        if (!(mass ? m.pmass : m.pelas).count(s.pid))
            f.fail(1, fmt::format("property {} is not defined (no {} {})", s.pid, mass ? "PMASS" : "PELAS", s.pid));
    }
}

void checkRigids(const Model& m) {
    std::map<std::pair<int, char>, int> dependentOf;   // (GRID, component) -> rigid element
    for (const auto& [id, rg] : m.rigids) {
        const Fields f(m.cards[rg.card]);
        checkGridRef(m, rg.gn, f, 1);
        for (size_t k = 0; k < rg.dependent.size(); ++k) {
            const size_t field = rg.type == "RBAR" ? 2 : 3 + k;
            const int g = rg.dependent[k];
            checkGridRef(m, g, f, field);
            if (g == rg.gn) f.fail(field, fmt::format("GRID {} is both independent and dependent", g));
            for (char c : rg.cm) {
                const auto [it, fresh] = dependentOf.emplace(std::make_pair(g, c), id);
                if (!fresh)
                    f.fail(field, fmt::format("component {} of GRID {} is already dependent in rigid element {}: a DOF "
                                              "may be dependent only once", c, g, it->second));
            }
        }
    }
}

void checkConstraints(const Model& m) {
    std::set<int> spcSets;
    for (const Spc& s : m.spcs) {
        spcSets.insert(s.sid);
        if (s.inThruRange || m.grids.count(s.grid)) continue;
        const RawCard& c = m.cards[s.card];
        for (size_t i = 0; i < c.data.size(); ++i)
            if (c.data[i].loc.col == s.loc.col && c.data[i].loc.line == s.loc.line)
                Fields(c).fail(i, fmt::format("GRID {} is not defined", s.grid));
    }
    for (const auto& [sid, sets] : m.spcadd) {
        for (int s : sets)
            if (!spcSets.count(s)) {
                for (const RawCard& c : m.cards)
                    if (c.name == "SPCADD" && parseNastranInt(c.data[0].text) == sid)
                        for (size_t i = 1; i < c.data.size(); ++i)
                            if (parseNastranInt(c.data[i].text) == s)
                                Fields(c).fail(i, fmt::format("SPC set {} is not defined (no SPC or SPC1 with SID {})", s, s));
            }
    }
    if (m.caseSpc && !spcSets.count(*m.caseSpc) && !m.spcadd.count(*m.caseSpc))
        throw BulkError(m.caseSpcLoc,
                        fmt::format("case control SPC = {}: no SPC, SPC1 or SPCADD card has SID {}", *m.caseSpc, *m.caseSpc));
    if (m.caseMethod && !m.eigen.count(*m.caseMethod))
        throw BulkError(m.caseMethodLoc,
                        fmt::format("case control METHOD = {}: no EIGRL or EIGR card has SID {}", *m.caseMethod,
                                    *m.caseMethod));
}

}  // namespace

void checkModel(Model& m) {
    Resolver r(m);
    for (auto& [id, g] : m.grids) r.resolveGrid(g);
    for (auto& [id, c] : m.coords) r.coord(id, Fields(m.cards[c.card]), 0);
    for (const auto& [id, e] : m.elements) checkElement(m, e, r);
    for (const auto& [id, p] : m.properties) {
        if (p.type == "PBAR" || p.type == "PBEAM" || p.type == "PROD" || p.type == "PBARL" || p.type == "PBEAML")
            material(m, p.mid, Fields(m.cards[p.card]), 1, "");
    }
    checkMasses(m, r);
    checkRigids(m);
    checkConstraints(m);
}

}  // namespace tt::nastran
