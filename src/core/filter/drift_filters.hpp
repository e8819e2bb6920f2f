// Streaming drift filters of one axis (KF, UKF, PF, RPF, OPF) for the
// companion-form AR model. Every buffer is sized in the constructor; step()
// and predict() allocate nothing.
#pragma once

#include "filter/resample.hpp"
#include "filter/rng.hpp"

#include <Eigen/Dense>

#include <string>

#include <cstdint>
#include <cmath>
#include <memory>
#include <vector>

namespace gyrf::core {

// The drift of one axis. The AR form (the default): z_k = a_1 z_{k-1} + ...
// + a_p z_{k-p} + w_k in companion form, w_k ~ N(0, var_w). The general
// linear-Gaussian form (F not empty): x_k = F x_{k-1} + w_k, w_k ~ N(0, Q),
// x_0 ~ N(0, P0), the drift is x_k[0] (any model whose drift is a linear
// function of its state can be put in this basis); a and var_w are unused.
// Both: y_k = drift_k + v_k, v_k ~ N(0, var_v).
struct DriftModel {
    Eigen::VectorXd a; // a_1..a_p
    double var_w = 1.0, var_v = 1.0;
    bool force_nonstationary = false;
    Eigen::MatrixXd F, Q, P0; // general form (n x n each)

