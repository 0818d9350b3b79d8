// treeflx: the flexible-body preprocessor. Builds the lumped-mass model of a
// uniform beam (lib/flex/beam) and writes its NODE, MODE and SHAPE cards (and
// optionally the BODY card) for a FLEX body. Inputs come from an optional
// key=value file and then the command line (which wins). Exit 0 on success,
// 1 when the computation fails, 2 for a usage or input error (nothing written).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>
#include <unistd.h>
#include <fmt/format.h>
#include "util/guard.hpp"
#include "util/format.hpp"
#include "flex/beam.hpp"
#include "flex/cards.hpp"
#include "nastran/assembly.hpp"
#include "nastran/body.hpp"
#include "nastran/bulk.hpp"
#include "nastran/f06.hpp"
#include "util/files.hpp"

namespace {

using tt::flex::BeamSpec;
using tt::flex::RootBC;

constexpr const char* kUsage = R"(usage: treeflx [INPUT] [options] [-o OUT.dat]

Makes the NODE, MODE and SHAPE cards of a FLEX body from a uniform
Euler-Bernoulli beam (lumped-mass finite elements, unit modal mass).
INPUT is an optional file of key = value lines, keys as the long options
without "--" ("#" starts a comment); options on the command line win.
Without -o the cards go to standard output.

beam (required: --length, --ei or both --ei-y and --ei-z, --gj, --ea,
      --mass-per-length):
  --length L            beam length (m)
  --ei EI               bending stiffness of both planes (N m^2)
  --ei-y EI             bending stiffness about local y (deflection along z)
  --ei-z EI             bending stiffness about local z (deflection along y)
  --gj GJ               torsional stiffness (N m^2)
  --ea EA               axial stiffness (N)
  --mass-per-length M   mass per length (kg/m)
  --rotary J            polar rotary inertia per length, about the axis (kg m)
  --rotary-bending J    bending rotary inertia per length, both planes (kg m)
  --rotary-y J, --rotary-z J   bending rotary inertia per length, one plane
                        (node inertias must be physical: polar <= y + z and
                        each bending one <= the sum of the other two; a solid
                        section has polar = y + z)
  --tip-mass M          point mass at the tip node (kg)
  --tip-inertia IXX,IYY,IZZ,IXY,IXZ,IYZ   tip inertia about the tip node, body frame
model:
  --elements N          number of elements (default 10); nodes N+1
  --modes N             number of modes written (default 4)
  --bc clamped|free|pinned   root condition (default clamped); the tip is free
  --keep-rigid          also write the zero-frequency rigid-body modes
  --axis X,Y,Z          beam direction in the body frame (default 1,0,0)
  --yref X,Y,Z          local y axis: its part normal to the axis
                        (default body y, or body z for an axis along y)
  --origin X,Y,Z        root position in the body frame (default 0,0,0)
 geometric stiffness (manual/geometric-stiffness.md):
  --geometric           also write GSTIFF cards: the modal geometric stiffness for
                        the body's unit inertia loads and for unit forces at
                        the --gstiff-nodes (the stiffening of a spinning or
                        accelerating beam)
  --gstiff-nodes LIST   nodes that get point-load matrices, comma-separated
                        node numbers, or "none" (default: the tip node)
NASTRAN model (manual/treeflx.md, "NASTRAN models"; in progress):
  --nastran MODEL.bdf   the FLEX body from a NASTRAN model: its bulk data read
                        and checked, its modes solved, the summary as comment
                        lines and one NODE per GRID (lumped mass only), MODE
                        and SHAPE cards (with --modes N, --keep-rigid, --body,
                        --zeta, --with-body)
  --root GRID           with --nastran: the body frame origin (default: the
                        GRID constrained in all six components)
  --check               with --nastran: write the summary and the modes only,
                        no cards (a model NODE cards cannot carry is no error)
  --f06 RESULTS.f06     with --nastran: NASTRAN's own modes from RESULTS (the
                        REAL EIGENVECTOR tables), checked against the model
output:
  --body ID             body number on the cards (default 1)
  --first-node N        number of the root node (default 1)
  --zeta Z              damping ratio on the MODE cards (default 0)
  --with-body           also write the card "BODY ID FLEX"
  -o, --output FILE     write FILE (atomically) instead of standard output
  -h, --help            this text
)";

struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// Everything the user can set, as text per option until parsed.
struct Options {
    std::map<std::string, std::string> values;   // option name (no "--") -> text
    std::map<std::string, std::string> where;    // option name -> "file:line" or "command line"
    std::string input, output;
};

enum class Kind { Real, Int, Vec3, Inertia, Bc, Flag, IntList, Path };

const std::map<std::string, Kind>& optionKinds() {
    static const std::map<std::string, Kind> kinds = {
        {"length", Kind::Real}, {"ei", Kind::Real}, {"ei-y", Kind::Real}, {"ei-z", Kind::Real},
        {"gj", Kind::Real}, {"ea", Kind::Real}, {"mass-per-length", Kind::Real},
        {"rotary", Kind::Real}, {"rotary-bending", Kind::Real}, {"rotary-y", Kind::Real},
        {"rotary-z", Kind::Real}, {"tip-mass", Kind::Real}, {"tip-inertia", Kind::Inertia},
        {"elements", Kind::Int}, {"modes", Kind::Int}, {"bc", Kind::Bc}, {"keep-rigid", Kind::Flag},
        {"axis", Kind::Vec3}, {"yref", Kind::Vec3}, {"origin", Kind::Vec3}, {"body", Kind::Int},
        {"first-node", Kind::Int}, {"zeta", Kind::Real}, {"with-body", Kind::Flag},
        {"geometric", Kind::Flag}, {"gstiff-nodes", Kind::IntList}, {"nastran", Kind::Path}, {"f06", Kind::Path}, {"root", Kind::Int}, {"check", Kind::Flag}};
    return kinds;
}

std::string trim(const std::string& s) {
    const size_t b = s.find_first_not_of(" \t\r");
    if (b == std::string::npos) return "";
    const size_t e = s.find_last_not_of(" \t\r");
    return s.substr(b, e - b + 1);
}

void set(Options& o, const std::string& key, const std::string& value, const std::string& where) {
    if (!optionKinds().count(key)) throw UsageError(fmt::format("{}: unknown option --{}", where, key));
    o.values[key] = value;
    o.where[key] = where;
}

// key = value lines; flags may be written alone or as key = yes/no/true/false/1/0.
void readInputFile(Options& o, const std::string& path) {
    std::ifstream in(path);
    if (!in) throw UsageError(fmt::format("{}: cannot read the input file", path));
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
        const std::string where = fmt::format("{}:{}", path, n);
        const std::string text = trim(line.substr(0, line.find('#')));
        if (text.empty()) continue;
        const size_t eq = text.find('=');
        const std::string key = trim(text.substr(0, eq));
        const std::string value = eq == std::string::npos ? "" : trim(text.substr(eq + 1));
        const auto kind = optionKinds().find(key);
        if (kind == optionKinds().end()) throw UsageError(fmt::format("{}: unknown key \"{}\"", where, key));
        if (kind->second != Kind::Flag && eq == std::string::npos)
            throw UsageError(fmt::format("{}: --{}: expected \"{} = value\"", where, key, key));
        set(o, key, kind->second == Kind::Flag && value.empty() ? "yes" : value, where);
    }
}

Options parseArgs(int argc, char** argv, bool& help) {
    Options o;
    std::vector<std::pair<std::string, std::string>> cli;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i];
        if (a == "-h" || a == "--help") { help = true; return o; }
        if (a == "-o" || a == "--output") {
            if (i + 1 >= argc) throw UsageError(fmt::format("{}: missing file name", a));
            o.output = argv[++i];
            continue;
        }
        if (a.rfind("--", 0) == 0) {
            std::string key = a.substr(2), value;
            if (const size_t eq = key.find('='); eq != std::string::npos) {
                value = key.substr(eq + 1);
                key = key.substr(0, eq);
            } else {
                const auto kind = optionKinds().find(key);
                if (kind == optionKinds().end()) throw UsageError(fmt::format("unknown option --{}", key));
                if (kind->second == Kind::Flag) value = "yes";
                else if (i + 1 >= argc) throw UsageError(fmt::format("--{}: missing value", key));
                else value = argv[++i];
            }
            cli.emplace_back(key, value);
            continue;
        }
        if (a.size() > 1 && a[0] == '-') throw UsageError(fmt::format("unknown option {}", a));
        if (!o.input.empty()) throw UsageError(fmt::format("{}: only one input file may be given", a));
        o.input = a;
    }
    if (!o.input.empty()) readInputFile(o, o.input);
    for (const auto& [k, v] : cli) set(o, k, v, "command line");
    return o;
}

