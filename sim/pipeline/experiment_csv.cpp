#include "sim/pipeline/experiment_csv.h"

#include <charconv>
#include <cstdint>
#include <cstdio>

namespace mtp::sim {

namespace {
void put(std::string& out, std::int64_t v) {
  char buf[24];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}
// Shortest round-trip representation (std::to_chars), so a reader gets the double back exactly.
void put(std::string& out, double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, res.ptr);
}
void put(std::string& out, bool v) {
  out += v ? '1' : '0';
}
}  // namespace

const char* const kFramesCsvHeader =
    "refresh,frame_id,repeat,bands,tear_lines,warped,stale,vblank_ns,sensor_time_ns,pose_time_ns,photon_time_"
    "ns,"
    "predicted_display_ns,latency_ms,tracking_ms,staleness_ms,app_ms,wait_ms,display_ms,horizon_ms,error_deg,"
    "error_px,error_px_max,error_angle_px,imu_to_display_ms,predict_to_display_ms,render_to_display_ms\n";
std::string frames_csv_header(bool image) {
  std::string h = kFramesCsvHeader;
  if (image) {
    h.pop_back();
    h += ",image_error_px,image_error_px_max,image_mae,image_rmse,image_psnr_db,holes_disocclusion,holes_"
         "outside\n";
  }
  return h;
}

const char* const kBandsCsvHeader = "refresh,line_begin,line_end,frame_id,pose_time_ns,warped,stale\n";

void append_csv(std::string& o, const DisplayedFrame& d) {
  put(o, d.refresh), o += ',', put(o, d.frame_id), o += ',', put(o, d.repeat), o += ',';
  put(o, std::int64_t{d.bands}), o += ',', put(o, std::int64_t{d.tear_lines}), o += ',';
  put(o, d.warped), o += ',', put(o, d.stale), o += ',';
  put(o, d.vblank.ns_since_origin()), o += ',', put(o, d.sensor_time.ns_since_origin()), o += ',';
  put(o, d.pose_time.ns_since_origin()), o += ',', put(o, d.photon_time.ns_since_origin()), o += ',';
  if (d.predicted_display) put(o, d.predicted_display->ns_since_origin());
  for (double v : {d.latency_ms, d.tracking_ms, d.staleness_ms, d.app_ms, d.wait_ms, d.display_ms,
                   d.horizon_ms, d.error_deg, d.error_px, d.error_px_max, d.error_angle_px,
                   d.imu_to_display_ms, d.predict_to_display_ms, d.render_to_display_ms})
    o += ',', put(o, v);
  if (const auto& m = d.image)
    for (double v :
         {m->error_px, m->error_px_max, m->mae, m->rmse, m->psnr_db, m->holes_disocclusion, m->holes_outside})
      o += ',', put(o, v);
  o += '\n';
}

void append_csv(std::string& o, const BandRow& b) {
  put(o, b.refresh), o += ',', put(o, std::int64_t{b.line_begin}), o += ',', put(o, std::int64_t{b.line_end});
  o += ',', put(o, b.frame_id), o += ',';
  if (b.frame_id >= 0) put(o, b.pose_time.ns_since_origin());
  o += ',', put(o, b.warped), o += ',', put(o, b.stale), o += '\n';
}

std::string frames_csv(const ExperimentResult& r) {
  std::string out = frames_csv_header(r.image);
  for (const DisplayedFrame& d : r.frames) append_csv(out, d);
  return out;
}

std::string bands_csv(const ExperimentResult& r) {
  std::string out = kBandsCsvHeader;
  for (const BandRow& b : r.bands) append_csv(out, b);
  return out;
}

std::string rows_csv(const ExperimentResult& r) {
  std::string out =
      "line,physical,eye,count,error_px_mean,error_px_p50,error_px_p95,error_px_p99,error_px_max,latency_ms_"
      "mean,"
      "latency_ms_max\n";
  if (r.image) {
    out.pop_back();
    out += ",image_count,image_error_px_mean,image_error_px_p95,image_error_px_max\n";
  }
  char buf[256];
  for (const LineStats& l : r.lines) {
    if (l.error_px.count == 0) {  // no statistics, not zeros
      std::snprintf(buf, sizeof buf, "%d,%d,%s,0,,,,,,,", l.line, l.physical, l.eye.c_str());
    } else {
      std::snprintf(buf, sizeof buf, "%d,%d,%s,%zu,%.9g,%.9g,%.9g,%.9g,%.9g,%.6f,%.6f", l.line, l.physical,
                    l.eye.c_str(), l.error_px.count, l.error_px.mean, l.error_px.p50, l.error_px.p95,
                    l.error_px.p99, l.error_px.max, l.latency_ms.mean, l.latency_ms.max);
    }
    out += buf;
    if (r.image) {
      const Distribution& m = l.image_error_px;
      if (m.count == 0)
        out += ",0,,,";
      else
        std::snprintf(buf, sizeof buf, ",%zu,%.9g,%.9g,%.9g", m.count, m.mean, m.p95, m.max), out += buf;
    }
    out += '\n';
  }
  return out;
}

}  // namespace mtp::sim
