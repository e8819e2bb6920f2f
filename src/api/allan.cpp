// C shim of gyrf-allan.h: validation and result storage; the numerics live in
// core/allan.
#include "gyrf/gyrf-allan.h"

#include "allan/analysis.hpp"
#include "allan/confidence.hpp"
#include "allan/noise_terms.hpp"
#include "allan/statistics.hpp"
#include "allan/stream.hpp"
#include "api/guard.hpp"
#include "util/huge_pages.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <thread>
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
constexpr std::uint32_t kTagAllan = 0x6779616cu;  // "gyal"
constexpr std::uint32_t kTagStream = 0x67796173u; // "gyas"
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using core::AllanResult;

// The core's enums carry the public values (the shim converts by cast).
static_assert(static_cast<int>(core::AllanTaus::explicit_list) == GYRF_ALLAN_TAUS_EXPLICIT &&
                  static_cast<int>(core::AllanTaus::per_decade) == GYRF_ALLAN_TAUS_PER_DECADE,
              "AllanTaus must match gyrf_allan_taus");
static_assert(static_cast<int>(core::AllanStat::mtotdev) == GYRF_ALLAN_MTOTDEV &&
                  static_cast<int>(core::AllanStat::totdev) == GYRF_ALLAN_TOTDEV,
              "AllanStat must match gyrf_allan_stat");
} // namespace

struct gyrf_allan : gyrf::api::HandleBase {
    gyrf_allan() : HandleBase(kTagAllan) {}
    core::AllanAnalysis analysis; // settings, and a work buffer repeated analyses reuse
    std::unique_ptr<AllanResult> result;
};

struct gyrf_allan_stream : gyrf::api::HandleBase {
    gyrf_allan_stream(double rate, unsigned oct) : HandleBase(kTagStream), acc(rate, oct) {}
    core::AllanStream acc;
};

extern "C" GYRF_API gyrf_status gyrf_allan_create(gyrf_allan **out) noexcept
{
    if (out == nullptr)
        return GYRF_E_INVALID_ARG;
    *out = nullptr;
    return guard_stateless([&] { *out = new gyrf_allan(); });
}

extern "C" GYRF_API void gyrf_allan_destroy(gyrf_allan *a) noexcept
{
    gyrf::api::destroy_handle<kTagAllan>(a);
}

extern "C" GYRF_API gyrf_status gyrf_allan_set_param(gyrf_allan *a, gyrf_allan_param key, double value) noexcept
{
    return guard<kTagAllan>(a, [&] {
        const int k = raw_enum(key);
        auto need_int = [&](double lo, double hi, const char *name) {
            if (!std::isfinite(value) || value < lo || value > hi || value != std::floor(value))
                invalid(std::string(name) + " must be an integer in [" + std::to_string(static_cast<int>(lo)) + ", " +
                        std::to_string(static_cast<int>(hi)) + "], got " + gyrf::api::number_text(value));
            return static_cast<int>(value);
        };
        switch (k) {
        case GYRF_ALLAN_PARAM_STAT: {
            const core::AllanStatInfo *s = std::floor(value) == value && std::abs(value) < 1e9
                                               ? core::find_allan_stat(static_cast<int>(value))
                                               : nullptr;
            if (s == nullptr)
                invalid("statistic " + gyrf::api::number_text(value) + " is not a gyrf_allan_stat value");
            a->analysis.settings.stat = s->stat;
            return;
        }
        case GYRF_ALLAN_PARAM_INPUT: a->analysis.settings.angle_input = need_int(0, 1, "input") == GYRF_ALLAN_INPUT_ANGLE; return;
        case GYRF_ALLAN_PARAM_TAUS: a->analysis.settings.taus = static_cast<core::AllanTaus>(need_int(0, 4, "taus")); return;
        case GYRF_ALLAN_PARAM_POINTS_PER_DECADE: a->analysis.settings.per_decade = need_int(1, 1000, "points_per_decade"); return;
        case GYRF_ALLAN_PARAM_CI_LEVEL:
            if (!(value > 0.0 && value < 1.0))
                invalid("ci_level must be in (0, 1), got " + gyrf::api::number_text(value));
            a->analysis.settings.level = value;
            return;
        case GYRF_ALLAN_PARAM_TAU_LIMIT:
            if (!(value > 0.0 && value <= 0.5))
                invalid("tau_limit must be in (0, 0.5] (a fraction of the record), got " + gyrf::api::number_text(value));
            a->analysis.settings.tau_limit = value;
            return;
        }
        invalid("unknown parameter key " + std::to_string(k));
    });
}

