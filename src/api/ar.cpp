// C shim of gyrf-ar.h: converts, validates, delegates to core/ar, maps errors.
#include "gyrf/gyrf-ar.h"

#include "api/guard.hpp"
#include "ar/ar_families.hpp"
#include "ar/identify.hpp"
#include "filter/kalman_ar.hpp"

#include <cmath>
#include <memory>
#include <string>

using gyrf::api::guard;
using gyrf::api::guard_stateless;
using gyrf::api::invalid;
using gyrf::api::kTagAr;
using gyrf::api::require_nonnull;
namespace core = gyrf::core;

struct gyrf_ar : gyrf::api::HandleBase {
    gyrf_ar() : HandleBase(kTagAr) {}
    core::IdentifySettings settings;
    std::unique_ptr<core::Identification> result;
};

namespace {

struct ParamSpec {
    double lo, hi;
    bool integer;
    const char *name;
};

bool param_spec(int key, ParamSpec &spec)
{
    switch (key) {
    case GYRF_AR_PARAM_METHOD: spec = {0, 3, true, "method"}; return true;
    case GYRF_AR_PARAM_ORDER: spec = {0, GYRF_AR_MAX_ORDER, true, "order"}; return true;
    case GYRF_AR_PARAM_MAX_ORDER: spec = {1, GYRF_AR_MAX_ORDER, true, "max_order"}; return true;
    case GYRF_AR_PARAM_CRITERION: spec = {0, 1, true, "criterion"}; return true;
    case GYRF_AR_PARAM_DETREND: spec = {0, 2, true, "detrend"}; return true;
    case GYRF_AR_PARAM_OUTLIERS: spec = {0, 3, true, "outliers"}; return true;
    case GYRF_AR_PARAM_OUTLIER_THRESHOLD: spec = {1, 1e6, false, "outlier_threshold"}; return true;
    case GYRF_AR_PARAM_OUTLIER_WINDOW: spec = {0, 1e7, true, "outlier_window"}; return true;
    case GYRF_AR_PARAM_LJUNG_BOX_LAGS: spec = {0, 1e6, true, "ljung_box_lags"}; return true;
    }
    return false;
}

const core::Identification &result_of(const gyrf_ar *ar)
{
    if (!ar->result)
        core::fail(core::ErrorKind::state, "no identification result yet: call gyrf_ar_identify first");
    return *ar->result;
}

} // namespace

extern "C" GYRF_API gyrf_status gyrf_ar_create(gyrf_ar **out) noexcept
{
    if (out == nullptr)
        return GYRF_E_INVALID_ARG;
    *out = nullptr;
    return guard_stateless([&] { *out = new gyrf_ar(); });
}

extern "C" GYRF_API void gyrf_ar_destroy(gyrf_ar *ar) noexcept
{
    gyrf::api::destroy_handle<kTagAr>(ar);
}

extern "C" GYRF_API gyrf_status gyrf_ar_param_bounds(gyrf_ar_param key, double *lo, double *hi) noexcept
{
    ParamSpec spec{};
    if (lo == nullptr || hi == nullptr || !param_spec(gyrf::api::raw_enum(key), spec))
        return GYRF_E_INVALID_ARG;
    *lo = spec.lo;
    *hi = spec.hi;
    return GYRF_OK;
}

extern "C" GYRF_API gyrf_status gyrf_ar_set_param(gyrf_ar *ar, gyrf_ar_param key, double value) noexcept
{
    return guard<kTagAr>(ar, [&] {
        const int k = gyrf::api::raw_enum(key);
        ParamSpec spec{};
        if (!param_spec(k, spec))
            invalid("unknown parameter key " + std::to_string(k));
        if (!std::isfinite(value) || value < spec.lo || value > spec.hi)
            invalid(std::string("parameter '") + spec.name + "' must be in [" + gyrf::api::number_text(spec.lo) +
                    ", " + gyrf::api::number_text(spec.hi) + "], got " + gyrf::api::number_text(value));
        if (spec.integer && value != std::floor(value))
            invalid(std::string("parameter '") + spec.name + "' must be an integer, got " +
                    gyrf::api::number_text(value));
        core::IdentifySettings &s = ar->settings;
        const auto u = static_cast<std::size_t>(value);
        switch (k) {
        case GYRF_AR_PARAM_METHOD: s.method = static_cast<core::ArMethod>(u); break;
        case GYRF_AR_PARAM_ORDER: s.order = u; break;
        case GYRF_AR_PARAM_MAX_ORDER: s.max_order = u; break;
        case GYRF_AR_PARAM_CRITERION: s.criterion = static_cast<core::Criterion>(u); break;
        case GYRF_AR_PARAM_DETREND: s.detrend = static_cast<int>(u); break;
        case GYRF_AR_PARAM_OUTLIERS: s.outliers = static_cast<int>(u); break;
        case GYRF_AR_PARAM_OUTLIER_THRESHOLD: s.outlier_threshold = value; break;
        case GYRF_AR_PARAM_OUTLIER_WINDOW: s.outlier_window = u; break;
        case GYRF_AR_PARAM_LJUNG_BOX_LAGS: s.ljung_box_lags = u; break;
        }
    });
}

