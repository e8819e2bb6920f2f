gyrf(1)

# NAME

gyrf - model, filter and characterise the random drift of MEMS gyroscopes

# SYNOPSIS

*gyrf* [*--help*] [*--version*] _COMMAND_ [_OPTIONS_]

*gyrf demo* [_FILE_] [*--out* _DIR_] [*--json*]

*gyrf paper* [*--runs* _N_] [*--json*]

*gyrf identify* _FILE_ [_OPTIONS_]

*gyrf allan* _FILE_ [_OPTIONS_]

*gyrf filter* _FILE_ [_OPTIONS_]

*gyrf imu* _FILE_|_BAG_ [_OPTIONS_]

*gyrf batch* _DIR_|_LIST_... *--out* _FILE_ [_OPTIONS_]

*gyrf simulate* [_OPTIONS_]

*gyrf mc* [_OPTIONS_]

*gyrf devices* [*--sysfs* _DIR_] [*--json*]

*gyrf record* _SOURCE_ *--out* _FILE_ [*--duration* _T_]

*gyrf live* _SOURCE_ [*--method* _M_] [_OPTIONS_]

*gyrf monitor* _SOURCE_ *--baseline* _FILE_ [*--json*] [*--fast*] [_OPTIONS_]

*gyrf info* _FILE_ [*--topic* _T_] [*--json*]

# DESCRIPTION

*gyrf* is the command-line front end of libgyrf. It identifies an
autoregressive (AR) model of a static gyro recording, estimates the drift with
the exact Kalman filter (KF), an unscented Kalman filter (UKF), a particle
filter (PF), a regularized particle filter (RPF) or a particle filter with the
locally optimal proposal (OPF), and characterises the noise by Allan analysis
(IEEE Std 952 terms Q, N, B, K, R).

*gyrf --help* and *gyrf* _COMMAND_ *--help* list the options; *gyrf --version*
prints the version.

# INPUT FILES

A recording is CSV, TSV, semicolon- or whitespace-separated text; lines
starting with *#* are comments; a header row names the columns; a *key,value*
preamble before it is read (*Fs,100*, or *Fs 100* in a whitespace file, gives
the rate in Hz); a row may end in its separator. Files ending in *.gz* (any
gzip data) are read directly; *-* reads standard input. A file with a binary
byte in its first 64 KiB is refused as of an unknown format. Every error names
the file and the line (or offset). The library reads the file
(gyrf-recording.h), as it does for the Python binding and for a C program.

A recording may also be a ROS bag, read with no ROS installation: an MCAP
file (chunks uncompressed, zstd or lz4), a ROS 1 bag (format 2.0; chunks
uncompressed, bz2 or lz4), a ROS 2 SQLite *.db3* or a ROS 2 bag folder
(*metadata.yaml* with its files). The messages are *sensor_msgs/Imu*,
*geometry_msgs/Vector3Stamped*, or any type holding them, decoded through the
definition the bag embeds. Its channels are *gyro_x*, *gyro_y*, *gyro_z*
(rad/s) and, when the type has them, *accel_x*, *accel_y*, *accel_z* (m/s^2);
the header stamps are the time column. Errors name the file and the offset or
the message. A PX4 ULog (*.ulg*) is read the same way: its topics are the IMU
topics of the log, *sensor_combined* (the default), *sensor_gyro/N*,
*sensor_accel/N*, *vehicle_imu/N*, *sensor_gyro_fifo/N*, *sensor_accel_fifo/N*
(raw FIFO samples unpacked) and *sensor_imu_fifo/N* (the two FIFOs paired); a
dropout is a gap of known length. An ArduPilot DataFlash log (*.bin*) likewise:
*IMU* (the default), *IMU/N* (older logs: *IMU2*, *IMU3*), the raw *GYR/N* and
*ACC/N*, *GYR+ACC/N* (the two paired) and the batch sampler's *ISB_GYR/N* and
*ISB_ACC/N* (bursts of raw samples). *gyrf info* gives each topic's device id.
See docs/bags.md.

