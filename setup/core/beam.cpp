// The flexible beam of the guided setup: questions, checking by
// tt::flex::checkSpec, the modes by tt::flex::buildBeam and the cards by
// tt::flex::addBeamToSpec (the code treeflx runs, setup/treeflx/main.cpp).
// The cards are written into the deck itself, after comment lines that record
// the inputs and the frequencies; nothing is written to disk before the deck
// is saved, and a recovered journal computes the same cards again. With
// geometric stiffness, GSTIFF cards as treeflx --geometric writes them
// (flex::beamGeometricStiffness). The recorded comment lines let an edited
// beam be computed again (beamAnswersOf, Wizard::recomputeBeam).
#include "core/beam.hpp"
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <sstream>
#include <stdexcept>
#include "core/question.hpp"
#include "core/wizard.hpp"
#include "util/format.hpp"
#include "flex/cards.hpp"
#include "flex/geometric.hpp"

namespace tt::setup {

namespace {

enum Q { Length, EI, GJ, EA, MassPerLength, Rotary, TipMass, TipInertia, Elements, Modes, Root, Axis, Origin, Zeta, Yref,
         KeepRigid, FirstNode };

// The reals of `text` (deck number syntax), or nullopt and why.
std::optional<std::vector<double>> reals(const std::string& text, std::string& why) {
    std::istringstream in(text);
    std::vector<double> v;
    for (std::string w; in >> w;) {
        double x = 0;
        RealStatus s = parseReal(w, x);
        if (s != RealStatus::Ok) {
            why = s == RealStatus::NonFinite ? fmt::format("expected a finite real, got \"{}\"", w)
                                             : fmt::format("expected a real, got \"{}\"", w);
            return std::nullopt;
        }
        v.push_back(x);
    }
    return v;
}

std::string countProblem(size_t n, std::initializer_list<size_t> allowed, const char* what) {
    for (size_t a : allowed)
        if (n == a) return "";
    return fmt::format("expected {}, got {} value{}", what, n, n == 1 ? "" : "s");
}

// The answer to question i, or its default when "" (nullopt: required, not given).
std::optional<std::string> effective(int i, const std::string& a) {
    if (!a.empty()) return a;
    const char* d = beamQuestions()[i].dflt;
    if (d[0]) return std::string(d);
    return std::nullopt;
}

}  // namespace

const std::vector<BeamQuestion>& beamQuestions() {
    static const std::vector<BeamQuestion> q = {
        {"LENGTH", "beam length (m)", "LENGTH: length of the beam, root to tip (m); required; > 0", ""},
        {"EI", "bending stiffness, both planes, or EIy EIz (N*m^2)",
         "EI: bending stiffness (N*m^2); required; one value for both planes, or two: EIy (about the beam's local "
         "y axis, deflection along z) and EIz (about local z, deflection along y); > 0", ""},
        {"GJ", "torsional stiffness (N*m^2)",
         "GJ: torsional stiffness (N*m^2); required; > 0; rarely matters for a beam that only bends (its torsion "
         "modes lie far above the bending ones); a solid round section has GJ = EI/(1+nu), about 0.77 EI", ""},
        {"EA", "axial stiffness (N)",
         "EA: axial stiffness (N); required; > 0; rarely matters for a beam that only bends (its axial modes lie "
         "far above the bending ones); a solid round section of radius r has EA = 4 EI/r^2", ""},
        {"MASS/LENGTH", "mass per length (kg/m)",
         "MASS/LENGTH: mass per length (kg/m); required; >= 0 (0 only with a tip mass)", ""},
        {"ROTARY", "rotary inertia per length: 0, or polar, y, z (kg*m)",
         "ROTARY: rotary inertia per length (kg*m); default 0 (none); or three values: polar (about the beam axis), "
         "about local y, about local z; each at most the sum of the other two (a solid section has polar = y + z)",
         "0"},
        {"TIP MASS", "point mass at the tip (kg)", "TIP MASS: point mass at the tip node (kg); default 0; >= 0", "0"},
        {"TIP INERTIA", "inertia of the tip mass: 0, or IXX IYY IZZ IXY IXZ IYZ (kg*m^2)",
         "TIP INERTIA: inertia of the tip mass about the tip node, body frame (kg*m^2); default 0 (none); or six "
         "values IXX IYY IZZ IXY IXZ IYZ (principal moments >= 0, triangle inequality)", "0"},
        {"ELEMENTS", "number of beam elements (nodes: elements + 1)",
         "ELEMENTS: number of finite elements; the nodes are numbered 1 (the root) to ELEMENTS + 1 (the tip); "
         "default 10; 1 to 500", "10"},
        {"MODES", "number of modes written to the deck",
         "MODES: number of modes (lowest frequencies first) written as MODE cards; default 4; >= 1 (fewer when the "
         "model has fewer)", "4"},
        {"ROOT", "root condition (the tip is free)",
         "ROOT: CLAMPED (the root is fixed to the body origin frame), PINNED (root translations fixed, rotations "
         "free) or FREE; rigid-body modes of PINNED and FREE beams are left out (the hinge gives those motions); "
         "default CLAMPED", "CLAMPED"},
        {"AXIS", "beam direction in the body frame",
         "AXIS: direction from root to tip in the body frame: x, y, z, -x, -y, -z or three values; default x; not "
         "zero", "x"},
        {"ORIGIN", "root position in the body frame, X Y Z (m)",
         "ORIGIN: position of the root node in the body frame, three values (m); default 0 0 0 (the hinge point)",
         "0 0 0"},
        {"ZETA", "damping ratio of every mode", "ZETA: modal damping ratio on every MODE card; default 0; >= 0", "0"},
        {"YREF", "reference for the beam's local y axis: auto, or three values",
         "YREF: the beam's local y axis is the part of this direction (body frame) normal to AXIS; it fixes which "
         "bending plane EIy and EIz belong to; default auto (body y, or body z for a beam along y); not parallel "
         "to AXIS", "auto"},
        {"KEEP RIGID", "keep the zero-frequency rigid-body modes? (yes/no)",
         "KEEP RIGID: yes also writes the rigid-body modes of a PINNED or FREE beam (0 Hz, as the first modes); "
         "no leaves them out (the hinge gives those motions); a CLAMPED beam has none; default no", "no"},
        {"FIRST NODE", "number of the root node",
         "FIRST NODE: the nodes are numbered FIRST NODE (root) to FIRST NODE + ELEMENTS (tip); default 1; >= 1 "
         "(node 0 is the body origin)", "1"},
    };
    return q;
}

std::string beamSyntax(int i, const std::string& text) {
    std::string why;
    switch (i) {
    case Elements: case Modes: case FirstNode: return checkInteger(text);
    case KeepRigid: {
        std::string u = upper(text);
        return u == "Y" || u == "YES" || u == "N" || u == "NO" ? "" : "expected yes or no, got \"" + text + "\"";
    }
    case Yref:
        if (upper(text) == "AUTO") return "";
        break;
    case Root: return checkKeyword(text, {"CLAMPED", "FREE", "PINNED"});
    case Axis: parseAxis(text, &why); return why;
    default: break;
    }
    std::optional<std::vector<double>> v = reals(text, why);
    if (!v) return why;
    size_t n = v->size();
    switch (i) {
    case EI: return countProblem(n, {1, 2}, "one value (both planes) or two (EIy EIz)");
    case Rotary:
        if (n == 1 && (*v)[0] != 0) return "expected 0 or three values (polar, y, z)";
        return countProblem(n, {1, 3}, "0 or three values (polar, y, z)");
    case TipInertia:
        if (n == 1 && (*v)[0] != 0) return "expected 0 or six values (IXX IYY IZZ IXY IXZ IYZ)";
        return countProblem(n, {1, 6}, "0 or six values (IXX IYY IZZ IXY IXZ IYZ)");
    case Origin: return countProblem(n, {3}, "three values (X Y Z)");
    case Yref: return countProblem(n, {3}, "auto or three values (X Y Z)");
    case Zeta:
        if (n == 1 && (*v)[0] < 0) return fmt::format("expected a damping ratio >= 0, got {}", text);
        return countProblem(n, {1}, "one value");
    default: return countProblem(n, {1}, "one value");
    }
}

flex::BeamSpec beamOf(const std::vector<std::string>& answers, double* zeta) {
    flex::BeamSpec s;
    // Neutral values for the questions not answered yet.
    s.length = 1;
    s.EIy = s.EIz = s.GJ = s.EA = 1;
    s.massPerLength = 1;
    s.tipMass = answers.size() > TipMass ? 0 : 1;
    s.yref = Eigen::Vector3d::Zero();   // as treeflx: the program's choice of the local y axis
    if (zeta) *zeta = 0;
    for (int i = 0; i < static_cast<int>(answers.size()); ++i) {
        std::optional<std::string> a = effective(i, answers[i]);
        if (!a || !beamSyntax(i, *a).empty()) continue;
        std::string why;
        bool text = i == Elements || i == Modes || i == Root || i == Axis || i == KeepRigid || i == FirstNode ||
                    (i == Yref && upper(*a) == "AUTO");
        std::vector<double> v = text ? std::vector<double>{} : *reals(*a, why);
        switch (i) {
        case Length: s.length = v[0]; break;
        case EI: s.EIy = v[0]; s.EIz = v.size() > 1 ? v[1] : v[0]; break;
        case GJ: s.GJ = v[0]; break;
        case EA: s.EA = v[0]; break;
        case MassPerLength: s.massPerLength = v[0]; break;
        case Rotary:
            if (v.size() == 3) { s.rotaryPolar = v[0]; s.rotaryY = v[1]; s.rotaryZ = v[2]; }
            break;
        case TipMass: s.tipMass = v[0]; break;
        case TipInertia:
            if (v.size() == 6) s.tipInertia << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
            break;
        case Elements: s.elements = *parseInteger(*a); break;
        case Modes: s.modes = *parseInteger(*a); break;
        case Root: {
            std::string u = upper(*a);
            s.bc = u == "FREE" ? flex::RootBC::Free : u == "PINNED" ? flex::RootBC::Pinned : flex::RootBC::Clamped;
            break;
        }
        case Axis: {
            std::vector<std::string> ax = *parseAxis(*a);
            double x = 0, y = 0, z = 0;
            parseReal(ax[0], x);
            parseReal(ax[1], y);
            parseReal(ax[2], z);
            s.axis = {x, y, z};
            break;
        }
        case Origin: s.origin = {v[0], v[1], v[2]}; break;
        case Zeta: if (zeta) *zeta = v[0]; break;
        case Yref: s.yref = v.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(v[0], v[1], v[2]); break;
        case KeepRigid: s.keepRigid = upper(*a)[0] == 'Y'; break;
        case FirstNode: s.firstNode = *parseInteger(*a); break;
        default: break;
        }
    }
    return s;
}

std::string beamMessage(const std::string& m) {
    // Longest option names first, so that --ei-y is not read as --ei.
    static const std::vector<std::pair<std::string, std::string>> names = {
        {"--mass-per-length", "MASS/LENGTH"}, {"--rotary-bending", "ROTARY y and z"}, {"--tip-inertia", "TIP INERTIA"},
        {"--first-node", "the first node"}, {"--rotary-y", "ROTARY y"}, {"--rotary-z", "ROTARY z"},
        {"--tip-mass", "TIP MASS"}, {"--elements", "ELEMENTS"}, {"--rotary", "ROTARY polar"}, {"--length", "LENGTH"},
        {"--origin", "ORIGIN"}, {"--modes", "MODES"}, {"--axis", "AXIS"}, {"--yref", "the local y reference"},
        {"--ei-y", "EI y"}, {"--ei-z", "EI z"}, {"--zeta", "ZETA"}, {"--ei", "EI"}, {"--gj", "GJ"}, {"--ea", "EA"},
    };
    std::string out;
    for (size_t i = 0; i < m.size();) {
        bool done = false;
        if (m.compare(i, 2, "--") == 0)
            for (const auto& [opt, name] : names)
                if (m.compare(i, opt.size(), opt) == 0) {
                    out += name;
                    i += opt.size();
                    done = true;
                    break;
                }
        if (!done) out += m[i++];
    }
    return out;
}

namespace {

std::string real(double x) { return formatReal(x); }

// A value of a NODE, MODE or SHAPE card in the deck's fixed format: the
// shortest round-trip form when it fits a 12-column field with a blank after
// it, else rounded to as many significant digits as fit (8 or more, far
// below the accuracy of the lumped-mass model).
std::string fixed(double x) {
    std::string s = formatReal(x);
    for (int digits = 16; s.size() > 11 && digits >= 1; --digits) {
        std::string t = fmt::format("{:.{}g}", x, digits);
        if (t.find_first_of(".eE") == std::string::npos) t += ".0";   // still a real
        if (t.size() <= 11) s = t;
    }
    return s;
}
bool allZero(std::initializer_list<double> v) {
    return std::all_of(v.begin(), v.end(), [](double x) { return x == 0 && !std::signbit(x); });
}

}  // namespace

BeamCards beamCards(const flex::BeamSpec& spec, const flex::BeamModel& model, int body, double zeta) {
    BeamCards out;
    std::istringstream header(flex::beamHeader(spec, model, body, zeta));
    for (std::string l; std::getline(header, l);) {
        const std::string tag = "$ treeflx: ";
        out.comments.push_back(l.compare(0, tag.size(), tag) == 0 ? "$ treeset beam: " + l.substr(tag.size()) : l);
    }
    ModelSpec s;
    flex::addBeamToSpec(model, body, zeta, false, s);
    out.cards.push_back({"BODY", {std::to_string(body), "FLEX"}});
    // The fields and omissions of flex::writeFlexCards.
    for (const NodeSpec& n : s.nodes) {
        std::vector<std::string> f{std::to_string(n.body), std::to_string(n.node), fixed(n.pos[0]), fixed(n.pos[1]),
                                   fixed(n.pos[2]), fixed(n.mass)};
        const Inertia6& j = n.inertia;
        if (!allZero({j.xx, j.yy, j.zz, j.xy, j.xz, j.yz}))
            for (double v : {j.xx, j.yy, j.zz, j.xy, j.xz, j.yz}) f.push_back(fixed(v));
        out.cards.push_back({"NODE", f});
    }
    for (const ModeSpec& m : s.modes)
        out.cards.push_back({"MODE", {std::to_string(m.body), std::to_string(m.mode), fixed(m.freq), fixed(m.zeta)}});
    for (const ShapeSpec& h : s.shapes) {
        std::vector<std::string> f{std::to_string(h.body), std::to_string(h.mode), std::to_string(h.node),
                                   fixed(h.u[0]), fixed(h.u[1]), fixed(h.u[2])};
        if (!allZero({h.r[0], h.r[1], h.r[2]}))
            for (double v : h.r) f.push_back(fixed(v));
        out.cards.push_back({"SHAPE", f});
    }
    return out;
}

void addGeometricCards(BeamCards& cards, const flex::BeamModel& model, int body, const std::vector<int>& loadNodes) {
    ModelSpec s;
    flex::addGeometricStiffnessToSpec(flex::beamGeometricStiffness(model, loadNodes), body, s);
    // The fields of flex::writeFlexCards.
    for (const GStiffSpec& g : s.gstiff)
        cards.cards.push_back({"GSTIFF", {std::to_string(g.body), kGsLoadNames[static_cast<int>(g.load)],
                                          g.node >= 0 ? std::to_string(g.node) : "", std::to_string(g.i),
                                          std::to_string(g.j), real(g.value)}});
    // treeflx's header line (setup/treeflx/main.cpp).
    std::string nodes;
    for (int n : loadNodes) nodes += fmt::format(" {}", n);
    cards.comments.push_back(fmt::format("$ treeset beam: geometric stiffness (GSTIFF): inertia loads; unit forces at node(s):{}",
                                         nodes.empty() ? " none" : nodes));
}

std::optional<std::vector<int>> loadNodesOf(const std::string& text, int first, int last, std::string* why) {
    std::string t = trim(text);
    if (t.empty()) return std::vector<int>{last};
    if (upper(t) == "NONE") return std::vector<int>{};
    std::istringstream in(t);
    std::vector<int> v;
    for (std::string w; in >> w;) {
        std::optional<int> n = parseInteger(w);
        if (!n) {
            if (why) *why = fmt::format("expected node numbers separated by blanks, or none, got \"{}\"", w);
            return std::nullopt;
        }
        if (*n < first || *n > last) {
            if (why) *why = fmt::format("node {} is not a node of the beam ({} to {})", *n, first, last);
            return std::nullopt;
        }
        if (std::find(v.begin(), v.end(), *n) != v.end()) {
            if (why) *why = fmt::format("node {} is given twice", *n);
            return std::nullopt;
        }
        v.push_back(*n);
    }
    return v;
}

namespace {

// "1.0,0.0,0.0" -> the three texts; nullopt unless three reals.
std::optional<std::vector<std::string>> commaReals(const std::string& text, size_t count) {
    std::vector<std::string> v;
    std::stringstream ss(text);
    for (std::string w; std::getline(ss, w, ',');) {
        double x = 0;
        if (parseReal(w, x) != RealStatus::Ok) return std::nullopt;
        v.push_back(w);
    }
    if (v.size() != count) return std::nullopt;
    return v;
}

bool allZeroText(const std::vector<std::string>& v) {
    return std::all_of(v.begin(), v.end(), [](const std::string& w) {
        double x = 1;
        parseReal(w, x);
        return x == 0;
    });
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& w : v) s += (s.empty() ? "" : " ") + w;
    return s;
}

}  // namespace

