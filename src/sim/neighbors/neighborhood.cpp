#include "sim/neighbors/neighborhood.hpp"

#include <cmath>

namespace sph {

int latticeNeighborCount(float support, float spacing) {
    const int n = static_cast<int>(std::ceil(support / spacing)) + 1;
    const double s2 = static_cast<double>(support) * support;
    int count = 0;
    for (int z = -n; z <= n; ++z)
        for (int y = -n; y <= n; ++y)
            for (int x = -n; x <= n; ++x) {
                const double r2 = static_cast<double>(spacing) * spacing * (x * x + y * y + z * z);
                count += (r2 < s2) ? 1 : 0;
            }
    return count - 1;
}

NeighborForm chooseNeighborForm(float support, float spacing, bool iterative) {
    const int limit = iterative ? kListNeighborLimitIterative : kListNeighborLimit;
    return latticeNeighborCount(support, spacing) < limit ? NeighborForm::Lists : NeighborForm::Ranges;
}

}  // namespace sph
