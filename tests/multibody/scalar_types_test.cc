// Every algorithm of the rigid-body layer on double, ceres::Jet and swc::Batch<W>: a Jet's value
// part agrees with double (to rounding: ceres divides through a reciprocal), and every lane of a
// batch equals the double result bit for bit.
#include <ceres/jet.h>
#include <gtest/gtest.h>

#include <cstring>
#include <random>
#include <vector>

#include "common/bitwise.h"
#include "common/simd_widths.h"
#include "multibody/random_tree.h"
#include "swc/multibody/multibody.h"

namespace swc::multibody {
namespace {

using testing::kTreeN;
constexpr int N = kTreeN;
using Vec = Vector<double, N>;

/// Every output of the layer, flattened, for one scalar type.
template <class T>
std::vector<T> everything(const Model<double, N>& model, const Vector<T, N>& q,
                          const Vector<T, N>& qd, const Vector<T, N>& qdd) {
  std::vector<T> out;
  auto put3 = [&](const Vec3<T>& a) { out.insert(out.end(), {a.x, a.y, a.z}); };
  for (const auto& row : mass_matrix(model, q)) out.insert(out.end(), row.begin(), row.end());
  for (const T& x : inverse_dynamics(model, q, qd, qdd)) out.push_back(x);
  for (const T& x : bias_forces(model, q, qd)) out.push_back(x);
  for (const T& x : gravity_forces(model, q)) out.push_back(x);
  for (const T& x : forward_dynamics(model, q, qd, qdd)) out.push_back(x);
  out.push_back(kinetic_energy(model, q, qd));
  out.push_back(gravity_potential(model, q));
  put3(center_of_mass(model, q));
  put3(com_velocity(model, q, qd));
  put3(linear_momentum(model, q, qd));
  put3(angular_momentum_about(model, q, qd, Vec3<double>{0.2, -0.1, 0.4}));
  const Vec3<double> p{0.3, -0.2, 0.1};
  for (int b = 0; b < N; ++b) {
    Data<T, N> d;
    forward_kinematics(model, q, qd, d);
    put3(point_position(model, d, b, p));
    put3(point_velocity(model, d, b, p));
    for (const auto& row : point_jacobian(model, q, b, p))
      out.insert(out.end(), row.begin(), row.end());
    put3(point_bias_acceleration(model, q, qd, b, p));
  }
  const auto M = mass_matrix(model, q);
  for (const T& x : solve_spd(M, qdd)) out.push_back(x);
  Matrix<double, N, N> A{};
  for (int i = 0; i < N; ++i) A[i][i] = 1.0, A[i][(i + 1) % N] = -0.5;
  const CoordinateMap<N> map(A);
  for (const auto& row : map.pull_back(M)) out.insert(out.end(), row.begin(), row.end());
  for (const T& x : map.to_joint(q)) out.push_back(x);
  return out;
}

TEST(MultibodyScalarTypes, JetValuesAgreeWithDouble) {
  using J = ceres::Jet<double, 3>;
  const Model<double, N> model = testing::random_tree();
  std::mt19937 rng(5);
  const Vec q = testing::random_vector(rng, 2.0), qd = testing::random_vector(rng, 2.0),
            qdd = testing::random_vector(rng, 2.0);
  Vector<J, N> qj, qdj, qddj;
  for (int i = 0; i < N; ++i) qj[i] = J(q[i], i % 3), qdj[i] = J(qd[i]), qddj[i] = J(qdd[i]);
  const auto ref = everything(model, q, qd, qdd);
  const auto jet = everything(model, qj, qdj, qddj);
  ASSERT_EQ(ref.size(), jet.size());
  for (std::size_t k = 0; k < ref.size(); ++k)
    EXPECT_NEAR(jet[k].a, ref[k], 1e-12 * std::max(1.0, std::abs(ref[k]))) << "output " << k;
}

// A model whose parameters are Jets (parameter derivatives): d(mass matrix)/d(mass of body 4)
// is the mass matrix of body 4 alone with unit mass at its centre of mass, i.e. linear in m_4.
TEST(MultibodyScalarTypes, JetParametersCarryDerivatives) {
  using J = ceres::Jet<double, 1>;
  const Model<double, N> md = testing::random_tree();
  Model<J, N> mj;
  for (int i = 0; i < N; ++i) {
    const Body<double>& b = md.bodies[i];
    auto c3 = [](const Vec3<double>& a) { return Vec3<J>{J(a.x), J(a.y), J(a.z)}; };
    Mat3<J> E, I;
    for (int k = 0; k < 9; ++k) E.m[k] = J(b.placement.E.m[k]), I.m[k] = J(b.inertia.m[k]);
    mj.bodies[i] = {b.name, b.parent, b.joint, c3(b.axis), {E, c3(b.placement.r)},
                    J(b.mass), c3(b.com), I};
  }
  mj.gravity = {J(md.gravity.x), J(md.gravity.y), J(md.gravity.z)};
  mj.bodies[4].mass.v[0] = 1.0;
  mj.validate();
  std::mt19937 rng(9);
  const Vec q = testing::random_vector(rng, 2.0);
  Vector<J, N> qj;
  for (int i = 0; i < N; ++i) qj[i] = J(q[i]);
  const auto Mj = mass_matrix(mj, qj);
  Model<double, N> m2 = md;
  m2.bodies[4].mass += 1.0;
  const auto M1 = mass_matrix(md, q), M2 = mass_matrix(m2, q);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) EXPECT_NEAR(Mj[i][j].v[0], M2[i][j] - M1[i][j], 1e-12);
  // A double computation on the Jet model uses the values.
  const auto Md = mass_matrix(mj, q);
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) EXPECT_EQ(Md[i][j], M1[i][j]);
}