std::optional<BeamAnswers> beamAnswersOf(const std::vector<std::string>& comments) {
    // The header of flex::beamHeader, one line per group of inputs, keyed by its first words.
    std::vector<std::string> body;
    for (const std::string& c : comments) {
        for (const char* tag : {"$ treeset beam: ", "$ treeflx: "})
            if (c.rfind(tag, 0) == 0) body.push_back(c.substr(std::string(tag).size()));
    }
    BeamAnswers out;
    std::vector<std::string>& a = out.answers;
    a.assign(beamQuestions().size(), "");
    int seen = 0;
    for (const std::string& line : body) {
        std::istringstream in(line);
        std::vector<std::string> w;
        for (std::string x; in >> x;) w.push_back(x);
        if (w.empty()) continue;
        if (w[0] == "body" && w.size() >= 10 && w[2] == "length" && w[4] == "elements" && w[6] == "bc" && w[8] == "modes") {
            a[Length] = w[3];
            a[Elements] = w[5];
            a[Root] = upper(w[7]);
            a[Modes] = w[9];
            a[KeepRigid] = line.find("(rigid kept)") != std::string::npos ? "yes" : "no";
            seen |= 1;
        } else if (w[0] == "EIy" && w.size() == 8) {
            a[EI] = w[1] == w[3] ? w[1] : w[1] + " " + w[3];
            a[GJ] = w[5];
            a[EA] = w[7];
            seen |= 2;
        } else if (w[0] == "mass/length" && w.size() == 9) {
            a[MassPerLength] = w[1];
            std::vector<std::string> r{w[4], w[6], w[8]};
            a[Rotary] = allZeroText(r) ? "0" : joined(r);
            seen |= 4;
        } else if (w[0] == "axis" && w.size() == 9 && w[2] == "yref" && w[4] == "origin") {
            auto ax = commaReals(w[1], 3), yr = commaReals(w[3], 3), org = commaReals(w[5], 3);
            if (!ax || !yr || !org) return std::nullopt;
            a[Axis] = joined(*ax);
            a[Yref] = allZeroText(*yr) ? "auto" : joined(*yr);
            a[Origin] = joined(*org);
            a[FirstNode] = w[8];
            seen |= 8;
        } else if (w[0] == "tip" && w.size() == 6) {
            a[TipMass] = w[2];
            auto j = commaReals(w[5], 6);
            if (!j) return std::nullopt;
            a[TipInertia] = allZeroText(*j) ? "0" : joined(*j);
            seen |= 16;
        } else if (w[0] == "zeta" && w.size() == 2) {
            a[Zeta] = w[1];
            seen |= 32;
        } else if (w[0] == "geometric") {
            out.geometric = true;
            size_t p = line.find("node(s):");
            out.loadNodes = p == std::string::npos ? "" : trim(line.substr(p + 8));
        }
    }
    if (seen != 63) return std::nullopt;
    for (int i = 0; i < static_cast<int>(a.size()); ++i)
        if (!beamSyntax(i, a[i]).empty()) return std::nullopt;
    return out;
}

