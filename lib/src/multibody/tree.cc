// Validation of multibody models and coordinate maps (non-template work of swc/multibody).
#include "swc/multibody/tree.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "swc/core/error.h"
#include "swc/multibody/coordinates.h"

namespace swc::multibody {

const char* to_string(JointType j) {
  switch (j) {
    case JointType::Revolute: return "revolute";
    case JointType::Prismatic: return "prismatic";
  }
  return "unknown";
}

namespace detail {
namespace {

std::string num(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}
std::string vec(const Vec3<double>& a) {
  std::string s = "(";  // appended: GCC 12 misreads "literal" + std::string (-Wstringop-overflow)
  s += num(a.x);
  s += ", ";
  s += num(a.y);
  s += ", ";
  s += num(a.z);
  s += ")";
  return s;
}
std::string label(const Body<double>& b, int i) {
  return "body " + std::to_string(i) + (b.name.empty() ? "" : " '" + b.name + "'");
}
bool finite(const Vec3<double>& a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}
bool finite(const Mat3<double>& A) {
  return std::all_of(A.m.begin(), A.m.end(), [](double x) { return std::isfinite(x); });
}
[[noreturn]] void fail(const std::string& what) {
  throw InvalidArgument(what);
}
double det(const Mat3<double>& A) {
  return A(0, 0) * (A(1, 1) * A(2, 2) - A(1, 2) * A(2, 1)) -
         A(0, 1) * (A(1, 0) * A(2, 2) - A(1, 2) * A(2, 0)) +
         A(0, 2) * (A(1, 0) * A(2, 1) - A(1, 1) * A(2, 0));
}

}  // namespace

void validate_bodies(const Body<double>* bodies, int n, const Vec3<double>& gravity) {
  double total = 0.0;
  for (int i = 0; i < n; ++i) {
    const Body<double>& b = bodies[i];
    const std::string who = label(b, i);
    if (b.parent < -1 || b.parent >= i)
      fail(who + ": parent = " + std::to_string(b.parent) +
           " is invalid: expected -1 (the world) or " +
           (i == 0 ? std::string("nothing else for the first body")
                   : "0.." + std::to_string(i - 1)) +
           " (parents are numbered before their children)");
    if (b.joint != JointType::Revolute && b.joint != JointType::Prismatic)
      fail(who + ": joint = " + std::to_string(static_cast<int>(b.joint)) +
           " is invalid: expected Revolute or Prismatic");
    if (!finite(b.axis) || std::abs(std::sqrt(dot(b.axis, b.axis)) - 1.0) > 1e-9)
      fail(who + ": axis = " + vec(b.axis) +
           " is invalid: expected a finite unit vector (|axis| = 1 to 1e-9)");
    const Mat3<double>& E = b.placement.E;
    if (!finite(E) || !finite(b.placement.r))
      fail(who + ": placement is invalid: expected finite E and r");
    const Mat3<double> EEt = E * transpose(E);
    double err = 0.0;
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) err = std::max(err, std::abs(EEt(r, c) - (r == c ? 1.0 : 0.0)));
    if (err > 1e-9 || det(E) < 0.0)
      fail(who + ": placement.E is invalid (|E E^T - 1| = " + num(err) + ", det E = " +
           num(det(E)) + "): expected a rotation matrix (E E^T = 1 to 1e-9, det E = +1)");
    if (!std::isfinite(b.mass) || b.mass < 0.0)
      fail(who + ": mass = " + num(b.mass) + " is invalid: expected a finite mass >= 0 [kg]");
    if (!finite(b.com))
      fail(who + ": com = " + vec(b.com) + " is invalid: expected finite coordinates [m]");
    const Mat3<double>& I = b.inertia;
    if (!finite(I)) fail(who + ": inertia is invalid: expected finite entries [kg m^2]");
    double scale = 0.0, asym = 0.0;
    for (int k = 0; k < 9; ++k) scale = std::max(scale, std::abs(I.m[k]));
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < r; ++c) asym = std::max(asym, std::abs(I(r, c) - I(c, r)));
    if (asym > 1e-9 * scale)
      fail(who + ": inertia is not symmetric (largest |I_ij - I_ji| = " + num(asym) +
           "): expected a symmetric matrix (to 1e-9 relative)");
    // Positive semi-definite: all principal minors >= 0 (to rounding).
    const double tol = 1e-12 * scale;
    const double m2a = I(0, 0) * I(1, 1) - I(0, 1) * I(1, 0),
                 m2b = I(0, 0) * I(2, 2) - I(0, 2) * I(2, 0),
                 m2c = I(1, 1) * I(2, 2) - I(1, 2) * I(2, 1);
    if (I(0, 0) < -tol || I(1, 1) < -tol || I(2, 2) < -tol || m2a < -tol * scale ||
        m2b < -tol * scale || m2c < -tol * scale || det(I) < -tol * scale * scale)
      fail(who + ": inertia (diagonal " + num(I(0, 0)) + ", " + num(I(1, 1)) + ", " + num(I(2, 2)) +
           ") is invalid: expected a positive semi-definite matrix about the centre of mass");
    total += b.mass;
  }
  if (!finite(gravity))
    fail("gravity = " + vec(gravity) + " is invalid: expected finite components [m/s^2]");
  if (!(total > 0.0)) fail("total mass = " + num(total) + " is invalid: expected > 0 [kg]");
}

void invert_coordinate_map(const double* a, double* ainv, int n) {
  std::vector<double> M(a, a + n * n), R(static_cast<std::size_t>(n * n), 0.0);
  double scale = 0.0;
  for (int k = 0; k < n * n; ++k) {
    if (!std::isfinite(a[k]))
      fail("A[" + std::to_string(k / n) + "][" + std::to_string(k % n) + "] = " + num(a[k]) +
           " is invalid: expected a finite coordinate map");
    scale = std::max(scale, std::abs(a[k]));
  }
  for (int i = 0; i < n; ++i) R[i * n + i] = 1.0;
  for (int c = 0; c < n; ++c) {
    int p = c;
    for (int r = c + 1; r < n; ++r)
      if (std::abs(M[r * n + c]) > std::abs(M[p * n + c])) p = r;
    if (!(std::abs(M[p * n + c]) > 1e-12 * scale))
      fail("A is singular (pivot " + num(M[p * n + c]) + " in column " + std::to_string(c) +
           "): expected an invertible coordinate map theta = A q");
    for (int k = 0; k < n; ++k) {
      std::swap(M[c * n + k], M[p * n + k]);
      std::swap(R[c * n + k], R[p * n + k]);
    }
    const double d = M[c * n + c];
    for (int k = 0; k < n; ++k) {
      M[c * n + k] /= d;
      R[c * n + k] /= d;
    }
    for (int r = 0; r < n; ++r) {
      if (r == c) continue;
      const double f = M[r * n + c];
      if (f == 0.0) continue;
      for (int k = 0; k < n; ++k) {
        M[r * n + k] -= f * M[c * n + k];
        R[r * n + k] -= f * R[c * n + k];
      }
    }
  }
  std::copy(R.begin(), R.end(), ainv);
}

}  // namespace detail
}  // namespace swc::multibody
