// tests/multibody/random_tree.h — a fixed pseudo-random 3-D tree for the multibody tests:
// branching topology, revolute and prismatic joints with non-parallel axes, rotated and offset
// joint frames, full inertia tensors.
#pragma once

#include <cmath>
#include <random>

#include "swc/multibody/multibody.h"

namespace swc::multibody::testing {

inline constexpr int kTreeN = 6;

inline Vec3<double> unit(const Vec3<double>& a) {
  const double n = std::sqrt(dot(a, a));
  return {a.x / n, a.y / n, a.z / n};
}

/// Parents {-1, 0, 1, 1, 3, -1}: a chain with a branch at body 1 and a second root (body 5).
/// Body 2 and body 5 are prismatic. seed chooses the numbers.
inline Model<double, kTreeN> random_tree(unsigned seed = 11) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.5, 2.0);
  const int parents[kTreeN] = {-1, 0, 1, 1, 3, -1};
  Model<double, kTreeN> m;
  for (int i = 0; i < kTreeN; ++i) {
    Body<double>& b = m.bodies[i];
    b.name = "b" + std::to_string(i);
    b.parent = parents[i];
    b.joint = (i == 2 || i == 5) ? JointType::Prismatic : JointType::Revolute;
    b.axis = unit({u(rng), u(rng), u(rng)});
    const Mat3<double> R = rotation(unit({u(rng), u(rng), u(rng)}), 2.0 * u(rng));
    b.placement = pose(R, Vec3<double>{0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)});
    b.mass = pos(rng);
    b.com = {0.4 * u(rng), 0.4 * u(rng), 0.4 * u(rng)};
    // A principal-axes inertia (triangle inequality holds: a + b > c) rotated at random.
    const double p1 = 0.05 * pos(rng), p2 = 0.05 * pos(rng), p3 = 0.5 * (p1 + p2);
    const Mat3<double> Q = rotation(unit({u(rng), u(rng), u(rng)}), 2.0 * u(rng));
    const Mat3<double> D{{p1, 0, 0, 0, p2, 0, 0, 0, p3}};
    const Mat3<double> I = Q * (D * transpose(Q));
    b.inertia = 0.5 * (I + transpose(I));
  }
  m.gravity = {0.3, -9.81, 0.7};
  return m;
}

/// A state drawn from the same generator family.
inline Vector<double, kTreeN> random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Vector<double, kTreeN> v;
  for (auto& x : v) x = u(rng);
  return v;
}

}  // namespace swc::multibody::testing