extern "C" GYRF_API gyrf_status gyrf_allan_set_taus(gyrf_allan *a, const double *m, size_t n) noexcept
{
    return guard<kTagAllan>(a, [&] {
        if (n > 0)
            require_nonnull(m, "m");
        std::vector<std::size_t> list;
        for (size_t i = 0; i < n; ++i) {
            if (!std::isfinite(m[i]) || m[i] < 1.0 || m[i] != std::floor(m[i]) || m[i] > 1e15)
                invalid("m[" + std::to_string(i) + "] must be a positive integer, got " + std::to_string(m[i]));
            list.push_back(static_cast<std::size_t>(m[i]));
        }
        a->analysis.settings.explicit_m = std::move(list);
    });
}

extern "C" GYRF_API gyrf_status gyrf_allan_compute(gyrf_allan *a, const double *x, size_t n, double rate_hz) noexcept
{
    return guard<kTagAllan>(a, [&] {
        require_nonnull(x, "x");
        if (!std::isfinite(rate_hz) || !(rate_hz > 0.0))
            invalid("argument 'rate_hz' must be finite and > 0, got " + std::to_string(rate_hz));
        a->result = a->analysis.run(x, n, rate_hz);
    });
}

extern "C" GYRF_API gyrf_status gyrf_allan_get_array(const gyrf_allan *a, gyrf_allan_array key, double *out,
                                                     size_t capacity, size_t *count) noexcept
{
    gyrf_allan *h = const_cast<gyrf_allan *>(a);
    return guard<kTagAllan>(h, [&] {
        require_nonnull(count, "count");
        if (!a->result)
            core::fail(core::ErrorKind::state, "no result yet: call gyrf_allan_compute first");
        const AllanResult &r = *a->result;
        const std::vector<double> *v = nullptr;
        switch (raw_enum(key)) {
        case GYRF_ALLAN_AF: v = &r.af; break;
        case GYRF_ALLAN_TAU: v = &r.tau; break;
        case GYRF_ALLAN_DEV: v = &r.dev; break;
        case GYRF_ALLAN_CI_LOW: v = &r.lo; break;
        case GYRF_ALLAN_CI_HIGH: v = &r.hi; break;
        case GYRF_ALLAN_EDF: v = &r.edf; break;
        case GYRF_ALLAN_COUNT: v = &r.count; break;
        case GYRF_ALLAN_ALPHA: v = &r.alpha; break;
        case GYRF_ALLAN_SIMPLE_ERROR: v = &r.simple; break;
        case GYRF_ALLAN_SKIPPED_AF: v = &r.skipped; break;
        case GYRF_ALLAN_MODEL_DEV: v = &r.fit.model_dev; break;
        default: invalid("unknown array key " + std::to_string(raw_enum(key)));
        }
        *count = v->size();
        if (out != nullptr && capacity >= v->size())
            std::copy(v->begin(), v->end(), out);
    });
}

extern "C" GYRF_API gyrf_status gyrf_allan_noise(const gyrf_allan *a, gyrf_noise_method method, gyrf_noise_term term,
                                                 double *value, double *sigma) noexcept
{
    gyrf_allan *h = const_cast<gyrf_allan *>(a);
    return guard<kTagAllan>(h, [&] {
        require_nonnull(value, "value");
        require_nonnull(sigma, "sigma");
        if (!a->result)
            core::fail(core::ErrorKind::state, "no result yet: call gyrf_allan_compute first");
        const int mth = raw_enum(method), t = raw_enum(term);
        if (mth < 0 || mth > 1)
            invalid("unknown noise method " + std::to_string(mth));
        if (t < 0 || t > 4)
            invalid("unknown noise term " + std::to_string(t));
        const core::NoiseTerms &nt = mth == GYRF_NOISE_FIT ? a->result->fit.terms : a->result->slopes;
        if (!nt.found[static_cast<std::size_t>(t)]) {
            *value = 0.0;
            *sigma = kNaN;
            core::fail(core::ErrorKind::numerical, "noise term cannot be read from this curve");
        }
        *value = nt.value[static_cast<std::size_t>(t)];
        *sigma = nt.sigma[static_cast<std::size_t>(t)];
    });
}

