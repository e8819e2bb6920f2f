/* gyrf.h: umbrella header of libgyrf, modelling and filtering of MEMS gyro
 * random drift. Include this one header to get the whole public C API. */
#ifndef GYRF_H
#define GYRF_H

#include <gyrf/gyrf-version.h>
#include <gyrf/gyrf-common.h>
#include <gyrf/gyrf-ar.h>
#include <gyrf/gyrf-allan.h>
#include <gyrf/gyrf-estimator.h>
#include <gyrf/gyrf-source.h>
#include <gyrf/gyrf-time.h>
#include <gyrf/gyrf-imu.h>
#include <gyrf/gyrf-lot.h>
#include <gyrf/gyrf-recording.h>
#include <gyrf/gyrf-monitor.h>

#endif /* GYRF_H */