template <int W>
void CheckLanesBitwise() {
  using B = Batch<W>;
  const Model<double, N> model = testing::random_tree();
  std::mt19937 rng(17);
  alignas(64) double lanes[3][N][W];
  std::vector<Vec> q(W), qd(W), qdd(W);
  for (int l = 0; l < W; ++l) {
    q[l] = testing::random_vector(rng, 2.5);
    qd[l] = testing::random_vector(rng, 2.5);
    qdd[l] = testing::random_vector(rng, 2.5);
    for (int i = 0; i < N; ++i) lanes[0][i][l] = q[l][i], lanes[1][i][l] = qd[l][i],
                                lanes[2][i][l] = qdd[l][i];
  }
  Vector<B, N> qb, qdb, qddb;
  for (int i = 0; i < N; ++i) {
    qb[i] = B::load_aligned(lanes[0][i]);
    qdb[i] = B::load_aligned(lanes[1][i]);
    qddb[i] = B::load_aligned(lanes[2][i]);
  }
  const auto batch = everything(model, qb, qdb, qddb);
  for (int l = 0; l < W; ++l) {
    const auto ref = everything(model, q[l], qd[l], qdd[l]);
    ASSERT_EQ(ref.size(), batch.size());
    int mismatches = 0;
    for (std::size_t k = 0; k < ref.size(); ++k) {
      alignas(64) double out[W];
      batch[k].store_aligned(out);
      if (!swc::testing::same_bits(out[l], ref[k]) && ++mismatches <= 5)
        ADD_FAILURE() << "lane " << l << " output " << k << ": "
                      << swc::testing::bits_text(out[l]) << " vs "
                      << swc::testing::bits_text(ref[k]);
    }
    EXPECT_EQ(mismatches, 0) << "lane " << l;
  }
}

TEST(MultibodyScalarTypes, BatchLanesEqualDoubleBitwiseWidth4) {
  SWC_SKIP_UNLESS_WIDTH(4);
#if XSIMD_WITH_FMA3_AVX2
  CheckLanesBitwise<4>();
#endif
}

TEST(MultibodyScalarTypes, BatchLanesEqualDoubleBitwiseWidth8) {
  SWC_SKIP_UNLESS_WIDTH(8);
#if XSIMD_WITH_AVX512F
  CheckLanesBitwise<8>();
#endif
}

}  // namespace
}  // namespace swc::multibody
