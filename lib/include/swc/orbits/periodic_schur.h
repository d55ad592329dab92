// swc/orbits/periodic_schur.h — eigenvalues of a product of matrices without forming it: the
// product QR algorithm (a periodic Schur decomposition by simultaneous iteration).
//
// Problem. Factors F_0, ..., F_{m-1} (n x n, in order of application), the product
//   P = F_{m-1} ... F_1 F_0.
// Forming P in floating point loses every eigenvalue smaller than about eps |P| (for factors whose
// entries span 1e+-150 the small ones are pure rounding). The product QR algorithm works on the
// factors only:
//   Q_0 = Q (orthogonal, initially I);  F_i Q_i = Q_{i+1} R_i  (QR, diag(R_i) >= 0),  i = 0..m-1,
// so that P Q = Q_m R_{m-1} ... R_0 with every R_i upper triangular. One sweep replaces Q by Q_m.
// This is simultaneous (subspace) iteration on P carried out factor by factor: Q converges to a
// Schur basis of P, with the coupling between eigenvalues of moduli |l_i| > |l_j| decaying like
// (|l_j| / |l_i|)^sweeps. With B = Q^T Q_m (orthogonal), Q^T P Q = B R, R = R_{m-1} ... R_0
// (upper triangular). At convergence B is block diagonal, the blocks being the groups of equal
// (or not yet separated) moduli (+-1 for real eigenvalues, 2x2 rotations for complex pairs), and
// the eigenvalues of P are those of the diagonal blocks B_bb R_bb, where R_bb = prod_i (R_i)_bb
// (the diagonal blocks of a product of upper-triangular matrices are the products of the
// blocks). For a 1x1 block l = B_jj prod_i (R_i)_jj, accumulated as a sum of logs (no overflow);
// a larger block's product is accumulated with a running scale factor.
//
// Splitting: a block boundary is placed between j and j+1 when the lower-left part of B across it
// is below split_tol (B is orthogonal, so this is an absolute measure; the eigenvalue error of
// neglecting it is about split_tol |P| / gap). Sweeps stop when every boundary between
// neighbouring eigenvalue groups has stopped changing and either split or stagnated for `patience`
// sweeps, or at max_sweeps (converged = false only when a pair of neighbours still couples more
// than split_tol yet keeps decreasing by more than 1 % per sweep: not yet resolved).
//
//   PeriodicQrResult r = periodic_eigenvalues({F0, F1, F2});   // eig(F2 F1 F0)
//   for (auto l : r.eigenvalues) ...;  r.log_moduli; r.blocks; r.sweeps
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <string>
#include <vector>

namespace swc::orbits {

struct PeriodicQrOptions {
  int max_sweeps = 2000;     ///< >= 1
  double split_tol = 1e-14;  ///< 0 < split_tol < 1
  int patience = 20;         ///< sweeps without progress before a coupling counts as stagnant, >= 1
  std::string invalid_reason() const;
  void validate() const;  ///< throws swc::InvalidArgument
};

/// How the periodic QR sweeps ended.
enum class PeriodicQrStatus {
  Converged,  ///< every coupling resolved (split or stagnant)
  MaxSweeps,  ///< max_sweeps used up first
};
/// "converged", "max_sweeps".
const char* to_string(PeriodicQrStatus s);

struct PeriodicQrResult {
  bool converged = false;
  PeriodicQrStatus status = PeriodicQrStatus::MaxSweeps;  ///< Converged or MaxSweeps
  int sweeps = 0;
  std::vector<std::complex<double>> eigenvalues;  ///< in Schur order (decreasing modulus, roughly)
  std::vector<double> log_moduli;                 ///< log |l| (from the factors; -inf for 0)
  std::vector<int> blocks;                        ///< sizes of the diagonal blocks, in order
  Eigen::MatrixXd Q;                              ///< the Schur basis (Q^T P Q = B R)
};

/// Eigenvalues of F_{m-1} ... F_0 (see the top of this header). Throws swc::InvalidArgument for
/// an empty list, non-square or mismatched factors, non-finite entries or bad options.
PeriodicQrResult periodic_eigenvalues(const std::vector<Eigen::MatrixXd>& factors,
                                      const PeriodicQrOptions& opt = {});

}  // namespace swc::orbits
