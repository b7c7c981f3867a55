#include "sim/pipeline/experiment_summary.h"

#include "sim/metrics/streaming_stats.h"
#include "sim/pipeline/experiment_table.h"

namespace mtp::sim {

nlohmann::json to_json(const PresentationReport& r) {
  const display::PresentationStats& s = r.stats;
  nlohmann::json j = {{"arrangement", std::string(to_string(r.arrangement))},
                      {"present_mode", r.present_mode},
                      {"refreshes", s.refreshes},
                      {"refreshes_with_frame", s.refreshes_with_frame},
                      {"repeated_refreshes", s.repeated_refreshes},
                      {"torn_refreshes", s.torn_refreshes},
                      {"tear_lines", s.tear_lines},
                      {"frames_presented", s.frames_presented},
                      {"frames_shown", s.frames_shown},
                      {"frames_dropped", s.frames_dropped},
                      {"frames_pending", s.frames_pending},
                      {"judder",
                       {{"display_periods_mean", s.display_periods_mean},
                        {"display_periods_stddev", s.display_periods_stddev},
                        {"display_periods_max", s.display_periods_max},
                        {"cadence_changes", s.cadence_changes}}}};
  switch (r.arrangement) {
    case ArrangementKind::compositor:
      j["compositor"] = {{"warps", r.warps}, {"late_warps", r.late_warps}, {"lost_warps", r.lost_warps}};
      break;
    case ArrangementKind::beam_racing:
      j["beam_racing"] = {{"slices", r.slices},
                          {"late_slices", r.late_slices},
                          {"dropped_slices", r.dropped_slices},
                          {"stale_lines", r.stale_lines}};
      break;
    case ArrangementKind::direct:
      break;
  }
  if (r.paced_frames_shown > 0)
    j["pacer"] = {{"frames_shown", r.paced_frames_shown},
                  {"prediction_error_ms_mean", r.prediction_error_ms_mean},
                  {"prediction_error_ms_max_abs", r.prediction_error_ms_max_abs}};
  return j;
}

namespace {
// What the statistics are of, in summary.json's own words (the README says the same).
nlohmann::json summary_definitions() {
  return {
      {"error_px",
       "per measured refresh, the projected MTP error in pixels averaged over the reference line's measured "
       "points ([metrics] columns across the line, in each eye that sees it); the statistics are over "
       "refreshes"},
      {"error_px_max", "per measured refresh, the largest projected MTP error over the same points"},
      {"error_angle_px",
       "per measured refresh, the angle between the shown and the true orientation at the reference line's "
       "photon time times the centre pixels per degree (small-angle)"},
      {"latency_ms",
       "per measured refresh, from the sensor sample behind the pose shown on the reference line "
       "to that line's photon time"},
      {"runtime_spans_ms",
       "per measured refresh, the three spans ILLIXR logs per vsync, the swap taken as the refresh's vblank "
       "(the vblank its image is latched at): imu_to_display from the sample time of the sensor sample "
       "behind "
       "the pose shown on the reference line, predict_to_display from when that pose was asked for (by the "
       "compositor's warp, or by the application where nothing warps), render_to_display from when the "
       "application frame shown was done (presented, or submitted to the compositor)"},
      {"reused",
       "the measured refreshes whose render_to_display exceeds older_than_ms (their frame shown again rather "
       "than new, as ILLIXR's desktop results count it), and their percentage of the measured refreshes"},
      {"rows",
       "per measured line, the statistics over every measured point of that line in every measured refresh"},
  };
}

// The image path's statistics ([render] kind other than none), in the same words as the README.
nlohmann::json image_definitions() {
  return {
      {"image.error_px",
       "per measured refresh, the geometric error in the pixels shown, averaged over the reference line's "
       "pixels (in each eye the analytic metric measures): for each shown pixel, the distance in pixels "
       "between it and where its surface point (from the source image's depth and camera, through the "
       "warp that moved it) projects with the true pose at the line's photon time; directions at infinite "
       "depth"},
      {"image.error_px_max", "per measured refresh, the largest geometric error on the reference line"},
      {"image.mae",
       "per measured refresh, the mean absolute difference over R, G, B (0..255) between the composed panel "
       "(both eyes, every line) and the ideal images: the scene drawn at the true pose at the middle photon "
       "time of each of [render] reference_bands bands of lines, scissored to that band"},
      {"image.rmse", "per measured refresh, the RMS of the same differences"},
      {"image.psnr_db",
       "per measured refresh, 10 log10(255^2 / MSE) of the same differences, 100 when equal"},
      {"image.holes_disocclusion",
       "per measured refresh, the share of the panel's pixels a positional warp left as disocclusion holes"},
      {"image.holes_outside",
       "per measured refresh, the share of the panel's pixels whose source lies outside the rendered image "
       "(a warp's border) or behind its eye"},
      {"image.frames_drawn",
       "application frames drawn (each eye once): only frames a measured refresh shows"},
      {"image.frames_kept_max",
       "the most frames whose images were held at once (frames that can still be shown)"},
      {"image.pictures",
       "[output] images: per pictured refresh, both eyes side by side (left eye left): the panel as "
       "composed, "
       "the ideal images, the geometric error per pixel (black 0, through red and yellow, to white at "
       "heat_max_px; dark blue where no surface point) and the shown surface's view depth in metres (EXR; "
       "inf at infinity, 0 where none)"},
      {"rows.image_error_px",
       "per measured line, over measured refreshes, its mean geometric error over its pixels"},
  };
}
}  // namespace

nlohmann::json summary_json(const ExperimentSpec& spec, const ExperimentResult& r) {
  nlohmann::json j;
  j["program"] = "mtpsim";
  j["version"] = MTPSIM_VERSION;
  j["schema_version"] = kSummarySchemaVersion;
  j["experiment"] = spec.name;
  j["seed"] = spec.seed;
  j["config"] = spec.config_as_read;
  j["motion"] = spec.motion.report;
  j["stages"] = spec.stages.report;
  j["stages"]["tracker"]["reports"] = r.tracker_reports;
  for (const auto& [name, n] : r.tracker_counters) j["stages"]["tracker"][name] = n;
  j["measured_refreshes"] = r.measured;
  if (r.measured == 0) j["no_statistics"] = why_nothing_measured(spec, r);
  j["presentation"] = to_json(r.presentation);
  j["reference_line"] = r.reference_line;
  j["error_px"] = to_json(r.error_px);
  j["error_px_max"] = to_json(r.error_px_max);
  j["error_angle_px"] = to_json(r.error_angle_px);
  j["latency_ms"] = to_json(r.latency_ms);
  j["latency_spans_ms"] = {{"tracking", to_json(r.tracking_ms)},
                           {"staleness", to_json(r.staleness_ms)},
                           {"app", to_json(r.app_ms)},
                           {"wait", to_json(r.wait_ms)},
                           {"display", to_json(r.display_ms)}};
  j["prediction_horizon_ms"] = to_json(r.horizon_ms);
  j["runtime_spans_ms"] = {{"imu_to_display", to_json(r.imu_to_display_ms)},
                           {"predict_to_display", to_json(r.predict_to_display_ms)},
                           {"render_to_display", to_json(r.render_to_display_ms)}};
  j["reused"] = {
      {"older_than_ms", kReusedAfterMs},
      {"refreshes", r.reused},
      {"percent",
       r.measured > 0 ? 100.0 * static_cast<double>(r.reused) / static_cast<double>(r.measured) : 0.0}};
  j["quantiles"] = {{"method", "log-bucketed histogram (DDSketch), type-7 interpolation"},
                    {"relative_error", StreamingStats::kDefaultRelativeError},
                    {"zero_below_px", kPixelResolution},
                    {"zero_below_ms", kMsResolution}};
  nlohmann::json rows = nlohmann::json::array();
  for (const LineStats& l : r.lines)
    rows.push_back({{"line", l.line},
                    {"physical", l.physical},
                    {"eye", l.eye},
                    {"error_px", to_json(l.error_px)},
                    {"latency_ms", to_json(l.latency_ms)}});
  j["rows"] = std::move(rows);
  if (r.image) {
    for (std::size_t i = 0; i < r.lines.size(); ++i)
      j["rows"][i]["image_error_px"] = to_json(r.lines[i].image_error_px);
    j["image"] = {{"error_px", to_json(r.image_error_px)},
                  {"error_px_max", to_json(r.image_error_px_max)},
                  {"mae", to_json(r.image_mae)},
                  {"rmse", to_json(r.image_rmse)},
                  {"psnr_db", to_json(r.image_psnr_db)},
                  {"holes_disocclusion", to_json(r.holes_disocclusion)},
                  {"holes_outside", to_json(r.holes_outside)},
                  {"frames_drawn", r.frames_drawn},
                  {"frames_kept_max", r.frames_kept_max}};
    nlohmann::json pictures = nlohmann::json::array();
    for (const auto& [refresh, heat_max] : r.pictures) {
      const std::string stem = "refresh_" + std::to_string(refresh) + "_";
      pictures.push_back({{"refresh", refresh},
                          {"heat_max_px", heat_max},
                          {"panel", stem + "panel.png"},
                          {"ideal", stem + "ideal.png"},
                          {"error", stem + "error.png"},
                          {"depth", stem + "depth.exr"}});
    }
    if (!pictures.empty()) j["image"]["pictures"] = std::move(pictures);
  }
  j["events"] = r.events;
  j["definitions"] = summary_definitions();
  if (r.image) j["definitions"].update(image_definitions());
  return j;
}

}  // namespace mtp::sim