extern "C" GYRF_API gyrf_status gyrf_allan_fit_get(const gyrf_allan *a, gyrf_allan_fit_key key, double *value) noexcept
{
    gyrf_allan *h = const_cast<gyrf_allan *>(a);
    return guard<kTagAllan>(h, [&] {
        require_nonnull(value, "value");
        const int k = raw_enum(key);
        if (k < GYRF_FIT_CHI2_PER_DOF || k > GYRF_FIT_BIAS_INSTABILITY_DIVISOR)
            invalid("unknown fit key " + std::to_string(k));
        if (!a->result)
            core::fail(core::ErrorKind::state, "no result yet: call gyrf_allan_compute first");
        const core::NoiseFit &f = a->result->fit;
        const core::BiasInstability &bi = f.bias_instability;
        switch (k) {
        case GYRF_FIT_CHI2_PER_DOF: *value = f.chi2_per_dof; break;
        case GYRF_FIT_DOF: *value = f.dof; break;
        case GYRF_FIT_MODEL_ERROR: *value = f.model_error; break;
        case GYRF_FIT_MEDIAN_REL_ERROR: *value = f.median_rel_error; break;
        case GYRF_FIT_WORST_RATIO: *value = f.worst_ratio; break;
        case GYRF_FIT_TAU_MIN: *value = f.tau_min; break;
        case GYRF_FIT_TAU_MAX: *value = f.tau_max; break;
        case GYRF_FIT_BIAS_INSTABILITY: *value = bi.value; break;
        case GYRF_FIT_BIAS_INSTABILITY_TAU: *value = bi.tau; break;
        case GYRF_FIT_BIAS_INSTABILITY_LOW: *value = bi.ci_low; break;
        case GYRF_FIT_BIAS_INSTABILITY_HIGH: *value = bi.ci_high; break;
        case GYRF_FIT_BIAS_INSTABILITY_DIVISOR: *value = bi.divisor; break;
        default: *value = bi.resolved ? 1.0 : 0.0; break;
        }
    });
}

extern "C" GYRF_API gyrf_status gyrf_allan_noise_bound(const gyrf_allan *a, gyrf_noise_term term, int *resolved,
                                                       double *upper) noexcept
{
    gyrf_allan *h = const_cast<gyrf_allan *>(a);
    return guard<kTagAllan>(h, [&] {
        require_nonnull(resolved, "resolved");
        require_nonnull(upper, "upper");
        const int t = raw_enum(term);
        if (t < 0 || t > 4)
            invalid("unknown noise term " + std::to_string(t));
        if (!a->result)
            core::fail(core::ErrorKind::state, "no result yet: call gyrf_allan_compute first");
        const auto k = static_cast<std::size_t>(t);
        *resolved = a->result->fit.resolved[k] ? 1 : 0;
        *upper = a->result->fit.resolved[k] ? kNaN : a->result->fit.upper[k];
    });
}

extern "C" GYRF_API const char *gyrf_allan_last_error(const gyrf_allan *a) noexcept
{
    if (a == nullptr)
        return "gyrf_allan handle is NULL";
    if (a->tag != kTagAllan)
        return "not a live gyrf_allan handle";
    return a->message;
}

extern "C" GYRF_API gyrf_status gyrf_allan_edf(gyrf_allan_stat stat, int alpha, size_t m, size_t N, double *edf) noexcept
{
    return guard_stateless([&] {
        require_nonnull(edf, "edf");
        const core::AllanStatInfo *s = core::find_allan_stat(raw_enum(stat));
        if (s == nullptr)
            invalid("unknown statistic " + std::to_string(raw_enum(stat)));
        if (m < 1 || N < 3 || m > core::max_averaging_factor(s->stat, N))
            invalid("m out of range for N");
        *edf = core::equivalent_dof(s->stat, alpha, m, N);
    });
}

