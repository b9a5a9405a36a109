#include "sim/validation/dam_break_reference.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace sph {

std::vector<SurgePoint> readSurgeFront(const std::filesystem::path& csv) {
    std::ifstream in(csv);
    if (!in) throw std::runtime_error(csv.string() + ": cannot open the Martin & Moyce reference data");
    std::vector<SurgePoint> pts;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#' || line[0] == 'T') continue;
        std::istringstream ss(line);
        SurgePoint p;
        char comma = 0;
        if (ss >> p.T >> comma >> p.Z) pts.push_back(p);
    }
    if (pts.empty()) throw std::runtime_error(csv.string() + ": no T,Z points");
    return pts;
}

SurgeComparison compareSurgeFront(Solver& s, const std::vector<SurgePoint>& measured, double a, double tMax, double shift,
                                  double frameS, const std::function<void()>& afterFrame) {
    const double g = std::abs(s.params().gravity.z), spacing = s.params().spacing, x0 = s.domain().min.x;
    const double tScale = std::sqrt(2.0 * g / a);  // T = t * tScale
    std::vector<SurgePoint> sim{{0.0, 1.0}};
    const double frame = frameS;
    for (int f = 1; f * frame * tScale <= tMax - shift + 0.05 && !s.failed(); ++f) {
        s.advance(frame);
        float front = static_cast<float>(x0);
        for (const glm::vec3& x : s.state().position) front = std::max(front, x.x);
        sim.push_back({f * frame * tScale, (front - x0 + 0.5 * spacing) / a});
        if (afterFrame) afterFrame();
    }
    const auto simZ = [&](double T) {
        for (std::size_t k = 1; k < sim.size(); ++k)
            if (sim[k].T >= T) {
                const double w = (T - sim[k - 1].T) / (sim[k].T - sim[k - 1].T);
                return sim[k - 1].Z + w * (sim[k].Z - sim[k - 1].Z);
            }
        return sim.back().Z;
    };
    SurgeComparison c;
    double sum2 = 0.0;
    for (const SurgePoint& m : measured) {
        if (m.T > tMax) continue;
        const double z = simZ(m.T - shift);
        c.measured.push_back(m);
        c.simulatedZ.push_back(z);
        const double e = (z - m.Z) / m.Z;
        sum2 += e * e;
        c.maxRelError = std::max(c.maxRelError, std::abs(e));
    }
    if (!c.measured.empty()) c.rmsRelError = std::sqrt(sum2 / static_cast<double>(c.measured.size()));
    return c;
}

}  // namespace sph
