// motion_setup.h: the true head motion of an experiment, with what was loaded and from where.
//
// Models: ground truth as a MotionSource, the report of how it was built (for summary.json), and the
// files it reads; the file reading itself deferred until every key of the config is known to be valid
// (sim/config/motion_config.h fills it). Ignores: what the tracker makes of it (tracker stages).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "tracking/imu/recorded_imu.h"
#include "tracking/motion_source.h"
#include "tracking/traces/trace_axes.h"

namespace mtp::sim {

struct MotionSetup {
  std::unique_ptr<tracking::MotionSource> truth;     // ground truth head motion (after load_motion)
  nlohmann::json report = nlohmann::json::object();  // what was loaded or repaired, for summary.json
  std::vector<std::filesystem::path> inputs;         // files it reads (a trace)
  // The file reading still to do (a trace), run by load_motion once every key of the config is known
  // to be valid, so that a misspelt key is reported before a long load.
  std::function<void(MotionSetup&)> load;
  // Set before load() by a tracker that replays the trace's own IMU stream ([tracker] kind =
  // "trace_imu"): load() then also reads it (libsurvive i lines, EuRoC imu0) into `imu`, on the same time
  // shift as the poses, in the trace's own IMU axes, and sets `axes` to the [motion] axes the poses were
  // mapped by (the tracker maps the IMU's vectors by them too).
  bool want_imu = false;
  std::shared_ptr<const tracking::RecordedImu> imu;
  tracking::AxisMap axes;
};

}  // namespace mtp::sim
