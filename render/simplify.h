// simplify.h: fewer triangles for the same shape, the book's "simplify the virtual world" (§7.4).
//
// Models: edge-collapse simplification under a quadric error metric (Garland & Heckbert 1997) as
// meshoptimizer implements it (meshopt_simplify, version 0.18): edges collapse onto existing vertices
// (no vertex moves) until the index count reaches the target or the next collapse would exceed the
// error bound (an estimate: on the UV sphere the surface strays up to about 4× that estimate from the
// original, measured in tests/render/simplify_test.cpp); vertices that share a position (UV seams, the
// sphere's poles) collapse together, so seams stay closed. The error is meshoptimizer's estimate of the
// largest distance from the simplified surface to the original, converted from its relative units to the
// mesh's own (world units). Unused vertices are dropped and the rest keep their order. Ignores:
// attribute-aware simplification (normals and uv are carried over, not weighed), level-of-detail chains,
// view-dependent simplification.
#pragma once

#include "render/mesh.h"

namespace mtp::render {

struct Simplified {
  Mesh mesh;
  double error = 0;  // meshoptimizer's estimate of the deviation reached, in the mesh's units
};

// Keeps about `target_fraction` (in (0, 1]) of the triangles, stopping early where a collapse would
// deviate more than `target_error` (mesh units, >= 0) from the original. A fraction of 1 returns the
// mesh unchanged (error 0). Throws std::invalid_argument for a fraction outside (0, 1] or a negative
// error.
Simplified simplify(const Mesh& mesh, double target_fraction, double target_error);

}  // namespace mtp::render