*gyrf monitor* checks a running IMU (a live source, a bag or flight log with
*--topic*, or a recording replayed) against the parameter file *gyrf imu*
wrote (*--baseline* imu_params.json): per window of data (*--window*, 1 s) a
status line with each axis's N, B and K verdicts (consistent, degraded by a
factor, or not yet decidable with the data it still needs), an event line per
verdict change or fault (stuck output, saturation, bias step, a stopped time
line), *--json* for JSON lines. *--false-alarms* sets the rate per hour of
data (0.01), *--horizon* the tests' sliding horizon (3600 s). Exit status 0
consistent or undecided, 3 a term degraded, 4 a fault. See docs/monitor.md.

Options shared by *identify*, *allan* and *filter*:

*--topic* _T_
	The bag topic to read. Default: the only *sensor_msgs/Imu* topic, else
	the only topic holding an IMU reading; several or none is an error
	listing the topics with their types and message counts.

*--field* _PATH_
	In a vendor message type, the gyro vector's field (e.g.
	*imu.angular_velocity*); its sibling *linear_acceleration* is the
	accelerometer. Default: found by name.

*--accel-column* _NAME_|_INDEX_[,...]
	Accelerometer column(s) of a text recording, analysed after the
	*--column* ones, in m/s^2 after *--accel-scale* _S_ (e.g. *9.80665* for
	g). Allan analysis gives their IEEE Std 1293 terms: velocity random walk
	(m/s/sqrt(h)), bias instability (m/s^2, and micro-g), acceleration
	random walk (m/s^2/sqrt(h)).

*--rate* _HZ_
	Sample rate. Default: the time stamps (*--time-column*), else the
	file's *Fs* preamble.

*--column* _NAME_|_INDEX_[,...]
	The data column(s), by 0-based index or header name. Several columns
	(*gx,gy,gz*) are processed one after the other and the output is
	labelled per axis. Default: the first numeric column.

*--time-column* _NAME_|_INDEX_
	Time stamps in seconds. The rate and the gaps come from a sample grid
	fitted to the stamps: bursts of host stamps are not gaps, a hole after
	which every sample is late is one. Gaps are counted and reported on
	stderr (*filter* bridges them with prediction-only steps, or, for a
	gap longer than the model's memory, a restart from its stationary
	prior; *identify* and
	*allan* treat the samples as evenly spaced). Stamps going back, or not
	following one rate, are an error naming the line.

*--scale* _S_
	Multiply every value, e.g. *0.05* or *1/131* (MPU6050 counts to deg/s).

*--plot* _FILE_
	Write a plot; the format comes from the extension: *.png*, *.svg* or
	*.pdf* (PLplot, cairo). Only when built with PLplot.

*--json*
	Print one JSON object (see docs/cli.md for every schema).

# COMMANDS

## demo

The whole method on the bundled MPU6050 recording (or _FILE_): identification
(mean removal, Hampel outliers, ADF, AR order by BIC over 1..4, exact ML split
of process and measurement noise), the five filters over the whole record, the
Allan noise terms of the raw and of each filtered output; plots *identify.png*,
*filter.png* and *allan.png* in *--out* _DIR_ (default *gyrf-demo*).