// Typed access to one option, errors naming it and where it was given.
class Values {
public:
    explicit Values(const Options& o) : o_(o) {}
    bool has(const std::string& k) const { return o_.values.count(k) > 0; }
    double real(const std::string& k, double dflt) const {
        if (!has(k)) return dflt;
        return parseRealText(k, o_.values.at(k));
    }
    int integer(const std::string& k, int dflt) const {
        if (!has(k)) return dflt;
        const std::optional<int> v = tt::parseInteger(o_.values.at(k));
        if (!v) fail(k, fmt::format("expected an integer, got \"{}\"", o_.values.at(k)));
        return *v;
    }
    std::vector<double> list(const std::string& k, size_t n) const {
        std::vector<double> out;
        std::stringstream ss(o_.values.at(k));
        for (std::string item; std::getline(ss, item, ',');) out.push_back(parseRealText(k, trim(item)));
        if (out.size() != n) fail(k, fmt::format("expected {} comma-separated numbers, got \"{}\"", n, o_.values.at(k)));
        return out;
    }
    bool flag(const std::string& k) const {
        if (!has(k)) return false;
        const std::string& v = o_.values.at(k);
        if (v == "yes" || v == "true" || v == "1") return true;
        if (v == "no" || v == "false" || v == "0") return false;
        fail(k, fmt::format("expected yes or no, got \"{}\"", v));
    }
    std::string text(const std::string& k) const { return o_.values.at(k); }
    [[noreturn]] void fail(const std::string& k, const std::string& msg) const {
        const std::string& w = o_.where.at(k);
        throw UsageError(w == "command line" ? fmt::format("--{}: {}", k, msg) : fmt::format("{}: --{}: {}", w, k, msg));
    }
private:
    double parseRealText(const std::string& k, const std::string& t) const {
        double v = 0;
        if (tt::parseReal(t, v) != tt::RealStatus::Ok) fail(k, fmt::format("expected a finite real, got \"{}\"", t));
        return v;
    }
    const Options& o_;
};

Eigen::Vector3d vec3(const Values& v, const std::string& k, const Eigen::Vector3d& dflt) {
    if (!v.has(k)) return dflt;
    const std::vector<double> x = v.list(k, 3);
    return {x[0], x[1], x[2]};
}

struct Job {
    BeamSpec beam;
    int body = 1;
    double zeta = 0;
    bool withBody = false;
    bool geometric = false;
    std::vector<int> gstiffNodes;      // point-load nodes (node numbers)
};

void require(const Values& v, const char* key) {
    if (!v.has(key)) throw UsageError(fmt::format("--{}: missing (required)", key));
}