extern "C" GYRF_API gyrf_status gyrf_allan_confidence(double dev, double edf, double level, double *low, double *high) noexcept
{
    return guard_stateless([&] {
        require_nonnull(low, "low");
        require_nonnull(high, "high");
        if (!std::isfinite(dev) || dev < 0.0 || !(edf > 0.0) || !std::isfinite(edf) || !(level > 0.0 && level < 1.0))
            invalid("dev >= 0, edf > 0 and level in (0, 1) required");
        core::chi2_interval(dev, edf, level, *low, *high);
    });
}

extern "C" GYRF_API gyrf_status gyrf_allan_stream_create(gyrf_allan_stream **out, double rate_hz, unsigned max_octave) noexcept
{
    if (out == nullptr)
        return GYRF_E_INVALID_ARG;
    *out = nullptr;
    if (!std::isfinite(rate_hz) || !(rate_hz > 0.0) || max_octave > 40)
        return GYRF_E_INVALID_ARG;
    return guard_stateless([&] { *out = new gyrf_allan_stream(rate_hz, max_octave); });
}

extern "C" GYRF_API void gyrf_allan_stream_destroy(gyrf_allan_stream *s) noexcept
{
    gyrf::api::destroy_handle<kTagStream>(s);
}

extern "C" GYRF_API gyrf_status gyrf_allan_stream_push(gyrf_allan_stream *s, const double *y, size_t n) noexcept
{
    return guard<kTagStream>(s, [&] {
        if (n > 0)
            require_nonnull(y, "y");
        for (size_t i = 0; i < n; ++i)
            if (!std::isfinite(y[i]))
                core::fail(core::ErrorKind::bad_data, "sample " + std::to_string(i) + " of the block is not finite");
        s->acc.push(y, n);
    });
}

extern "C" GYRF_API gyrf_status gyrf_allan_stream_result(const gyrf_allan_stream *s, double *tau, double *dev,
                                                         double *terms, size_t capacity, size_t *count) noexcept
{
    gyrf_allan_stream *h = const_cast<gyrf_allan_stream *>(s);
    return guard<kTagStream>(h, [&] {
        require_nonnull(count, "count");
        const auto pts = s->acc.result();
        *count = pts.size();
        if (capacity < pts.size())
            return;
        for (std::size_t i = 0; i < pts.size(); ++i) {
            if (tau)
                tau[i] = pts[i].tau;
            if (dev)
                dev[i] = pts[i].dev;
            if (terms)
                terms[i] = pts[i].count;
        }
    });
}

extern "C" GYRF_API gyrf_status gyrf_allan_stream_analyze(const gyrf_allan_stream *s, gyrf_allan *a) noexcept
{
    if (s == nullptr || s->tag != kTagStream)
        return GYRF_E_INVALID_ARG;
    return guard<kTagAllan>(a, [&] {
        a->result = core::analyze_stream(s->acc, a->analysis.settings.level);
    });
}

using gyrf::api::from_name;
using gyrf::api::row_description;
using gyrf::api::row_name;

extern "C" GYRF_API const char *gyrf_allan_stat_name(gyrf_allan_stat stat) noexcept
{
    return row_name(core::find_allan_stat(raw_enum(stat)));
}

extern "C" GYRF_API gyrf_status gyrf_allan_stat_from_name(const char *name, gyrf_allan_stat *stat) noexcept
{
    return from_name(core::find_allan_stat(name), stat, &core::AllanStatInfo::stat);
}

extern "C" GYRF_API const char *gyrf_allan_stat_description(gyrf_allan_stat stat) noexcept
{
    return row_description(core::find_allan_stat(raw_enum(stat)));
}

extern "C" GYRF_API const char *gyrf_noise_term_name(gyrf_noise_term term) noexcept
{
    return row_name(core::find_noise_term(raw_enum(term)));
}
