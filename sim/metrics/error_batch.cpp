#include "sim/metrics/error_batch.h"

#include <cmath>

namespace mtp::metrics {

bool ErrorBatch::applies(const ErrorModel& model) {
  if (!std::isinf(model.depth_m())) return false;
  for (const EyeGeometry& e : model.eyes())
    if (e.lens) return false;
  return true;
}

void ErrorBatch::add_point(const ErrorModel& model, std::size_t eye, const glm::dvec2& pixel,
                           const Vec3& dir) {
  const Projection& p = model.eyes()[eye].projection;
  dx.push_back(dir.x), dy.push_back(dir.y), dz.push_back(dir.z);
  px.push_back(pixel.x), py.push_back(pixel.y);
  tan_left.push_back(p.tan_left()), tan_down.push_back(p.tan_down());
  x_per_tan.push_back(p.pixels_per_tan_x()), y_per_tan.push_back(p.pixels_per_tan_y());
  for (auto* v : {&sw, &sx, &sy, &sz, &tw, &tx, &ty, &tz, &err}) v->push_back(0.0);
  ok.push_back(0);
}

void errors_px_scalar(ErrorBatch& b, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) {
    // error_px at infinite depth, spelled out: (conj(truth) · shown) · dir, glm's formulas in glm's order.
    const Quat shown = b.shown_uniform ? b.shown : Quat(b.sw[i], b.sx[i], b.sy[i], b.sz[i]);
    const Quat rel = glm::conjugate(Quat(b.tw[i], b.tx[i], b.ty[i], b.tz[i])) * shown;
    const Vec3 v = rel * Vec3(b.dx[i], b.dy[i], b.dz[i]);
    const double len2 = glm::dot(v, v);
    b.ok[i] = 0;
    if (v.z < 0 && v.z * v.z > kMinAxisCosine * kMinAxisCosine * len2) {
      const double inv = -1.0 / v.z;
      const double ex = (v.x * inv - b.tan_left[i]) * b.x_per_tan[i] - b.px[i];
      const double ey = (v.y * inv - b.tan_down[i]) * b.y_per_tan[i] - b.py[i];
      const double dist = std::sqrt(ex * ex + ey * ey);
      if (std::isfinite(dist)) b.err[i] = dist, b.ok[i] = 1;
    }
  }
}

}  // namespace mtp::metrics