*--column* _C_, *--scale* _S_, *--units deg/s|rad/s|none*: for the bundled file
*gx*, *1/131* and deg/s (N in deg/sqrt(h), B in deg/h); for _FILE_ the first
numeric column, 1 and none (the input's own unit) unless given. *--rate* _HZ_,
*--particles* _N_ (default 200), *--seed* _S_, *--no-plots*, *--json*,
*--quiet*.

Example: *gyrf demo --out /tmp/plots*

## paper

The method paper's experiment: AR(2) drift *z_k = 0.5235 z_{k-1} - 0.2411
z_{k-2} + w_k* observed as *y_k = z_k + v_k*, 10 Hz, 5000 samples per run,
a fresh realisation per run. Table 1: RMSE of PF and RPF at N = 50, 100, 200
(plus KF, UKF and OPF rows); Table 2: Allan Q, N, B of the raw series and of
each filter's output, averaged over the runs; the paper's printed values
beside ours, labelled.

*--runs* _N_ (default 100), *--n* _N_ (default 5000), *--q* _VAR_W_ (default
45), *--r* _VAR_V_ (default 0.3), *--seed* _S_, *--json*, *--quiet*.

Example: *gyrf paper --runs 100 --json > paper.json*

## identify

Pre-treatment (*--detrend none|mean|linear*, *--outliers
off|flag|replace|reject* with *--outlier-threshold* _T_ robust sd and
*--outlier-window* _H_ samples), ADF and Jarque-Bera tests, AR estimation
(*--method yw|burg|ls|ml*), order fixed (*--order* _P_) or selected
(*--max-order* _P_, *--criterion aic|bic*), Ljung-Box test of the residuals
(*--lb-lags* _H_), characteristic roots, companion state-space form. *--plot*
draws the residual autocorrelation with its white-noise bounds and the roots.
*--units deg/s|rad/s|none* labels var(w) and var(v). One line on stderr says
what is identified (unless *--quiet*); an order at the search limit and
residuals failing Ljung-Box (p < 0.05) are warnings on stderr and the JSON
flags *order_at_limit* and *residuals_white*.

Example: *gyrf identify data.csv.gz --column gx,gy,gz --scale 1/131 --method ml*

## allan

Allan-family deviation (*--stat oadev|adev|mdev|hdev|ohdev|tdev|totdev|mtotdev*) of a
rate (*--input rate*, default) or angle (*--input angle*) series at *--taus
octave|decade|all*, _N_ points per decade, or explicit taus *t1,t2,...* in
seconds; the sets stop at T/10 of the record (as Stable32), *--tail* shows the
longer taus up to the statistic's limit (their EDF falls to a few units; no term
ever rests on a tau with EDF below 5); each statistic's terms use its own
response (MDEV, HDEV, TDEV, TOTDEV: NIST SP 1065; none are read from MTOTDEV, whose bias is not corrected); the noise type at each
tau by its navigation name for a rate input (angle random walk, bias
instability, rate random walk, quantization), by the time-and-frequency name
(white FM, flicker FM, ...) for an angle input or *--noise-names tf*; chi-squared confidence intervals at *--ci* _LEVEL_ (default 0.683) with
Greenhall's EDF and per-tau noise identification; IEEE 952 noise terms by a
weighted least-squares fit that follows the curve (a term the record does not
resolve is shown as an upper bound, "K < 99") and by slope lines, in the units of
*--units deg/s|rad/s* (Q deg, N deg/sqrt(h), B deg/h, K deg/h/sqrt(h), R
deg/h^2); the datasheet bias instability (floor of the curve / 0.664, with its
tau); and how well the fitted curve follows the data (median and worst ratio,
chi^2/dof). *--csv* prints tau,dev,ci_low,ci_high,edf,count. *--plot* draws the
deviation, its band, the whole fitted curve and the asymptotes of the resolved
terms with their values.

Example: *gyrf allan data.csv.gz --column gx --scale 1/131 --units deg/s --plot allan.png*

## filter

