// Tiny hand-built meshes for the sim tests (planes, walls, boxes from quads).
#pragma once

#include <Eigen/Core>

#include "worlds/world.h"

namespace sim_test {

// Appends the quad a-b-c-d (counter-clockwise) as two triangles.
inline void AddQuad(worlds::Mesh* m,
                    const Eigen::Vector3f& a,
                    const Eigen::Vector3f& b,
                    const Eigen::Vector3f& c,
                    const Eigen::Vector3f& d) {
  const int i = static_cast<int>(m->vertices.size());
  m->vertices.insert(m->vertices.end(), {a, b, c, d});
  m->triangles.emplace_back(i, i + 1, i + 2);
  m->triangles.emplace_back(i, i + 2, i + 3);
}

// Flat ground: a 1 km square at z = 0 around the origin.
inline worlds::Mesh Ground() {
  worlds::Mesh m;
  AddQuad(&m, {-500, -500, 0}, {500, -500, 0}, {500, 500, 0}, {-500, 500, 0});
  return m;
}

}  // namespace sim_test
