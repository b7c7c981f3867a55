// motion_config.h: the experiment's [motion] table, read into a tracking::MotionSource (ground truth).
//
// Keys of [motion] (name, type, default, meaning; units in the names). Keys of another kind are
// unknown keys (an error), so a misplaced key never goes unnoticed.
//   kind                string  "constant_turn"  constant_turn | sinusoid | min_jerk | random | tremor
//                                                | trace
//   axis                string  "yaw"            yaw | pitch | roll: the world axis (constant_turn,
//                                                sinusoid, min_jerk)
//  kind = "constant_turn"
//   speed_deg_s         number  100              angular speed, deg/s, in [-1e5, 1e5]
//  kind = "sinusoid"
//   amplitude_deg       number  20               peak angle, deg, in [0, 180]
//   frequency_hz        number  0.5              Hz, in [0, 1000]
//   phase_deg           number  0                phase at t = 0, deg
//  kind = "min_jerk"     (minimum-jerk turns; each peaks at peak_speed_deg_s = 1.875·amplitude/duration)
//   amplitude_deg       number  60               size of each turn (alternating ±amplitude/2), deg, (0, 360]
//   peak_speed_deg_s    number  300              every turn's peak speed, deg/s, (0, 1e5]
//   dwell_ms            number  300              still time after each turn, ms, >= 0
//   random_targets      bool    false            seeded random targets in ±amplitude/2 instead
//  kind = "random"       (band-limited random motion: sums of seeded sinusoids per axis)
//   yaw_rms_deg         number  15               RMS angle about +Y, deg, in [0, 180]
//   pitch_rms_deg       number  8                RMS angle about +X, deg, in [0, 180]
//   roll_rms_deg        number  3                RMS angle about +Z, deg, in [0, 180]
//   min_frequency_hz    number  0.05             band, Hz, > 0
//   max_frequency_hz    number  2                band, Hz, >= min_frequency_hz
//   components          int     16               sinusoids per axis, [1, 1000]
//  kind = "tremor"       (standing still: slow sway plus physiological tremor, per axis)
//   sway_rms_deg            number 0.3           deg, in [0, 30]
//   sway_max_frequency_hz   number 0.5           sway band is [0.05, this] Hz
//   tremor_rms_deg          number 0.05          deg, in [0, 30]
//   tremor_min_frequency_hz number 8             Hz
//   tremor_max_frequency_hz number 12            Hz
//   components              int    8             sinusoids per band and axis, [1, 1000]
//  kind = "trace"        (a recorded trace as ground truth, tracking/traces/pose_history.h)
//   format              string  (required)       nasrabadi | libsurvive | euroc | generic | mtpsim
//   path                string  (required)       the file (euroc: or its mav0 folder), relative to this
//                                                config file's folder; gzip is recognised by content
//   interpolation       string  "slerp"          slerp | squad
//   extrapolation       string  "hold"           hold | constant_velocity (beyond the last sample)
//   start_s             number  0                trace time (s after its first sample) put at run t = 0
//   end_s               number  (none)           trace time (s after its first sample) after which
//                                                nothing is used, checked or kept (trims the trace)
//   on_too_short        string  "error"          error | hold: the trace ends before the run does
//   axes                string  "x,y,z"          our x,y,z from the file's axes, e.g. "x,z,-y" for a
//                                                z-up world (libsurvive, euroc, generic)
//   device              string  ""               libsurvive: device codename; "" = the only one with data
//   validation and repairs (each counted and reported in summary.json under motion.validation):
//   on_non_finite       string  "error"          error | drop: rows with NaN or infinity
//   on_time_backwards   string  "error"          error | drop: rows whose time goes backwards
//   on_time_repeat      string  "error"          error | drop: rows repeating the previous time (first kept)
//   on_non_unit         string  "error"          error | normalize: | |q| − 1 | > unit_tolerance
//   unit_tolerance      number  0.001            (0, 1)
//   on_sign_flip        string  "error"          error | fix: q·q_prev < 0 (negated to continue)
//   max_gap_ms          number  250              longest interval, ms; 0 = no check
//   on_gap              string  "error"          error | hold: keep, hold the pose across the gap
//   max_speed_deg_s     number  2000             implausible angular speed (over max(dt, 5 ms)); 0 = off
//   max_speed_m_s       number  20               implausible linear speed; 0 = off
//   on_jump             string  "error"          error | hold: keep, hold the pose across the jump
//  [motion.generic]      (format = "generic" only; tracking/traces/trace_generic.h)
//   layout              string  "delimited"      delimited | json (array, records_key, or JSON Lines)
//   delimiter           string  ","              one character; "whitespace" for runs of blanks; "tab"
//   skip_lines          int     0                lines before the header (or data)
//   header              bool    true             the first line names the columns
//   comment             string  "#"              prefix of lines to skip; "" for none
//   extra_fields        string  "error"          error | ignore: rows with more (or fewer) fields than the
//                                                header (or, without one, the first row)
//   records_key         string  ""               json: key (dotted) of the array of records; a
//                                                number picks an array element ("runs.0.samples")
//   time_column         string  "t"              a header name, "$N" (1-based field, N <= 1e6), or a JSON key
//   time_unit           string  "s"              s | ms | us | ns
//   time_origin         string  "as_written"     as_written | first_sample (first kept sample at 0)
//   rotation            string  "quaternion"     quaternion | euler
//   qw_column, qx_column, qy_column, qz_column   "qw" "qx" "qy" "qz": the quaternion's columns, in any
//                                                file order (w first or last is just which column is w)
//   quat_order          string  (none)           wxyz | xyzw: instead of the q*_column keys, four
//   quat_start_column   int     2                consecutive fields from this one (1-based, <= 999997), in
//                                                this order
//   rx_column, ry_column, rz_column   "rx" "ry" "rz": Euler angles about the file's x, y, z axes
//   euler_order         string  "yxz"            q = R_first·R_second·R_third (intrinsic)
//   angle_unit          string  "deg"            deg | rad
//   wrapped             bool    true             angles lie within ±360 deg; false: unwrapped angles
//   euler_signs         array   [1, 1, 1]        ±1 for rx, ry, rz (sign conventions)
//   px_column, py_column, pz_column   ""         position columns (all three or none)
//   position_scale      number  1                to metres (0.001 for mm)
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <vector>
#include <memory>

#include <nlohmann/json.hpp>

#include "sim/config/config.h"
#include "sim/pipeline/motion_setup.h"
#include "tracking/motion_source.h"
#include "tracking/traces/trace_data.h"

namespace mtp::sim {


// Reads root's [motion] table (every key, no file yet). `end` is the end of the simulated span (traces
// are checked to cover it). Problems surface as ConfigError at their key.
MotionSetup read_motion(const config::Table& root, std::uint64_t seed, TimePoint end);
// Reads the trace, if any, and sets `truth`. Trace problems surface as ConfigError at the `path` key,
// carrying the trace's own "file:line: ...". The config's Document must still be alive.
void load_motion(MotionSetup& setup);

// The validation report as JSON (counts of each check and repair, notes), for summary.json.
nlohmann::json to_json(const tracking::ValidationReport& r);

}  // namespace mtp::sim
