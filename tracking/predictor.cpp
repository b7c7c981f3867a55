#include "tracking/predictor.h"

namespace mtp::tracking {

std::optional<Prediction> HoldPredictor::predict(TimePoint target) const {
  if (!newest_) return std::nullopt;
  Prediction p;
  p.pose = newest_->pose;
  p.quality = target == newest_->sensor_time ? PoseQuality::exact : PoseQuality::extrapolated;
  p.horizon = Duration::zero();  // nothing extrapolated
  p.report_time = newest_->sensor_time;
  p.report_arrival = newest_->arrival;
  return p;
}

}  // namespace mtp::tracking
