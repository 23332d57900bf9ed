// Algebraic Riccati solvers for fixed sizes (N states, M inputs), iteration-bounded:
//   CARE  A^T X + X A - X B R^-1 B^T X + Q = 0, by the matrix sign function of the
//         Hamiltonian with determinant scaling (Newton iteration, quadratic convergence);
//   DARE  A^T X A - X - A^T X B (R + B^T X B)^-1 B^T X A + Q = 0, by the structured
//         doubling algorithm (SDA; quadratic convergence, n x n solves only).
// Both return the stabilising solution with an honest status: converged or not, the
// iterations used and the residual of the equation itself.
#pragma once

#include <Eigen/Core>
#include <cmath>

#include "model/linalg.hpp"

namespace stewart::control {

enum class RiccatiStatus { converged, not_converged, invalid_input, singular };

template <int N, int M>
struct RiccatiResult {
  Eigen::Matrix<double, N, N> X;
  Eigen::Matrix<double, M, N> K;  // the optimal gain: u = -K x
  RiccatiStatus status;
  int iterations;
  double residual;  // max-abs entry of the equation's left-hand side at X
  bool ok() const { return status == RiccatiStatus::converged; }
};

struct RiccatiOptions {
  int max_iterations = 100;
  double tolerance = 1e-13;  // relative change of the iterate between steps
};

namespace detail {
template <class Mat>
bool symmetric_finite(const Mat& a) {
  return a.allFinite() && (a - a.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + a.cwiseAbs().maxCoeff());
}

// Checks the inputs both equations share and forms G = B R^-1 B^T; false (and `out`
// marked invalid_input) if A or B is not finite, Q or R not symmetric, or R not positive
// definite.
template <int N, int M>
bool prepare(const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<double, N, M>& B,
             const Eigen::Matrix<double, N, N>& Q, const Eigen::Matrix<double, M, M>& R, RiccatiResult<N, M>& out,
             Eigen::Matrix<double, N, N>& G) {
  out = RiccatiResult<N, M>{Eigen::Matrix<double, N, N>::Zero(), Eigen::Matrix<double, M, N>::Zero(),
                            RiccatiStatus::invalid_input, 0, INFINITY};
  if (!A.allFinite() || !B.allFinite() || !symmetric_finite(Q) || !symmetric_finite(R)) return false;
  const model::SpdSolver<M> r_spd(R);
  if (!r_spd.ok()) return false;
  G = B * r_spd.solve(Eigen::Matrix<double, M, N>(B.transpose()));
  out.status = RiccatiStatus::not_converged;
  return true;
}

// One scaled Newton step of the matrix sign function in place: Z <- (c Z + (c Z)^-1) / 2,
// c = |det Z|^(-1/K), with `change` the largest change of an entry; false if Z is singular.
// The inverse is formed a column at a time (as Lu::inverse does, so the result is the
// same bits) and each column of Z replaced as soon as its inverse column is known: beside
// Z only the LU lives, not a K x K inverse and the next iterate (4.5 KiB each for a
// 24 x 24 Hamiltonian). Out of line, so the LU does not share the caller's frame either:
// a solve of 12 states on the Zynq's stack must fit it (the firmware's own design solves
// 2-state axes, control/lqr.hpp).
template <int K>
__attribute__((noinline)) bool sign_step(Eigen::Matrix<double, K, K>& Z, double& change) {
  const model::Lu<K> lu(Z);
  const double log_det = lu.log_abs_det();
  if (!lu.ok() || !std::isfinite(log_det)) return false;
  // Scaling by |det Z|^(-1/K) puts the eigenvalues around 1 and speeds convergence.
  const double c = std::exp(-log_det / static_cast<double>(K));
  change = 0.0;
  for (int j = 0; j < K; ++j) {
    Eigen::Matrix<double, K, 1> e = Eigen::Matrix<double, K, 1>::Zero();
    e(j) = 1.0;
    const Eigen::Matrix<double, K, 1> inv = lu.solve(e);
    for (int i = 0; i < K; ++i) {
      const double next = 0.5 * (c * Z(i, j) + inv(i) / c);
      change = std::fmax(change, std::fabs(next - Z(i, j)));
      Z(i, j) = next;
    }
  }
  return true;
}
// The CARE's solution from the converged sign of its Hamiltonian: sign(H) [I; X] = -[I; X],
// i.e. [Z12; Z22 + I] X = -[Z11 + I; Z21], by least squares; then K and the residual. Out
// of line for the same reason as sign_step: its matrices need not share the solver's frame.
template <int N, int M>
__attribute__((noinline)) void care_from_sign(const Eigen::Matrix<double, 2 * N, 2 * N>& Z,
                                              const Eigen::Matrix<double, N, N>& A,
                                              const Eigen::Matrix<double, N, M>& B,
                                              const Eigen::Matrix<double, N, N>& G,
                                              const Eigen::Matrix<double, N, N>& Q,
                                              const Eigen::Matrix<double, M, M>& R, RiccatiResult<N, M>& out) {
  using MatN = Eigen::Matrix<double, N, N>;
  Eigen::Matrix<double, 2 * N, N> lhs, rhs;
  lhs << Z.topRightCorner(N, N), Z.bottomRightCorner(N, N) + MatN::Identity();
  rhs << Z.topLeftCorner(N, N) + MatN::Identity(), Z.bottomLeftCorner(N, N);
  const model::SpdSolver<N> normal(lhs.transpose() * lhs);
  MatN X = -normal.solve(MatN(lhs.transpose() * rhs));
  X = 0.5 * (X + X.transpose());
  out.X = X;
  out.K = model::SpdSolver<M>(R).solve(Eigen::Matrix<double, M, N>(B.transpose() * X));
  out.residual = (A.transpose() * X + X * A - X * G * X + Q).cwiseAbs().maxCoeff();
  if (!X.allFinite()) out.status = RiccatiStatus::singular;
}
}  // namespace detail

template <int N, int M>
RiccatiResult<N, M> solve_care(const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<double, N, M>& B,
                               const Eigen::Matrix<double, N, N>& Q, const Eigen::Matrix<double, M, M>& R,
                               const RiccatiOptions& opt = {}) {
  using MatN = Eigen::Matrix<double, N, N>;
  using Mat2N = Eigen::Matrix<double, 2 * N, 2 * N>;
  RiccatiResult<N, M> out;
  MatN G;
  if (!detail::prepare<N, M>(A, B, Q, R, out, G)) return out;

  Mat2N Z;
  Z << A, -G, -Q, -A.transpose();
  for (int it = 1; it <= opt.max_iterations; ++it) {
    out.iterations = it;
    double change = 0.0;
    if (!detail::sign_step<2 * N>(Z, change)) {
      out.status = RiccatiStatus::singular;  // an eigenvalue on the imaginary axis
      return out;
    }
    if (change <= opt.tolerance * Z.cwiseAbs().maxCoeff()) {
      out.status = RiccatiStatus::converged;
      break;
    }
  }
  if (out.status != RiccatiStatus::converged) return out;
  detail::care_from_sign<N, M>(Z, A, B, G, Q, R, out);
  return out;
}

template <int N, int M>
RiccatiResult<N, M> solve_dare(const Eigen::Matrix<double, N, N>& A, const Eigen::Matrix<double, N, M>& B,
                               const Eigen::Matrix<double, N, N>& Q, const Eigen::Matrix<double, M, M>& R,
                               const RiccatiOptions& opt = {}) {
  using MatN = Eigen::Matrix<double, N, N>;
  RiccatiResult<N, M> out;
  MatN Gk;
  if (!detail::prepare<N, M>(A, B, Q, R, out, Gk)) return out;
  MatN Ak = A;
  MatN Hk = Q;
  for (int it = 1; it <= opt.max_iterations; ++it) {
    out.iterations = it;
    const model::Lu<N> w(MatN::Identity() + Gk * Hk);
    if (!w.ok() || !std::isfinite(w.log_abs_det())) {
      out.status = RiccatiStatus::singular;
      return out;
    }
    const MatN w_a = w.solve(Ak);  // W^-1 A_k
    const MatN w_g = w.solve(Gk);  // W^-1 G_k
    const MatN h_next = Hk + Ak.transpose() * Hk * w_a;
    Gk = Gk + Ak * w_g * Ak.transpose();
    Ak = Ak * w_a;
    const double change = (h_next - Hk).cwiseAbs().maxCoeff();
    Hk = 0.5 * (h_next + h_next.transpose());
    Gk = 0.5 * (Gk + Gk.transpose());
    if (change <= opt.tolerance * Hk.cwiseAbs().maxCoeff()) {
      out.status = RiccatiStatus::converged;
      break;
    }
  }
  if (out.status != RiccatiStatus::converged) return out;
  const MatN& X = Hk;
  const Eigen::Matrix<double, M, M> s = R + B.transpose() * X * B;
  const model::SpdSolver<M> s_spd(s);
  out.X = X;
  out.K = s_spd.solve(Eigen::Matrix<double, M, N>(B.transpose() * X * A));
  out.residual = (A.transpose() * X * A - X - A.transpose() * X * B * out.K + Q).cwiseAbs().maxCoeff();
  if (!X.allFinite()) out.status = RiccatiStatus::singular;
  return out;
}

}  // namespace stewart::control
