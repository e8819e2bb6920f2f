// C shim of gyrf-estimator.h: the streaming estimator handle, one drift filter
// per axis, time-stamp handling (dropouts), validation before any change.
#include "gyrf/gyrf-estimator.h"

#include "api/guard.hpp"
#include "filter/drift_filters.hpp"
#include "filter/estimator.hpp"
#include "filter/kalman_ar.hpp"
#include "filter/methods.hpp"
#include "filter/noise_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

using gyrf::api::guard;
using gyrf::api::guard_stateless;
using gyrf::api::invalid;
using gyrf::api::raw_enum;
using gyrf::api::require_nonnull;
namespace core = gyrf::core;

namespace {
constexpr std::uint32_t kTagEstimator = 0x67796573u; // "gyes"
constexpr std::size_t kMaxAxes = 16;
} // namespace

struct gyrf_estimator : gyrf::api::HandleBase {
    gyrf_estimator() : HandleBase(kTagEstimator) {}
    std::unique_ptr<core::Estimator> est;
};

extern "C" GYRF_API gyrf_status gyrf_create(gyrf_estimator **out, gyrf_method method, size_t n_axes, const double *coef, size_t p,
                                            const double *var_w, const double *var_v, double rate_hz,
                                            int force_nonstationary) noexcept
{
    if (out == nullptr)
        return GYRF_E_INVALID_ARG;
    *out = nullptr;
    return guard_stateless([&] {
        const core::FilterMethodInfo *info = core::find_filter_method(raw_enum(method));
        if (info == nullptr)
            invalid("unknown method " + std::to_string(raw_enum(method)));
        if (n_axes < 1 || n_axes > kMaxAxes)
            invalid("axes must be 1..16");
        if (p < 1 || p > 64)
            invalid("order p must be 1..64");
        require_nonnull(coef, "coef");
        require_nonnull(var_w, "var_w");
        require_nonnull(var_v, "var_v");
        if (!std::isfinite(rate_hz) || !(rate_hz > 0.0))
            invalid("rate_hz must be > 0");
        std::vector<core::DriftModel> models;
        for (size_t a = 0; a < n_axes; ++a) {
            core::DriftModel model;
            model.a = Eigen::Map<const Eigen::VectorXd>(coef + a * p, static_cast<Eigen::Index>(p));
            if (!model.a.allFinite())
                invalid("coefficients of axis " + std::to_string(a) + " are not finite");
            if (!std::isfinite(var_w[a]) || !(var_w[a] > 0.0))
                invalid("var_w of axis " + std::to_string(a) + " must be > 0");
            if (!std::isfinite(var_v[a]) || var_v[a] < 0.0)
                invalid("var_v of axis " + std::to_string(a) + " must be >= 0");
            if (info->is_particle && !(var_v[a] > 0.0))
                invalid("particle filters need var_v > 0 (axis " + std::to_string(a) + ")");
            model.var_w = var_w[a];
            model.var_v = var_v[a];
            model.force_nonstationary = force_nonstationary != 0;
            if (!core::ar_has_stationary_variance(model.a) && !model.force_nonstationary)
                invalid("AR model of axis " + std::to_string(a) + " is not stationary (pass force_nonstationary)");
            models.push_back(model);
        }
        auto g = std::make_unique<gyrf_estimator>();
        g->est = std::make_unique<core::Estimator>(*info, std::move(models), 1.0 / rate_hz);
        *out = g.release();
    });
}


extern "C" GYRF_API gyrf_status gyrf_create_state_space(gyrf_estimator **out, gyrf_method method, size_t n_axes,
                                                        size_t n, const double *F, const double *Q, const double *P0,
                                                        const double *var_v, double rate_hz) noexcept
{
    if (out == nullptr)
        return GYRF_E_INVALID_ARG;
    *out = nullptr;
    return guard_stateless([&] {
        const core::FilterMethodInfo *info = core::find_filter_method(raw_enum(method));
        if (info == nullptr)
            invalid("unknown method " + std::to_string(raw_enum(method)));
        if (n_axes < 1 || n_axes > kMaxAxes)
            invalid("axes must be 1..16");
        if (n < 1 || n > 64)
            invalid("state dimension n must be 1..64");
        require_nonnull(F, "F");
        require_nonnull(Q, "Q");
        require_nonnull(P0, "P0");
        require_nonnull(var_v, "var_v");
        if (!std::isfinite(rate_hz) || !(rate_hz > 0.0))
            invalid("rate_hz must be > 0");
        using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
        const auto dim = static_cast<Eigen::Index>(n);
        std::vector<core::DriftModel> models;
        for (size_t a = 0; a < n_axes; ++a) {
            const std::string axis = " of axis " + std::to_string(a);
            models.push_back(core::general_drift_model(Eigen::Map<const RowMajor>(F + a * n * n, dim, dim),
                                                       Eigen::Map<const RowMajor>(Q + a * n * n, dim, dim),
                                                       Eigen::Map<const RowMajor>(P0 + a * n * n, dim, dim), var_v[a],
                                                       info->is_particle, axis));
        }
        auto g = std::make_unique<gyrf_estimator>();
        g->est = std::make_unique<core::Estimator>(*info, std::move(models), 1.0 / rate_hz);
        *out = g.release();
    });
}

