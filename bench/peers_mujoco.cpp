// MuJoCo side of make bench-peers (see peers.hpp).
#include <cstdio>
#include <fmt/format.h>
#include <string>
#include <unistd.h>
#include <mujoco/mujoco.h>
#include "peers.hpp"

namespace peers {

namespace {

// Body k and what hangs from it, nested as MJCF wants.
std::string bodyXml(const Tree& t, int k) {
    static const char* axes[3] = {"1 0 0", "0 1 0", "0 0 1"};
    const TreeBody& b = t.bodies[static_cast<size_t>(k)];
    std::string x = fmt::format("<body name=\"b{}\" pos=\"{} {} {}\">", k, b.at[0], b.at[1], b.at[2]);
    if (b.joint == Joint::Pin) x += fmt::format("<joint type=\"hinge\" axis=\"{}\"/>", axes[b.axis]);
    else if (b.joint == Joint::Ball) x += "<joint type=\"ball\"/>";
    else x += "<freejoint/>";
    x += fmt::format("<inertial pos=\"{} {} {}\" mass=\"{}\" diaginertia=\"{} {} {}\"/>", b.cm[0], b.cm[1], b.cm[2], b.m,
                     b.I[0], b.I[1], b.I[2]);
    for (size_t c = 0; c < t.bodies.size(); ++c)
        if (t.bodies[c].parent == k) x += bodyXml(t, static_cast<int>(c));
    return x + "</body>";
}

std::string treeXml(const Tree& t) {
    std::string x = "<mujoco><option gravity=\"0 -9.81 0\"><flag contact=\"disable\"/></option><worldbody>";
    for (size_t k = 0; k < t.bodies.size(); ++k)
        if (t.bodies[k].parent < 0) x += bodyXml(t, static_cast<int>(k));
    return x + "</worldbody></mujoco>";
}

}  // namespace

Result mujocoTree(const Tree& t, const std::vector<BodyState>& xs, double seconds) {
    Result r;
    std::string path = "/tmp/tt_peers_XXXXXX.xml";
    const int fd = ::mkstemps(path.data(), 4);
    const std::string xml = treeXml(t);
    if (fd < 0 || ::write(fd, xml.data(), xml.size()) != static_cast<ssize_t>(xml.size())) {
        if (fd >= 0) ::close(fd);
        r.error = "cannot write the model file";
        return r;
    }
    ::close(fd);
    char err[1000] = "";
    mjModel* m = mj_loadXML(path.c_str(), nullptr, err, sizeof err);
    std::remove(path.c_str());
    if (!m) {
        r.error = err;
        return r;
    }
    mjData* d = mj_makeData(m);
    // joints by body name (MJCF numbers bodies depth first)
    std::vector<int> qa(t.bodies.size()), va(t.bodies.size());
    for (size_t k = 0; k < t.bodies.size(); ++k) {
        const int id = mj_name2id(m, mjOBJ_BODY, fmt::format("b{}", k).c_str());
        const int j = m->body_jntadr[id];
        qa[k] = m->jnt_qposadr[j];
        va[k] = m->jnt_dofadr[j];
        const BodyState& x = xs[k];
        mjtNum* q = d->qpos + qa[k];
        mjtNum* v = d->qvel + va[k];
        switch (t.bodies[k].joint) {
        case Joint::Pin:
            q[0] = x.q;
            v[0] = x.u;
            break;
        case Joint::Ball:   // quaternion (w, x, y, z); angular velocity in the body
            for (int i = 0; i < 4; ++i) q[i] = x.e[i];
            for (int i = 0; i < 3; ++i) v[i] = x.w[i];
            break;
        case Joint::Free:   // position, quaternion; velocity in the ground, angular velocity in the body
            for (int i = 0; i < 3; ++i) q[i] = x.p[i];
            for (int i = 0; i < 4; ++i) q[3 + i] = x.e[i];
            for (int i = 0; i < 3; ++i) v[i] = x.v[i];
            for (int i = 0; i < 3; ++i) v[3 + i] = x.w[i];
            break;
        }
    }
    mj_forward(m, d);
    for (size_t k = 0; k < t.bodies.size(); ++k) {
        const mjtNum* a = d->qacc + va[k];
        switch (t.bodies[k].joint) {
        case Joint::Pin: r.udot.push_back(a[0]); break;
        case Joint::Ball: r.udot.insert(r.udot.end(), a, a + 3); break;
        case Joint::Free:
            r.udot.insert(r.udot.end(), a + 3, a + 6);
            r.udot.insert(r.udot.end(), a, a + 3);
            break;
        }
    }
    r.nsPerEval = nsPerCall([&] { mj_forward(m, d); }, seconds);
    mj_deleteData(d);
    mj_deleteModel(m);
    r.ok = true;
    return r;
}

}  // namespace peers
