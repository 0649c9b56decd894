// The mesher's coordinate range (coordinate_range.h).
#include "treemesh/geometry/coordinate_range.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "treemesh/core/error.h"
#include "treemesh/core/format.h"

namespace treemesh::mesh {

void check_coordinate_range(const std::vector<Vec<3>>& points, const std::string& what,
                            const std::vector<std::uint32_t>* ids) {
  const std::size_t n = ids ? ids->size() : points.size();
  if (n == 0) return;
  Box<3> b{points[ids ? (*ids)[0] : 0], points[ids ? (*ids)[0] : 0]};
  double mag = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = ids ? (*ids)[k] : k;
    const Vec<3>& p = points[i];
    if (!is_finite<3>(p))
      throw InputError(what + " " + std::to_string(i) + " has a non-finite coordinate");
    for (int a = 0; a < 3; ++a) {
      if (std::abs(p[a]) > kMaxCoordinate)
        throw InputError(what + " " + std::to_string(i) + " at " + to_string<3>(p) +
                         " is outside the mesher's coordinate range (magnitudes up to 1e100): "
                         "scale the model");
      mag = std::max(mag, std::abs(p[a]));
      b.lo[a] = std::min(b.lo[a], p[a]);
      b.hi[a] = std::max(b.hi[a], p[a]);
    }
  }
  double extent = 0;
  for (int a = 0; a < 3; ++a) extent = std::max(extent, b.hi[a] - b.lo[a]);
  if (extent > 0 && extent < kMinRelativeExtent * mag)
    throw InputError("the " + what + "s span " + to_string<1>({extent}) + " at a distance " +
                     to_string<1>({mag}) +
                     " from the origin: below 1e-10 of it, too few "
                     "significant digits are left for a lattice; translate the model to the "
                     "origin");
}

}  // namespace treemesh::mesh