extern "C" GYRF_API gyrf_status gyrf_model_from_noise(const double *terms, double floor_tau_s, double bias_sd,
                                                      double rate_hz, gyrf_noise_model *out) noexcept
{
    if (out == nullptr || out->struct_size < sizeof out->struct_size)
        return GYRF_E_INVALID_ARG;
    return guard_stateless([&] {
        require_nonnull(terms, "terms");
        const std::array<double, 5> t{terms[0], terms[1], terms[2], terms[3], terms[4]};
        const core::NoiseModelParts parts = core::noise_model_parts(t, floor_tau_s, bias_sd, rate_hz);
        const core::DriftModel m = core::drift_model_from_noise(parts);
        gyrf_noise_model full{};
        full.struct_size = sizeof full;
        for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j) {
                full.F[2 * i + j] = m.F(i, j);
                full.Q[2 * i + j] = m.Q(i, j);
                full.P0[2 * i + j] = m.P0(i, j);
            }
        full.var_v = parts.var_v;
        full.rw_var = parts.rw_var;
        full.gm_sigma = parts.gm_sigma;
        full.gm_tau_s = parts.gm_tau_s;
        full.gm_phi = parts.gm_phi;
        full.gm_var = parts.gm_var;
        const size_t size = std::min(out->struct_size, sizeof full);
        std::memcpy(reinterpret_cast<char *>(out) + sizeof full.struct_size,
                    reinterpret_cast<const char *>(&full) + sizeof full.struct_size, size - sizeof full.struct_size);
    });
}

extern "C" GYRF_API void gyrf_destroy(gyrf_estimator *g) noexcept
{
    gyrf::api::destroy_handle<kTagEstimator>(g);
}

extern "C" GYRF_API gyrf_status gyrf_set_param(gyrf_estimator *g, gyrf_param key, double value) noexcept
{
    return guard<kTagEstimator>(g, [&] {
        const int k = raw_enum(key);
        if (!std::isfinite(value))
            invalid("parameter value must be finite");
        auto integer = [&](double lo, double hi, const char *name) {
            if (value < lo || value > hi || value != std::floor(value))
                invalid(std::string(name) + " out of range or not an integer: " + gyrf::api::number_text(value));
        };
        core::ParticleSettings ps = g->est->particles();
        core::UkfSettings us = g->est->ukf();
        std::uint64_t seed = g->est->seed();
        switch (k) {
        case GYRF_PARAM_PARTICLES: integer(1, 1e15, "particles"); ps.particles = static_cast<std::size_t>(value); break;
        case GYRF_PARAM_SEED: integer(0, 9007199254740992.0, "seed"); seed = static_cast<std::uint64_t>(value); break;
        case GYRF_PARAM_RESAMPLER: {
            const core::ResamplerInfo *r = std::floor(value) == value && std::abs(value) < 1e9
                                               ? core::find_resampler(static_cast<int>(value))
                                               : nullptr;
            if (r == nullptr)
                invalid("resampler " + gyrf::api::number_text(value) + " is not a gyrf_resampler value");
            ps.resampler = r->scheme;
            break;
        }
        case GYRF_PARAM_ESS_THRESHOLD:
            if (value < 0.0 || value > 1.0)
                invalid("ess_threshold must be in [0, 1]");
            ps.ess_threshold = value;
            break;
        case GYRF_PARAM_UKF_ALPHA:
            if (!(value > 0.0) || value > 1.0)
                invalid("ukf alpha must be in (0, 1]");
            us.alpha = value;
            break;
        case GYRF_PARAM_UKF_BETA:
            if (value < 0.0)
                invalid("ukf beta must be >= 0");
            us.beta = value;
            break;
        case GYRF_PARAM_UKF_KAPPA:
            if (value < 0.0)
                invalid("ukf kappa must be >= 0");
            us.kappa = value;
            break;
        case GYRF_PARAM_COLLAPSE_GUARD:
            integer(0, 1, "collapse_guard");
            ps.collapse_guard = value != 0.0;
            break;
        default: invalid("unknown parameter key " + std::to_string(k));
        }
        // Every setting is baked into the filters: rebuilt (a reset); on
        // failure (out of memory) the previous settings and filters stay.
        g->est->configure(ps, us, seed);
    });
}

