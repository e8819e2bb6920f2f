// The IMU samples of an ArduPilot DataFlash log (dataflash.hpp), message by
// message and instance by instance, as the channels the bag readers give
// (gyro_x..z rad/s, accel_x..z m/s^2) with stamps in ns:
//   IMU, IMU/N     GyrX..Z and AccX..Z at TimeUS, one message per IMU and
//                  loop (instance N by the I column; logs before 4.0 name
//                  the second and third IMU IMU2 and IMU3);
//   GYR, GYR/N     the raw gyro samples (INS_RAW_LOG_OPT, LOG_BITMASK's
//                  IMU_RAW) at SampleUS; older logs name them GYR1..GYR3;
//   ACC, ACC/N     the raw accelerometer samples, likewise;
//   GYR+ACC, /N    GYR and ACC of one IMU paired sample by sample: offered
//                  when both hold the same number of samples, read only when
//                  each pair's stamps agree within half a sample period;
//   ISB_GYR, /N    the batch sampler's raw blocks (ISBH then ISBD: INS_LOG_BAT_*):
//   ISB_ACC, /N    each ISBH starts a batch of smp_cnt samples of one sensor
//                  (type 0 accelerometer, 1 gyro) from SampleUS at smp_rate;
//                  its ISBD carry 32 samples each, int16 / mul, the block
//                  seqno'th of the batch (AP_InertialSensor's
//                  BatchSampler::Write_ISBH/Write_ISBD; pymavlink's
//                  tools/isb_extract.py stamps sample i at SampleUS + i * 1e6 /
//                  smp_rate). The sampler logs one sensor's batch at a time,
//                  so a topic is bursts with gaps between them.
// Topic names: the message's name for instance 0 and "NAME/N" for instance N;
// "NAME/0", and IMU2/IMU3 and GYR1..3/ACC1..3 for their instances, are
// accepted too. Device ids: the INS_GYR_ID, INS_GYR2_ID, ... and INS_ACC_ID,
// ... parameters of the instance (0 when the log has none).
#pragma once

#include "bag/dataflash.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace gyrf::core::bag {

enum class DataflashImuKind { imu, gyr, acc, pair, isb_gyro, isb_accel };

struct DataflashImuTopic {
    std::string name;  // "IMU", "GYR/1", "ISB_GYR"
    DataflashImuKind kind = DataflashImuKind::imu;
    int instance = 0;
    const DataflashFormat *format = nullptr;       // IMU, IMU2, GYR, GYR1, ISBD ...
    const DataflashFormat *accel_format = nullptr; // the ACC half of a pair
    bool by_column = false; // the instance is the I column (else the message's name)
    bool gyro = false, accel = false;
    std::uint64_t samples = 0;
    std::uint64_t first_us = 0, last_us = 0; // the samples' stamps
    std::uint32_t device_id = 0;
    double rate_hz = 0.0; // (samples - 1) / span; a batch topic: its batches' smp_rate
};

// Every IMU topic of the log: IMU instances, then GYR, ACC, their pairs, the
// batch sampler's.
std::vector<DataflashImuTopic> dataflash_imu_topics(const DataflashLog &log);

// The topic called name, or Error(invalid_argument) listing the log's IMU topics.
const DataflashImuTopic &find_dataflash_imu_topic(const std::vector<DataflashImuTopic> &topics,
                                                  const std::string &name, const std::string &file);

// The topic's samples, all at once: t_ns[i]; gyro[3i..] (zeros for an
// accelerometer-only topic); accel[3i..] (zeros for a gyro-only one).
// notes gets what the reading found (batch blocks without their ISBH or
// past their batch's end, skipped). Throws Error(bad_data) naming the file
// and the message's offset for a batch header with mul or smp_rate 0, and
// for a pair whose stamps part.
void read_dataflash_imu(const DataflashLog &log, const DataflashImuTopic &topic, const std::string &file,
                        std::vector<std::int64_t> &t_ns, std::vector<double> &gyro, std::vector<double> &accel,
                        std::vector<std::string> &notes);

} // namespace gyrf::core::bag
