// A streaming drift estimator over several axes: one DriftFilter per axis,
// the time stamps (a gap is bridged by prediction-only steps, or by one
// restart from the stationary prior past the model's prior horizon), and the
// counters gyrf_state reports. Every buffer is sized when the filters are
// built; push_sample and push_block allocate nothing. Not thread-safe; the
// filters hold a reference to the estimator's generator, so it neither copies
// nor moves.
#pragma once

#include "filter/drift_filters.hpp"
#include "filter/methods.hpp"
#include "filter/rng.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace gyrf::core {

class Estimator {
public:
    // models: one per axis, validated by the caller (stationary or forced,
    // var_w > 0, var_v > 0 for a particle method); period_s > 0. Builds the
    // filters with default settings.
    Estimator(const FilterMethodInfo &method, std::vector<DriftModel> models, double period_s);
    Estimator(const Estimator &) = delete;
    Estimator &operator=(const Estimator &) = delete;

    // New settings: the filters are rebuilt with them (a reset). On failure
    // (out of memory) the previous settings and filters stay.
    void configure(const ParticleSettings &particles, const UkfSettings &ukf, std::uint64_t seed);
    // Back to the state after construction with the current settings (the
    // generator reseeded), without rebuilding.
    void reset();

    // One sample per axis at time t_s. Throws Error(bad_data), with nothing
    // changed, for a non-finite value or stamp, a stamp that does not advance
    // by half a period, a jump beyond 2^62 periods, or a gap longer than
    // kMaxPredictionSteps for a model without a prior horizon.
    void push_sample(double t_s, const double *y);
    // n samples per axis, interleaved, at the nominal rate; drift_out (may be
    // null) gets each step's drift estimate. Throws Error(bad_data) for a
    // non-finite value, with nothing changed.
    void push_block(const double *y, std::size_t n, double *drift_out);

    const FilterMethodInfo &method() const { return *method_; }
    std::size_t axes() const { return axes_.size(); }
    std::size_t order() const { return models_.empty() ? 0 : static_cast<std::size_t>(models_.front().dim()); }
    const ParticleSettings &particles() const { return particles_; }
    const UkfSettings &ukf() const { return ukf_; }
    std::uint64_t seed() const { return seed_; }
    std::uint64_t samples() const { return samples_; }
    std::uint64_t gap_steps() const { return gap_steps_; } // missing periods bridged so far
    const DriftFilter &filter(std::size_t axis) const { return *axes_[axis].filter; }
    double last_measurement(std::size_t axis) const { return axes_[axis].last_y; }
    std::uint64_t predicted_steps(std::size_t axis) const { return axes_[axis].predicted_steps; }
    std::uint64_t prior_resets(std::size_t axis) const { return axes_[axis].prior_resets; }

private:
    struct Axis {
        std::unique_ptr<DriftFilter> filter;
        std::uint64_t horizon = kNoPriorHorizon; // prior_horizon of its model
        std::uint64_t predicted_steps = 0, prior_resets = 0;
        double last_y = 0.0;
    };
    std::vector<Axis> build(const ParticleSettings &particles, const UkfSettings &ukf, Rng &rng) const;

    const FilterMethodInfo *method_;
    std::vector<DriftModel> models_;
    double period_;
    ParticleSettings particles_;
    UkfSettings ukf_;
    std::uint64_t seed_ = 1;
    Rng rng_;
    std::vector<Axis> axes_;
    bool started_ = false;
    double t_last_ = 0.0;
    std::uint64_t samples_ = 0, gap_steps_ = 0;
};

} // namespace gyrf::core
