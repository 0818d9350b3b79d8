// Building the controller (deck.md §6): blocks, the CONNECT network, USER
// libraries, algebraic-loop detection, signal-flow order and the reduction of
// the continuous blocks to one quadruple (paper Eqs. 31–32).
#include <algorithm>
#include <map>
#include <fmt/format.h>
#include "ctrl/controller_impl.hpp"
#include "ctrl/signal_graph.hpp"

namespace tt {

PlantFeedthrough defaultPlantFeedthrough(const ModelSpec& spec) {
    PlantFeedthrough p;
    for (const ActuatorSpec& a : spec.actuators) {
        // A HYDR with a lag (PARAM > 0) acts through its state, not instantly.
        if (a.type == ActuatorType::Hydr && a.param > 0) continue;
        for (const SensorSpec& s : spec.sensors)
            if (s.type == SensorType::Accel) p.pairs.emplace_back(a.id, s.id);
    }
    return p;
}

Controller::Impl::~Impl() {
    for (UserBlock& u : users)
        if (u.lib && u.initialized && u.lib->table().terminate) u.lib->table().terminate(&u.proto);
}

namespace {

using Impl = Controller::Impl;

enum class PortKind { Sensor, Func, Actuator, ContIn, ContOut, DiscIn, DiscOut, LimitIn, LimitOut, UserIn, UserOut };

struct Port {
    PortKind kind;
    int entity;    // index into the kind's list
    int channel;   // 0-based
};

struct Builder {
    const ModelSpec& spec;
    Diagnostics& diags;
    Impl& m;
    const PlantFeedthrough& plant;
    UserLoading loading = UserLoading::Run;
    bool ok = true;

    Builder(const ModelSpec& s, Diagnostics& d, Impl& impl, const PlantFeedthrough& p)
        : spec(s), diags(d), m(impl), plant(p) {}

    std::map<int, std::pair<char, int>> blockById;   // 'c' continuous, 'd' discrete, 'l' limit
    std::map<int, int> userById;
    std::vector<std::pair<Port, Port>> links;        // resolved CONNECT cards (same order)
    std::vector<int> linkCard;                       // index into spec.connects

    SignalGraph g;
    std::vector<int> sensorNode, funcNode, actNode, limitIn, limitOut;
    std::vector<int> contIn0, contOut0, discIn0, discOut0, userIn0, userOut0;

    void error(const SourceLoc& loc, std::string msg) {
        diags.error(loc, std::move(msg));
        ok = false;
    }