Job buildJob(const Options& o) {
    const Values v(o);
    for (const char* k : {"length", "gj", "ea", "mass-per-length"}) require(v, k);
    if (!v.has("ei") && !(v.has("ei-y") && v.has("ei-z")))
        throw UsageError("--ei: missing (required, or both --ei-y and --ei-z)");
    Job job;
    BeamSpec& s = job.beam;
    s.length = v.real("length", 0);
    s.EIy = v.real("ei-y", v.real("ei", 0));
    s.EIz = v.real("ei-z", v.real("ei", 0));
    s.GJ = v.real("gj", 0);
    s.EA = v.real("ea", 0);
    s.massPerLength = v.real("mass-per-length", 0);
    s.rotaryPolar = v.real("rotary", 0);
    s.rotaryY = v.real("rotary-y", v.real("rotary-bending", 0));
    s.rotaryZ = v.real("rotary-z", v.real("rotary-bending", 0));
    s.tipMass = v.real("tip-mass", 0);
    if (v.has("tip-inertia")) {
        const std::vector<double> j = v.list("tip-inertia", 6);   // IXX IYY IZZ IXY IXZ IYZ (deck order)
        s.tipInertia << j[0], j[3], j[4], j[3], j[1], j[5], j[4], j[5], j[2];
    }
    s.elements = v.integer("elements", s.elements);
    s.modes = v.integer("modes", s.modes);
    s.firstNode = v.integer("first-node", s.firstNode);
    s.axis = vec3(v, "axis", s.axis);
    s.yref = vec3(v, "yref", Eigen::Vector3d::Zero());
    s.origin = vec3(v, "origin", s.origin);
    s.keepRigid = v.flag("keep-rigid");
    if (v.has("bc")) {
        const std::string bc = v.text("bc");
        if (bc == "clamped") s.bc = RootBC::Clamped;
        else if (bc == "free") s.bc = RootBC::Free;
        else if (bc == "pinned") s.bc = RootBC::Pinned;
        else v.fail("bc", fmt::format("expected clamped, free or pinned, got \"{}\"", bc));
    }
    job.body = v.integer("body", 1);
    if (job.body < 1) v.fail("body", "must be at least 1 (body 0 is the inertial frame)");
    job.zeta = v.real("zeta", 0);
    if (job.zeta < 0) v.fail("zeta", "must be 0 or more");
    job.withBody = v.flag("with-body");
    job.geometric = v.flag("geometric");
    if (v.has("gstiff-nodes") && !job.geometric) v.fail("gstiff-nodes", "needs --geometric");
    if (job.geometric) {
        const std::string list = v.has("gstiff-nodes") ? trim(v.text("gstiff-nodes")) : "";
        if (!v.has("gstiff-nodes")) {
            job.gstiffNodes = {s.firstNode + s.elements};   // the tip
        } else if (list != "none") {
            std::stringstream ss(list);
            for (std::string item; std::getline(ss, item, ',');) {
                const std::optional<int> n = tt::parseInteger(trim(item));
                if (!n) v.fail("gstiff-nodes", fmt::format("expected node numbers separated by commas, or none, got \"{}\"", list));
                if (*n < s.firstNode || *n > s.firstNode + s.elements)
                    v.fail("gstiff-nodes", fmt::format("node {} is not a node of the beam ({}…{})", *n, s.firstNode,
                                                       s.firstNode + s.elements));
                job.gstiffNodes.push_back(*n);
            }
        }
    }
    if (std::string e = tt::flex::checkSpec(s); !e.empty()) {
        const std::string key = e.substr(2, e.find(':') - 2);
        if (o.where.count(key) && o.where.at(key) != "command line") e = o.where.at(key) + ": " + e;
        throw UsageError(e);
    }
    return job;
}

// Temporary file in the target's folder, then rename: never a half-written OUT.
void writeAtomically(const std::string& path, const std::string& text) {
    if (const std::string err = tt::writeFileAtomic(path, text); !err.empty()) throw std::runtime_error(err);
}

void checkOutputPath(const Options& o) {
    if (o.output.empty() || o.input.empty()) return;
    std::error_code ec;
    if (std::filesystem::equivalent(o.input, o.output, ec))
        throw UsageError(fmt::format("{}: the output would overwrite the input file", o.output));
}

