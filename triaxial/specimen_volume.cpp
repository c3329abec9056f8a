#include "triaxial/specimen_volume.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "core/error.hpp"

namespace flexmem::triaxial {

namespace {

using Point = Eigen::Vector3d;
using Polygon = std::vector<Point>;
using Segment = std::pair<Point, Point>;  // directed, in the membrane's orientation

// Point where the edge from the kept end `in` to the dropped end `out` meets z = plane.
// Always computed from the kept end so both triangles sharing the edge get the same point.
Point crossing(const Point& in, const Point& out, double plane) {
  Point p = in + ((plane - in.z()) / (out.z() - in.z())) * (out - in);
  p.z() = plane;
  return p;
}

// One Sutherland-Hodgman pass keeping side * (z - plane) <= 0; the cut edge (exit -> entry)
// of the kept polygon, if any, is appended to `cut`.
Polygon clip(const Polygon& poly, double plane, double side, std::vector<Segment>& cut) {
  Polygon out;
  if (poly.empty()) return out;
  auto kept = [&](const Point& p) { return side * (p.z() - plane) <= 0.0; };
  std::optional<Point> exit, entry;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Point& a = poly[i];
    const Point& b = poly[(i + 1) % poly.size()];
    const bool ka = kept(a), kb = kept(b);
    if (ka) out.push_back(a);
    if (ka && !kb) {
      exit = crossing(a, b, plane);
      out.push_back(*exit);
    } else if (!ka && kb) {
      entry = crossing(b, a, plane);
      out.push_back(*entry);
    }
  }
  if (exit && entry) cut.emplace_back(*exit, *entry);
  return out;
}

// Keeps the part of directed segment a -> b with side * (z - plane) <= 0.
std::optional<Segment> clip_segment(const Point& a, const Point& b, double plane, double side) {
  const bool ka = side * (a.z() - plane) <= 0.0, kb = side * (b.z() - plane) <= 0.0;
  if (ka && kb) return Segment{a, b};
  if (ka) return Segment{a, crossing(a, b, plane)};
  if (kb) return Segment{crossing(b, a, plane), b};
  return std::nullopt;
}

Point area_vector(const Polygon& poly) {
  Point s = Point::Zero();
  for (std::size_t i = 1; i + 1 < poly.size(); ++i) s += 0.5 * (poly[i] - poly[0]).cross(poly[i + 1] - poly[0]);
  return s;
}

// Directed edges that belong to exactly one triangle (the open ends of the membrane tube).
std::vector<std::array<int, 2>> boundary_edges(const std::vector<std::array<int, 3>>& triangles) {
  std::map<std::pair<int, int>, int> count;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) ++count[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
  std::vector<std::array<int, 2>> edges;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (count[{std::min(a, b), std::max(a, b)}] == 1) edges.push_back({a, b});
    }
  return edges;
}

void check_nodes(const std::vector<std::array<int, 3>>& triangles, std::size_t n) {
  for (const auto& t : triangles)
    for (int v : t)
      if (v < 0 || static_cast<std::size_t>(v) >= n)
        throw Error("specimen volume: triangle node " + std::to_string(v) + " is outside 0.." + std::to_string(n));
}

}  // namespace

std::vector<Eigen::Vector3d> offset_surface(const std::vector<std::array<int, 3>>& triangles,
                                            const std::vector<Eigen::Vector3d>& positions, double offset) {
  if (!(offset >= 0.0)) throw Error("specimen volume: offset = " + std::to_string(offset) + " m must be >= 0");
  check_nodes(triangles, positions.size());
  std::vector<Eigen::Vector3d> normal(positions.size(), Eigen::Vector3d::Zero());
  for (const auto& t : triangles) {
    const Point a = 0.5 * (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]);
    for (int v : t) normal[v] += a;
  }
  std::vector<Eigen::Vector3d> moved = positions;
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const double len = normal[i].norm();
    if (len > 0.0) moved[i] -= (offset / len) * normal[i];
  }
  return moved;
}