// The beam questions (defaults: the answers of `previous`, else the
// questions' own), the modes and frequencies, the confirmation, then the
// geometric stiffness; the cards (BODY first) and, in `geomOff`, whether the
// user turned the geometric stiffness off (GEOMSTIF OFF).
BeamCards Wizard::askBeam(int body, const std::optional<BeamAnswers>& recorded, bool& geomOff) {
    const std::string label = fmt::format("BODY {} beam", body);
    const std::vector<BeamQuestion>& qs = beamQuestions();
    std::vector<std::string> previous;   // the data entered before, when asked again
    if (recorded) previous = recorded->answers;
    for (;;) {
        std::vector<std::string> answers;
        for (int i = 0; i < static_cast<int>(qs.size()); ++i) {
            const BeamQuestion& bq = qs[i];
            Question q;
            q.prompt = fmt::format("{} {}: {}", label, bq.name, bq.prompt);
            q.help = bq.help;
            q.dflt = previous.empty() ? bq.dflt : previous[i];
            if (i == Root) q.choices = {"CLAMPED", "FREE", "PINNED"};
            if (i == KeepRigid) q.choices = {"yes", "no"};
            std::string what = fmt::format("{} {}", label, bq.name);
            q.check = [i, answers, what](const std::string& a) -> std::string {
                if (a.empty()) return what + " is required";
                std::string why = beamSyntax(i, a);
                if (!why.empty()) return why;
                std::vector<std::string> with = answers;
                with.push_back(a);
                return beamMessage(flex::checkSpec(beamOf(with)));
            };
            answers.push_back(ask(ui_, q));
        }
        double zeta = 0;
        flex::BeamSpec spec = beamOf(answers, &zeta);
        flex::BeamModel model;
        try {
            model = flex::buildBeam(spec);
        } catch (const std::exception& e) {
            ui_.error(fmt::format("{}: the modes cannot be computed: {}; enter the data again", label, beamMessage(e.what())));
            previous = answers;
            continue;
        }
        double mass = 0;
        for (double m : model.mass) mass += m;
        ui_.say(fmt::format("{}: {} nodes ({} root to {} tip), mass {} kg, {} mode{}:", label, model.nodeIds.size(),
                            model.nodeIds.front(), model.nodeIds.back(), formatReal(mass), model.modes.size(),
                            model.modes.size() == 1 ? "" : "s"));
        for (size_t l = 0; l < model.modes.size(); ++l)
            ui_.say(fmt::format("  mode {}: {:.6g} Hz{}", l + 1, model.modes[l].freqHz, model.modes[l].rigid ? " (rigid)" : ""));
        if (static_cast<int>(model.modes.size()) < spec.modes)
            ui_.say(fmt::format("  (only {} of the {} modes asked for exist in this model)", model.modes.size(), spec.modes));
        if (!askYesNo(ui_, fmt::format("{}: write the cards of these modes into the deck? (no: enter the data again)", label),
                      true, "yes: BODY, NODE, MODE and SHAPE cards go into the deck; no: the beam questions again, "
                            "with these answers as defaults")) {
            previous = answers;
            continue;
        }
        BeamCards cards = beamCards(spec, model, body, zeta);
        // Geometric stiffness (treeflx --geometric, manual/geometric-stiffness.md).
        geomOff = false;
        if (!askYesNo(ui_, fmt::format("{}: add its geometric stiffness (GSTIFF cards, treeflx --geometric)?", label),
                      recorded && recorded->geometric,
                      "yes: GSTIFF cards of the modal geometric stiffness for the body's inertia loads and for unit "
                      "forces at chosen nodes: the stiffening of a spinning or accelerating beam (Southwell), which "
                      "the conventional modal model leaves out; no: none"))
            return cards;
        const int first = model.nodeIds.front(), last = model.nodeIds.back();
        Question n;
        n.prompt = fmt::format("{} GSTIFF NODES: nodes that get point-load matrices (unit forces), or none", label);
        n.help = fmt::format("GSTIFF NODES: node numbers {} to {} separated by blanks, or none; at these nodes the "
                             "forces from outside the body (hinges of child bodies, springs, actuators) stiffen it; "
                             "default the tip node ({})", first, last, last);
        std::string old = recorded && recorded->geometric ? recorded->loadNodes : "";
        // The old tip stays the tip when the beam's nodes change.
        if (recorded) {
            std::optional<int> f0 = parseInteger(recorded->answers[FirstNode]), ne = parseInteger(recorded->answers[Elements]);
            if (f0 && ne && trim(old) == std::to_string(*f0 + *ne)) old = "";
        }
        n.dflt = loadNodesOf(old, first, last) ? old : "";
        n.shown = n.dflt.empty() ? std::to_string(last) : "";
        n.check = [first, last](const std::string& a) {
            std::string why;
            loadNodesOf(a, first, last, &why);
            return why;
        };
        addGeometricCards(cards, model, body, *loadNodesOf(ask(ui_, n), first, last));
        Question on = fieldQuestion(fmt::format("GEOMSTIF {}", body), "GEOMSTIF", 1, 0, std::string("ON"));
        on.prompt = fmt::format("GEOMSTIF {}: geometric stiffness ON, or OFF (the conventional model, the cards kept)", body);
        geomOff = upper(ask(ui_, on)) == "OFF";
        return cards;
    }
}

