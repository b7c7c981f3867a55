// trace_axes.h: mapping a dataset's axes onto ours.
//
// Models: a signed permutation A of the three axes: our axis i is sign_i × the source's axis perm_i,
// written like ["x", "-z", "y"] (our +X is the source's +x, our +Y is its −z, our +Z is its +y). A
// rotation R in the source frame becomes A·R·Aᵀ in ours (the same physical motion seen in our axes);
// for a quaternion that is (w, det(A)·A·v), which also converts left-handed data (det A = −1) into a
// proper right-handed rotation. Positions map as A·p. The same A is applied to the world and head
// frames, which is right when both use the dataset's convention (the usual case). Ignores: general
// (non-axis-aligned) frame offsets; calibrate those outside.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "sim/core/pose.h"

namespace mtp::tracking {

struct AxisMap {
  std::array<int, 3> source{0, 1, 2};  // our axis i comes from the source's axis source[i]
  std::array<int, 3> sign{1, 1, 1};

  // From three names "x", "-y", "+z" (case-insensitive); throws std::invalid_argument with the reason
  // (unknown name, an axis used twice).
  static AxisMap parse(const std::vector<std::string>& names);
  // The same from one comma-separated list, "x, -z, y" (spaces around the names ignored).
  static AxisMap parse_list(std::string_view list);
  bool is_identity() const {
    return source == std::array<int, 3>{0, 1, 2} && sign == std::array<int, 3>{1, 1, 1};
  }
  int det() const;
  Vec3 apply(const Vec3& v) const;        // a polar vector: position, acceleration
  Vec3 apply_axial(const Vec3& v) const;  // an axial vector (angular velocity): det(A)·A·v
  Quat apply(const Quat& q) const;
  std::string describe() const;  // "[x, -z, y]"
};

}  // namespace mtp::tracking