// --nastran: the bulk data read and checked (status 2 and nothing written at
// the first error), its summary written.
int nastranMain(const Options& opts) {
    const std::string path = opts.values.at("nastran");
    for (const auto& [key, where] : opts.where)
        if (key != "nastran" && key != "modes" && key != "keep-rigid" && key != "f06" && key != "body" &&
            key != "root" && key != "with-body" && key != "zeta" && key != "check")
            throw UsageError(fmt::format("--{}: not used with --nastran (yet)", key));
    const Values v(opts);
    const int modes = v.integer("modes", 0);
    if (modes < 0) v.fail("modes", "must be 0 (all, or EIGRL ND) or more");
    if (v.has("f06") && !opts.output.empty()) {
        std::error_code same;
        if (std::filesystem::equivalent(v.text("f06"), opts.output, same))
            throw UsageError(fmt::format("{}: the output would overwrite the f06", opts.output));
    }
    const bool keepRigid = v.flag("keep-rigid");
    const int body = v.integer("body", 1);
    if (body < 1) v.fail("body", "must be at least 1 (body 0 is the inertial frame)");
    const double zeta = v.real("zeta", 0);
    if (zeta < 0) v.fail("zeta", "must be 0 or more");
    std::error_code ec;
    if (!opts.output.empty() && std::filesystem::equivalent(path, opts.output, ec))
        throw UsageError(fmt::format("{}: the output would overwrite the NASTRAN model", opts.output));
    tt::nastran::Model model;
    try {
        model = tt::nastran::readBulk(path);
    } catch (const tt::nastran::BulkError& e) {
        std::cerr << e.what() << "\n";
        return 2;
    }
    for (const std::string& w : model.warnings) std::cerr << w << "\n";
    std::string text = tt::nastran::summary(model);
    try {
        const tt::nastran::Assembled a = tt::nastran::assemble(model);
        const tt::nastran::ModalSolution sol =
            v.has("f06") ? tt::nastran::modesFromF06(model, a, tt::nastran::readF06(v.text("f06")), modes, keepRigid)
                         : tt::nastran::solveModes(model, a, modes, keepRigid);
        if (v.has("f06"))
            text += fmt::format("$ nastran: modes from {}, unit modal mass with the bulk data's mass matrix\n",
                                v.text("f06"));
        for (size_t i = 0; i < sol.eigenvalues.size(); ++i)
            text += fmt::format("$ nastran: mode {} {:.6g} Hz (eigenvalue {:.7g})\n", i + 1,
                                std::sqrt(sol.eigenvalues[i]) / (2 * M_PI), sol.eigenvalues[i]);
        text += tt::nastran::massSummary(a, model);
        int root = v.integer("root", 0);
        if (root && !model.grids.count(root)) v.fail("root", fmt::format("GRID {} is not in the model", root));
        if (!root) root = tt::nastran::defaultRootGrid(model);
        text += fmt::format("$ nastran: body frame origin at GRID {}, axes of the basic system\n",
                            root ? std::to_string(root) : std::string("none (the basic origin)"));
        if (v.flag("check")) {
            if (opts.output.empty()) std::cout << text;
            else if (const std::string err = tt::writeFileAtomic(opts.output, text); !err.empty()) {
                std::cerr << "treeflx: error: " << err << "\n";
                return 1;
            }
            return 0;
        }
        const tt::flex::BeamModel flex = tt::nastran::toFlexModel(model, a, sol, root);
        tt::ModelSpec spec;
        tt::flex::addBeamToSpec(flex, body, zeta, v.flag("with-body"), spec);
        text += tt::flex::writeFlexCards(spec);
    } catch (const tt::nastran::BulkError& e) {
        std::cerr << e.what() << "\n";
        return 2;
    } catch (const tt::nastran::SolveError& e) {
        std::cerr << path << ": error: " << e.what() << "\n";
        return 2;
    }
    if (opts.output.empty()) std::cout << text;
    else if (const std::string err = tt::writeFileAtomic(opts.output, text); !err.empty()) {
        std::cerr << "treeflx: error: " << err << "\n";
        return 1;
    }
    return 0;
}

}  // namespace

static int programMain(int argc, char** argv) {
    Options opts;
    Job job;
    try {
        bool help = false;
        opts = parseArgs(argc, argv, help);
        if (help) { std::cout << kUsage; return 0; }
        if (opts.values.count("nastran")) {
            checkOutputPath(opts);
            return nastranMain(opts);
        }
        job = buildJob(opts);
        checkOutputPath(opts);
    } catch (const UsageError& e) {
        std::cerr << "treeflx: error: " << e.what() << "\n(treeflx --help lists the options)\n";
        return 2;
    }
    try {
        const tt::flex::BeamModel model = tt::flex::buildBeam(job.beam);
        tt::ModelSpec spec;
        tt::flex::addBeamToSpec(model, job.body, job.zeta, job.withBody, spec);
        if (job.geometric)
            tt::flex::addGeometricStiffnessToSpec(tt::flex::beamGeometricStiffness(model, job.gstiffNodes), job.body,
                                                  spec);
        std::string header = tt::flex::beamHeader(job.beam, model, job.body, job.zeta);
        if (job.geometric) {
            std::string nodes;
            for (int n : job.gstiffNodes) nodes += fmt::format(" {}", n);
            header += fmt::format("$ treeflx: geometric stiffness (GSTIFF): inertia loads; unit forces at node(s):{}\n",
                                  nodes.empty() ? " none" : nodes);
        }
        const std::string text = header + tt::flex::writeFlexCards(spec);
        if (int(model.modes.size()) < job.beam.modes)
            std::cerr << fmt::format("treeflx: warning: --modes: only {} of {} modes exist in this model\n",
                                     model.modes.size(), job.beam.modes);
        if (opts.output.empty()) std::cout << text;
        else writeAtomically(opts.output, text);
    } catch (const std::exception& e) {
        std::cerr << "treeflx: error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}

// Whatever is thrown ends the program with a message and a documented status.
int main(int argc, char** argv) {
    return tt::guardedMain("treeflx", [&] { return programMain(argc, argv); });
}
