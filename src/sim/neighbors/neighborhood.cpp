#include "sim/neighbors/neighborhood.hpp"

#include <cmath>

namespace sph {

int latticeNeighborCount(float support, float spacing) {
    int count = 0;
    forEachLatticeNeighbor(support, spacing, [&](int, int, int, double) { ++count; });
    return count;
}

NeighborForm chooseNeighborForm(float support, float spacing, bool iterative) {
    const int limit = iterative ? kListNeighborLimitIterative : kListNeighborLimit;
    return latticeNeighborCount(support, spacing) < limit ? NeighborForm::Lists : NeighborForm::Ranges;
}

}  // namespace sph