    bool general() const { return F.size() != 0; }
    Eigen::Index dim() const { return general() ? F.rows() : a.size(); }
    // Variance of the process noise on the drift component (var_w, or Q[0][0]).
    double drift_noise_var() const { return general() ? Q(0, 0) : var_w; }
};

// The general linear-Gaussian model of one axis from a caller's matrices,
// checked: F, Q, P0 finite; Q and P0 symmetric positive semi-definite to
// rounding (symmetric to 1e-9 of the largest entry, no eigenvalue below -1e-9
// of the largest) and then symmetrised exactly; var_v finite, >= 0 (> 0 for
// a particle filter); Q[0][0] + var_v > 0. `axis` (" of axis 2") ends each
// message. Throws Error (invalid_argument).
DriftModel general_drift_model(const Eigen::MatrixXd &F, const Eigen::MatrixXd &Q, const Eigen::MatrixXd &P0,
                               double var_v, bool particle, const std::string &axis);

// A square root G of a symmetric positive semi-definite matrix, G G^T = S
// (Cholesky when S is definite, else from its eigen decomposition with the
// negative rounding-level eigenvalues clipped to 0).
Eigen::MatrixXd psd_square_root(const Eigen::MatrixXd &S);

struct ParticleSettings {
    std::size_t particles = 200;
    Resampler resampler = Resampler::systematic;
    double ess_threshold = 0.5;
    // PF and RPF draw from the locally optimal proposal (exact for this model)
    // while the likelihood is sharper than the prior's one-step predictive,
    // var_v < var_w: the prior proposal then puts almost every particle where
    // the likelihood is ~0 and the cloud collapses. Off: the textbook SIR
    // filter (the method paper's "PF"), collapse and all.
    bool collapse_guard = true;
};

struct UkfSettings {
    double alpha = 1e-3, beta = 2.0, kappa = 0.0;
};

class DriftFilter {
public:
    virtual ~DriftFilter() = default;
    virtual void reset() = 0;
    virtual void predict() = 0;      // a prediction-only step (no measurement)
    virtual void step(double y) = 0; // predict, then update with y
    virtual double mean() const = 0;
    virtual double stddev() const = 0;
    // Back to the stationary prior after a gap past prior_horizon(): reset()
    // with the step counters kept.
    void restart_from_prior()
    {
        const std::uint64_t r = resamples_, c = collapsed_, g = guarded_;
        reset();
        resamples_ = r;
        collapsed_ = c;
        guarded_ = g;
    }
    double ess() const { return ess_; }
    std::uint64_t resamples() const { return resamples_; }
    // Steps whose weighted cloud was under half the width no posterior of this
    // model goes below (collapse; the reported stddev never goes under that
    // floor), and steps run with the locally optimal proposal by the guard.
    std::uint64_t collapsed_steps() const { return collapsed_; }
    std::uint64_t guarded_steps() const { return guarded_; }

protected:
    double ess_ = 0.0;
    std::uint64_t resamples_ = 0;
    std::uint64_t collapsed_ = 0, guarded_ = 0;
};

// Stationary prior covariance (Toeplitz of the autocovariances), or 1e6 var_w I
// for a forced non-stationary model; P0 for a general model.
Eigen::MatrixXd prior_covariance(const DriftModel &m);

// Prediction-only steps after which the prediction of the model has forgotten
// any starting state: the least power of two h with ||F^h||_F times the bound
// prod_i max(1, ||F^(2^i)||_F) on every shorter power below 1e-9 (F the
// companion matrix; the product bounds the transient growth of a non-normal
// F). The k-step prediction is N(F^k m, Sigma + F^k (P - Sigma) F^k'), so past
// h it equals the stationary prior N(0, Sigma) to 1e-9 of the state's scale.
// For a general model F itself (its prediction mean is F^k m, its covariance
// converges as F^k P F^k'). kNoPriorHorizon for a non-stationary model
// (spectral radius of F >= 1) or when h would exceed
// kMaxPredictionSteps.
constexpr std::uint64_t kMaxPredictionSteps = std::uint64_t(1) << 20;
constexpr std::uint64_t kNoPriorHorizon = ~std::uint64_t(0);
std::uint64_t prior_horizon(const DriftModel &m);

// Optimal kernel bandwidth for the Epanechnikov kernel in dimension n with N
// particles (Musso, Oudjane & Le Gland 2001, eq. 2.3):
// h = A N^(-1/(n+4)), A = [8 (n+4) (2 sqrt(pi))^n / c_n]^(1/(n+4)), c_n the unit n-ball volume.
double epanechnikov_bandwidth(int n, std::size_t N);

// One draw from the Epanechnikov kernel on the unit ball of dimension n,
// K(x) ~ (1 - |x|^2), covariance I/(n+4): for n = 1 Devroye's three-uniform
// rule, for n = 2 the polar form below, otherwise the first n coordinates of a
// uniform point of the unit (n+2)-ball (that projection has exactly this
// density). scratch: n + 2 doubles.
void epanechnikov_draw(Rng &rng, int n, double *out, double *scratch);

// The n = 2 draw, inline for the RPF's jitter loop. A uniform point (u, v) of
// the unit disk by rejection gives the direction and, independently, s = u^2 +
// v^2 ~ U(0, 1); the radius needs r^2 = 1 - sqrt(1 - s) (r^2 ~ Beta(1, 2), the
// density 4 r (1 - r^2)), and r / sqrt(s) = 1 / sqrt(1 + sqrt(1 - s)): no
// third uniform, no division by a small s.
inline void epanechnikov_draw_2d(Rng &rng, double *out)
{
    double u, v, s;
    do {
        u = 2.0 * rng.uniform() - 1.0;
        v = 2.0 * rng.uniform() - 1.0;
        s = u * u + v * v;
    } while (s >= 1.0);
    const double scale = 1.0 / std::sqrt(1.0 + std::sqrt(1.0 - s));
    out[0] = u * scale;
    out[1] = v * scale;
}

// The filter classes; filter/methods.hpp maps each gyrf_method to one of them.
std::unique_ptr<DriftFilter> make_kalman_filter(const DriftModel &model);
std::unique_ptr<DriftFilter> make_unscented_filter(const DriftModel &model, const UkfSettings &us);

// What distinguishes the particle methods from each other.
struct ParticleScheme {
    bool kernel_jitter = false;    // Epanechnikov jitter after each resampling (regularized PF)
    bool optimal_proposal = false; // always the locally optimal proposal (else the prior, guard aside)
};
// rng is referenced, not copied: it must outlive the filter.
std::unique_ptr<DriftFilter> make_particle_filter(ParticleScheme scheme, const DriftModel &model,
                                                  const ParticleSettings &ps, Rng &rng);

} // namespace gyrf::core