extern "C" GYRF_API gyrf_status gyrf_ar_get_param(const gyrf_ar *ar, gyrf_ar_param key, double *value) noexcept
{
    gyrf_ar *h = const_cast<gyrf_ar *>(ar); // only the message buffer is written
    return guard<kTagAr>(h, [&] {
        require_nonnull(value, "value");
        const core::IdentifySettings &s = ar->settings;
        const int k = gyrf::api::raw_enum(key);
        switch (k) {
        case GYRF_AR_PARAM_METHOD: *value = static_cast<double>(s.method); return;
        case GYRF_AR_PARAM_ORDER: *value = static_cast<double>(s.order); return;
        case GYRF_AR_PARAM_MAX_ORDER: *value = static_cast<double>(s.max_order); return;
        case GYRF_AR_PARAM_CRITERION: *value = static_cast<double>(s.criterion); return;
        case GYRF_AR_PARAM_DETREND: *value = s.detrend; return;
        case GYRF_AR_PARAM_OUTLIERS: *value = s.outliers; return;
        case GYRF_AR_PARAM_OUTLIER_THRESHOLD: *value = s.outlier_threshold; return;
        case GYRF_AR_PARAM_OUTLIER_WINDOW: *value = static_cast<double>(s.outlier_window); return;
        case GYRF_AR_PARAM_LJUNG_BOX_LAGS: *value = static_cast<double>(s.ljung_box_lags); return;
        }
        invalid("unknown parameter key " + std::to_string(k));
    });
}

extern "C" GYRF_API gyrf_status gyrf_ar_identify(gyrf_ar *ar, const double *x, size_t n, double rate_hz) noexcept
{
    return guard<kTagAr>(ar, [&] {
        require_nonnull(x, "x");
        if (!std::isfinite(rate_hz) || !(rate_hz > 0.0))
            invalid("argument 'rate_hz' must be finite and > 0, got " + std::to_string(rate_hz));
        // Computed aside and swapped in only on success: an error keeps the old result.
        auto fresh = std::make_unique<core::Identification>(core::identify(x, n, rate_hz, ar->settings));
        ar->result = std::move(fresh);
    });
}

extern "C" GYRF_API gyrf_status gyrf_ar_get(const gyrf_ar *ar, gyrf_ar_value key, double *value) noexcept
{
    gyrf_ar *h = const_cast<gyrf_ar *>(ar);
    return guard<kTagAr>(h, [&] {
        require_nonnull(value, "value");
        const core::Identification &r = result_of(ar);
        const int k = gyrf::api::raw_enum(key);
        switch (k) {
        case GYRF_AR_N: *value = static_cast<double>(r.n); return;
        case GYRF_AR_RATE_HZ: *value = r.rate_hz; return;
        case GYRF_AR_MEAN: *value = r.mean; return;
        case GYRF_AR_TREND_SLOPE: *value = r.trend_slope; return;
        case GYRF_AR_ORDER: *value = static_cast<double>(r.order); return;
        case GYRF_AR_NOISE_VAR: *value = r.var_w; return;
        case GYRF_AR_NOISE_VAR_SE: *value = r.var_w_se; return;
        case GYRF_AR_MEASUREMENT_VAR: *value = r.var_v; return;
        case GYRF_AR_MEASUREMENT_VAR_SE: *value = r.var_v_se; return;
        case GYRF_AR_LOGLIK: *value = r.loglik; return;
        case GYRF_AR_AIC: *value = r.aic; return;
        case GYRF_AR_BIC: *value = r.bic; return;
        case GYRF_AR_LJUNG_BOX_LAGS: *value = static_cast<double>(r.lb_lags); return;
        case GYRF_AR_LJUNG_BOX_Q: *value = r.lb_q; return;
        case GYRF_AR_LJUNG_BOX_P: *value = r.lb_p; return;
        case GYRF_AR_ADF_STAT: *value = r.adf_stat; return;
        case GYRF_AR_ADF_P: *value = r.adf_p; return;
        case GYRF_AR_ADF_LAGS: *value = static_cast<double>(r.adf_lags); return;
        case GYRF_AR_JB_STAT: *value = r.jb_stat; return;
        case GYRF_AR_JB_P: *value = r.jb_p; return;
        case GYRF_AR_RESID_JB_STAT: *value = r.resid_jb_stat; return;
        case GYRF_AR_RESID_JB_P: *value = r.resid_jb_p; return;
        case GYRF_AR_OUTLIER_COUNT: *value = static_cast<double>(r.outliers.size()); return;
        case GYRF_AR_STATIONARY: *value = r.stationary ? 1.0 : 0.0; return;
        case GYRF_AR_MAX_ROOT_MODULUS: *value = r.max_root_modulus; return;
        case GYRF_AR_METHOD: *value = static_cast<double>(r.method); return;
        case GYRF_AR_CRITERION_VALUE: *value = r.criterion_value; return;
        }
        invalid("unknown result key " + std::to_string(k));
    });
}