extern "C" GYRF_API gyrf_status gyrf_shape(const gyrf_estimator *g, gyrf_method *method, size_t *axes, size_t *order) noexcept
{
    gyrf_estimator *h = const_cast<gyrf_estimator *>(g); // the error message is the only state written
    return guard<kTagEstimator>(h, [&] {
        if (method)
            *method = g->est->method().method;
        if (axes)
            *axes = g->est->axes();
        if (order)
            *order = g->est->order();
    });
}

extern "C" GYRF_API gyrf_status gyrf_reset(gyrf_estimator *g) noexcept
{
    return guard<kTagEstimator>(g, [&] { g->est->reset(); });
}

extern "C" GYRF_API gyrf_status gyrf_push_sample(gyrf_estimator *g, double t_s, const double *y) noexcept
{
    return guard<kTagEstimator>(g, [&] {
        require_nonnull(y, "y");
        g->est->push_sample(t_s, y);
    });
}

extern "C" GYRF_API gyrf_status gyrf_push_block(gyrf_estimator *g, const double *y, size_t n, double *drift_out) noexcept
{
    return guard<kTagEstimator>(g, [&] {
        if (n == 0)
            return;
        require_nonnull(y, "y");
        g->est->push_block(y, n, drift_out);
    });
}

extern "C" GYRF_API gyrf_status gyrf_estimate(const gyrf_estimator *g, size_t axis, gyrf_state *out) noexcept
{
    gyrf_estimator *h = const_cast<gyrf_estimator *>(g);
    return guard<kTagEstimator>(h, [&] {
        require_nonnull(out, "out");
        if (out->struct_size < sizeof(size_t))
            invalid("out->struct_size must be set to sizeof(gyrf_state)");
        const core::Estimator &e = *g->est;
        if (axis >= e.axes())
            invalid("axis " + std::to_string(axis) + " out of range");
        if (e.samples() == 0)
            core::fail(core::ErrorKind::state, "no sample pushed yet");
        gyrf_state s;
        s.struct_size = sizeof s;
        const core::DriftFilter &f = e.filter(axis);
        s.drift = f.mean();
        s.drift_std = f.stddev();
        s.compensated = e.last_measurement(axis) - s.drift;
        s.ess = f.ess();
        s.resamples = f.resamples();
        s.samples = e.samples();
        s.gap_steps = e.gap_steps();
        s.collapsed_steps = f.collapsed_steps();
        s.guarded_steps = f.guarded_steps();
        s.predicted_steps = e.predicted_steps(axis);
        s.prior_resets = e.prior_resets(axis);
        const std::size_t n = out->struct_size < sizeof s ? out->struct_size : sizeof s;
        std::memcpy(out, &s, n);
        out->struct_size = n;
    });
}

extern "C" GYRF_API const char *gyrf_last_error(const gyrf_estimator *g) noexcept
{
    if (g == nullptr)
        return "gyrf handle is NULL";
    if (g->tag != kTagEstimator)
        return "not a live gyrf handle";
    return g->message;
}

using gyrf::api::from_name;
using gyrf::api::row_description;
using gyrf::api::row_name;

extern "C" GYRF_API const char *gyrf_method_name(gyrf_method method) noexcept
{
    return row_name(core::find_filter_method(raw_enum(method)));
}

extern "C" GYRF_API gyrf_status gyrf_method_from_name(const char *name, gyrf_method *method) noexcept
{
    return from_name(core::find_filter_method(name), method, &core::FilterMethodInfo::method);
}

extern "C" GYRF_API const char *gyrf_method_description(gyrf_method method) noexcept
{
    return row_description(core::find_filter_method(raw_enum(method)));
}

extern "C" GYRF_API int gyrf_method_is_particle(gyrf_method method) noexcept
{
    const core::FilterMethodInfo *m = core::find_filter_method(raw_enum(method));
    return m ? (m->is_particle ? 1 : 0) : -1;
}

extern "C" GYRF_API const char *gyrf_resampler_name(gyrf_resampler resampler) noexcept
{
    return row_name(core::find_resampler(raw_enum(resampler)));
}

extern "C" GYRF_API gyrf_status gyrf_resampler_from_name(const char *name, gyrf_resampler *resampler) noexcept
{
    return from_name(core::find_resampler(name), resampler, &core::ResamplerInfo::scheme);
}