Drift estimate of a recording, one CSV row per sample: *t,measurement,estimate,std*
(several axes: *t,gx_measurement,gx_estimate,gx_std,...*). *--method
kf|ukf|pf|rpf|opf* (default rpf); the model is identified from the file by
exact ML (order by BIC up to 4) on its first *--identify-samples* _N_ samples
(default 1048576, 0 = all; said on stderr when the record is longer) unless
*--ar a1,a2,...* *--q* _VAR_W_ *--r* _VAR_V_ give it; *--particles* _N_, *--seed* _S_, *--resampler
systematic|stratified|multinomial|residual*, *--ess-threshold* _F_;
*--detrend mean|none*; *--quiet*. *--plot* draws measurement, estimate and the
+-2 sigma band. Particle methods print on stderr how many steps the cloud
collapsed (its std is then reported at the model's posterior floor, never 0) and
how many the collapse guard drew from the locally optimal proposal (while var(v) <
var(w)); *--no-collapse-guard* runs the textbook SIR proposal instead. The JSON
carries both counters per axis.

*--model-from allan* runs the estimator on the model of the Allan terms instead
(gyrf_model_from_noise: white measurement noise from N, the bias a random walk
from K, its upper bound when the record does not resolve K, plus a first-order
Gauss-Markov state for the flicker part from B with its time constant from the
tau of the Allan floor); *--model-from ar* (default) is the AR model above. The
JSON's *model* says which (*from*: *ar* or *allan*) with its parameters.

Example: *gyrf filter data.csv --column gx --method rpf --particles 500 --plot f.svg*

## imu

The noise parameters an estimator asks for, from a static recording of all six
axes (a bag: gyro and accelerometer of its IMU topic; a text file: *--column*
gyro axes in *--units deg/s|rad/s*, *--accel-column* accelerometer axes in
m/s^2 after *--accel-scale*), or of the gyro axes alone. Per axis: the
overlapping Allan deviation at octave taus, the weighted IEEE 952 fit, the noise
density N and random walk K in SI with their 68 % intervals (a term the record
does not resolve: its upper bound, said so), the bias instability (Allan floor /
0.664; reported, never written into a random-walk field), a verdict on the
record (long enough, or how many hours would bring K's interval under +-20 %),
and a closed-loop check: a record simulated from the fitted terms at the data's
rate and length, its deviation compared with the measured one (median relative
difference and worst ratio; a poor agreement is a warning, exit status 0).
Files in *--out* _DIR_ (default .), *--format kalibr* (imu.yaml), *openvins*
(kalibr_imu_chain.yaml), *vins* (vins_imu.yaml: per-sample values), *matlab*
(imu_params.m: gyroparams, accelparams, imuSensor), *json* (imu_params.json),
*orbslam3* (orbslam3_imu.yaml: IMU.NoiseGyro ... IMU.Frequency, to merge into the
settings file), *basalt* (basalt_imu.json: per-axis noise and bias std), *px4*
(px4_ekf2.params: EKF2_GYR_NOISE, EKF2_ACC_NOISE, EKF2_GYR_B_NOISE, EKF2_ACC_B_NOISE
for QGroundControl, at EKF2_PREDICT_US, the log's when it has one), *ardupilot*
(ardupilot_ek3.parm: EK3_GYRO_P_NSE, EK3_ACC_P_NSE, EK3_GBIAS_P_NSE, EK3_ABIAS_P_NSE
at EKF3's 12.5 ms step; each value beside the firmware default, a warning where far
below it) or *all* (default). Single-valued fields take the worst axis or the mean
(*--choose worst|mean*, default worst); *--inflate* _X_ multiplies every written
value, both recorded as comments in each file. With time stamps and *--rate* _HZ_
(the sensor's output rate), a record whose stamps show a lower rate is warned
about as decimated, with the factor its noise densities are inflated by; gaps
and stamps that went back are warned about too. *--plot* draws a panel per
sensor in its own unit: x, y, z in red, green, blue, each axis's curve solid with
its band, the fitted model dashed, the simulated curve dotted, N and K marked at
tau = 1 s and 3 s. *--report* _FILE_.html writes one self-contained page (the
plots, per axis the terms with intervals and verdicts, the warnings, every
parameter file ready to copy; docs/reports.md). *--out* is made when it does not
exist. *--json* prints
the summary on stdout; *--seed* _S_ seeds the simulation; *--quiet*.
Conventions, sources and worked examples: docs/imu-params.md.

Example: *gyrf imu run1.mcap --out calib/ --plot calib/allan.png*

## batch

A lot of recordings characterised in one table: *gyrf batch* _DIR_|_LIST_...
*--out* _FILE_.csv|_FILE_.json. A directory gives every recording below it (a
ROS 2 bag folder counts as one), a list file one path per line (- for stdin).
Per unit and axis, the analysis of *imu* without its closed loop: N, the bias
instability, the B coefficient and K in SI units with their 68 % intervals
or upper bounds, the fit's goodness, the record's length and the hours K's
+-20 % needs. *--jobs* _N_ units at a time (default: the cores), each in a
child process of its own: a recording that crashes its reader is that unit's
failed row. Every finished unit goes to _FILE_.journal at once; after a kill,
a crash or Ctrl-C (exit status 130) the same command goes on where it stopped
and recomputes none of them (*--retry-failed* runs the failed ones again).
A unit still running after *--unit-timeout* _S_ seconds (default 600; 0: no
limit) is stopped and becomes a failed row. The journal is locked: a second
batch on the same *--out* stops at once. Text cells that a spreadsheet would
evaluate (led by = + - @, tab or CR) are written with a leading apostrophe.
*--limits* _limits.yaml_ judges each axis (pass, marginal, fail, with the
reason); the lot summary (_FILE_.lot.json, or *--summary*) gives per axis and
term the median and the robust spread of log10 values, and the outliers beyond
*--k* _K_ spreads (default: the limits' k_sigma, else 4); the lot plot (_FILE_.lot.png, or *--plot*
_FILE_|none) draws every unit's Allan curve with the limits, the outliers named
at their ends. The statistics are grouped by sensor axis: a channel named for
its axis (gyro_x, gx_dps, GyX) is that axis, so bags and text files meet;
*--axis-map* _NAME_=_AXIS_,... (x, y, z, or none: a group of its own) says it
where the name does not. *--report* _FILE_.html writes one self-contained page
(the lot plot, a table of the units that sorts by a click, the lot statistics,
each unit's curves and terms a click away; docs/reports.md). The input options
(*--column*, *--units*, *--scale*, *--accel-column*, *--accel-scale*,
*--time-column*, *--rate*, *--topic*, *--field*) apply to every unit; a bag
always gives its IMU. Exit status: the number of failed units (100 for 100 or
more); a usage error stops before any unit runs (status 2, with a message).
Columns, the limits file and the outlier rule: docs/fleet.md.

Example: *gyrf batch lot/ --out lot.csv --units rad/s --column gx,gy,gz --limits limits.yaml --jobs 8*

## simulate

CSV *t,truth,measurement* of an AR drift in white noise: *--ar a1,a2,...*,
*--q* _VAR_W_, *--r* _VAR_V_, *--n* _N_, *--rate* _HZ_, *--seed* _S_.

Example: *gyrf simulate --q 45 --r 0.3 --n 5000 > sim.csv*

## mc

Monte Carlo RMSE (the paper's eq. 14) of the estimators: *--ar*, *--q*,
*--r*, *--n*, *--runs*, *--particles 50,100,200*, *--methods
kf,ukf,pf,rpf,opf*, *--rate*, *--seed*, *--same-data* (one sequence, filters
reseeded), *--no-collapse-guard* (the textbook SIR and RPF, as the paper ran
them), *--json*, *--quiet*. Runs use every core.

Example: *gyrf mc --runs 100 --json*

## devices

Lists the IIO gyros the kernel exposes (devices with *in_anglvel_\** channels):
id, driver name, axes, sampling frequency, the source to open it by (its name,
or its number when the name is too long to open by or not unique) and the
available rates. *--sysfs* _DIR_ (default /sys/bus/iio/devices; a folder given
that does not exist is an error, the default one missing means no IIO driver),
*--json*.

Example: *gyrf devices*

## record

Records _SOURCE_ to *--out* _FILE_ (CSV with an *Fs* preamble and a header;
*.gz* compresses) for *--duration* _T_ (*2h*, *30m*, *90s*, seconds; default
1h) of wall-clock time (a replayed file: of its own time line). SIGINT (Ctrl-C)
or SIGTERM ends it cleanly: the file is complete and valid. A compressed file
is flushed at least every second, so a killed recorder loses at most the last
second. A live source that sends nothing for *--no-data-timeout* _T_ (default
10s) ends the command with exit 1 and that reason. *--quiet*.

_SOURCE_ is *iio:*_NAME_|_N_[*?rate=*_HZ_*&buffer=*_N_*&sysfs=*_DIR_*&dev=*_DIR_],
*serial:*_PATH_*?baud=*_B_*&proto=witmotion|vectornav|ascii*[*&rate=*_HZ_] (ascii:
*&sep=comma|tab|space|semicolon&cols=*_X,Y,Z_), or a recording replayed at its
own rate. Serial samples get one time stamp each: the last of a read at its
arrival, the ones before it a period apart (*rate=*, else the rate measured
from the arrivals), spread evenly since the previous stamp where that would
overlap it; the recording reads back with *--time-column t*. A replayed file is read as every command reads it: *--column*,
*--time-column*, *--scale*, *--rate* (default: its *Fs* preamble, else its time
stamps); without *--column* a gyrf recording (header *t* and one column per
axis) replays whole with its stamps, so recording it reproduces it, any other
file gives its first numeric column, under its own name.

Example: *gyrf record iio:mpu6050?rate=200 --duration 2h --out still.csv.gz*

## live

Filters _SOURCE_'s drift as it arrives; CSV *t,measurement0,estimate0,std0,...*
on stdout. The model is *--ar* _a1,a2,..._ *--q* _VAR_W_ *--r* _VAR_V_, or
identified (exact ML, order by BIC up to 4) on the first *--calibrate* _T_
(default 30s, keep the gyro still). *--method kf|ukf|pf|rpf|opf*,
*--particles* _N_, *--seed* _S_, *--every* _N_ (print every N-th sample),
*--fast* (replay a file without waiting), *--column*, *--time-column*,
*--scale*, *--rate* for a replayed file (as *record*), *--no-data-timeout*
(as *record*), *--quiet*. A source of unknown rate (serial without *rate=*)
takes the rate measured on the calibration; with *--ar* it needs *rate=*.
SIGINT or SIGTERM ends it cleanly (exit 0), from the calibration on. A sample
whose time stamp is not after the previous one is left out of the filter
(its row has an empty estimate), said when it happens and counted at the end.

Example: *gyrf live "serial:/dev/ttyUSB0?baud=115200&proto=witmotion" --method rpf --every 10*

## monitor

Checks _SOURCE_ (a live source, a bag or flight log by its path with
*--topic* _T_, or a recording replayed) against *--baseline* _FILE_, the JSON
parameter file *gyrf imu* wrote. *--sensor gyroscope|accelerometer|all*
(default gyroscope) picks the baseline's axes; a recording's columns are the
axes' names unless *--column* says otherwise; *--units rad/s|deg/s* is the
source's gyro unit. After each window of data (*--window* _S_, default 1) a
status line: per axis each tested term's verdict (*ok*, *DEGRADED x*_factor_,
or *?* with the data a verdict still needs) and the window's faults; an
*event* line per verdict change and per fault (stuck, saturation, bias-step,
time-stopped, motion). *--json* prints JSON lines instead (a window object
with each term's verdict, estimate, 95 % interval, factor and
decidable_in_s; an event object). *--false-alarms* _R_ (per hour of data, per
term and axis; default 0.01), *--horizon* _S_ (the sliding horizon; default
3600), *--fast* (replay without waiting), *--column*, *--time-column*,
*--scale*, *--rate* for a replayed file and *--no-data-timeout* (as
*record*), *--quiet* (no summary on stderr). Exit status 0 when every term is
consistent or undecided, 3 when a term degraded, 4 after a fault. See
docs/monitor.md.

Example: *gyrf monitor iio:bmi160 --baseline imu_params.json --json*

## info

What a recording holds. A bag: its format, its topics with their types and
message counts, and for each topic holding an IMU reading its rate from the
stamps, its span, the gaps (count, samples missing, largest), the stamps that
went back or repeated, and its channels with their units. A text file: its
columns, rows and *Fs*. *--topic* limits a bag to one topic; *--json* prints
one object.

Example: *gyrf info run1.mcap*

# PROGRESS

Runs longer than a second draw a progress bar on stderr when stderr is a
terminal; never in pipes or with *--quiet*.

# EXIT STATUS

*0* success; *2* bad input or usage (missing file, bad column, a non-numeric
cell, empty input, conflicting options: the message names the file and line);
*1* any other failure. *gyrf monitor*: *3* a term degraded, *4* a fault.

# FILES

_<prefix>_/share/gyrf/mpu6050-imucal-7min.csv.gz
	The bundled recording (MIT licence, see README.md beside it).

# SEE ALSO

libgyrf's guides in _<prefix>_/share/doc/libgyrf: method.md, identify.md,
allan.md, estimators.md, cli.md, paper.md, bindings.md, imu-params.md,
monitor.md.
