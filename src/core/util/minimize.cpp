#include "util/minimize.hpp"

#include <cmath>
#include <limits>

namespace gyrf::core {

Eigen::VectorXd numerical_gradient(const std::function<double(const Eigen::VectorXd &)> &f,
                                   const Eigen::VectorXd &x, double step)
{
    Eigen::VectorXd g(x.size());
    Eigen::VectorXd xp = x;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
        const double h = step * std::max(1.0, std::abs(x[i]));
        xp[i] = x[i] + h;
        const double fp = f(xp);
        xp[i] = x[i] - h;
        const double fm = f(xp);
        xp[i] = x[i];
        g[i] = (fp - fm) / (2.0 * h);
    }
    return g;
}

Eigen::MatrixXd numerical_hessian(const std::function<double(const Eigen::VectorXd &)> &f,
                                  const Eigen::VectorXd &x, const Eigen::VectorXd &h)
{
    const Eigen::Index n = x.size();
    Eigen::MatrixXd H(n, n);
    Eigen::VectorXd xp = x;
    const double f0 = f(x);
    for (Eigen::Index i = 0; i < n; ++i) {
        xp[i] = x[i] + h[i];
        const double fp = f(xp);
        xp[i] = x[i] - h[i];
        const double fm = f(xp);
        xp[i] = x[i];
        H(i, i) = (fp - 2.0 * f0 + fm) / (h[i] * h[i]);
        for (Eigen::Index j = 0; j < i; ++j) {
            double v[4];
            const int si[4] = {1, 1, -1, -1};
            const int sj[4] = {1, -1, 1, -1};
            for (int k = 0; k < 4; ++k) {
                xp[i] = x[i] + si[k] * h[i];
                xp[j] = x[j] + sj[k] * h[j];
                v[k] = f(xp);
            }
            xp[i] = x[i];
            xp[j] = x[j];
            H(i, j) = H(j, i) = (v[0] - v[1] - v[2] + v[3]) / (4.0 * h[i] * h[j]);
        }
    }
    return H;
}

MinimizeResult minimize_bfgs(const std::function<double(const Eigen::VectorXd &)> &f,
                             const Eigen::VectorXd &x0, int max_iterations, double ftol, double gtol)
{
    return minimize_bfgs_with_gradient(
        f, [&](const Eigen::VectorXd &x) { return numerical_gradient(f, x); }, x0, max_iterations, ftol, gtol);
}

namespace {
// The BFGS loop of both entry points below. With value_and_gradient (may be
// empty) the first trial point of every line search, and the start, are
// evaluated by it: when that trial is accepted, as it mostly is near the
// optimum, its gradient is already at hand and the step costs one pass of
// the objective instead of two.
MinimizeResult bfgs(const std::function<double(const Eigen::VectorXd &)> &f,
                    const std::function<Eigen::VectorXd(const Eigen::VectorXd &)> &gradient,
                    const std::function<double(const Eigen::VectorXd &, Eigen::VectorXd &)> &value_and_gradient,
                    const Eigen::VectorXd &x0, int max_iterations, double ftol, double gtol,
                    const Eigen::MatrixXd &inverse_hessian0)
{
    const Eigen::Index n = x0.size();
    MinimizeResult r;
    r.x = x0;
    Eigen::VectorXd g;
    r.value = value_and_gradient ? value_and_gradient(x0, g) : f(x0);
    if (!std::isfinite(r.value))
        return r;
    Eigen::MatrixXd Hinv = inverse_hessian0.rows() == n && inverse_hessian0.cols() == n
                               ? inverse_hessian0
                               : Eigen::MatrixXd(Eigen::MatrixXd::Identity(n, n));
    if (!value_and_gradient)
        g = gradient(r.x);
    int small_steps = 0;
    for (int it = 0; it < max_iterations; ++it) {
        r.iterations = it + 1;
        if (g.lpNorm<Eigen::Infinity>() < gtol) {
            r.converged = true;
            break;
        }
        Eigen::VectorXd dir = -Hinv * g;
        double slope = g.dot(dir);
        if (!(slope < 0.0)) { // not a descent direction: restart from steepest descent
            Hinv.setIdentity();
            dir = -g;
            slope = -g.squaredNorm();
        }
        // Backtracking line search (Armijo, c1 = 1e-4).
        double t = 1.0;
        Eigen::VectorXd xn, gn;
        double fn = std::numeric_limits<double>::infinity();
        bool accepted = false, have_gradient = false;
        for (int ls = 0; ls < 60; ++ls) {
            xn = r.x + t * dir;
            have_gradient = ls == 0 && value_and_gradient;
            fn = have_gradient ? value_and_gradient(xn, gn) : f(xn);
            if (std::isfinite(fn) && fn <= r.value + 1e-4 * t * slope) {
                accepted = true;
                break;
            }
            t *= 0.5;
        }
        if (!accepted) {
            // No decrease possible along the direction: at a minimum to the
            // accuracy of the numerical gradient.
            r.converged = g.lpNorm<Eigen::Infinity>() < 1e-4;
            break;
        }
        const Eigen::VectorXd s = xn - r.x;
        if (!have_gradient)
            gn = gradient(xn);
        const Eigen::VectorXd y = gn - g;
        const double change = r.value - fn;
        r.x = xn;
        r.value = fn;
        g = gn;
        const double sy = s.dot(y);
        if (sy > 1e-12 * s.norm() * y.norm()) { // curvature condition, else skip update
            const double rho = 1.0 / sy;
            const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);
            Hinv = (I - rho * s * y.transpose()) * Hinv * (I - rho * y * s.transpose()) +
                   rho * s * s.transpose();
        }
        if (change < ftol * (1.0 + std::abs(fn))) {
            if (++small_steps >= 2) {
                r.converged = true;
                break;
            }
        } else {
            small_steps = 0;
        }
    }
    r.inverse_hessian = Hinv;
    return r;
}
} // namespace

MinimizeResult minimize_bfgs_with_gradient(const std::function<double(const Eigen::VectorXd &)> &f,
                                           const std::function<Eigen::VectorXd(const Eigen::VectorXd &)> &gradient,
                                           const Eigen::VectorXd &x0, int max_iterations, double ftol, double gtol,
                                           const Eigen::MatrixXd &inverse_hessian0)
{
    return bfgs(f, gradient, {}, x0, max_iterations, ftol, gtol, inverse_hessian0);
}

MinimizeResult minimize_bfgs_with_value_gradient(
    const std::function<double(const Eigen::VectorXd &)> &f,
    const std::function<double(const Eigen::VectorXd &, Eigen::VectorXd &)> &value_and_gradient,
    const Eigen::VectorXd &x0, int max_iterations, double ftol, double gtol, const Eigen::MatrixXd &inverse_hessian0)
{
    auto gradient = [&](const Eigen::VectorXd &x) {
        Eigen::VectorXd g;
        value_and_gradient(x, g);
        return g;
    };
    return bfgs(f, gradient, value_and_gradient, x0, max_iterations, ftol, gtol, inverse_hessian0);
}

} // namespace gyrf::core
