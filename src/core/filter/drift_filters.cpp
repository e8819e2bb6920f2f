#include "util/fast_exp.hpp"
#include "util/hot_loops.hpp"
#include "filter/drift_filters.hpp"

#include "filter/kalman_ar.hpp"
#include "util/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gyrf::core {

namespace {
bool symmetric_psd(const Eigen::MatrixXd &S)
{
    const double scale = std::max(S.cwiseAbs().maxCoeff(), 1e-300);
    if ((S - S.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
        return false;
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues();
    return ev.minCoeff() >= -1e-9 * std::max(ev.cwiseAbs().maxCoeff(), 1e-300);
}
} // namespace

DriftModel general_drift_model(const Eigen::MatrixXd &F, const Eigen::MatrixXd &Q, const Eigen::MatrixXd &P0,
                               double var_v, bool particle, const std::string &axis)
{
    if (!F.allFinite() || !Q.allFinite() || !P0.allFinite())
        fail(ErrorKind::invalid_argument, "F, Q or P0" + axis + " is not finite");
    if (!symmetric_psd(Q))
        fail(ErrorKind::invalid_argument, "Q" + axis + " is not symmetric positive semi-definite");
    if (!symmetric_psd(P0))
        fail(ErrorKind::invalid_argument, "P0" + axis + " is not symmetric positive semi-definite");
    if (!std::isfinite(var_v) || var_v < 0.0)
        fail(ErrorKind::invalid_argument, "var_v" + axis + " must be >= 0");
    if (particle && !(var_v > 0.0))
        fail(ErrorKind::invalid_argument, "particle filters need var_v > 0 (axis" + axis.substr(axis.rfind(' ')) + ")");
    if (!(Q(0, 0) + var_v > 0.0))
        fail(ErrorKind::invalid_argument, "Q[0][0] + var_v" + axis + " must be > 0");
    DriftModel model;
    model.F = F;
    model.Q = 0.5 * (Q + Q.transpose());
    model.P0 = 0.5 * (P0 + P0.transpose());
    model.var_v = var_v;
    model.var_w = model.Q(0, 0);
    model.force_nonstationary = true;
    return model;
}

Eigen::MatrixXd psd_square_root(const Eigen::MatrixXd &S)
{
    Eigen::LLT<Eigen::MatrixXd> llt(S);
    if (llt.info() == Eigen::Success)
        return llt.matrixL();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);
    return eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
}

Eigen::MatrixXd prior_covariance(const DriftModel &m)
{
    if (m.general())
        return m.P0;
    const Eigen::Index p = m.a.size();
    if (m.force_nonstationary && !ar_has_stationary_variance(m.a))
        return Eigen::MatrixXd::Identity(p, p) * (1e6 * m.var_w);
    return stationary_covariance(m.a, m.var_w);
}

std::uint64_t prior_horizon(const DriftModel &m)
{
    if (m.general() ? m.F.eigenvalues().cwiseAbs().maxCoeff() >= 1.0 : !ar_is_stationary(m.a))
        return kNoPriorHorizon;
    Eigen::MatrixXd power = m.general() ? m.F : companion_matrix(m.a); // F^(2^j)
    double growth = 1.0;                            // bound on ||F^k|| for every k < 2^j
    for (std::uint64_t h = 1; h <= kMaxPredictionSteps; h *= 2) {
        const double norm = power.norm();
        if (!std::isfinite(norm))
            return kNoPriorHorizon;
        if (norm * growth < 1e-9)
            return h;
        growth *= std::max(1.0, norm);
        power = power * power;
    }
    return kNoPriorHorizon;
}

double epanechnikov_bandwidth(int n, std::size_t N)
{
    const double dn = n;
    const double cn = std::pow(M_PI, dn / 2.0) / std::tgamma(dn / 2.0 + 1.0);
    const double A = std::pow(8.0 * (dn + 4.0) * std::pow(2.0 * std::sqrt(M_PI), dn) / cn, 1.0 / (dn + 4.0));
    return A * std::pow(static_cast<double>(N), -1.0 / (dn + 4.0));
}

void epanechnikov_draw(Rng &rng, int n, double *out, double *g)
{
    if (n == 1) {
        // Devroye (1986, p. 237): of three U(-1, 1), return the second if the
        // third has the largest modulus, else the third; density 3/4 (1 - x^2).
        const double u1 = 2.0 * rng.uniform() - 1.0, u2 = 2.0 * rng.uniform() - 1.0, u3 = 2.0 * rng.uniform() - 1.0;
        out[0] = (std::abs(u3) >= std::abs(u2) && std::abs(u3) >= std::abs(u1)) ? u2 : u3;
        return;
    }
    if (n == 2) {
        epanechnikov_draw_2d(rng, out);
        return;
    }
    const int m = n + 2;
    double norm2 = 0.0;
    for (int i = 0; i < m; ++i) {
        g[i] = rng.normal();
        norm2 += g[i] * g[i];
    }
    // Radius U^(1/m) of a uniform point in the m-ball; sqrt/cbrt for the
    // common small m (p = 1, 2: m = 3, 4) are much cheaper than pow.
    const double u = rng.uniform_open0();
    const double root = m == 3 ? std::cbrt(u) : m == 4 ? std::sqrt(std::sqrt(u)) : std::pow(u, 1.0 / m);
    const double radius = root / std::sqrt(norm2);
    for (int i = 0; i < n; ++i)
        out[i] = g[i] * radius;
}

namespace {

// ---- exact Kalman filter, companion structure: O(p^2) per step ----
class Kalman final : public DriftFilter {
public:
    explicit Kalman(const DriftModel &m) : m_(m), p_(m.dim())
    {
        P0_ = prior_covariance(m);
        x_.resize(p_);
        P_.resize(p_, p_);
        Pp_.resize(p_, p_);
        FP_.resize(p_, p_);
        aP_.resize(p_);
        K_.resize(p_);
        reset();
    }
    void reset() override
    {
        x_.setZero();
        P_ = P0_;
    }
    void predict() override
    {
        if (m_.general()) {
            aP_.noalias() = m_.F * x_;
            x_ = aP_;
            FP_.noalias() = m_.F * P_; // two products: a triple one would allocate a temporary
            Pp_.noalias() = FP_ * m_.F.transpose();
            P_ = Pp_ + m_.Q;
            return;
        }
        predict_state(m_.a, x_);
        predict_covariance(m_.a, m_.var_w, P_, Pp_, aP_);
        P_ = Pp_;
    }
    void step(double y) override
    {
        predict();
        const double f = P_(0, 0) + m_.var_v;
        K_ = P_.col(0) / f;
        const double e = y - x_[0];
        x_ += K_ * e;
        Pp_.noalias() = K_ * P_.row(0);
        P_ -= Pp_;
    }
    double mean() const override { return x_[0]; }
    double stddev() const override { return std::sqrt(std::max(P_(0, 0), 0.0)); }

private:
    DriftModel m_;
    Eigen::Index p_;
    Eigen::VectorXd x_, aP_, K_;
    Eigen::MatrixXd P_, Pp_, P0_, FP_;
};

// ---- unscented Kalman filter, scaled sigma points (Julier 2002; Wan & van der Merwe 2000) ----
// Plain arrays and loops: for the small p of drift models, Eigen's dynamic-size
// machinery costs more than the arithmetic (measured: 2x per sample).
class Unscented final : public DriftFilter {
public:
    Unscented(const DriftModel &m, const UkfSettings &s) : m_(m), n_(static_cast<std::size_t>(m.dim()))
    {
        const double n = static_cast<double>(n_);
        const double lambda = s.alpha * s.alpha * (n + s.kappa) - n;
        c_ = n + lambda;
        wc0_ = lambda / c_ + (1.0 - s.alpha * s.alpha + s.beta);
        wi_ = 1.0 / (2.0 * c_);
        const Eigen::MatrixXd P0 = prior_covariance(m);
        P0_.assign(P0.data(), P0.data() + n_ * n_);
        x_.assign(n_, 0.0);
        P_.assign(n_ * n_, 0.0);
        L_.assign(n_ * n_, 0.0);
        X_.assign(n_ * (2 * n_ + 1), 0.0);
        pxy_.assign(n_, 0.0);
        tmp_.assign(n_, 0.0);
        if (m.general()) {
            Fr_.resize(n_ * n_);
            Qc_.resize(n_ * n_);
            for (std::size_t i = 0; i < n_; ++i)
                for (std::size_t j = 0; j < n_; ++j) {
                    Fr_[i * n_ + j] = m.F(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
                    Qc_[i + j * n_] = m.Q(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j));
                }
        }
        reset();
    }
    void reset() override
    {
        std::fill(x_.begin(), x_.end(), 0.0);
        P_ = P0_;
    }
    void predict() override
    {
        sigma_points();
        const std::size_t n = n_, cols = 2 * n_ + 1;
        for (std::size_t k = 0; k < cols && m_.general(); ++k) { // x -> F x, F row-major in Fr_
            double *c = &X_[k * n];
            for (std::size_t i = 0; i < n; ++i) {
                double z = 0.0;
                for (std::size_t j = 0; j < n; ++j)
                    z += Fr_[i * n + j] * c[j];
                tmp_[i] = z;
            }
            std::copy(tmp_.begin(), tmp_.end(), c);
        }
        for (std::size_t k = 0; k < cols && !m_.general(); ++k) { // propagate through the (linear) state model
            double *c = &X_[k * n];
            double z = 0.0;
            for (std::size_t i = 0; i < n; ++i)
                z += m_.a[static_cast<Eigen::Index>(i)] * c[i];
            for (std::size_t i = n - 1; i >= 1; --i)
                c[i] = c[i - 1];
            c[0] = z;
        }
        // Mean as X_0 + sum_k W_k (X_k - X_0) (the weights sum to 1): no
        // cancellation of W_0 ~ -1/alpha^2 against the rest.
        for (std::size_t i = 0; i < n; ++i) {
            double acc = 0.0;
            for (std::size_t k = 1; k < cols; ++k)
                acc += X_[k * n + i] - X_[i];
            x_[i] = X_[i] + wi_ * acc;
        }
        std::fill(P_.begin(), P_.end(), 0.0);
        for (std::size_t k = 0; k < cols; ++k) {
            const double w = k == 0 ? wc0_ : wi_;
            const double *c = &X_[k * n];
            for (std::size_t a = 0; a < n; ++a) {
                const double da = w * (c[a] - x_[a]);
                for (std::size_t b = 0; b < n; ++b)
                    P_[a + b * n] += da * (c[b] - x_[b]);
            }
        }
        if (m_.general())
            for (std::size_t i = 0; i < n * n; ++i)
                P_[i] += Qc_[i];
        else
            P_[0] += m_.var_w;
    }
    void step(double y) override
    {
        predict();
        // Update through the propagated sigma points (no second factorisation):
        // for the measurement y = x[0] + v and additive process noise Q, their
        // transformed moments plus Q are Pyy = P-[0][0] + var_v and
        // Pxy = P-[:, 0] exactly (Wan & van der Merwe 2000, additive-noise form),
        // and P- already holds sum W (X_k - x-)(X_k - x-)^T + Q.
        const std::size_t n = n_;
        const double yhat = x_[0];
        const double Pyy = P_[0] + m_.var_v;
        for (std::size_t i = 0; i < n; ++i)
            pxy_[i] = P_[i]; // column 0 of P-
        const double e = (y - yhat) / Pyy;
        for (std::size_t i = 0; i < n; ++i)
            x_[i] += pxy_[i] * e;
        for (std::size_t a = 0; a < n; ++a)
            for (std::size_t b = 0; b < n; ++b)
                P_[a + b * n] -= pxy_[a] * pxy_[b] / Pyy;
    }
    double mean() const override { return x_[0]; }
    double stddev() const override { return std::sqrt(std::max(P_[0], 0.0)); }

private:
    // Cholesky P = L L^T (column-major, lower). Returns false if not positive definite.
    bool cholesky(double jitter)
    {
        const std::size_t n = n_;
        for (std::size_t j = 0; j < n; ++j) {
            double d = P_[j + j * n] + jitter;
            for (std::size_t k = 0; k < j; ++k)
                d -= L_[j + k * n] * L_[j + k * n];
            if (!(d > 0.0))
                return false;
            const double ljj = std::sqrt(d);
            L_[j + j * n] = ljj;
            for (std::size_t i = j + 1; i < n; ++i) {
                double v = P_[i + j * n];
                for (std::size_t k = 0; k < j; ++k)
                    v -= L_[i + k * n] * L_[j + k * n];
                L_[i + j * n] = v / ljj;
            }
            for (std::size_t i = 0; i < j; ++i)
                L_[i + j * n] = 0.0;
        }
        return true;
    }
    void sigma_points()
    {
        if (!cholesky(0.0)) { // numerically semi-definite: a tiny jitter keeps it usable
            double mx = 0.0;
            for (std::size_t i = 0; i < n_; ++i)
                mx = std::max(mx, P_[i + i * n_]);
            if (!cholesky(1e-12 * std::max(mx, 1e-300)))
                std::fill(L_.begin(), L_.end(), 0.0);
        }
        const double sc = std::sqrt(c_);
        const std::size_t n = n_;
        for (std::size_t i = 0; i < n; ++i)
            X_[i] = x_[i];
        for (std::size_t j = 0; j < n; ++j)
            for (std::size_t i = 0; i < n; ++i) {
                X_[(1 + j) * n + i] = x_[i] + sc * L_[i + j * n];
                X_[(1 + n + j) * n + i] = x_[i] - sc * L_[i + j * n];
            }
    }
    DriftModel m_;
    std::size_t n_;
    double c_ = 0, wc0_ = 0, wi_ = 0;
    std::vector<double> x_, P_, P0_, L_, X_, pxy_, tmp_;
    std::vector<double> Fr_, Qc_; // general model: F row-major, Q column-major
};

// ---- particle filters: SIR with the prior proposal (PF), regularized (RPF),
// locally optimal proposal (OPF) ----

struct WeightSums {
    double sum, sq, m1, m2;
};

// The weight pass of every particle step, the filters' hottest loop: shifts
// the log weights by their max, exponentiates (exp_nonpositive: vectorisable),
// and sums w, w^2, w z, w z^2 (z = the first state component, stride p).
GYRF_HOT_CLONES
WeightSums weight_pass(double *logw, double *w, const double *X, std::size_t p, std::size_t n, double mx)
{
    double sum = 0.0, sq = 0.0, m1 = 0.0, m2 = 0.0;
#pragma omp simd reduction(+ : sum, sq, m1, m2)
    for (std::size_t j = 0; j < n; ++j) {
        const double l = logw[j] - mx;
        logw[j] = l;
        const double wj = exp_nonpositive(l);
        w[j] = wj;
        const double z = X[j * p];
        sum += wj;
        sq += wj * wj;
        m1 += wj * z;
        m2 += wj * z * z;
    }
    return {sum, sq, m1, m2};
}

class Particles final : public DriftFilter {
public:
    Particles(ParticleScheme scheme, const DriftModel &m, const ParticleSettings &s, Rng &rng)
        : scheme_(scheme), m_(m), s_(s), rng_(rng), p_(m.dim()), N_(s.particles), llt_(m.dim())
    {
        X_.resize(p_, static_cast<Eigen::Index>(N_));
        Xn_.resize(p_, static_cast<Eigen::Index>(N_));
        logw_.resize(N_);
        w_.resize(N_);
        scratch_.resize(N_);
        anc_.resize(N_);
        mean_x_.resize(p_);
        dv_.resize(p_);
        S_.resize(p_, p_);
        D_.resize(p_, p_);
        eps_.resize(static_cast<std::size_t>(p_));
        gauss_.resize(static_cast<std::size_t>(p_) + 2);
        const Eigen::MatrixXd P0 = prior_covariance(m);
        L0_ = psd_square_root(P0);
        h_ = epanechnikov_bandwidth(static_cast<int>(p_), N_);
        const double q = m.drift_noise_var();
        sq_w_ = std::sqrt(q);
        if (m.general()) {
            // Prior proposal x = F x + G e, G G' = Q; the locally optimal one
            // draws x = F x + k (y - (F x)[0]) + Gs e, k = Q[:,0] / (Q00 + r),
            // Gs Gs' = Q - Q[:,0] Q[0,:] / (Q00 + r) (the Kalman update of
            // N(F x, Q) by y; for the AR form this is the scalar rule of step()).
            G_ = psd_square_root(m.Q);
            gain_ = m.Q.col(0) / (q + m.var_v);
            Gs_ = psd_square_root(m.Q - gain_ * m.Q.row(0));
            fx_.resize(p_);
        }
        // No posterior of z_k can be narrower than z_k's given x_{k-1} exactly
        // and y_k: var = q r / (q + r) (law of total variance). A cloud below it
        // has collapsed.
        floor_sd_ = q + m.var_v > 0.0 ? std::sqrt(q * m.var_v / (q + m.var_v)) : 0.0;
        // The RPF's posterior is the kernel-smoothed cloud: its variance adds
        // the kernel's, h^2 S / (n + 4) (Epanechnikov on the unit ball).
        kernel_factor_ = scheme.kernel_jitter ? std::sqrt(1.0 + h_ * h_ / (static_cast<double>(p_) + 4.0)) : 1.0;
        optimal_ = scheme.optimal_proposal || (s.collapse_guard && m.var_v < q);
        reset();
    }
    void reset() override
    {
        // Particles from the stationary prior N(0, P0).
        for (std::size_t j = 0; j < N_; ++j) {
            for (Eigen::Index i = 0; i < p_; ++i)
                eps_[static_cast<std::size_t>(i)] = rng_.normal();
            const Eigen::Map<const Eigen::VectorXd> e(eps_.data(), p_);
            X_.col(static_cast<Eigen::Index>(j)).noalias() = L0_ * e;
        }
        std::fill(logw_.begin(), logw_.end(), 0.0);
        normalise();
        resamples_ = collapsed_ = guarded_ = 0;
    }
    void predict() override
    {
        for (std::size_t j = 0; j < N_ && m_.general(); ++j)
            draw_general(X_.col(static_cast<Eigen::Index>(j)).data(), false, 0.0);
        for (std::size_t j = 0; j < N_ && !m_.general(); ++j) {
            double *x = X_.col(static_cast<Eigen::Index>(j)).data();
            const double z = dot(x) + sq_w_ * rng_.normal();
            shift_in(x, z);
        }
        normalise();
        count_collapse();
    }
    void step(double y) override
    {
        const double r = m_.var_v, q = m_.drift_noise_var();
        double mx = -std::numeric_limits<double>::infinity();
        if (m_.general()) {
            if (optimal_ && !scheme_.optimal_proposal)
                ++guarded_;
            const double inv2 = 0.5 / (optimal_ ? q + r : r);
            for (std::size_t j = 0; j < N_; ++j) {
                double *x = X_.col(static_cast<Eigen::Index>(j)).data();
                // Optimal: weight by p(y | x_{k-1}) = N(y; (F x)[0], Q00 + r), then draw; prior: draw, then
                // weight by p(y | x_k) = N(y; x_k[0], r).
                const double e = optimal_ ? draw_general(x, true, y) : (draw_general(x, false, 0.0), y - x[0]);
                logw_[j] -= e * e * inv2;
                mx = std::max(mx, logw_[j]);
            }
        } else if (optimal_) {
            if (!scheme_.optimal_proposal)
                ++guarded_;
            // Locally optimal proposal p(x_k | x_{k-1}, y_k): z ~ N((mu r + y q)/(q + r), q r/(q + r)),
            // weight update p(y_k | x_{k-1}) = N(y; mu, q + r) (Doucet, Godsill & Andrieu 2000, sec. II.D).
            const double s = q + r, sd = std::sqrt(q * r / s), inv2s = 0.5 / s;
            for (std::size_t j = 0; j < N_; ++j) {
                double *x = X_.col(static_cast<Eigen::Index>(j)).data();
                const double mu = dot(x);
                const double e = y - mu;
                logw_[j] -= e * e * inv2s;
                mx = std::max(mx, logw_[j]);
                shift_in(x, (mu * r + y * q) / s + sd * rng_.normal());
            }
        } else {
            const double inv2r = 0.5 / r;
            for (std::size_t j = 0; j < N_; ++j) {
                double *x = X_.col(static_cast<Eigen::Index>(j)).data();
                const double z = dot(x) + sq_w_ * rng_.normal();
                shift_in(x, z);
                const double e = y - z;
                logw_[j] -= e * e * inv2r; // log-domain weights: no underflow at any var_v
                mx = std::max(mx, logw_[j]);
            }
        }
        normalise(mx);
        count_collapse();
        if (ess_ < s_.ess_threshold * static_cast<double>(N_) || s_.ess_threshold >= 1.0)
            resample_step();
    }
    double mean() const override { return mean_; }
    // The weighted cloud's spread (with the RPF's kernel), never below the
    // floor no posterior of the model goes under.
    double stddev() const override { return std::max(sd_ * kernel_factor_, floor_sd_); }

private:
    // Collapse: the cloud at under half the floor's width. (A healthy cloud
    // of a model whose posterior sits at the floor, e.g. AR coefficients near
    // 0, scatters around it by its Monte Carlo error.)
    void count_collapse()
    {
        if (sd_ * kernel_factor_ < 0.5 * floor_sd_)
            ++collapsed_;
    }
    // General model: x <- F x + G e (e standard normal, G G' = Q), or with the
    // optimal proposal x <- F x + k (y - (F x)[0]) + Gs e. Returns the
    // innovation y - (F x)[0].
    double draw_general(double *x, bool optimal, double y)
    {
        Eigen::Map<Eigen::VectorXd> xv(x, p_);
        fx_.noalias() = m_.F * xv;
        const double innovation = y - fx_[0];
        if (optimal)
            fx_ += gain_ * innovation;
        const Eigen::MatrixXd &G = optimal ? Gs_ : G_;
        for (Eigen::Index i = 0; i < p_; ++i)
            eps_[static_cast<std::size_t>(i)] = rng_.normal();
        xv = fx_;
        xv.noalias() += G * Eigen::Map<const Eigen::VectorXd>(eps_.data(), p_);
        return innovation;
    }
    double dot(const double *x) const
    {
        double s = 0.0;
        for (Eigen::Index i = 0; i < p_; ++i)
            s += m_.a[i] * x[i];
        return s;
    }
    void shift_in(double *x, double z) const
    {
        for (Eigen::Index i = p_ - 1; i >= 1; --i)
            x[i] = x[i - 1];
        x[0] = z;
    }
    // One pass: w_j = exp(logw_j - max) (max over the particles, tracked by
    // the caller's loop or found here), the log weights shifted to max 0 so
    // they stay bounded, and the sums for ESS = (sum w)^2 / sum w^2 and the
    // weighted mean and sd of z (eq. 8-9). w_ is left unnormalised; the sum is
    // kept for resampling.
    void normalise(double mx = std::numeric_limits<double>::quiet_NaN())
    {
        if (std::isnan(mx)) {
            mx = -std::numeric_limits<double>::infinity();
            for (double l : logw_)
                mx = std::max(mx, l);
        }
        const WeightSums ws = weight_pass(logw_.data(), w_.data(), X_.data(), static_cast<std::size_t>(p_), N_, mx);
        const double sum = ws.sum, sq = ws.sq, m1 = ws.m1, m2 = ws.m2;
        wsum_ = sum;
        ess_ = sum * sum / sq;
        mean_ = m1 / sum;
        sd_ = std::sqrt(std::max(m2 / sum - mean_ * mean_, 0.0));
    }
    void resample_step()
    {
        const double inv = 1.0 / wsum_;
        for (std::size_t j = 0; j < N_; ++j)
            w_[j] *= inv;
        if (scheme_.kernel_jitter) {
            // Empirical covariance S_k of the weighted particles and D_k D_k^T = S_k
            // (method paper, section 2.3, steps 4-6).
            // Plain loops: Eigen's dynamic-size expressions cost more than the
            // arithmetic for p = 2 and N particles per step.
            const double *X = X_.data();
            if (p_ == 2) {
                // The paper's AR(2): two passes with the sums in registers (the
                // generic loop below accumulates in memory: store-bound).
                double m0 = 0.0, m1 = 0.0;
                for (std::size_t j = 0; j < N_; ++j) {
                    m0 += w_[j] * X[2 * j];
                    m1 += w_[j] * X[2 * j + 1];
                }
                double s00 = 0.0, s10 = 0.0, s11 = 0.0;
                for (std::size_t j = 0; j < N_; ++j) {
                    const double d0 = X[2 * j] - m0, d1 = X[2 * j + 1] - m1, wd0 = w_[j] * d0;
                    s00 += wd0 * d0;
                    s10 += wd0 * d1;
                    s11 += w_[j] * d1 * d1;
                }
                S_(0, 0) = s00;
                S_(1, 0) = S_(0, 1) = s10;
                S_(1, 1) = s11;
            }
            double *mu = mean_x_.data();
            for (Eigen::Index i = 0; i < p_ && p_ != 2; ++i)
                mu[i] = 0.0;
            for (std::size_t j = 0; j < N_ && p_ != 2; ++j)
                for (Eigen::Index i = 0; i < p_; ++i)
                    mu[i] += w_[j] * X[j * static_cast<std::size_t>(p_) + static_cast<std::size_t>(i)];
            if (p_ != 2)
                S_.setZero();
            double *S = S_.data();
            for (std::size_t j = 0; j < N_ && p_ != 2; ++j) {
                const double *x = X + j * static_cast<std::size_t>(p_);
                for (Eigen::Index a = 0; a < p_; ++a) {
                    const double da = w_[j] * (x[a] - mu[a]);
                    for (Eigen::Index b = 0; b <= a; ++b)
                        S[a + b * p_] += da * (x[b] - mu[b]);
                }
            }
            for (Eigen::Index a = 0; a < p_ && p_ != 2; ++a)
                for (Eigen::Index b = 0; b < a; ++b)
                    S[b + a * p_] = S[a + b * p_];
        }
        resample(s_.resampler, w_.data(), N_, rng_, anc_.data(), scratch_.data());
        {
            const auto p = static_cast<std::size_t>(p_);
            const double *src = X_.data();
            double *dst = Xn_.data();
            for (std::size_t j = 0; j < N_; ++j)
                for (std::size_t i = 0; i < p; ++i)
                    dst[j * p + i] = src[anc_[j] * p + i];
        }
        X_.swap(Xn_);
        if (scheme_.kernel_jitter)
            jitter();
        std::fill(logw_.begin(), logw_.end(), 0.0); // uniform weights (log 1, max 0)
        ++resamples_;
    }
    void jitter()
    {
        // D_k from the Cholesky factor of S_k. The companion state's components
        // are shifted copies, so S_k is often (numerically) singular: fall back to
        // the factor of S_k + eps I, then to the diagonal square roots.
        llt_.compute(S_);
        bool ok = llt_.info() == Eigen::Success;
        if (!ok) {
            const double eps = 1e-10 * std::max(S_.diagonal().maxCoeff(), 1e-300);
            S_.diagonal().array() += eps;
            llt_.compute(S_);
            ok = llt_.info() == Eigen::Success;
        }
        if (ok)
            D_ = llt_.matrixL();
        else {
            D_.setZero();
            D_.diagonal() = S_.diagonal().cwiseMax(0.0).cwiseSqrt();
        }
        // x_j += h D eps_j, eps_j from the Epanechnikov kernel (lower-triangular D).
        if (p_ == 2) { // the paper's AR(2): unrolled, the draw inlined
            const double d00 = h_ * D_(0, 0), d10 = h_ * D_(1, 0), d11 = h_ * D_(1, 1);
            double *X = X_.data();
            for (std::size_t j = 0; j < N_; ++j) {
                double e[2];
                epanechnikov_draw_2d(rng_, e);
                X[2 * j] += d00 * e[0];
                X[2 * j + 1] += d10 * e[0] + d11 * e[1];
            }
            return;
        }
        for (std::size_t j = 0; j < N_; ++j) {
            epanechnikov_draw(rng_, static_cast<int>(p_), eps_.data(), gauss_.data());
            double *x = X_.col(static_cast<Eigen::Index>(j)).data();
            for (Eigen::Index i = 0; i < p_; ++i) {
                double s = 0.0;
                for (Eigen::Index k = 0; k <= i; ++k)
                    s += D_(i, k) * eps_[static_cast<std::size_t>(k)];
                x[i] += h_ * s;
            }
        }
    }

