#include <Eigen/SVD>
#include <algorithm>

#include "swc/orbits/detail/ceres_lm.h"

namespace swc::orbits::detail {

int numerical_rank(const Eigen::MatrixXd& A, double rank_tol) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const auto& sv = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < sv.size(); ++i)
    if (sv[i] > rank_tol * std::max(sv[0], 1.0)) ++rank;
  return rank;
}

}  // namespace swc::orbits::detail
