#include "sim/pipeline/warp.h"

namespace mtp::sim {

Pose ShownPose::at(int line, int lines) const {
  if (!per_line || lines <= 1) return first;
  const double h = static_cast<double>(line) / static_cast<double>(lines - 1);
  Pose p;
  p.orientation = glm::slerp(first.orientation, last.orientation, h);
  p.position = first.position + (last.position - first.position) * h;
  return p;
}

const char* to_string(WarpKind k) {
  return name_of(kWarpKindNames, k).data();
}

std::optional<WarpKind> parse_warp_kind(const std::string& s) {
  return value_of(kWarpKindNames, s);
}

namespace {

class NoWarp final : public Warp {
 public:
  ShownPose warp(const ShownPose& rendered, const PoseQuery&, const display::Panel&, std::int64_t) const override {
    return rendered;
  }
  WarpKind kind() const override { return WarpKind::none; }
};

class OrientationWarp final : public Warp {
 public:
  ShownPose warp(const ShownPose& rendered, const PoseQuery& query, const display::Panel& panel,
                 std::int64_t n) const override {
    ShownPose p = query(panel.photon_time(n, panel.lines() / 2));
    p.first.position = p.last.position = rendered.first.position;
    p.per_line = false;
    return p;
  }
  WarpKind kind() const override { return WarpKind::orientation; }
};

class ScanoutBlendWarp final : public Warp {
 public:
  ShownPose warp(const ShownPose& rendered, const PoseQuery& query, const display::Panel& panel,
                 std::int64_t n) const override {
    ShownPose top = query(panel.photon_time(n, 0));
    const ShownPose bottom = query(panel.photon_time(n, panel.lines() - 1));
    top.last = bottom.first;
    top.first.position = top.last.position = rendered.first.position;
    top.per_line = true;
    return top;
  }
  WarpKind kind() const override { return WarpKind::scanout_blend; }
};

class PositionalWarp final : public Warp {
 public:
  ShownPose warp(const ShownPose&, const PoseQuery& query, const display::Panel& panel,
                 std::int64_t n) const override {
    ShownPose p = query(panel.photon_time(n, panel.lines() / 2));
    p.per_line = false;
    return p;
  }
  WarpKind kind() const override { return WarpKind::positional; }
};

}  // namespace

std::unique_ptr<Warp> make_warp(WarpKind kind) {
  switch (kind) {
    case WarpKind::none:
      return std::make_unique<NoWarp>();
    case WarpKind::orientation:
      return std::make_unique<OrientationWarp>();
    case WarpKind::scanout_blend:
      return std::make_unique<ScanoutBlendWarp>();
    case WarpKind::positional:
      return std::make_unique<PositionalWarp>();
  }
  return nullptr;
}

}  // namespace mtp::sim
