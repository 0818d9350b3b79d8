// MuJoCo side of make bench-peers (see peers.hpp).
#include <cstdio>
#include <string>
#include <unistd.h>
#include <mujoco/mujoco.h>
#include "peers.hpp"

namespace peers {

namespace {

const char* axisOf(int k) {
    static const char* axes[3] = {"0 0 1", "0 1 0", "1 0 0"};
    return axes[k % 3];
}

std::string chainXml(const Chain& c) {
    std::string x = "<mujoco><option gravity=\"0 -9.81 0\"><flag contact=\"disable\"/></option><worldbody>";
    for (int k = 1; k <= c.n; ++k) {
        x += std::string("<body pos=\"") + (k == 1 ? "0 0 0" : "1 0 0") + "\">";
        x += c.sphere ? std::string("<joint type=\"ball\"/>")
                      : std::string("<joint type=\"hinge\" axis=\"") + axisOf(k) + "\"/>";
        x += "<inertial pos=\"0.5 0 0\" mass=\"1\" diaginertia=\"0.01 0.1 0.1\"/>";
    }
    for (int k = 1; k <= c.n; ++k) x += "</body>";
    return x + "</worldbody></mujoco>";
}

}  // namespace

Result mujocoChain(const Chain& c, const std::vector<double>& q, const std::vector<double>& u, double seconds) {
    Result r;
    std::string path = "/tmp/tt_peers_XXXXXX.xml";
    const int fd = ::mkstemps(path.data(), 4);
    const std::string xml = chainXml(c);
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
    // ball: qpos the quaternion (w, x, y, z), qvel the angular velocity in the child frame
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = q[i];
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = u[i];
    mj_forward(m, d);
    r.udot.assign(d->qacc, d->qacc + m->nv);
    r.nsPerEval = nsPerCall([&] { mj_forward(m, d); }, seconds);
    mj_deleteData(d);
    mj_deleteModel(m);
    r.ok = true;
    return r;
}

}  // namespace peers
