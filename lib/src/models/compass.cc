#include "swc/models/compass.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "swc/core/error.h"
#include "swc/core/validate.h"

namespace swc {

template <>
void BasicCompassParams<double>::validate() const {
  require_finite("m1", m1);
  require_finite("m2", m2);
  require_finite("L", L);
  require_finite("b", b);
  require_finite("g", g);
  require_finite("slope", slope);
  require(m1 > 0.0, "m1", m1, "m1 > 0 [kg]");
  require(m2 > 0.0, "m2", m2, "m2 > 0 [kg]");
  require(L > 0.0, "L", L, "L > 0 [m]");
  // b = 0 puts the leg mass at the hip: the swing leg has no inertia and M(q) is singular.
  require(b > 0.0, "b", b, "0 < b <= L [m] (b = 0 makes M(q) singular)");
  if (b > L) {
    std::ostringstream os;
    os.precision(17);
    os << "0 < b <= L = " << L << " [m]";
    require(false, "b", b, os.str());
  }
  require(g > 0.0, "g", g, "g > 0 [m/s^2]");
  require(std::abs(slope) < std::numbers::pi / 4, "slope", slope, "|slope| < pi/4 [rad]");
}

}  // namespace swc