namespace {
template <class T, class Src>
void copy_out(const Src &src, std::size_t count, T *out, std::size_t capacity, std::size_t *n_out)
{
    *n_out = count;
    if (out == nullptr || capacity < count)
        return;
    for (std::size_t i = 0; i < count; ++i)
        out[i] = static_cast<T>(src(i));
}
} // namespace

extern "C" GYRF_API gyrf_status gyrf_ar_get_array(const gyrf_ar *ar, gyrf_ar_array key, double *out,
                                                  size_t capacity, size_t *count) noexcept
{
    gyrf_ar *h = const_cast<gyrf_ar *>(ar);
    return guard<kTagAr>(h, [&] {
        require_nonnull(count, "count");
        const core::Identification &r = result_of(ar);
        const std::size_t p = r.order;
        const int k = gyrf::api::raw_enum(key);
        switch (k) {
        case GYRF_AR_COEF: copy_out([&](std::size_t i) { return r.coef[static_cast<Eigen::Index>(i)]; }, p, out, capacity, count); return;
        case GYRF_AR_COEF_SE: copy_out([&](std::size_t i) { return r.coef_se[static_cast<Eigen::Index>(i)]; }, p, out, capacity, count); return;
        case GYRF_AR_ROOTS_MODULUS: copy_out([&](std::size_t i) { return std::abs(r.roots[i]); }, p, out, capacity, count); return;
        case GYRF_AR_ROOTS_REAL: copy_out([&](std::size_t i) { return r.roots[i].real(); }, p, out, capacity, count); return;
        case GYRF_AR_ROOTS_IMAG: copy_out([&](std::size_t i) { return r.roots[i].imag(); }, p, out, capacity, count); return;
        case GYRF_AR_CRITERION_BY_ORDER: copy_out([&](std::size_t i) { return r.criterion_by_order[i]; }, r.criterion_by_order.size(), out, capacity, count); return;
        case GYRF_AR_RESIDUALS: copy_out([&](std::size_t i) { return r.residuals[i]; }, r.residuals.size(), out, capacity, count); return;
        case GYRF_AR_PRETREATED: copy_out([&](std::size_t i) { return r.pretreated[i]; }, r.pretreated.size(), out, capacity, count); return;
        }
        invalid("unknown array key " + std::to_string(k));
    });
}

extern "C" GYRF_API gyrf_status gyrf_ar_outlier_indices(const gyrf_ar *ar, size_t *out, size_t capacity,
                                                        size_t *count) noexcept
{
    gyrf_ar *h = const_cast<gyrf_ar *>(ar);
    return guard<kTagAr>(h, [&] {
        require_nonnull(count, "count");
        const core::Identification &r = result_of(ar);
        copy_out([&](std::size_t i) { return r.outliers[i]; }, r.outliers.size(), out, capacity, count);
    });
}

extern "C" GYRF_API const char *gyrf_ar_last_error(const gyrf_ar *ar) noexcept
{
    if (ar == nullptr)
        return "gyrf_ar handle is NULL";
    if (ar->tag != kTagAr)
        return "not a live gyrf_ar handle";
    return ar->message;
}

namespace {
void check_model(const double *coef, size_t p, double var_w)
{
    require_nonnull(coef, "coef");
    if (p < 1 || p > GYRF_AR_MAX_ORDER)
        invalid("AR order p must be in 1..64, got " + std::to_string(p));
    for (size_t i = 0; i < p; ++i)
        if (!std::isfinite(coef[i]))
            invalid("coef[" + std::to_string(i) + "] is not finite");
    if (!std::isfinite(var_w) || var_w < 0.0)
        invalid("var_w must be finite and >= 0, got " + std::to_string(var_w));
}
} // namespace