// The cards of a beam into the deck: the cards, then the comment lines right
// before the first NODE card; GEOMSTIF OFF when asked for.
void Wizard::writeBeam(const BeamCards& cards, int body, bool geomOff, bool withBody) {
    int firstNode = -1;
    for (const auto& [name, fields] : cards.cards) {
        if (name == "BODY" && !withBody) continue;
        int at = doc_.add(makeCard(name, fields));
        if (name == "NODE" && firstNode < 0) firstNode = at;
    }
    for (size_t k = 0; firstNode >= 0 && k < cards.comments.size(); ++k)
        doc_.insert(firstNode + static_cast<int>(k), makeComment(cards.comments[k]));
    if (geomOff) doc_.add(makeCard("GEOMSTIF", {std::to_string(body), "OFF"}));
}

void Wizard::flexBeam(int body) {
    bool geomOff = false;
    BeamCards cards = askBeam(body, std::nullopt, geomOff);
    writeBeam(cards, body, geomOff, true);
    checkUnit();
}

namespace {

bool bodyCard(const Item& it, int body, std::initializer_list<const char*> names) {
    if (!it.isCard() || it.fields.empty() || parseInteger(it.fields[0]) != body) return false;
    return std::any_of(names.begin(), names.end(), [&](const char* n) { return it.name == n; });
}

}  // namespace

