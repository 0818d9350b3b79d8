// Helpers for the validator tests: hand-built ModelSpec cards with fixed-format
// field locations (field k of a card on line L sits on line L + k/6, column
// 9 + 12·(k mod 6), deck.md §1), and a diagnostics matcher.
#pragma once
#include <string>
#include "util/diagnostics.hpp"
#include "model/spec.hpp"

namespace tt::testing {

inline Origin org(int line, int nfields = 18) {
    Origin o;
    o.card = {"t.dat", line, 1};
    for (int k = 0; k < nfields; ++k) o.fields.push_back({"t.dat", line + k / 6, 9 + 12 * (k % 6)});
    return o;
}

// True when some diagnostic of severity `sev` sits at line:col and contains `text`.
inline bool has(const Diagnostics& d, Severity sev, int line, int col, const std::string& text) {
    for (const Diagnostic& x : d.all())
        if (x.severity == sev && x.loc.line == line && x.loc.column == col && x.message.find(text) != std::string::npos)
            return true;
    return false;
}
inline bool hasError(const Diagnostics& d, int line, int col, const std::string& text) {
    return has(d, Severity::Error, line, col, text);
}
inline bool hasWarning(const Diagnostics& d, int line, int col, const std::string& text) {
    return has(d, Severity::Warning, line, col, text);
}

inline std::string dump(const Diagnostics& d) {
    std::string s;
    for (const Diagnostic& x : d.all()) s += x.format() + "\n";
    return s;
}

inline BodySpec rigidBody(int id, int line, double mass = 1) {
    BodySpec b;
    b.id = id;
    b.mass = mass;
    b.inertia = {1, 1, 1, 0, 0, 0};
    b.src = org(line);
    return b;
}

inline HingeSpec hinge(int id, int parent, int pnode, int line, HingeType type = HingeType::Gimbal) {
    HingeSpec h;
    h.id = id;
    h.parent = parent;
    h.pnode = pnode;
    h.type = type;
    h.src = org(line);
    return h;
}

inline AxisSpec axis(int hingeId, Vec3 a, int line) {
    AxisSpec x;
    x.hinge = hingeId;
    x.axis = a;
    x.src = org(line);
    return x;
}

inline NodeSpec node(int body, int n, Vec3 pos, int line, double mass = 0) {
    NodeSpec x;
    x.body = body;
    x.node = n;
    x.pos = pos;
    x.mass = mass;
    x.src = org(line);
    return x;
}

inline SignalName sig(char kind, int id, int index = 0) {
    SignalName s;
    s.kind = kind;
    s.id = id;
    s.index = index;
    s.text = std::string(1, kind) + std::to_string(id) + (index ? "." + std::to_string(index) : "");
    return s;
}

// A one-body pendulum that is valid: BODY 1 (line 2), HINGE 1 (line 4), HROT 1 z
// (line 5), TIME 0 10 0.1 (line 6). Free lines for added cards: 10 and up.
inline ModelSpec pendulum() {
    ModelSpec s;
    s.topFile = {"t.dat", 1, 1};
    s.bodies.push_back(rigidBody(1, 2));
    s.hinges.push_back(hinge(1, 0, 0, 4));
    s.hrot.push_back(axis(1, {0, 0, 1}, 5));
    TimeSpec t;
    t.t0 = 0;
    t.tf = 10;
    t.printdt = 0.1;
    t.src = org(6);
    s.time = t;
    return s;
}

}  // namespace tt::testing
