// NASTRAN bulk-data cards to a checked Model: one reader per card, then the
// references (GRIDs, properties, materials, coordinate systems) checked.
#include "nastran/bulk.hpp"

#include <cmath>
#include <functional>
#include <set>
#include <fmt/format.h>
#include "nastran/fields.hpp"
#include "nastran/lexer.hpp"

namespace tt::nastran {

namespace {

int currentCard = -1;
}  // namespace

const std::vector<const char*>& fieldNames(const std::string& card) {
    static const std::map<std::string, std::vector<const char*>> names = {
        {"GRID", {"ID", "CP", "X1", "X2", "X3", "CD", "PS", "SEID"}},
        {"CORD2R", {"CID", "RID", "A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"}},
        {"CORD2C", {"CID", "RID", "A1", "A2", "A3", "B1", "B2", "B3", "C1", "C2", "C3"}},
        {"CORD1R", {"CIDA", "G1A", "G2A", "G3A", "CIDB", "G1B", "G2B", "G3B"}},
        {"CBAR", {"EID", "PID", "GA", "GB", "X1/G0", "X2", "X3", "OFFT", "PA", "PB", "W1A", "W2A", "W3A", "W1B", "W2B", "W3B"}},
        {"CBEAM", {"EID", "PID", "GA", "GB", "X1/G0", "X2", "X3", "OFFT/BIT", "PA", "PB", "W1A", "W2A", "W3A", "W1B",
                   "W2B", "W3B", "SA", "SB"}},
        {"CROD", {"EID", "PID", "G1", "G2"}},
        {"CONROD", {"EID", "G1", "G2", "MID", "A", "J", "C", "NSM"}},
        {"PBAR", {"PID", "MID", "A", "I1", "I2", "J", "NSM", "", "C1", "C2", "D1", "D2", "E1", "E2", "F1", "F2", "K1",
                  "K2", "I12"}},
        {"PBARL", {"PID", "MID", "GROUP", "TYPE", "", "", "", "", "DIM1", "DIM2", "DIM3", "DIM4", "DIM5", "DIM6"}},
        {"PBEAML", {"PID", "MID", "GROUP", "TYPE", "", "", "", "", "DIM1(A)", "DIM2(A)", "DIM3(A)", "DIM4(A)",
                    "DIM5(A)", "DIM6(A)"}},
        {"PBEAM", {"PID", "MID", "A(A)", "I1(A)", "I2(A)", "I12(A)", "J(A)", "NSM(A)"}},
        {"PROD", {"PID", "MID", "A", "J", "C", "NSM"}},
        {"MAT1", {"MID", "E", "G", "NU", "RHO", "A", "TREF", "GE", "ST", "SC", "SS", "MCSID"}},
        {"CONM2", {"EID", "G", "CID", "M", "X1", "X2", "X3", "", "I11", "I21", "I22", "I31", "I32", "I33"}},
        {"CONM1", {"EID", "G", "CID", "M11", "M21", "M22", "M31", "M32", "M33", "M41", "M42", "M43", "M44", "M51",
                   "M52", "M53", "M54", "M55", "M61", "M62", "M63", "M64", "M65", "M66"}},
        {"CMASS1", {"EID", "PID", "G1", "C1", "G2", "C2"}},
        {"CMASS2", {"EID", "M", "G1", "C1", "G2", "C2"}},
        {"CELAS1", {"EID", "PID", "G1", "C1", "G2", "C2"}},
        {"CELAS2", {"EID", "K", "G1", "C1", "G2", "C2", "GE", "S"}},
        {"PMASS", {"PID1", "M1", "PID2", "M2", "PID3", "M3", "PID4", "M4"}},
        {"PELAS", {"PID1", "K1", "GE1", "S1", "PID2", "K2", "GE2", "S2"}},
        {"RBE2", {"EID", "GN", "CM", "GM1", "GM2", "GM3", "GM4", "GM5"}},
        {"RBAR", {"EID", "GA", "GB", "CNA", "CNB", "CMA", "CMB", "ALPHA"}},
        {"SPC", {"SID", "G1", "C1", "D1", "G2", "C2", "D2"}},
        {"SPC1", {"SID", "C", "G1", "G2", "G3", "G4", "G5", "G6"}},
        {"SPCADD", {"SID", "S1", "S2", "S3", "S4", "S5", "S6", "S7"}},
        {"PARAM", {"N", "V1", "V2"}},
        {"EIGRL", {"SID", "V1", "V2", "ND", "MSGLVL", "MAXSET", "SHFSCL", "NORM"}},
        {"EIGR", {"SID", "METHOD", "F1", "F2", "NE", "ND", "", "", "NORM", "G", "C"}}};
    static const std::vector<const char*> none;
    const auto it = names.find(card);
    return it == names.end() ? none : it->second;
}

namespace {   // index of the card being read, stored in what it defines

template <class Map>
void insertUnique(Map& map, int id, typename Map::mapped_type v, const Fields& f, const char* kind) {
    v.card = currentCard;
    const auto [it, fresh] = map.emplace(id, std::move(v));
    if (!fresh)
        f.fail(0, fmt::format("{} {} is defined twice (first at {}:{})", kind, id, it->second.loc.file, it->second.loc.line));
}

void readGrid(const RawCard& c, Model& m) {
    const Fields f(c);
    Grid g;
    g.id = f.id(0);
    g.cp = f.ref(1);
    for (int k = 0; k < 3; ++k) g.x[k] = f.real(2 + k, 0.0);
    g.cd = f.ref(5);
    g.ps = f.components(6, false);
    f.unsupported(7, "a superelement (SEID)");
    f.noMore(8);
    g.loc = c.loc;
    insertUnique(m.grids, g.id, g, f, "GRID");
}

void readCord2(const RawCard& c, Model& m, char type) {
    const Fields f(c);
    Coord k;
    k.id = f.id(0);
    k.rid = f.ref(1);
    k.type = type;
    for (int i = 0; i < 9; ++i) k.abc[i] = f.real(2 + i);
    f.noMore(11);
    k.loc = c.loc;
    insertUnique(m.coords, k.id, k, f, "coordinate system");
}

void readCord1r(const RawCard& c, Model& m) {
    const Fields f(c);
    for (size_t base : {size_t(0), size_t(4)}) {
        if (base == 4 && f.blank(4)) break;
        Coord k;
        k.id = f.id(base);
        k.byGrids = true;
        k.field = int(base);
        for (int i = 0; i < 3; ++i) k.grids[i] = f.id(base + 1 + i);
        k.loc = c.loc;
        insertUnique(m.coords, k.id, k, f, "coordinate system");
    }
    f.noMore(8);
}

void readOrientation(const Fields& f, LineElement& e) {
    // X1 an integer: G0; a real: the vector (NASTRAN's rule for field 6).
    if (!f.blank(4) && parseNastranInt(f.text(4))) {
        e.g0 = f.id(4);
        if (!f.blank(5) || !f.blank(6)) f.fail(5, "must be blank when field 6 gives a GRID (G0)");
    } else {
        for (int k = 0; k < 3; ++k) e.v[k] = f.real(4 + k, 0.0);
        e.hasOrientation = !f.blank(4) || !f.blank(5) || !f.blank(6);
    }
}

void readBar(const RawCard& c, Model& m) {
    const bool beam = c.name == "CBEAM";
    const Fields f(c);
    LineElement e;
    e.type = c.name;
    e.id = f.id(0);
    e.pid = f.ref(1, e.id);
    e.ga = f.id(2);
    e.gb = f.id(3);
    if (e.ga == e.gb) f.fail(3, fmt::format("GB equals GA ({}): an element needs two different GRIDs", e.ga));
    readOrientation(f, e);
    if (!f.blank(7) && f.text(7) != "GGG") f.unsupported(7, "an orientation or offset option other than GGG");
    for (size_t i = 8; i < 16; ++i) {
        if (f.blank(i)) continue;
        if (i < 10) f.unsupported(i, "a pin flag");
        const auto v = parseNastranReal(f.text(i));
        if (!v || *v != 0.0) f.unsupported(i, "an offset");
    }
    if (beam) { f.unsupported(16, "a scalar point for warping (SA)"); f.unsupported(17, "a scalar point for warping (SB)"); }
    f.noMore(beam ? 18 : 16);
    e.loc = c.loc;
    insertUnique(m.elements, e.id, e, f, "element");
}

void readRod(const RawCard& c, Model& m) {
    const Fields f(c);
    LineElement e;
    e.type = c.name;
    e.id = f.id(0);
    e.pid = f.ref(1, e.id);
    e.ga = f.id(2);
    e.gb = f.id(3);
    if (e.ga == e.gb) f.fail(3, fmt::format("G2 equals G1 ({}): an element needs two different GRIDs", e.ga));
    f.noMore(4);
    e.loc = c.loc;
    insertUnique(m.elements, e.id, e, f, "element");
}

void readConrod(const RawCard& c, Model& m) {
    const Fields f(c);
    LineElement e;
    e.type = c.name;
    e.id = f.id(0);
    e.ga = f.id(1);
    e.gb = f.id(2);
    if (e.ga == e.gb) f.fail(2, fmt::format("G2 equals G1 ({}): an element needs two different GRIDs", e.ga));
    e.mid = f.id(3);
    e.a = f.real(4);
    e.j = f.real(5, 0.0);
    f.real(6, 0.0);
    e.nsm = f.real(7, 0.0);
    if (e.a <= 0) f.fail(4, "the area must be positive");
    f.noMore(8);
    e.loc = c.loc;
    insertUnique(m.elements, e.id, e, f, "element");
}

void readPbar(const RawCard& c, Model& m) {
    const Fields f(c);
    Property p;
    p.type = c.name;
    p.id = f.id(0);
    p.mid = f.id(1);
    p.a = f.real(2, 0.0);
    p.i1 = f.real(3, 0.0);
    p.i2 = f.real(4, 0.0);
    p.j = f.real(5, 0.0);
    p.nsm = f.real(6, 0.0);
    for (size_t i = 8; i < 16; ++i) f.real(i, 0.0);
    p.k1 = f.real(16, 0.0);   // blank: infinite shear stiffness (QRG PBAR)
    p.k2 = f.real(17, 0.0);
    if (p.k1 < 0 || p.k2 < 0) f.fail(p.k1 < 0 ? 16 : 17, "a shear factor must not be negative");
    p.i12 = f.real(18, 0.0);
    if (p.a < 0 || p.i1 < 0 || p.i2 < 0 || p.j < 0) f.failCard("A, I1, I2 and J must not be negative");
    f.noMore(19);
    p.loc = c.loc;
    insertUnique(m.properties, p.id, p, f, "property");
}

void readProd(const RawCard& c, Model& m) {
    const Fields f(c);
    Property p;
    p.type = c.name;
    p.id = f.id(0);
    p.mid = f.id(1);
    p.a = f.real(2);
    if (p.a <= 0) f.fail(2, "the area must be positive");
    p.j = f.real(3, 0.0);
    f.real(4, 0.0);
    p.nsm = f.real(5, 0.0);
    f.noMore(6);
    p.loc = c.loc;
    insertUnique(m.properties, p.id, p, f, "property");
}

// Number of dimensions of the PBARL/PBEAML shapes we know (QRG, PBARL).
int shapeDims(const std::string& s) {
    if (s == "ROD") return 1;
    if (s == "TUBE" || s == "BAR") return 2;
    if (s == "BOX" || s == "I") return s == "BOX" ? 4 : 6;
    return 0;
}

void readPbarl(const RawCard& c, Model& m) {
    const Fields f(c);
    Property p;
    p.type = c.name;
    p.id = f.id(0);
    p.mid = f.id(1);
    if (!f.blank(2) && f.text(2) != "MSCBML0" && f.text(2) != "MSCBMLO")
        f.fail(2, fmt::format("cross-section library \"{}\" is not supported (only the standard MSCBML0)", f.text(2)));
    if (f.blank(3)) f.fail(3, "missing (the section type: ROD, TUBE, BAR, BOX or I)");
    p.shape = f.text(3);
    const int n = shapeDims(p.shape);
    if (n == 0) f.fail(3, fmt::format("section type \"{}\" is not supported (ROD, TUBE, BAR, BOX, I)", p.shape));
    // PBARL: DIM1..DIMn, NSM from field 9 of line 2; PBEAML: DIM1..DIMn, NSM at end A (stations not supported).
    for (int k = 0; k < n; ++k) {
        p.dims.push_back(f.real(8 + k));
        if (p.dims.back() <= 0) f.fail(8 + k, fmt::format("DIM{} must be positive", k + 1));
    }
    p.nsm = f.real(8 + n, 0.0);
    for (size_t i = 9 + n; i < f.size(); ++i)
        if (!f.blank(i)) f.fail(i, c.name == "PBEAML" ? "a tapered beam (stations beyond end A) is not supported"
                                                     : "unexpected value after NSM");
    p.loc = c.loc;
    insertUnique(m.properties, p.id, p, f, "property");
}

void readPbeam(const RawCard& c, Model& m) {
    const Fields f(c);
    Property p;
    p.type = c.name;
    p.id = f.id(0);
    p.mid = f.id(1);
    p.a = f.real(2);
    p.i1 = f.real(3, 0.0);
    p.i2 = f.real(4, 0.0);
    p.i12 = f.real(5, 0.0);
    p.j = f.real(6, 0.0);
    p.nsm = f.real(7, 0.0);
    if (p.a <= 0) f.fail(2, "the area must be positive");
    p.k1 = p.k2 = 1.0;   // QRG PBEAM defaults
    // Line 2: stress points of end A; then station lines (SO in field 2), which
    // must repeat end A (a uniform beam); then K1 K2 ...; then the offsets M, N.
    const size_t lines = (f.size() + 7) / 8;
    size_t l = 2;
    const double endA[6] = {p.a, p.i1, p.i2, p.i12, p.j, p.nsm};
    while (l < lines && (f.text(8 * l) == "YES" || f.text(8 * l) == "YESA" || f.text(8 * l) == "NO")) {
        const std::string so = f.text(8 * l);
        f.real(8 * l + 1);   // X/XB
        for (size_t k = 0; k < 6; ++k)
            if (!f.blank(8 * l + 2 + k) && f.real(8 * l + 2 + k) != endA[k])
                f.fail(8 * l + 2 + k, "a tapered beam (a station that differs from end A) is not supported");
        l += so == "YES" ? 2 : 1;
    }
    if (l < lines) {
        p.k1 = f.real(8 * l, 1.0);
        p.k2 = f.real(8 * l + 1, 1.0);
        for (size_t k = 2; k < 8; ++k) f.real(8 * l + k, 0.0);
        ++l;
    }
    if (l < lines) {
        for (size_t k = 0; k < 8; ++k)
            if (f.real(8 * l + k, 0.0) != 0.0) f.unsupported(8 * l + k, "a neutral-axis or shear-centre offset");
        ++l;
    }
    f.noMore(8 * l);
    p.loc = c.loc;
    insertUnique(m.properties, p.id, p, f, "property");
}

void readMat1(const RawCard& c, Model& m) {
    const Fields f(c);
    Material mat;
    mat.id = f.id(0);
    const bool hasE = !f.blank(1), hasG = !f.blank(2), hasNu = !f.blank(3);
    mat.e = f.real(1, 0.0);
    mat.g = f.real(2, 0.0);
    mat.nu = f.real(3, 0.0);
    mat.rho = f.real(4, 0.0);
    for (size_t i = 5; i < 11; ++i) f.real(i, 0.0);
    f.ref(11);
    f.noMore(12);
    if (!hasE && !hasG) f.fail(1, "E and G are both blank (give E, G or both)");
    // NASTRAN's rule for the missing one (QRG, MAT1 remark 3).
    if (hasE && hasG && !hasNu) mat.nu = mat.e / (2 * mat.g) - 1;
    else if (hasE && !hasG) mat.g = hasNu ? mat.e / (2 * (1 + mat.nu)) : 0.0;
    else if (!hasE && hasG) mat.e = 2 * (1 + mat.nu) * mat.g;
    if (mat.e < 0 || mat.g < 0 || mat.rho < 0) f.failCard("E, G and RHO must not be negative");
    mat.loc = c.loc;
    insertUnique(m.materials, mat.id, mat, f, "material");
}

void readConm2(const RawCard& c, Model& m) {
    const Fields f(c);
    Conm2 k;
    k.id = f.id(0);
    k.grid = f.id(1);
    const long long cid = f.integer(2, 0);
    if (cid == -1) f.fail(2, "CID = -1 (offsets as basic coordinates of the mass) is not supported; give the offset from the GRID");
    if (cid < 0) f.fail(2, fmt::format("expected 0, -1 or a coordinate system id, got {}", cid));
    k.cid = int(cid);
    k.m = f.real(3);
    if (k.m < 0) f.fail(3, "the mass must not be negative");
    for (int i = 0; i < 3; ++i) k.offset[i] = f.real(4 + i, 0.0);
    for (int i = 0; i < 6; ++i) k.inertia[i] = f.real(8 + i, 0.0);
    f.noMore(14);
    k.loc = c.loc;
    insertUnique(m.conm2, k.id, k, f, "CONM2");
}

void readConm1(const RawCard& c, Model& m) {
    const Fields f(c);
    Conm1 k;
    k.id = f.id(0);
    k.grid = f.id(1);
    k.cid = f.ref(2);
    // M11..M66 lower triangle; fields 4-8 of line 1, then the continuations.
    for (int i = 0; i < 21; ++i) k.m[i] = f.real(3 + i, 0.0);
    f.noMore(24);
    k.loc = c.loc;
    insertUnique(m.conm1, k.id, k, f, "CONM1");
}

void readScalar(const RawCard& c, Model& m) {
    const bool byValue = c.name.back() == '2';
    const bool mass = c.name.rfind("CMASS", 0) == 0;
    const Fields f(c);
    Scalar s;
    s.type = c.name;
    s.id = f.id(0);
    if (byValue) { s.value = f.real(1, 0.0); s.hasValue = true; }
    else s.pid = f.ref(1, s.id);
    s.g1 = f.ref(2);
    s.c1 = s.g1 ? f.component(3) : 0;
    s.g2 = f.ref(4);
    s.c2 = s.g2 ? f.component(5) : 0;
    if (!s.g1 && !s.g2) f.fail(2, "G1 and G2 are both blank (the element connects nothing)");
    if ((s.g1 && s.c1 == 0) || (s.g2 && s.c2 == 0)) f.fail(s.g1 && s.c1 == 0 ? 3 : 5, "scalar points are not supported: give a component 1 to 6");
    if (byValue && !mass) { f.real(6, 0.0); f.real(7, 0.0); f.noMore(8); }
    else f.noMore(6);
    s.loc = c.loc;
    insertUnique(m.scalars, s.id, s, f, "scalar element");
}

void readPairs(const RawCard& c, std::map<int, double>& into, const char* what) {
    const Fields f(c);
    const size_t step = c.name == "PELAS" ? 4 : 2;
    for (size_t i = 0; i < 8; i += step) {
        if (f.blank(i)) continue;
        const int pid = f.id(i);
        const double v = f.real(i + 1);
        if (step == 4) { f.real(i + 2, 0.0); f.real(i + 3, 0.0); }
        if (!into.emplace(pid, v).second) f.fail(i, fmt::format("{} {} is defined twice", what, pid));
    }
    f.noMore(8);
}

void readRbe2(const RawCard& c, Model& m) {
    const Fields f(c);
    Rigid r;
    r.type = c.name;
    r.id = f.id(0);
    r.gn = f.id(1);
    r.cm = f.components(2);
    for (size_t i = 3; i < f.size(); ++i) {
        if (f.blank(i)) continue;
        if (parseNastranInt(f.text(i))) { r.dependent.push_back(f.id(i)); continue; }
        if (!parseNastranReal(f.text(i))) f.fail(i, fmt::format("expected a dependent GRID id, got \"{}\"", f.text(i)));
        for (size_t k = i + 1; k < f.size(); ++k) f.unsupported(k, "a value after ALPHA");   // ALPHA: thermal only
        break;
    }
    if (r.dependent.empty()) f.fail(3, "missing (at least one dependent GRID GM1)");
    r.loc = c.loc;
    insertUnique(m.rigids, r.id, r, f, "rigid element");
}

void readRbar(const RawCard& c, Model& m) {
    const Fields f(c);
    Rigid r;
    r.type = c.name;
    r.id = f.id(0);
    const int ga = f.id(1), gb = f.id(2);
    const std::string cna = f.components(3, false), cnb = f.components(4, false);
    const std::string cma = f.components(5, false), cmb = f.components(6, false);
    f.real(7, 0.0);
    f.noMore(8);
    // Only the common form: all six at one end independent, the other end dependent.
    if (cna == "123456" && cnb.empty() && (cmb.empty() || cmb == "123456") && cma.empty()) { r.gn = ga; r.dependent = {gb}; }
    else if (cnb == "123456" && cna.empty() && (cma.empty() || cma == "123456") && cmb.empty()) { r.gn = gb; r.dependent = {ga}; }
    else f.fail(3, "only CNA = 123456 (or CNB = 123456) with the other end fully dependent is supported");
    r.cm = "123456";
    r.loc = c.loc;
    insertUnique(m.rigids, r.id, r, f, "rigid element");
}

void readSpc(const RawCard& c, Model& m) {
    const Fields f(c);
    const int sid = f.id(0);
    for (size_t base : {size_t(1), size_t(4)}) {
        if (base == 4 && f.blank(4)) break;
        Spc s{sid, f.id(base), f.components(base + 1), f.real(base + 2, 0.0), f.loc(base), currentCard, false};
        if (s.value != 0) f.fail(base + 2, "an enforced displacement is not supported in a modal model (leave it 0.0)");
        m.spcs.push_back(s);
    }
    f.noMore(7);
}

void readSpc1(const RawCard& c, Model& m) {
    const Fields f(c);
    const int sid = f.id(0);
    const std::string comps = f.components(1);
    if (f.text(3) == "THRU") {
        const int a = f.id(2), b = f.id(4);
        if (b < a) f.fail(4, fmt::format("THRU range {} to {} goes down", a, b));
        f.noMore(5);
        for (int g = a; g <= b; ++g) m.spcs.push_back({sid, g, comps, 0.0, f.loc(2), currentCard, true});
        return;
    }
    for (size_t i = 2; i < f.size(); ++i)
        if (!f.blank(i)) m.spcs.push_back({sid, f.id(i), comps, 0.0, f.loc(i), currentCard, false});
    if (f.blank(2)) f.fail(2, "missing (at least one GRID)");
}

void readSpcadd(const RawCard& c, Model& m) {
    const Fields f(c);
    const int sid = f.id(0);
    std::vector<int> sets;
    for (size_t i = 1; i < f.size(); ++i)
        if (!f.blank(i)) sets.push_back(f.id(i));
    if (sets.empty()) f.fail(1, "missing (at least one SPC set)");
    if (!m.spcadd.emplace(sid, sets).second) f.fail(0, fmt::format("SPCADD {} is defined twice", sid));
}

void readParam(const RawCard& c, Model& m) {
    const Fields f(c);
    if (f.blank(0)) f.fail(0, "missing (the parameter name)");
    const std::string name = f.text(0);
    if (name == "COUPMASS") f.integer(1);
    if (name == "WTMASS" && f.real(1) <= 0) f.fail(1, "WTMASS must be positive");
    if (name == "AUTOSPC" && f.text(1) != "YES" && f.text(1) != "NO") f.fail(1, "expected YES or NO");
    m.params.emplace(name, f.text(1));
}

void readEigrl(const RawCard& c, Model& m) {
    const Fields f(c);
    EigenMethod e;
    e.type = c.name;
    e.sid = f.id(0);
    e.hasV1 = !f.blank(1);
    e.v1 = f.real(1, 0.0);
    e.hasV2 = !f.blank(2);
    e.v2 = f.real(2, 0.0);
    e.nd = int(f.integer(3, 0));
    if (e.nd < 0) f.fail(3, "the number of roots must not be negative");
    if (!e.hasV2 && e.nd == 0) f.fail(3, "give ND (the number of roots) or V2 (the highest frequency)");
    e.loc = c.loc;
    insertUnique(m.eigen, e.sid, e, f, "eigenvalue method");
}

void readEigr(const RawCard& c, Model& m) {
    const Fields f(c);
    EigenMethod e;
    e.type = c.name;
    e.sid = f.id(0);
    e.hasV1 = !f.blank(2);
    e.v1 = f.real(2, 0.0);
    e.hasV2 = !f.blank(3);
    e.v2 = f.real(3, 0.0);
    e.nd = int(f.integer(5, 0));
    if (e.nd < 0) f.fail(5, "the number of roots must not be negative");
    e.loc = c.loc;
    insertUnique(m.eigen, e.sid, e, f, "eigenvalue method");
}

using Reader = std::function<void(const RawCard&, Model&)>;

const std::map<std::string, Reader>& readers() {
    static const std::map<std::string, Reader> r = {
        {"GRID", readGrid},
        {"CORD2R", [](const RawCard& c, Model& m) { readCord2(c, m, 'R'); }},
        {"CORD2C", [](const RawCard& c, Model& m) { readCord2(c, m, 'C'); }},
        {"CORD1R", readCord1r},
        {"CBAR", readBar}, {"CBEAM", readBar}, {"CROD", readRod}, {"CONROD", readConrod},
        {"PBAR", readPbar}, {"PBARL", readPbarl}, {"PBEAML", readPbarl}, {"PBEAM", readPbeam}, {"PROD", readProd},
        {"MAT1", readMat1}, {"CONM2", readConm2}, {"CONM1", readConm1},
        {"CMASS1", readScalar}, {"CMASS2", readScalar}, {"CELAS1", readScalar}, {"CELAS2", readScalar},
        {"PMASS", [](const RawCard& c, Model& m) { readPairs(c, m.pmass, "PMASS"); }},
        {"PELAS", [](const RawCard& c, Model& m) { readPairs(c, m.pelas, "PELAS"); }},
        {"RBE2", readRbe2}, {"RBAR", readRbar},
        {"SPC", readSpc}, {"SPC1", readSpc1}, {"SPCADD", readSpcadd},
        {"PARAM", readParam}, {"EIGRL", readEigrl}, {"EIGR", readEigr}};
    return r;
}

// Cards that would change the structure (elements, constraints, loads on the
// mass) if ignored: an error. Everything else unknown is a warning.
bool changesStructure(const std::string& name) {
    static const std::set<std::string> known = {
        "MPC", "MPCADD", "RBE1", "RBE3", "RSPLINE", "RROD", "RTRPLT", "RBAR1", "RJOINT", "SUPORT", "SUPORT1",
        "SPCD", "SPCOID", "GENEL", "DMIG", "CORD1C", "CORD1S", "CORD2S", "SEQGP", "SPOINT", "EPOINT",
        "MAT2", "MAT8", "MAT9", "PBUSH", "PSHELL", "PSOLID", "PCOMP", "PBEND", "PBCOMP", "PBEAM3", "PBRSECT",
        "PBMSECT", "PDAMP", "PVISC", "PGAP", "PSHEAR", "PBUSH1D", "PELAS1", "PMASS1", "BAROR", "BEAMOR", "GRDSET"};
    if (known.count(name)) return true;
    if (name == "CBARAO" || name.rfind("CORD", 0) == 0) return false;
    return name.size() > 1 && name[0] == 'C';   // element connection cards: CQUAD4, CBUSH, CDAMP1, ...
}

void readCard(const RawCard& c, Model& m) {
    ++m.cardCounts[c.name];
    currentCard = int(m.cards.size()) - 1;
    if (const auto r = readers().find(c.name); r != readers().end()) { r->second(c, m); return; }
    if (changesStructure(c.name))
        throw BulkError(c.loc, fmt::format("{}: card not supported by treeflx, and ignoring it would change the structure "
                                           "(supported: GRID, CORD1R/2R/2C, CBAR, CBEAM, CROD, CONROD, CONM1/2, "
                                           "CMASS1/2, CELAS1/2, RBE2, RBAR, SPC, SPC1, SPCADD); remove it or model it "
                                           "with those", c.name));
    m.warnings.push_back(fmt::format("{}:{}:{}: warning: {}: card not used by treeflx, ignored", c.loc.file, c.loc.line,
                                     c.loc.col, c.name));
}

}  // namespace

int Model::coupmass() const {
    const auto p = params.find("COUPMASS");
    return p == params.end() ? -1 : int(*parseNastranInt(p->second));
}
double Model::wtmass() const {
    const auto p = params.find("WTMASS");
    return p == params.end() ? 1.0 : *parseNastranReal(p->second);
}
bool Model::autospc() const {
    const auto p = params.find("AUTOSPC");
    return p == params.end() || p->second != "NO";
}

void checkModel(Model& m);   // nastran/check.cpp

namespace {
Model build(const std::vector<RawCard>& cards, const CaseControl& cc) {
    Model m;
    m.caseSpc = cc.spc;
    m.caseMethod = cc.method;
    m.caseSpcLoc = cc.spcLoc;
    m.caseMethodLoc = cc.methodLoc;
    m.cards.reserve(cards.size());
    for (const RawCard& c : cards) { m.cards.push_back(c); readCard(m.cards.back(), m); }
    checkModel(m);
    return m;
}
}  // namespace

Model readBulk(const std::string& path) {
    CaseControl cc;
    const std::vector<RawCard> cards = lexBulkFile(path, cc);
    return build(cards, cc);
}

Model readBulkText(const std::string& text, const std::string& name) {
    CaseControl cc;
    const std::vector<RawCard> cards = lexBulk(text, name, cc);
    return build(cards, cc);
}

std::string summary(const Model& m) {
    std::string s = fmt::format("$ nastran: {} GRIDs\n", m.grids.size());
    std::map<std::string, int> byType;
    for (const auto& [id, e] : m.elements) ++byType[e.type];
    for (const auto& [id, e] : m.scalars) ++byType[e.type];
    for (const auto& [id, e] : m.rigids) ++byType[e.type];
    if (!m.conm2.empty()) byType["CONM2"] = int(m.conm2.size());
    if (!m.conm1.empty()) byType["CONM1"] = int(m.conm1.size());
    for (const auto& [type, n] : byType) s += fmt::format("$ nastran: {} {}\n", n, type);
    return s;
}

}  // namespace tt::nastran
