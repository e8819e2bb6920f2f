// A recording characterised through the library's gyrf_imu (gyrf-imu.h):
// the tool's part is only what the command line adds -- which unit each
// column is in (--units, a bag's own units), the rate the options resolve,
// and messages naming the file, the column and the source line.
#pragma once

#include "input.hpp"

#include <gyrf/gyrf.h>

#include <string>
#include <vector>

namespace gyrf_tool {

// One axis's result with its per-tau arrays (SI).
struct AxisView {
    gyrf_imu_axis a{};
    std::vector<double> tau, dev, lo, hi, edf, model, simulated;
};

// An owning gyrf_imu handle; failures are CommandErrors with its message.
class ImuCharacterisation {
public:
    struct Settings {
        gyrf_imu_choice choice = GYRF_IMU_WORST;
        double inflate = 1.0;
        std::uint64_t seed = 1;
        bool closed_loop = true;
    };
    // The record: rate (Hz, resolved by the caller), sensor_rate (--rate; 0
    // not given) and the recording's stamps; file names it; topic: a bag's.
    ImuCharacterisation(const Settings &settings, const Recording &rec, double rate, double sensor_rate,
                        const std::string &file, const std::string &topic);
    ~ImuCharacterisation();
    ImuCharacterisation(const ImuCharacterisation &) = delete;
    ImuCharacterisation &operator=(const ImuCharacterisation &) = delete;

    // Adds series (unit "deg/s", "rad/s" or "m/s^2"); an Allan failure is a
    // CommandError naming file, column and source line.
    void add(const Series &series, const std::string &unit);

    std::vector<AxisView> axes() const;
    gyrf_imu_value chosen(gyrf_imu_sensor sensor, gyrf_imu_term term, gyrf_imu_choice choice) const;
    std::vector<std::string> warnings() const;
    // The text of format `name` (gyrf_imu_format_name).
    std::string write(const char *name) const;
    // The report page (gyrf_imu_report); title "" for the library's.
    std::string report(const std::string &title) const;
    const gyrf_imu *handle() const { return h_; }

private:
    gyrf_imu *h_ = nullptr;
    std::string file_;
};

// The unit of a column: a bag's accelerometer channels are m/s^2; a gyro
// column takes --units when given (not "none"), else its source's unit.
std::string axis_unit(const Series &series, const std::string &units_option);

} // namespace gyrf_tool
