#include "sensor_axis.hpp"

#include <array>
#include <cctype>

namespace gyrf::core::imu {

namespace {

// Prefixes that say which sensor a word is about, lower case, as drivers and
// loggers name their fields: ROS sensor_msgs/Imu's angular_velocity and
// linear_acceleration (their words "velocity", "acceleration" with the axis
// its own word), MAVLink's xgyro / xacc, MPU-6050 sketches' GyX / AcX, and
// the short gx / ax / wx of bench CSVs.
constexpr std::array<std::string_view, 8> kGyroPrefixes = {"g", "gy", "gyr", "gyro", "w", "omega", "rate", "angvel"};
constexpr std::array<std::string_view, 7> kAccelPrefixes = {"a", "ac", "acc", "accel", "f", "acceleration", "linacc"};

bool is_prefix_of_sensor(std::string_view word, bool accelerometer)
{
    if (accelerometer) {
        for (std::string_view p : kAccelPrefixes)
            if (word == p)
                return true;
    } else {
        for (std::string_view p : kGyroPrefixes)
            if (word == p)
                return true;
    }
    return false;
}

int letter_axis(char c) { return c == 'x' ? 0 : c == 'y' ? 1 : c == 'z' ? 2 : -1; }

// The axis one lower-case word names, or -1.
int word_axis(std::string_view w, bool accelerometer)
{
    if (w.empty())
        return -1;
    if (w.size() == 1)
        return letter_axis(w[0]);
    const int last = letter_axis(w.back()), first = letter_axis(w.front());
    if (last >= 0 && is_prefix_of_sensor(w.substr(0, w.size() - 1), accelerometer))
        return last;
    if (first >= 0 && is_prefix_of_sensor(w.substr(1), accelerometer))
        return first;
    return -1;
}

} // namespace

int sensor_axis_of_name(std::string_view name, bool accelerometer)
{
    // A letter standing alone ("gyro_x", "GyX") outranks one inside a word
    // ("gx"): in "GyX" the word "gy" is the sensor's prefix, not the y axis.
    int alone = -1, in_word = -1;
    bool ambiguous_alone = false, ambiguous_in_word = false;
    // The current word, lower case; a word longer than the longest prefix
    // and its letter names nothing, so 16 characters hold every one that can.
    char buf[16];
    std::size_t len = 0, full = 0; // kept, and the word's whole length
    auto end_word = [&] {
        const std::string_view word(buf, len);
        const int a = full == len ? word_axis(word, accelerometer) : -1;
        if (a >= 0) {
            int &slot = word.size() == 1 ? alone : in_word;
            bool &clash = word.size() == 1 ? ambiguous_alone : ambiguous_in_word;
            clash = clash || (slot >= 0 && slot != a);
            slot = a;
        }
        len = full = 0;
    };
    for (std::size_t i = 0; i < name.size(); ++i) {
        const auto c = static_cast<unsigned char>(name[i]);
        if (!std::isalnum(c)) {
            end_word();
            continue;
        }
        // A lower-to-upper change starts a new word: "gyroX" is "gyro", "x".
        if (std::isupper(c) && i > 0 && std::islower(static_cast<unsigned char>(name[i - 1])))
            end_word();
        if (len < sizeof buf)
            buf[len++] = static_cast<char>(std::tolower(c));
        ++full;
    }
    end_word();
    if (alone >= 0)
        return ambiguous_alone ? -1 : alone;
    return ambiguous_in_word ? -1 : in_word;
}

} // namespace gyrf::core::imu
