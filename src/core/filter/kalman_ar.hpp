// The exact linear Kalman filter of an AR(p) drift observed in white noise, in
// the companion state-space form of the method paper (eq. 12-13):
//   x_k = A x_{k-1} + [w_k, 0, ..., 0]^T,  y_k = x_k[0] + v_k.
// It is the likelihood engine of the ML estimator and the optimal reference the
// particle filters are judged against.
#pragma once

#include <Eigen/Dense>

#include <cstddef>

namespace gyrf::core {

// Autocovariances gamma(0..p-1) of the stationary AR(p) process with innovation
// variance var_w: solves gamma(k) - sum_i a_i gamma(|k-i|) = var_w delta_k,
// k = 0..p (Brockwell & Davis 2016, eq. 3.2.5). Throws numerical if singular.
Eigen::VectorXd ar_autocovariance(const Eigen::VectorXd &a, double var_w, std::size_t lags);

// Companion matrix of the AR(p) model: first row a_1..a_p, shifted identity below.
Eigen::MatrixXd companion_matrix(const Eigen::VectorXd &a);

// The whole companion state space of the method paper (eq. 12-13): A the
// companion matrix, Q = var_w e1 e1^T (the innovation drives the first
// state alone), C = e1^T (the drift is the first state).
struct CompanionStateSpace {
    Eigen::MatrixXd A, Q;
    Eigen::RowVectorXd C;
};
CompanionStateSpace companion_state_space(const Eigen::VectorXd &a, double var_w);

// True when every root of z^p - a_1 z^{p-1} - ... - a_p has modulus < 1.
bool ar_is_stationary(const Eigen::VectorXd &a);

// ar_is_stationary, and the stationary variance exists, finite and positive:
// false too for a root on the unit circle that rounding put just inside
// (a = 2, -1: the eigenvalues come out 1 -+ 1e-8), whose autocovariance
// system is singular. For checking a model a caller gives.
bool ar_has_stationary_variance(const Eigen::VectorXd &a);

// Stationary covariance of the companion state: the Toeplitz matrix of the
// autocovariances gamma(|i - j|), i, j < p.
Eigen::MatrixXd stationary_covariance(const Eigen::VectorXd &a, double var_w);

// The two halves of the prediction step for the companion form, in O(p^2)
// using the shift structure of A (shared by the batch filter below and the
// streaming KF of filter/drift_filters):
// x <- A x, in place;
void predict_state(const Eigen::VectorXd &a, Eigen::VectorXd &x);
// Pp = A P A^T + Q (Q = var_w at [0][0]); aP is a p-vector of workspace.
void predict_covariance(const Eigen::VectorXd &a, double var_w, const Eigen::MatrixXd &P, Eigen::MatrixXd &Pp,
                        Eigen::VectorXd &aP);

struct KalmanSums {
    double loglik = 0.0;        // sum -1/2 (ln(2 pi f) + e^2/f)
    double sum_e2_over_f = 0.0; // sum e^2/f
    double sum_log_f = 0.0;     // sum ln f
};

// Runs the filter over y[0..n-1] from the stationary prior. Optional outputs
// (nullptr to skip): filtered z, its posterior sd, standardised innovation
// e/sqrt(f). The model must be stationary (checked by the caller).
// Once the error covariance has converged to its steady state (relative change
// below 1e-15 in every entry), the remaining steps reuse the steady gain: the
// Riccati recursion would reproduce the same numbers to rounding. Without
// outputs (the likelihood alone) that steady stretch runs as the equivalent
// ARMA(p, p) recursion of the innovations, equal to the state recursion's to
// rounding and about twice as fast at the higher orders. Thread-safe (a long
// steady stretch runs in two threads of its own); throws Error(numerical)
// when the model has no stationary covariance.
KalmanSums kalman_ar(const Eigen::VectorXd &a, double var_w, double var_v, const double *y,
                     std::size_t n, double *z, double *z_sd, double *std_innovation);

// The filter of kalman_ar at var_w = 1 together with the derivatives of its
// two sums with respect to psi = (a_1..a_p, var_v): the analytic gradient of
// the exact likelihood, by forward-mode differentiation of the Riccati and
// state recursions (the stationary prior's derivative from the
// autocovariance equations). The derivatives are exact for the recursion as
// run; once P and every dP have converged the steady gain and its derivatives
// are reused, as in kalman_ar, and on a steady stretch of more than 8192
// samples the derivatives come from the ARMA form's lagged cross products
// (O(p) per sample, where forward mode costs O(p^2); equal to it to about
// 1e-14 relative). One pass then costs about twice the function alone and
// replaces the 2 (p + 1) passes of a central-difference gradient, without
// its truncation error.
struct KalmanSumsGradient {
    KalmanSums sums;             // as kalman_ar(a, 1, var_v, ...)
    Eigen::VectorXd d_e2_over_f; // d sum e^2/f / d psi, p + 1 entries
    Eigen::VectorXd d_log_f;     // d sum ln f / d psi
};
KalmanSumsGradient kalman_ar_gradient(const Eigen::VectorXd &a, double var_v, const double *y, std::size_t n);

} // namespace gyrf::core
