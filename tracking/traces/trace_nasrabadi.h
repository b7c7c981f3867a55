// trace_nasrabadi.h: reader for the 360° video head-movement dataset of Nasrabadi et al. (MMSys 2019).
//
// Models: one CSV per user and video, no header, comma-separated: t (seconds since the video started),
// qx, qy, qz, qw (unit quaternion, w LAST, sign runs on smoothly), vx, vy, vz (unit viewing direction).
// Frame (shared/traces/public/README.md, checked on the upstream set): v = diag(−1, 1, −1)·R(q)·(0, 0, −1),
// R(q) the right-handed Hamilton rotation matrix: q turns the HMD's −Z (forward) axis, in a right-handed
// world with +Y up. That is our OpenXR convention already, so the mapping to our frame is the identity:
// orientation = Quat(qw, qx, qy, qz). The stored view vector lives in the video's frame (turned 180°
// about +Y, +Z at the video's centre); the reader checks every row's v against its q with that formula,
// which catches swapped columns and a wrong w position. Ignores: position (the dataset has none; zero),
// and the video content.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "tracking/traces/trace_data.h"
#include "tracking/traces/trace_validation.h"

namespace mtp::tracking {

struct NasrabadiRow {
  TimePoint t;
  Quat q;     // as written (w, x, y, z)
  Vec3 view;  // as written
  std::int64_t line = 0;
};

struct NasrabadiOptions {
  bool check_view_vector = true;
  double view_tolerance = 1e-3;  // |v_expected − v| allowed (the files print 5 significant digits)
};

// The rows as written, parsed but not validated; throws TraceError for a malformed line.
std::vector<NasrabadiRow> read_nasrabadi_rows(const std::filesystem::path& file);
// The viewing direction the README's formula gives for q: diag(−1, 1, −1)·R(q)·(0, 0, −1).
Vec3 nasrabadi_view_vector(const Quat& q);

PoseTrace read_nasrabadi(const std::filesystem::path& file, const ValidationPolicy& policy = {},
                         const NasrabadiOptions& options = {});

}  // namespace mtp::tracking