extern "C" GYRF_API gyrf_status gyrf_ar_state_space(const double *coef, size_t p, double var_w, double *A,
                                                    double *Q, double *C) noexcept
{
    return guard_stateless([&] {
        check_model(coef, p, var_w);
        const core::CompanionStateSpace m =
            core::companion_state_space(Eigen::Map<const Eigen::VectorXd>(coef, static_cast<Eigen::Index>(p)), var_w);
        const auto at = [](size_t i) { return static_cast<Eigen::Index>(i); };
        for (size_t i = 0; i < p; ++i)
            for (size_t j = 0; j < p; ++j) { // row-major out
                if (A)
                    A[i * p + j] = m.A(at(i), at(j));
                if (Q)
                    Q[i * p + j] = m.Q(at(i), at(j));
            }
        if (C)
            for (size_t j = 0; j < p; ++j)
                C[j] = m.C(at(j));
    });
}

extern "C" GYRF_API gyrf_status gyrf_ar_kalman_filter(const double *coef, size_t p, double var_w, double var_v,
                                                      const double *y, size_t n, double *z, double *z_sd,
                                                      double *loglik) noexcept
{
    return guard_stateless([&] {
        check_model(coef, p, var_w);
        require_nonnull(y, "y");
        if (n == 0)
            invalid("n must be > 0");
        if (!std::isfinite(var_v) || var_v < 0.0)
            invalid("var_v must be finite and >= 0");
        if (var_w == 0.0 && var_v == 0.0)
            invalid("var_w and var_v are both 0");
        const Eigen::Map<const Eigen::VectorXd> a(coef, static_cast<Eigen::Index>(p));
        if (!core::ar_has_stationary_variance(a))
            invalid("AR model is not stationary");
        for (size_t k = 0; k < n; ++k)
            if (!std::isfinite(y[k]))
                core::fail(core::ErrorKind::bad_data, "y[" + std::to_string(k) + "] is not finite");
        const core::KalmanSums s = core::kalman_ar(a, var_w, var_v, y, n, z, z_sd, nullptr);
        if (loglik)
            *loglik = s.loglik;
    });
}

// The AR families' names (core/ar/ar_families).
namespace {
template <class E>
const char *family_name(gyrf::core::ArFamily f, E value, bool description = false)
{
    const gyrf::core::ArFamilyRow *r = gyrf::core::find_ar_row(f, gyrf::api::raw_enum(value));
    return r ? (description ? r->description : r->name) : nullptr;
}
template <class E>
gyrf_status family_from_name(gyrf::core::ArFamily f, const char *name, E *out)
{
    const gyrf::core::ArFamilyRow *r = gyrf::core::find_ar_row(f, name);
    if (r == nullptr || out == nullptr)
        return GYRF_E_INVALID_ARG;
    *out = static_cast<E>(r->value);
    return GYRF_OK;
}
using gyrf::core::ArFamily;
} // namespace

extern "C" GYRF_API const char *gyrf_ar_method_name(gyrf_ar_method m) noexcept
{ return family_name(ArFamily::method, m); }
extern "C" GYRF_API gyrf_status gyrf_ar_method_from_name(const char *n, gyrf_ar_method *out) noexcept
{
    return family_from_name(ArFamily::method, n, out);
}
extern "C" GYRF_API const char *gyrf_ar_method_description(gyrf_ar_method m) noexcept
{
    return family_name(ArFamily::method, m, true);
}
extern "C" GYRF_API const char *gyrf_criterion_name(gyrf_criterion c) noexcept
{ return family_name(ArFamily::criterion, c); }
extern "C" GYRF_API gyrf_status gyrf_criterion_from_name(const char *n, gyrf_criterion *out) noexcept
{
    return family_from_name(ArFamily::criterion, n, out);
}
extern "C" GYRF_API const char *gyrf_detrend_name(gyrf_detrend d) noexcept
{ return family_name(ArFamily::detrend, d); }
extern "C" GYRF_API gyrf_status gyrf_detrend_from_name(const char *n, gyrf_detrend *out) noexcept
{
    return family_from_name(ArFamily::detrend, n, out);
}
extern "C" GYRF_API const char *gyrf_outlier_mode_name(gyrf_outlier_mode m) noexcept
{ return family_name(ArFamily::outliers, m); }
extern "C" GYRF_API gyrf_status gyrf_outlier_mode_from_name(const char *n, gyrf_outlier_mode *out) noexcept
{
    return family_from_name(ArFamily::outliers, n, out);
}
