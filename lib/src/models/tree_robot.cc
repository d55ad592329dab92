// Validation of a tree robot's description (models/tree_robot.h).
#include "swc/models/tree_robot.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "swc/core/validate.h"

namespace swc {
namespace {

using multibody::Mat3;
using multibody::Vec3;

[[noreturn]] void fail(const std::string& what) {
  throw InvalidArgument(what);
}

std::string vec(const Vec3<double>& a) {
  std::string s = "(";
  s += format_double(a.x) + ", " + format_double(a.y) + ", " + format_double(a.z) + ")";
  return s;
}
template <class V>
std::string list(const V& v, int n) {
  std::string s = "(";
  for (int i = 0; i < n; ++i) s += (i ? ", " : "") + format_double(v[i]);
  return s + ")";
}
bool finite(const Vec3<double>& a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}
double norm(const Vec3<double>& a) {
  return std::sqrt(multibody::dot(a, a));
}

std::string body_label(const TreeRobotSpec& s, int i) {
  return "bodies[" + std::to_string(i) + "] '" + s.bodies[i].name + "'";
}
std::string joint_label(const TreeRobotSpec& s, int j) {
  return "joint '" + s.bodies[j].joint_name + "'";
}

void check_point(const TreeRobotSpec& s, const TreePointSpec& p, const std::string& what) {
  if (p.body < 0 || p.body >= s.dof())
    fail(what + ": body index " + std::to_string(p.body) +
         " is invalid: expected a body of the tree");
  if (!finite(p.point))
    fail(what + ": point = " + vec(p.point) + " is invalid: expected finite numbers [m]");
  if (s.planar && p.point.z != 0.0)
    fail(what + ": point = " + vec(p.point) + " is invalid for a planar tree: expected z = 0");
}

/// A length scale of the description [m] (> 0), for the geometric tolerances and the samples.
double length_scale(const TreeRobotSpec& s) {
  double l = 0.0;
  for (const auto& b : s.bodies) l = std::max({l, norm(b.origin), norm(b.com)});
  for (const auto* p : {&s.stance_foot, &s.swing_foot}) l = std::max(l, norm(p->point));
  for (const auto& p : s.fall_points) l = std::max(l, norm(p.point));
  for (const auto& sp : s.springs)
    if (s.bodies[sp.joint].joint == multibody::JointType::Prismatic)
      l = std::max(l, std::abs(sp.natural));
  return l > 0.0 ? l : 1.0;
}

/// The checks that need the multibody tree, at sample configurations.
template <int N>
void check_dynamics(const TreeRobotSpec& s) {
  using V = multibody::Vector<double, N>;
  const auto model = tree_robot::build_model<N>(s, 0);
  model.validate();  // names the body and field (masses, inertias, axes, rotations)
  const double ell = length_scale(s);
  std::array<double, N> natural{}, stiffness{};
  for (const auto& sp : s.springs) {
    natural[sp.joint] = sp.natural;
    stiffness[sp.joint] = sp.stiffness;
  }
  auto spring_energy = [&](const V& th) {
    double e = 0.0;
    for (int i = 0; i < N; ++i)
      e += 0.5 * stiffness[i] * (th[i] - natural[i]) * (th[i] - natural[i]);
    return e;
  };
  auto position = [&](const V& th, const TreePointSpec& p) {
    multibody::Data<double, N> d;
    multibody::forward_kinematics(model, th, multibody::zero_vector<double, N>(), d);
    return multibody::point_position(model, d, p.body, p.point);
  };
  // sum_i R_i Ic_i R_i^T + m_i (|c_i - c|^2 1 - (c_i - c)(c_i - c)^T), world axes.
  auto centroidal_inertia = [&](const V& th) {
    multibody::Data<double, N> d;
    multibody::forward_kinematics(model, th, multibody::zero_vector<double, N>(), d);
    const Vec3<double> c = multibody::center_of_mass(model, th);
    Mat3<double> I = multibody::zero_mat3<double>();
    for (int i = 0; i < N; ++i) {
      const auto& b = model.bodies[i];
      const Mat3<double>& E = d.X0[i].E;  // world -> body
      const Vec3<double> r = multibody::point_position(model, d, i, b.com) - c;
      I = I + multibody::transpose(E) * (b.inertia * E) +
          b.mass * (multibody::dot(r, r) * multibody::identity3<double>() - multibody::outer(r, r));
    }
    return I;
  };
  for (int k = 0; k < 3; ++k) {
    V th;
    for (int i = 0; i < N; ++i) {
      const double w = std::sin(1.3 + 0.7 * k + 1.1 * i);
      th[i] = s.bodies[i].joint == multibody::JointType::Revolute ? 0.5 * w
                                                                  : natural[i] + 0.1 * ell * w;
    }
    const std::string at = " at theta = " + list(th, N);
    // The stance foot is pinned at the world origin.
    const Vec3<double> pst = position(th, s.stance_foot);
    if (norm(pst) > 1e-9 * ell)
      fail("stance_foot (" + body_label(s, s.stance_foot.body) + ", point " +
           vec(s.stance_foot.point) + ") is at " + vec(pst) + at +
           ": expected it at the world origin for every theta (the tree is pinned at the stance "
           "foot: its root joint's axis must pass through the foot)");
    const Vec3<double> psw = position(th, s.swing_foot);
    if (norm(psw) <= 1e-9 * ell)
      fail("swing_foot (" + body_label(s, s.swing_foot.body) + ", point " +
           vec(s.swing_foot.point) + ") stays at the stance foot" + at +
           ": expected a point that moves with the swing leg");
    // M positive definite: the pivots of L D L^T.
    auto M = multibody::mass_matrix(model, th);
    double scale = 0.0;
    for (int i = 0; i < N; ++i) scale = std::max(scale, std::abs(M[i][i]));
    auto F = M;
    multibody::ldlt_factor(F);
    for (int i = 0; i < N; ++i)
      if (!(F[i][i] > 1e-12 * scale))
        fail("the mass matrix is singular" + at + ": " + joint_label(s, i) +
             " moves no mass or inertia of its own (pivot " + format_double(F[i][i]) +
             "): expected every joint to move mass (give the bodies it moves mass or inertia)");
    if (!s.relabel) continue;
    const auto& Rv = *s.relabel;
    V rth;
    for (int i = 0; i < N; ++i) {
      double a = 0.0;
      for (int j = 0; j < N; ++j) a += Rv[i][j] * th[j];
      rth[i] = a;
    }
    const Vec3<double> psw_r = position(rth, s.swing_foot);
    if (norm(psw_r + psw) > 1e-9 * ell)
      fail("impact.relabel does not exchange the feet" + at + ": the swing foot is at " +
           vec(psw_r) + " after relabelling, expected " + vec(-psw) +
           " (the old stance foot seen from the new one)");
    // The mass distribution: the rotational inertia of the whole robot about its centre of mass
    // (world axes; for a planar tree only the z-z entry, the one the motion sees) is the same
    // after relabelling (the bodies may be permuted, masses moved
    // between bodies along joint axes: lumped point masses).
    const Mat3<double> Ic = centroidal_inertia(th), Icr = centroidal_inertia(rth);
    double iscale = 0.0;
    for (int k1 = 0; k1 < 9; ++k1) iscale = std::max(iscale, std::abs(Ic.m[k1]));
    for (int k1 = 0; k1 < 9; ++k1)
      if ((!s.planar || k1 == 8) && std::abs(Icr.m[k1] - Ic.m[k1]) > 1e-9 * iscale)
        fail("impact.relabel does not map the robot onto itself" + at +
             ": the rotational inertia about the centre of mass has entry (" +
             std::to_string(k1 / 3) + ", " + std::to_string(k1 % 3) + ") = " +
             format_double(Icr.m[k1]) + " after relabelling, expected " + format_double(Ic.m[k1]) +
             " (the legs it exchanges must have the same masses and geometry)");
    const Vec3<double> c = multibody::center_of_mass(model, th);
    const Vec3<double> cr = multibody::center_of_mass(model, rth);
    if (norm(cr - (c - psw)) > 1e-9 * ell)
      fail("impact.relabel does not map the robot onto itself" + at +
           ": the centre of mass is at " + vec(cr) + " after relabelling, expected " +
           vec(c - psw));
    const double vs = spring_energy(th), vsr = spring_energy(rth);
    if (std::abs(vs - vsr) > 1e-9 * (1.0 + std::abs(vs)))
      fail("impact.relabel does not map the springs onto springs" + at + ": V_s = " +
           format_double(vsr) + " J after relabelling, expected " + format_double(vs) + " J");
  }
}

}  // namespace

std::vector<std::string> TreeRobotSpec::joint_names() const {
  std::vector<std::string> n;
  for (const auto& b : bodies) n.push_back(b.joint_name);
  return n;
}

void TreeRobotSpec::validate() const {
  const int n = dof();
  if (n < 1 || n > kMaxTreeJoints)
    fail("bodies: " + std::to_string(n) + " bodies is invalid: expected 1 to " +
         std::to_string(kMaxTreeJoints) + " bodies (one joint each)");
  // Names: unique body names; joint names unique and distinct from the other CSV columns.
  std::set<std::string> body_names, columns{"t", "E"};
  for (int i = 0; i < n; ++i) {
    const auto& b = bodies[i];
    if (b.name.empty()) fail("bodies[" + std::to_string(i) + "].name is empty: expected a name");
    if (!body_names.insert(b.name).second)
      fail("bodies[" + std::to_string(i) + "].name = '" + b.name +
           "' is invalid: another body has that name (expected unique body names)");
    if (b.joint_name.empty()) fail(body_label(*this, i) + ": joint.name is empty: expected a name");
    for (const std::string& c : {b.joint_name, b.joint_name + "_dot"})
      if (!columns.insert(c).second)
        fail(body_label(*this, i) + ": joint.name = '" + b.joint_name +
             "' is invalid: it clashes with another column '" + c +
             "' (expected unique joint names, not t or E)");
  }
  // Topology: parents exist, no cycles, parents listed before their children.
  for (int i = 0; i < n; ++i) {
    const int p = bodies[i].parent;
    if (p < -1 || p >= n)
      fail(body_label(*this, i) + ": parent = " + std::to_string(p) +
           " is invalid: expected -1 (the world) or the index of another body, 0.." +
           std::to_string(n - 1));
    if (p == i)
      fail(body_label(*this, i) +
           ": parent is the body itself: expected another body or the world");
  }
  for (int i = 0; i < n; ++i) {
    std::vector<int> path{i};
    for (int j = bodies[i].parent; j >= 0; j = bodies[j].parent) {
      if (std::find(path.begin(), path.end(), j) != path.end()) {
        std::string cyc;
        for (int k : path) cyc += "'" + bodies[k].name + "' -> ";
        fail("bodies: the parents form a cycle " + cyc + "'" + bodies[j].name +
             "': expected a tree (every chain of parents ends at the world)");
      }
      path.push_back(j);
    }
  }
  for (int i = 0; i < n; ++i)
    if (bodies[i].parent > i)
      fail(body_label(*this, i) + ": parent '" + bodies[bodies[i].parent].name +
           "' is listed after it (bodies[" + std::to_string(bodies[i].parent) +
           "]): expected every parent before its children (the joint coordinates follow the "
           "file's order)");
  // Numbers of each body (the multibody layer checks them again, by body).
  for (int i = 0; i < n; ++i) {
    const auto& b = bodies[i];
    const std::string who = body_label(*this, i);
    if (!finite(b.axis))
      fail(who + ": joint.axis = " + vec(b.axis) + " is invalid: expected finite numbers");
    if (std::abs(norm(b.axis) - 1.0) > 1e-9)
      fail(who + ": joint.axis = " + vec(b.axis) +
           " is invalid: expected a unit vector (|axis| = 1)");
    if (!finite(b.origin))
      fail(who + ": joint.origin = " + vec(b.origin) + " is invalid: expected finite numbers [m]");
    {
      const Mat3<double>& R = b.rotation;
      double err = 0.0;
      bool fin = true;
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) {
          fin = fin && std::isfinite(R(r, c));
          const double d = R(r, 0) * R(c, 0) + R(r, 1) * R(c, 1) + R(r, 2) * R(c, 2);
          err = std::max(err, std::abs(d - (r == c ? 1.0 : 0.0)));
        }
      const double det = R(0, 0) * (R(1, 1) * R(2, 2) - R(1, 2) * R(2, 1)) -
                         R(0, 1) * (R(1, 0) * R(2, 2) - R(1, 2) * R(2, 0)) +
                         R(0, 2) * (R(1, 0) * R(2, 1) - R(1, 1) * R(2, 0));
      if (!fin || err > 1e-9 || det < 0.0)
        fail(who + ": joint.rotation is not a rotation (|R R^T - 1| = " + format_double(err) +
             ", det R = " + format_double(det) + "): expected orthonormal rows and det R = +1");
    }
    if (!std::isfinite(b.mass) || b.mass < 0.0)
      fail(who + ": mass = " + format_double(b.mass) + " is invalid: expected mass >= 0 [kg]");
    if (!finite(b.com))
      fail(who + ": com = " + vec(b.com) + " is invalid: expected finite numbers [m]");
    if (planar) {
      const bool axis_ok = b.joint == multibody::JointType::Revolute
                               ? (b.axis.x == 0.0 && b.axis.y == 0.0)
                               : b.axis.z == 0.0;
      if (!axis_ok)
        fail(who + ": joint.axis = " + vec(b.axis) + " is invalid for a planar tree: expected " +
             (b.joint == multibody::JointType::Revolute ? "(0, 0, +-1) for a revolute joint"
                                                        : "z = 0 for a prismatic joint") +
             " (or \"planar\": false)");
      const auto& R = b.rotation;
      if (b.origin.z != 0.0 || R(0, 2) != 0.0 || R(1, 2) != 0.0 || R(2, 0) != 0.0 || R(2, 1) != 0.0)
        fail(who + ": the joint placement leaves the x-y plane (origin " + vec(b.origin) +
             "): expected origin z = 0 and a rotation about z (or \"planar\": false)");
      if (b.com.z != 0.0)
        fail(who + ": com = " + vec(b.com) + " is invalid for a planar tree: expected z = 0");
    }
  }
  // The world: gravity, ground, friction.
  require(std::isfinite(g) && g > 0.0, "g", g, "g > 0 [m/s^2]");
  require(std::isfinite(slope) && std::abs(slope) < std::numbers::pi / 4, "slope", slope,
          "|slope| < pi/4 [rad]");
  require(std::isfinite(mu) && mu > 0.0, "mu", mu, "mu > 0");
  // Points.
  check_point(*this, stance_foot, "stance_foot");
  check_point(*this, swing_foot, "swing_foot");
  if (static_cast<int>(fall_points.size()) > kMaxTreeFallPoints)
    fail("fall_points: " + std::to_string(fall_points.size()) +
         " points is invalid: expected at most " + std::to_string(kMaxTreeFallPoints));
  std::set<std::string> guard_names{"heel_strike"};
  for (std::size_t k = 0; k < fall_points.size(); ++k) {
    const std::string who = "fall_points[" + std::to_string(k) + "]";
    if (fall_points[k].name.empty()) fail(who + ".name is empty: expected a name");
    if (!guard_names.insert(fall_points[k].name).second)
      fail(who + ".name = '" + fall_points[k].name +
           "' is invalid: expected a name unique among the fall points and not heel_strike");
    check_point(*this, fall_points[k], who);
  }
  // Springs, inputs, locked joints.
  std::set<int> sprung;
  for (std::size_t k = 0; k < springs.size(); ++k) {
    const auto& sp = springs[k];
    const std::string who = "springs[" + std::to_string(k) + "]";
    if (sp.joint < 0 || sp.joint >= n)
      fail(who + ": joint index " + std::to_string(sp.joint) + " is invalid");
    if (!sprung.insert(sp.joint).second)
      fail(who + ": " + joint_label(*this, sp.joint) +
           " has a spring already: expected at most one spring per joint");
    require(std::isfinite(sp.stiffness) && sp.stiffness >= 0.0, who + ".stiffness", sp.stiffness,
            "stiffness >= 0 [N m/rad or N/m]");
    require(std::isfinite(sp.natural), who + ".natural", sp.natural, "a finite number [rad or m]");
    require(std::isfinite(sp.damping) && sp.damping >= 0.0, who + ".damping", sp.damping,
            "damping >= 0 [N m s/rad or N s/m]");
  }
  for (const auto* js : {&actuated, &impact_locked}) {
    const std::string who = js == &actuated ? "actuated" : "impact.locked";
    std::set<int> seen;
    for (int j : *js) {
      if (j < 0 || j >= n) fail(who + ": joint index " + std::to_string(j) + " is invalid");
      if (!seen.insert(j).second)
        fail(who + ": " + joint_label(*this, j) + " is listed twice: expected each joint once");
    }
  }
  if (relabel) {
    const auto& R = *relabel;
    if (static_cast<int>(R.size()) != n)
      fail("impact.relabel has " + std::to_string(R.size()) + " rows: expected " +
           std::to_string(n) + " rows of " + std::to_string(n) + " numbers (one per joint)");
    for (int i = 0; i < n; ++i) {
      if (static_cast<int>(R[i].size()) != n)
        fail("impact.relabel[" + std::to_string(i) + "] has " + std::to_string(R[i].size()) +
             " numbers: expected " + std::to_string(n));
      for (int j = 0; j < n; ++j)
        require(std::isfinite(R[i][j]),
                "impact.relabel[" + std::to_string(i) + "][" + std::to_string(j) + "]", R[i][j],
                "a finite number");
    }
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        double a = 0.0;
        for (int k = 0; k < n; ++k) a += R[i][k] * R[k][j];
        if (std::abs(a - (i == j ? 1.0 : 0.0)) > 1e-12)
          fail("impact.relabel is not an involution: (R R)[" + std::to_string(i) + "][" +
               std::to_string(j) + "] = " + format_double(a) + ", expected " +
               (i == j ? "1" : "0") + " (relabelling twice must give the state back)");
      }
  }
  with_tree_dof(n, [&](auto N) { check_dynamics<decltype(N)::value>(*this); });
}

}  // namespace swc
