// Small closed meshes built in the tests (icosphere, cube, torus) and helpers to assemble them.
// Coordinates are computed in double and stored as float, metres; faces are 0-based indices.
// "Outward" means counter-clockwise seen from outside: (b − a) × (c − a) points out of the solid.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "smplsynth/body/model.hpp"

namespace smplsynth::testing {

// A mesh in the library's layout: what analyse_topology, rasterize etc. take.
struct Mesh {
  RowMatrixXf vertices;  // V×3, metres
  FaceMatrix faces;      // F×3, indices into vertices
};

// The mesh with these points (V = points.size()) and triangles (F = triangles.size()), in the
// given order and winding; no checks.
Mesh make_mesh(const std::vector<Eigen::Vector3d>& points,
               const std::vector<std::array<int, 3>>& triangles);

// `a` followed by `b`: b's vertices come after a's and b's face indices are shifted by
// a.vertices.rows(); faces of a keep their indices, b's start at row a.faces.rows().
Mesh combine(const Mesh& a, const Mesh& b);

// Flips (swaps corners 1 and 2 of) every face in rows [begin, end) whose normal points towards
// `inside`; end = −1 means all rows. For meshes star-shaped about `inside`, this makes them
// outward independently of the code under test.
void orient_away_from(Mesh& mesh, const Eigen::Vector3d& inside, Eigen::Index begin = 0,
                      Eigen::Index end = -1);

// An icosahedron with each triangle split into 4, `levels` times, the new vertices pushed onto
// the sphere of `radius` about `centre`. V = 10·4^levels + 2, F = 20·4^levels (level 0: 12, 20;
// 1: 42, 80; 2: 162, 320; 3: 642, 1280). Faces outward. An inscribed polyhedron: every vertex is
// on the sphere, faces lie inside it.
Mesh icosphere(int levels, double radius = 1.0,
               const Eigen::Vector3d& centre = Eigen::Vector3d::Zero());

// An axis-aligned cube of edge `side` centred at `centre`: V = 8, F = 12, faces outward.
// Vertex v has corner x = bit 0, y = bit 1, z = bit 2 of v (bit set = the + side). Faces come in
// pairs, one square each, in the order −z (rows 0–1), +z (2–3), −y (4–5), +y (6–7), −x (8–9),
// +x (10–11).
Mesh cube(double side = 1.0, const Eigen::Vector3d& centre = Eigen::Vector3d::Zero());

// A torus about the z axis: a tube of radius `small_r` around the circle of radius `big_r` in the
// xy plane, sampled at n angles around the z axis and m around the tube. V = n·m, F = 2·n·m
// (each of the n×m quads as two triangles), genus 1. Faces outward (away from the tube's centre
// line). Vertex i·m + j is at angle 2πi/n around z and 2πj/m around the tube, j = 0 outermost.
Mesh torus(int n, int m, double big_r = 1.0, double small_r = 0.3);

}  // namespace smplsynth::testing
