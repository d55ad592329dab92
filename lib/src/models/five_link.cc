#include "swc/models/five_link.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "swc/core/error.h"
#include "swc/core/validate.h"

namespace swc {

template <>
void BasicFiveLinkParams<double>::validate() const {
  for (int i = 0; i < kCount; ++i) require_finite(kNames[i], *find(kNames[i]));
  require(r0 > 0.0, "r0", r0, "r0 > 0 [m]");
  require(m_h >= 0.0, "m_h", m_h, "m_h >= 0 [kg]");
  require(m_t >= 0.0, "m_t", m_t, "m_t >= 0 [kg]");
  require(c >= 0.0, "c", c, "c >= 0 [m]");
  require(I_t >= 0.0, "I_t", I_t, "I_t >= 0 [kg m^2]");
  // The torso angle needs inertia of its own, or M(q) is singular.
  require(I_t + m_t * c * c > 0.0, "I_t", I_t,
          "I_t + m_t c^2 > 0 (the torso angle q5 needs inertia) [kg m^2]");
  require(m_u >= 0.0, "m_u", m_u, "m_u >= 0 [kg]");
  require(b_u >= 0.0, "b_u", b_u, "b_u >= 0 [m]");
  require(I_u >= 0.0, "I_u", I_u, "I_u >= 0 [kg m^2]");
  // The swing-leg length q4 carries the shank alone: M44 = m_l.
  require(m_l > 0.0, "m_l", m_l, "m_l > 0 [kg] (M44 = m_l: the swing-leg length needs mass)");
  require(d_l >= 0.0, "d_l", d_l, "d_l >= 0 [m]");
  require(I_l >= 0.0, "I_l", I_l, "I_l >= 0 [kg m^2]");
  require(k_l >= 0.0, "k_l", k_l, "k_l >= 0 [N/m]");
  require(c_l >= 0.0, "c_l", c_l, "c_l >= 0 [N s/m]");
  require(mu > 0.0, "mu", mu, "mu > 0");
  require(g > 0.0, "g", g, "g > 0 [m/s^2]");
  require(std::abs(slope) < std::numbers::pi / 4, "slope", slope, "|slope| < pi/4 [rad]");
}

std::string five_link_parameter_list() {
  std::string s;
  for (int i = 0; i < FiveLinkParams::kCount; ++i) {
    if (i) s += ", ";
    s += FiveLinkParams::kNames[i];
  }
  return s;
}

namespace {
[[noreturn]] void unknown(std::string_view name) {
  std::ostringstream os;
  os << "five-link parameter '" << name << "' is unknown: expected one of "
     << five_link_parameter_list();
  throw InvalidArgument(os.str());
}
}  // namespace

double five_link_parameter(const FiveLinkParams& P, std::string_view name) {
  const double* p = P.find(name);
  if (!p) unknown(name);
  return *p;
}

void set_five_link_parameter(FiveLinkParams& P, std::string_view name, double value) {
  double* p = P.find(name);
  if (!p) unknown(name);
  *p = value;
}

}  // namespace swc