    void collectBlocks();
    void collectUsers();
    void loadUsers();
    std::optional<Port> resolve(const ConnectSpec& c, bool from);
    void resolveConnects();
    void assignIndices();
    int node(const Port& p) const;
    int matrixIndex(const Port& p) const;
    void buildGraph();
    void checkLoops();
    void plan();
    void reduce();
    void discreteGroups();
    void signalTable();
};

void Builder::collectBlocks() {
    auto claim = [&](int id, const Origin& src) {
        if (!blockById.emplace(id, std::make_pair('x', 0)).second)
            error(src.at(0), fmt::format("duplicate controller block ID {} (TF, ZTF, SS, SUM and LIMIT share one ID space)", id));
    };
    const int errorsBefore = diags.errorCount();
    // Sorted by ID so that states, columns and rows follow ascending block ID.
    std::vector<std::pair<int, Quad>> cont, disc;
    std::vector<double> discPeriod;
    for (const TFSpec& tf : spec.tfs) {
        Quad q = realizeTF(tf, diags);
        if (tf.discrete) {
            disc.emplace_back(tf.id, std::move(q));
            discPeriod.push_back(tf.period);
        } else {
            cont.emplace_back(tf.id, std::move(q));
        }
    }
    for (const SSSpec& ss : spec.ss) {
        Quad q = realizeSS(ss, diags);
        if (ss.period > 0) {
            disc.emplace_back(ss.id, std::move(q));
            discPeriod.push_back(ss.period);
        } else {
            cont.emplace_back(ss.id, std::move(q));
        }
    }
    for (const SumSpec& s : spec.sums) cont.emplace_back(s.id, realizeSum(s.id));
    if (diags.errorCount() != errorsBefore) ok = false;

    std::vector<size_t> ci(cont.size()), di(disc.size());
    for (size_t i = 0; i < ci.size(); ++i) ci[i] = i;
    for (size_t i = 0; i < di.size(); ++i) di[i] = i;
    std::stable_sort(ci.begin(), ci.end(), [&](size_t a, size_t b) { return cont[a].first < cont[b].first; });
    std::stable_sort(di.begin(), di.end(), [&](size_t a, size_t b) { return disc[a].first < disc[b].first; });
    for (size_t i : ci) m.cont.push_back({cont[i].first, std::move(cont[i].second), 0, 0, 0});
    for (size_t i : di) {
        Impl::DiscBlock b;
        b.id = disc[i].first;
        b.q = std::move(disc[i].second);
        b.group = 0;
        m.disc.push_back(std::move(b));
        m.periods.push_back(discPeriod[i]);   // sorted and made unique below
    }
    std::vector<const LimitSpec*> lims;
    for (const LimitSpec& l : spec.limits) lims.push_back(&l);
    std::stable_sort(lims.begin(), lims.end(), [](auto* a, auto* b) { return a->id < b->id; });
    for (const LimitSpec* l : lims) m.limits.push_back({l->id, l->lower, l->upper, 0, 0});

    // Claim IDs in card order so that the duplicate points at the later card.
    for (const TFSpec& tf : spec.tfs) claim(tf.id, tf.src);
    for (const SSSpec& ss : spec.ss) claim(ss.id, ss.src);
    for (const SumSpec& s : spec.sums) claim(s.id, s.src);
    for (const LimitSpec& l : spec.limits) claim(l.id, l.src);
    for (size_t i = 0; i < m.cont.size(); ++i) blockById[m.cont[i].id] = {'c', static_cast<int>(i)};
    for (size_t i = 0; i < m.disc.size(); ++i) blockById[m.disc[i].id] = {'d', static_cast<int>(i)};
    for (size_t i = 0; i < m.limits.size(); ++i) blockById[m.limits[i].id] = {'l', static_cast<int>(i)};
}

void Builder::collectUsers() {
    std::vector<const UserSpec*> us;
    for (const UserSpec& u : spec.users) {
        if (userById.count(u.id)) {
            error(u.src.at(0), fmt::format("duplicate USER ID {}", u.id));
            continue;
        }
        userById[u.id] = 0;
        us.push_back(&u);
        if (u.nin < 0 || u.nout < 0 || u.nstate < 0)
            error(u.src.card, fmt::format("USER {}: NIN, NOUT and NSTATE must not be negative", u.id));
        if (u.period < 0) error(u.src.at(4), fmt::format("USER {}: PERIOD must not be negative", u.id));
        if (u.period > 0) m.periods.push_back(u.period);
    }
    std::stable_sort(us.begin(), us.end(), [](auto* a, auto* b) { return a->id < b->id; });
    m.users.resize(us.size());
    for (size_t i = 0; i < us.size(); ++i) {
        m.users[i].card = *us[i];
        userById[us[i]->id] = static_cast<int>(i);
    }
    for (const UserParSpec& p : spec.userpars) {
        auto it = userById.find(p.id);
        if (it == userById.end()) {
            error(p.src.at(0), fmt::format("USERPAR {}: no USER card with ID {}", p.id, p.id));
            continue;
        }
        std::vector<double>& dst = m.users[static_cast<size_t>(it->second)].params;
        dst.insert(dst.end(), p.params.begin(), p.params.end());
    }
}

void Builder::loadUsers() {
    std::map<int, const UserLibSpec*> libs;
    for (const UserLibSpec& l : spec.userlibs) {
        if (!userById.count(l.id)) {
            error(l.src.card, fmt::format("USERLIB {}: no USER card with ID {}", l.id, l.id));
            continue;
        }
        libs.emplace(l.id, &l);
    }
    for (Impl::UserBlock& u : m.users) {
        const UserSpec& c = u.card;
        auto it = libs.find(c.id);
        if (it == libs.end()) {
            error(c.src.card, fmt::format("USER {}: no USERLIB card names its library", c.id));
            continue;
        }
        const UserLibSpec& lib = *it->second;
        u.path = lib.path;
        u.symbol = lib.symbol;
        std::string why;
        if (loading == UserLoading::InspectOnly) {
            // --check runs no deck code: the file and symbol are checked, not loaded
            why = inspectUserLibrary(lib.path, lib.symbol);
            if (!why.empty()) error(lib.src.card, fmt::format("USERLIB {}: {}", c.id, why));
            continue;
        }
        u.lib = UserLib::load(lib.path, lib.symbol, why);
        if (!u.lib) {
            error(lib.src.card, fmt::format("USERLIB {}: {}", c.id, why));
            continue;
        }
        const tt_user_table& t = u.lib->table();
        if (const std::string bad = checkUserSizes(t, c, lib); !bad.empty()) {
            error(c.src.card, bad);
            continue;
        }
        if (c.nstate > 0 && c.period == 0 && !t.derivative) {
            error(c.src.card, fmt::format("USER {}: \"{}\" has no derivative function, needed for NSTATE > 0 with PERIOD 0",
                                          c.id, lib.symbol));
            continue;
        }
        if (c.nstate > 0 && c.period > 0 && !t.update) {
            error(c.src.card, fmt::format("USER {}: \"{}\" has no update function, needed for NSTATE > 0 with PERIOD > 0",
                                          c.id, lib.symbol));
            continue;
        }
        tt_user_block& b = u.proto;
        b.id = c.id;
        b.nin = c.nin;
        b.nout = c.nout;
        b.nstate = c.nstate;
        b.period = c.period;
        b.feedthru = c.feedthru != 0;
        b.nparam = static_cast<int>(u.params.size());
        b.param = u.params.data();
        b.msg[0] = '\0';
        if (t.init && t.init(&b) != 0) {
            error(c.src.card, fmt::format("USER {}: init of \"{}\" failed: {}", c.id, lib.symbol, userMessage(b)));
            continue;
        }
        u.initialized = true;
    }
}

std::optional<Port> Builder::resolve(const ConnectSpec& c, bool from) {
    const SignalName& s = from ? c.from : c.to;
    const SourceLoc loc = c.src.at(from ? 0 : 1);
    const char* field = from ? "FROM" : "TO";
    auto fail = [&](const std::string& why) -> std::optional<Port> {
        error(loc, fmt::format("CONNECT {} {} field {}: {}", c.from.text, c.to.text, field, why));
        return std::nullopt;
    };
    const int k = s.index == 0 ? 0 : s.index - 1;
    if (s.index < 0) return fail("channel numbers start at 1");
    auto indexIn = [](const std::vector<int>& ids, int id) {
        auto it = std::lower_bound(ids.begin(), ids.end(), id);
        return it != ids.end() && *it == id ? static_cast<int>(it - ids.begin()) : -1;
    };
    switch (s.kind) {
    case 'S':
    case 'F': {
        if (!from) return fail(fmt::format("{} is an output signal, not an input", s.text));
        const bool sensor = s.kind == 'S';
        const int i = indexIn(sensor ? m.sensorIds : m.funcIds, s.id);
        if (i < 0) return fail(fmt::format("no {} {}", sensor ? "SENSOR" : "FUNC", s.id));
        if (s.index != 0) return fail(fmt::format("{} has no channels", s.text));
        return Port{sensor ? PortKind::Sensor : PortKind::Func, i, 0};
    }
    case 'A': {
        if (from) return fail(fmt::format("an actuator command {} cannot be a FROM signal", s.text));
        const int i = indexIn(m.actuatorIds, s.id);
        if (i < 0) return fail(fmt::format("no ACTUATOR {}", s.id));
        if (s.index != 0) return fail(fmt::format("{} has no channels", s.text));
        return Port{PortKind::Actuator, i, 0};
    }
    case 'C': {
        auto it = blockById.find(s.id);
        if (it == blockById.end()) return fail(fmt::format("no TF, ZTF, SS, SUM or LIMIT block {}", s.id));
        const auto [kind, i] = it->second;
        int n = 1;
        if (kind == 'c') n = from ? m.cont[static_cast<size_t>(i)].q.ny() : m.cont[static_cast<size_t>(i)].q.nu();
        if (kind == 'd') n = from ? m.disc[static_cast<size_t>(i)].q.ny() : m.disc[static_cast<size_t>(i)].q.nu();
        if (k >= n)
            return fail(fmt::format("block {} has {} {}", s.id, n, from ? (n == 1 ? "output" : "outputs")
                                                                         : (n == 1 ? "input" : "inputs")));
        if (kind == 'c') return Port{from ? PortKind::ContOut : PortKind::ContIn, i, k};
        if (kind == 'd') return Port{from ? PortKind::DiscOut : PortKind::DiscIn, i, k};
        return Port{from ? PortKind::LimitOut : PortKind::LimitIn, i, 0};
    }
    case 'U': {
        auto it = userById.find(s.id);
        if (it == userById.end()) return fail(fmt::format("no USER block {}", s.id));
        const UserSpec& u = m.users[static_cast<size_t>(it->second)].card;
        const int n = from ? u.nout : u.nin;
        if (k >= n) return fail(fmt::format("USER {} has {} {}", s.id, n, from ? "outputs" : "inputs"));
        return Port{from ? PortKind::UserOut : PortKind::UserIn, it->second, k};
    }
    default:
        return fail(fmt::format("unknown signal \"{}\"", s.text));
    }
}

void Builder::resolveConnects() {
    for (size_t i = 0; i < spec.connects.size(); ++i) {
        const std::optional<Port> f = resolve(spec.connects[i], true);
        const std::optional<Port> t = resolve(spec.connects[i], false);
        if (!f || !t) continue;
        links.emplace_back(*f, *t);
        linkCard.push_back(static_cast<int>(i));
    }
}

// Columns of u, rows of r, offsets of block vectors, states and buffers.
void Builder::assignIndices() {
    m.sensorCol.assign(m.sensorIds.size(), -1);
    m.funcCol.assign(m.funcIds.size(), -1);
    m.actRow.assign(m.actuatorIds.size(), -1);
    for (const auto& [f, t] : links) {
        if (f.kind == PortKind::Sensor) m.sensorCol[static_cast<size_t>(f.entity)] = 0;
        if (f.kind == PortKind::Func) m.funcCol[static_cast<size_t>(f.entity)] = 0;
        if (t.kind == PortKind::Actuator) m.actRow[static_cast<size_t>(t.entity)] = 0;
    }
    int col = 0, row = 0;
    for (int& c : m.sensorCol)
        if (c == 0) c = col++;
    for (int& c : m.funcCol)
        if (c == 0) c = col++;
    for (int& r : m.actRow)
        if (r == 0) r = row++;
    for (Impl::LimitBlock& l : m.limits) {
        l.out = col++;
        l.in = row++;
    }
    int bufIn = 0, bufOut = 0, bufX = 0, xus = 0;
    for (Impl::UserBlock& u : m.users) {
        u.out0 = col;
        u.in0 = row;
        col += u.card.nout;
        row += u.card.nin;
        u.bufIn = bufIn;
        u.bufOut = bufOut;
        u.bufX = bufX;
        bufIn += u.card.nin;
        bufOut += u.card.nout;
        bufX += u.card.nstate;
        if (u.card.period > 0) {
            u.x0 = xus;
            xus += u.card.nstate;
        }
    }
    for (Impl::DiscBlock& d : m.disc) {
        d.out0 = col;
        d.in0 = row;
        col += d.q.ny();
        row += d.q.nu();
    }
    int x = 0, w = 0, y = 0;
    for (Impl::ContBlock& b : m.cont) {
        b.x0 = x;
        b.w0 = w;
        b.y0 = y;
        x += b.q.nx();
        w += b.q.nu();
        y += b.q.ny();
    }
    m.nxq = x;
    // Continuous USER states follow the quadruple's in s.x.
    for (Impl::UserBlock& u : m.users)
        if (u.card.period == 0) {
            u.x0 = x;
            x += u.card.nstate;
        }
    m.quad = Quad::zeros(m.nxq, col, row);
    for (const Impl::UserBlock& u : m.users) {
        for (int k = 0; k < u.card.nout; ++k)
            if (u.card.period > 0) m.heldCols.push_back(u.out0 + k);
    }
    for (const Impl::DiscBlock& d : m.disc)
        for (int k = 0; k < d.q.ny(); ++k) m.heldCols.push_back(d.out0 + k);
}

int Builder::node(const Port& p) const {
    const size_t e = static_cast<size_t>(p.entity);
    switch (p.kind) {
    case PortKind::Sensor: return sensorNode[e];
    case PortKind::Func: return funcNode[e];
    case PortKind::Actuator: return actNode[e];
    case PortKind::ContIn: return contIn0[e] + p.channel;
    case PortKind::ContOut: return contOut0[e] + p.channel;
    case PortKind::DiscIn: return discIn0[e] + p.channel;
    case PortKind::DiscOut: return discOut0[e] + p.channel;
    case PortKind::LimitIn: return limitIn[e];
    case PortKind::LimitOut: return limitOut[e];
    case PortKind::UserIn: return userIn0[e] + p.channel;
    case PortKind::UserOut: return userOut0[e] + p.channel;
    }
    return -1;
}

// Column of u (sources), index of y (ContOut), index of w (ContIn) or row of r.
int Builder::matrixIndex(const Port& p) const {
    const size_t e = static_cast<size_t>(p.entity);
    switch (p.kind) {
    case PortKind::Sensor: return m.sensorCol[e];
    case PortKind::Func: return m.funcCol[e];
    case PortKind::Actuator: return m.actRow[e];
    case PortKind::ContIn: return m.cont[e].w0 + p.channel;
    case PortKind::ContOut: return m.cont[e].y0 + p.channel;
    case PortKind::DiscIn: return m.disc[e].in0 + p.channel;
    case PortKind::DiscOut: return m.disc[e].out0 + p.channel;
    case PortKind::LimitIn: return m.limits[e].in;
    case PortKind::LimitOut: return m.limits[e].out;
    case PortKind::UserIn: return m.users[e].in0 + p.channel;
    case PortKind::UserOut: return m.users[e].out0 + p.channel;
    }
    return -1;
}

void Builder::buildGraph() {
    for (int id : m.sensorIds) sensorNode.push_back(g.addNode(fmt::format("S{}", id)));
    for (int id : m.funcIds) funcNode.push_back(g.addNode(fmt::format("F{}", id)));
    for (int id : m.actuatorIds) actNode.push_back(g.addNode(fmt::format("A{}", id)));
    // Channels of a block: inputs then outputs; internal direct edges where D ≠ 0.
    auto addBlock = [&](const std::string& name, const Quad& q, std::vector<int>& in0, std::vector<int>& out0) {
        in0.push_back(g.size());
        for (int j = 0; j < q.nu(); ++j) g.addNode(name);
        out0.push_back(g.size());
        for (int i = 0; i < q.ny(); ++i) g.addNode(name);
        for (int i = 0; i < q.ny(); ++i)
            for (int j = 0; j < q.nu(); ++j)
                if (q.D(i, j) != 0) g.addEdge(in0.back() + j, out0.back() + i);
    };
    for (const Impl::ContBlock& b : m.cont) addBlock(fmt::format("C{}", b.id), b.q, contIn0, contOut0);
    for (const Impl::DiscBlock& b : m.disc) addBlock(fmt::format("C{}", b.id), b.q, discIn0, discOut0);
    for (const Impl::LimitBlock& l : m.limits) {
        limitIn.push_back(g.addNode(fmt::format("C{}", l.id)));
        limitOut.push_back(g.addNode(fmt::format("C{}", l.id)));
        g.addEdge(limitIn.back(), limitOut.back());
    }
    for (const Impl::UserBlock& u : m.users) {
        const std::string name = fmt::format("U{}", u.card.id);
        userIn0.push_back(g.size());
        for (int j = 0; j < u.card.nin; ++j) g.addNode(name);
        userOut0.push_back(g.size());
        for (int i = 0; i < u.card.nout; ++i) g.addNode(name);
        if (u.card.feedthru != 0)
            for (int i = 0; i < u.card.nout; ++i)
                for (int j = 0; j < u.card.nin; ++j) g.addEdge(userIn0.back() + j, userOut0.back() + i);
    }
    for (size_t i = 0; i < links.size(); ++i) g.addEdge(node(links[i].first), node(links[i].second), linkCard[i]);

    // Which commands depend instantly on which sensors (before the plant's edges).
    const size_t na = m.actuatorIds.size(), ns = m.sensorIds.size();
    m.depends.assign(na * ns, 0);
    for (size_t s = 0; s < ns; ++s) {
        const std::vector<char> r = g.reachable(sensorNode[s]);
        for (size_t a = 0; a < na; ++a) m.depends[a * ns + s] = r[static_cast<size_t>(actNode[a])];
    }
    for (const auto& [aid, sid] : plant.pairs) {
        auto a = std::lower_bound(m.actuatorIds.begin(), m.actuatorIds.end(), aid);
        auto s = std::lower_bound(m.sensorIds.begin(), m.sensorIds.end(), sid);
        if (a == m.actuatorIds.end() || *a != aid || s == m.sensorIds.end() || *s != sid) continue;
        g.addEdge(actNode[static_cast<size_t>(a - m.actuatorIds.begin())],
                  sensorNode[static_cast<size_t>(s - m.sensorIds.begin())]);
    }
}

void Builder::checkLoops() {
    for (const std::vector<int>& cyc : g.cycles()) {
        // Point at the first CONNECT card along the cycle.
        SourceLoc loc = spec.topFile;
        for (size_t i = 0; i < cyc.size(); ++i) {
            const int to = cyc[(i + 1) % cyc.size()];
            const auto& es = g.edges(cyc[i]);
            auto e = std::find_if(es.begin(), es.end(), [&](const SignalGraph::Edge& x) { return x.to == to && x.connect >= 0; });
            if (e != es.end()) {
                loc = spec.connects[static_cast<size_t>(e->connect)].src.card;
                break;
            }
        }
        error(loc, "algebraic loop: " + g.describe(cyc));
    }
}

// Evaluation steps in topological (signal-flow) order.
void Builder::plan() {
    const std::vector<int> order = g.topologicalOrder();
    std::vector<int> pos(static_cast<size_t>(g.size()), 0);
    for (size_t i = 0; i < order.size(); ++i) pos[static_cast<size_t>(order[i])] = static_cast<int>(i);
    std::vector<std::pair<int, Impl::Step>> steps;
    for (size_t l = 0; l < m.limits.size(); ++l)
        steps.push_back({pos[static_cast<size_t>(limitOut[l])], {Impl::StepKind::Limit, static_cast<int>(l), 0}});
    for (size_t u = 0; u < m.users.size(); ++u) {
        const UserSpec& c = m.users[u].card;
        if (c.nout == 0) continue;
        if (c.period == 0 && c.feedthru == 0) {
            m.contUserNoFt.push_back(static_cast<int>(u));
            continue;
        }
        steps.push_back({pos[static_cast<size_t>(userOut0[u])], {Impl::StepKind::User, static_cast<int>(u), 0}});
    }
    for (size_t u = 0; u < m.users.size(); ++u)
        if (m.users[u].card.period == 0 && m.users[u].card.nstate > 0) m.contUserStates.push_back(static_cast<int>(u));
    for (size_t d = 0; d < m.disc.size(); ++d)
        for (int k = 0; k < m.disc[d].q.ny(); ++k)
            steps.push_back({pos[static_cast<size_t>(discOut0[d] + k)], {Impl::StepKind::Disc, static_cast<int>(d), k}});
    std::stable_sort(steps.begin(), steps.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [p, s] : steps) {
        m.samplePlan.push_back(s);
        const bool contUser = s.kind == Impl::StepKind::User && m.users[static_cast<size_t>(s.index)].card.period == 0;
        if (s.kind == Impl::StepKind::Limit || contUser) m.rhsPlan.push_back(s);
    }
}

// The continuous reduction of the header comment (Eqs. 31–32 for the whole diagram).
void Builder::reduce() {
    int n = 0, nw = 0, ny = 0;
    for (const Impl::ContBlock& b : m.cont) {
        n += b.q.nx();
        nw += b.q.nu();
        ny += b.q.ny();
    }
    const int nu = m.quad.nu(), nr = m.quad.ny();
    Eigen::MatrixXd Ab = Eigen::MatrixXd::Zero(n, n), Bb = Eigen::MatrixXd::Zero(n, nw);
    Eigen::MatrixXd Cb = Eigen::MatrixXd::Zero(ny, n), Db = Eigen::MatrixXd::Zero(ny, nw);
    for (const Impl::ContBlock& b : m.cont) {
        Ab.block(b.x0, b.x0, b.q.nx(), b.q.nx()) = b.q.A;
        Bb.block(b.x0, b.w0, b.q.nx(), b.q.nu()) = b.q.B;
        Cb.block(b.y0, b.x0, b.q.ny(), b.q.nx()) = b.q.C;
        Db.block(b.y0, b.w0, b.q.ny(), b.q.nu()) = b.q.D;
    }
    Eigen::MatrixXd Gwy = Eigen::MatrixXd::Zero(nw, ny), Gwu = Eigen::MatrixXd::Zero(nw, nu);
    Eigen::MatrixXd Gry = Eigen::MatrixXd::Zero(nr, ny), Gru = Eigen::MatrixXd::Zero(nr, nu);
    for (size_t i = 0; i < links.size(); ++i) {
        const auto& [f, t] = links[i];
        const double gain = spec.connects[static_cast<size_t>(linkCard[i])].gain;
        const int fi = matrixIndex(f), ti = matrixIndex(t);
        const bool fromY = f.kind == PortKind::ContOut, toW = t.kind == PortKind::ContIn;
        (toW ? (fromY ? Gwy : Gwu) : (fromY ? Gry : Gru))(ti, fi) += gain;   // CONNECT adds GAIN·FROM to TO
    }
    // y = E (C_blk x + D_blk G_wu u), E = (I − D_blk G_wy)⁻¹; nilpotent D_blk G_wy without loops.
    Eigen::MatrixXd E(0, 0);
    if (ny > 0) {
        const Eigen::MatrixXd IminusDG = Eigen::MatrixXd::Identity(ny, ny) - Db * Gwy;
        const Eigen::FullPivLU<Eigen::MatrixXd> lu(IminusDG);
        if (!lu.isInvertible()) {
            error(spec.topFile, "controller feed-through interconnection (I - D G) is singular");
            return;
        }
        E = lu.inverse();
    }
    m.Cy = E * Cb;
    m.Dy = E * Db * Gwu;
    m.quad.A = Ab + Bb * Gwy * m.Cy;
    m.quad.B = Bb * (Gwu + Gwy * m.Dy);
    m.quad.C = Gry * m.Cy;
    m.quad.D = Gru + Gry * m.Dy;
}

void Builder::discreteGroups() {
    std::sort(m.periods.begin(), m.periods.end());
    m.periods.erase(std::unique(m.periods.begin(), m.periods.end()), m.periods.end());
    auto groupOf = [&](double period) {
        return static_cast<int>(std::lower_bound(m.periods.begin(), m.periods.end(), period) - m.periods.begin());
    };
    // Discrete block periods: ZTF cards carry them in TFSpec, SS in SSSpec.
    std::map<int, double> periodById;
    for (const TFSpec& tf : spec.tfs)
        if (tf.discrete) periodById[tf.id] = tf.period;
    for (const SSSpec& ss : spec.ss)
        if (ss.period > 0) periodById[ss.id] = ss.period;
    std::vector<int> nx(m.periods.size(), 0), nin(m.periods.size(), 0), nout(m.periods.size(), 0);
    for (Impl::DiscBlock& d : m.disc) {
        d.group = groupOf(periodById[d.id]);
        const size_t gi = static_cast<size_t>(d.group);
        d.x0 = nx[gi];
        nx[gi] += d.q.nx();
        nin[gi] += d.q.nu();
        nout[gi] += d.q.ny();
        m.maxDiscNx = std::max(m.maxDiscNx, d.q.nx());
    }
    for (Impl::UserBlock& u : m.users)
        if (u.card.period > 0) u.group = groupOf(u.card.period);
    // Block-diagonal quadruple of each group, for the listing.
    for (size_t gi = 0; gi < m.periods.size(); ++gi) {
        Quad q = Quad::zeros(nx[gi], nin[gi], nout[gi]);
        int x = 0, i = 0, o = 0;
        for (const Impl::DiscBlock& d : m.disc) {
            if (static_cast<size_t>(d.group) != gi) continue;
            q.A.block(x, x, d.q.nx(), d.q.nx()) = d.q.A;
            q.B.block(x, i, d.q.nx(), d.q.nu()) = d.q.B;
            q.C.block(o, x, d.q.ny(), d.q.nx()) = d.q.C;
            q.D.block(o, i, d.q.ny(), d.q.nu()) = d.q.D;
            q.stateNames.insert(q.stateNames.end(), d.q.stateNames.begin(), d.q.stateNames.end());
            q.inputNames.insert(q.inputNames.end(), d.q.inputNames.begin(), d.q.inputNames.end());
            q.outputNames.insert(q.outputNames.end(), d.q.outputNames.begin(), d.q.outputNames.end());
            x += d.q.nx();
            i += d.q.nu();
            o += d.q.ny();
        }
        m.dquad.push_back(std::move(q));
    }
}

// Names of the continuous quadruple, state list and the output-name table.
void Builder::signalTable() {
    Quad& q = m.quad;
    q.inputNames.assign(static_cast<size_t>(q.nu()), "");
    q.outputNames.assign(static_cast<size_t>(q.ny()), "");
    for (size_t i = 0; i < m.sensorIds.size(); ++i)
        if (m.sensorCol[i] >= 0) q.inputNames[static_cast<size_t>(m.sensorCol[i])] = fmt::format("S{}", m.sensorIds[i]);
    for (size_t i = 0; i < m.funcIds.size(); ++i)
        if (m.funcCol[i] >= 0) q.inputNames[static_cast<size_t>(m.funcCol[i])] = fmt::format("F{}", m.funcIds[i]);
    for (size_t i = 0; i < m.actuatorIds.size(); ++i)
        if (m.actRow[i] >= 0) q.outputNames[static_cast<size_t>(m.actRow[i])] = fmt::format("A{}", m.actuatorIds[i]);
    for (const Impl::LimitBlock& l : m.limits) {
        q.inputNames[static_cast<size_t>(l.out)] = fmt::format("C{}.1", l.id);
        q.outputNames[static_cast<size_t>(l.in)] = fmt::format("C{}.1", l.id);
        m.signals.push_back({'C', l.id, 1, 'u', l.out});
    }
    for (const Impl::UserBlock& u : m.users) {
        for (int k = 0; k < u.card.nout; ++k) {
            q.inputNames[static_cast<size_t>(u.out0 + k)] = fmt::format("U{}.{}", u.card.id, k + 1);
            m.signals.push_back({'U', u.card.id, k + 1, 'u', u.out0 + k});
        }
        for (int k = 0; k < u.card.nin; ++k)
            q.outputNames[static_cast<size_t>(u.in0 + k)] = fmt::format("U{}.{}", u.card.id, k + 1);
    }
    for (const Impl::DiscBlock& d : m.disc) {
        for (int k = 0; k < d.q.ny(); ++k) {
            q.inputNames[static_cast<size_t>(d.out0 + k)] = d.q.outputNames[static_cast<size_t>(k)];
            m.signals.push_back({'C', d.id, k + 1, 'u', d.out0 + k});
        }
        for (int k = 0; k < d.q.nu(); ++k)
            q.outputNames[static_cast<size_t>(d.in0 + k)] = d.q.inputNames[static_cast<size_t>(k)];
    }
    for (const Impl::ContBlock& b : m.cont) {
        q.stateNames.insert(q.stateNames.end(), b.q.stateNames.begin(), b.q.stateNames.end());
        for (int k = 0; k < b.q.ny(); ++k) m.signals.push_back({'C', b.id, k + 1, 'y', b.y0 + k});
    }
    m.xNames = q.stateNames;
    for (const Impl::UserBlock& u : m.users)
        for (int j = 0; j < u.card.nstate; ++j)
            (u.card.period == 0 ? m.xNames : m.xusNames).push_back(fmt::format("U{}.X{}", u.card.id, j + 1));
}

}  // namespace

Controller::Controller() : p_(std::make_unique<Impl>()) {}
Controller::Controller(Controller&&) noexcept = default;
Controller& Controller::operator=(Controller&&) noexcept = default;
Controller::~Controller() = default;

std::optional<Controller> Controller::build(const ModelSpec& spec, std::vector<int> sensorIds,
                                            std::vector<int> actuatorIds, const PlantFeedthrough& plant,
                                            Diagnostics& diags, UserLoading loading) {
    Controller c;
    Impl& m = *c.p_;
    std::sort(sensorIds.begin(), sensorIds.end());
    std::sort(actuatorIds.begin(), actuatorIds.end());
    m.sensorIds = std::move(sensorIds);
    m.actuatorIds = std::move(actuatorIds);
    for (const FuncSpec& f : spec.funcs) m.funcIds.push_back(f.id);
    std::sort(m.funcIds.begin(), m.funcIds.end());
    if (spec.time) m.t0 = spec.time->t0;

    Builder b(spec, diags, m, plant);
    b.loading = loading;
    b.collectBlocks();
    b.collectUsers();
    if (!b.ok) return std::nullopt;
    b.loadUsers();
    b.resolveConnects();
    if (!b.ok) return std::nullopt;
    b.assignIndices();
    b.buildGraph();
    b.checkLoops();
    if (!b.ok) return std::nullopt;
    b.plan();
    b.reduce();
    b.discreteGroups();
    b.signalTable();
    if (!b.ok) return std::nullopt;
    return c;
}

}  // namespace tt