    ParticleScheme scheme_;
    DriftModel m_;
    ParticleSettings s_;
    Rng &rng_;
    Eigen::Index p_;
    std::size_t N_;
    Eigen::MatrixXd X_, Xn_, S_, D_, L0_;
    Eigen::MatrixXd G_, Gs_; // general model: square roots of Q and of the optimal proposal's covariance
    Eigen::VectorXd mean_x_, dv_, gain_, fx_;
    std::vector<double> logw_, w_, scratch_, eps_, gauss_;
    std::vector<std::size_t> anc_;
    Eigen::LLT<Eigen::MatrixXd> llt_;
    double h_ = 0, sq_w_ = 0, mean_ = 0, sd_ = 0, wsum_ = 1.0;
    double floor_sd_ = 0, kernel_factor_ = 1.0;
    bool optimal_ = false; // draw from the locally optimal proposal
};

} // namespace

std::unique_ptr<DriftFilter> make_kalman_filter(const DriftModel &model)
{
    return std::make_unique<Kalman>(model);
}

std::unique_ptr<DriftFilter> make_unscented_filter(const DriftModel &model, const UkfSettings &us)
{
    return std::make_unique<Unscented>(model, us);
}

std::unique_ptr<DriftFilter> make_particle_filter(ParticleScheme scheme, const DriftModel &model,
                                                  const ParticleSettings &ps, Rng &rng)
{
    return std::make_unique<Particles>(scheme, model, ps, rng);
}

} // namespace gyrf::core