SpecimenVolume specimen_volume(const std::vector<std::array<int, 3>>& triangles,
                               const std::vector<Eigen::Vector3d>& positions, double bottom_z, double top_z,
                               double offset, std::optional<Eigen::Vector3d> interior_point) {
  if (!(top_z > bottom_z)) {
    throw Error("specimen volume: top platen z = " + std::to_string(top_z) + " m must lie above the bottom platen z = " +
                std::to_string(bottom_z) + " m");
  }
  // offset_surface also rejects a negative or NaN offset and checks the node indices.
  const std::vector<Point> x = offset_surface(triangles, positions, offset);

  SpecimenVolume out;
  out.height = top_z - bottom_z;
  if (interior_point) {
    out.interior_point = *interior_point;
  } else {
    Point sum = Point::Zero();
    int n = 0;
    for (const Point& p : x)
      if (p.z() >= bottom_z && p.z() <= top_z) sum += p, ++n;
    if (n == 0) throw Error("specimen volume: no membrane node lies between the platens");
    out.interior_point = sum / n;
    out.interior_point.z() = 0.5 * (bottom_z + top_z);
  }
  const Point c = out.interior_point;

  // Clip every triangle to the slab; the cut edges and surviving boundary edges outline the platen faces.
  std::vector<Segment> top_cut, bottom_cut;
  double surface_term = 0.0, tetrahedra = 0.0;
  int kept_triangles = 0;
  for (const auto& t : triangles) {
    Polygon poly = clip({x[t[0]], x[t[1]], x[t[2]]}, top_z, +1.0, top_cut);
    poly = clip(poly, bottom_z, -1.0, bottom_cut);
    if (poly.size() < 3) continue;
    ++kept_triangles;
    Point centroid = Point::Zero();
    for (const Point& p : poly) centroid += p;
    centroid /= static_cast<double>(poly.size());
    surface_term += (centroid - c).dot(area_vector(poly));  // Eq. 28, origin moved to c (closed surface)
    // Eq. 29 with signed volumes: where the surface folds back (not star-shaped from c) the
    // tetrahedra seen from behind subtract, so the sum stays exact; the paper's |.| over-counts there.
    for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
      tetrahedra += (poly[0] - c).cross(poly[i] - c).dot(poly[i + 1] - c) / 6.0;  // Eq. 29
    }
  }
  if (kept_triangles == 0) throw Error("specimen volume: no membrane triangle lies between the platens");
  for (const auto& e : boundary_edges(triangles)) {
    auto s = clip_segment(x[e[0]], x[e[1]], top_z, +1.0);
    if (s) s = clip_segment(s->first, s->second, bottom_z, -1.0);
    if (!s) continue;
    const double mid = 0.5 * (s->first.z() + s->second.z());
    (std::abs(mid - top_z) <= std::abs(mid - bottom_z) ? top_cut : bottom_cut).push_back(*s);
  }

  // Platen faces: fans from the axis point on each plane, traversing each edge against the membrane.
  // `outward_area` is the face's area vector along its outward normal (+z top, -z bottom).
  auto face = [&](const std::vector<Segment>& cut, double plane, double outward_z, double& outward_area) {
    const Point o(c.x(), c.y(), plane);
    Point a = Point::Zero();
    double term = 0.0;
    for (const auto& [p, q] : cut) {
      const Point tri_area = 0.5 * (q - o).cross(p - o);
      a += tri_area;
      term += ((o + p + q) / 3.0 - c).dot(tri_area);
    }
    outward_area = outward_z * a.z();
    return term;
  };
  double top_outward = 0.0, bottom_outward = 0.0;
  const double top_term = face(top_cut, top_z, +1.0, top_outward);
  const double bottom_term = face(bottom_cut, bottom_z, -1.0, bottom_outward);
  out.top_area = std::abs(top_outward);
  out.bottom_area = std::abs(bottom_outward);

  out.divergence = (surface_term + top_term + bottom_term) / 3.0;  // Eq. 28 with the 1/3 (docs/paper_errata.md)
  // Eq. 29: one cone per platen face, each with its own area and apex height (docs/paper_errata.md); signed like
  // the tetrahedra, so an apex outside the slab still gives the enclosed volume.
  out.radial_polyhedron =
      tetrahedra + top_outward * (top_z - c.z()) / 3.0 + bottom_outward * (c.z() - bottom_z) / 3.0;
  return out;
}

}  // namespace flexmem::triaxial