std::optional<BeamAnswers> Wizard::beamOfBody(int body, int* headerAt, int* headerLines) const {
    const std::vector<Item>& items = doc_.items();
    for (int i = 0; i < static_cast<int>(items.size()); ++i) {
        if (!bodyCard(items[i], body, {"NODE"})) continue;
        int b = i;
        while (b > 0 && items[b - 1].kind == Item::Kind::Comment &&
               (items[b - 1].text.rfind("$ treeset beam: ", 0) == 0 || items[b - 1].text.rfind("$ treeflx: ", 0) == 0))
            --b;
        std::vector<std::string> lines;
        for (int k = b; k < i; ++k) lines.push_back(items[k].text);
        if (headerAt) *headerAt = b;
        if (headerLines) *headerLines = i - b;
        std::optional<BeamAnswers> a = beamAnswersOf(lines);
        // The header must describe this body.
        if (a && lines.size() > 1 && lines[1].find(fmt::format(": body {} ", body)) == std::string::npos) return std::nullopt;
        return a;
    }
    return std::nullopt;
}

bool Wizard::recomputeBeam(int body) {
    int at = -1, count = 0;
    std::optional<BeamAnswers> recorded = beamOfBody(body, &at, &count);
    if (!recorded) return false;
    doc_.beginUnit();
    bool geomOff = false;
    BeamCards cards = askBeam(body, recorded, geomOff);
    // Out with the old beam: its comment lines, its NODE, MODE, SHAPE, MSTIFF
    // and GSTIFF cards and its GEOMSTIF card (the other cards stay).
    for (int k = 0; k < count; ++k) doc_.erase(at);
    for (int i = static_cast<int>(doc_.items().size()) - 1; i >= 0; --i)
        if (bodyCard(doc_.items()[i], body, {"NODE", "MODE", "SHAPE", "MSTIFF", "GSTIFF", "GEOMSTIF"})) doc_.erase(i);
    writeBeam(cards, body, geomOff, false);
    checkUnit();
    return true;
}

}  // namespace tt::setup
