// Unconstrained quasi-Newton minimisation (BFGS with a backtracking Armijo line
// search; central-difference gradients unless one is supplied).
//
// Written here because no Debian-packaged library fits: Eigen has no
// general optimiser (its unsupported LevenbergMarquardt is for least squares),
// and Boost.Math 1.74 has only one-dimensional minimisers. The ML estimator
// needs a small (p + 1 parameters), smooth problem solved reliably; this is
// Nocedal & Wright (2006), Algorithm 6.1 with their update-skipping safeguard
// (eq. 6.17 curvature condition).
#pragma once

#include <Eigen/Dense>

#include <functional>

namespace gyrf::core {

struct MinimizeResult {
    Eigen::VectorXd x;
    double value = 0.0;
    int iterations = 0;
    bool converged = false;
    Eigen::MatrixXd inverse_hessian; // the final BFGS approximation
};

// Minimises f from x0. f may return +inf or NaN for points outside its domain;
// the line search then backs off. Stops when the step changes f by less than
// ftol * (1 + |f|) twice in a row or the gradient's max-norm is below gtol.
MinimizeResult minimize_bfgs(const std::function<double(const Eigen::VectorXd &)> &f,
                             const Eigen::VectorXd &x0, int max_iterations = 500,
                             double ftol = 1e-13, double gtol = 1e-9);

// The same with the gradient supplied (analytic, or any other), called once
// per accepted step; f alone serves the line search. inverse_hessian0, when
// not empty, replaces the identity as the first approximation (e.g. the one a
// previous run on a similar objective ended with).
MinimizeResult minimize_bfgs_with_gradient(const std::function<double(const Eigen::VectorXd &)> &f,
                                           const std::function<Eigen::VectorXd(const Eigen::VectorXd &)> &gradient,
                                           const Eigen::VectorXd &x0, int max_iterations = 500,
                                           double ftol = 1e-13, double gtol = 1e-9,
                                           const Eigen::MatrixXd &inverse_hessian0 = Eigen::MatrixXd());

// The same where one pass gives the value and the gradient together
// (value_and_gradient returns f(x) and writes the gradient; +inf or NaN
// outside the domain, the gradient then unused): it evaluates the start and
// the first trial point of every line search, f alone the line search's
// shorter steps. The iterates are those of minimize_bfgs_with_gradient.
MinimizeResult minimize_bfgs_with_value_gradient(
    const std::function<double(const Eigen::VectorXd &)> &f,
    const std::function<double(const Eigen::VectorXd &, Eigen::VectorXd &)> &value_and_gradient,
    const Eigen::VectorXd &x0, int max_iterations = 500, double ftol = 1e-13, double gtol = 1e-9,
    const Eigen::MatrixXd &inverse_hessian0 = Eigen::MatrixXd());

// Central-difference gradient with steps h_i = step * max(1, |x_i|).
Eigen::VectorXd numerical_gradient(const std::function<double(const Eigen::VectorXd &)> &f,
                                   const Eigen::VectorXd &x, double step = 1e-6);

// Central-difference Hessian (symmetric) with steps h_i given per coordinate.
Eigen::MatrixXd numerical_hessian(const std::function<double(const Eigen::VectorXd &)> &f,
                                  const Eigen::VectorXd &x, const Eigen::VectorXd &h);

} // namespace gyrf::core
