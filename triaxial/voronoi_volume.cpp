#include "triaxial/voronoi_volume.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <exception>
#include <cmath>
#include <limits>
#include <functional>
#include <omp.h>
#include <optional>
#include <string>
#include <voro++/voro++.hh>

#include "core/error.hpp"
#include "core/validate_value.hpp"
#include "triaxial/specimen_volume.hpp"

namespace flexmem::triaxial {

namespace {

using Point = Eigen::Vector3d;
using Box = Eigen::AlignedBox3d;
using Polygon = std::vector<Point>;
const std::string kWhat = "voronoi volume";
constexpr int kWallId = -7;  // voro++ neighbour id of closure faces (unused without neighbour tracking)

std::string point_text(const Point& p) {
  return "(" + value_text(p.x()) + ", " + value_text(p.y()) + ", " + value_text(p.z()) + ") m";
}

// Rigid wall as the circumscribed regular polygon: each cell is cut by the tangent planes it reaches.
class PolygonWall final : public voro::wall {
 public:
  PolygonWall(double radius, int sides) : radius_(radius), step_(2.0 * M_PI / sides), normals_(sides) {
    for (int k = 0; k < sides; ++k) normals_[k] = {std::cos(k * step_), std::sin(k * step_)};
  }
  bool point_inside(double x, double y, double) override { return std::hypot(x, y) <= radius_; }
  bool cut_cell(voro::voronoicell& c, double x, double y, double) override { return cut(c, x, y); }
  bool cut_cell(voro::voronoicell_neighbor& c, double x, double y, double) override { return cut(c, x, y); }

 private:
  template <class Cell>
  bool cut(Cell& c, double x, double y) {
    // The side facing the centre first: it brings the cell's far vertices (the uncut cell reaches
    // the container's box) back to the wall, so the span below covers only the sides that cut.
    const double theta = std::atan2(y, x);
    const long sides = static_cast<long>(normals_.size());
    const long facing = static_cast<long>(std::lround(theta / step_));
    if (!cut_side(c, x, y, facing)) return false;
    // Side k cuts the cell where a vertex at (rho, phi) has rho cos(k step - phi) > radius: only
    // within acos(radius / rho) of that vertex's angle.
    std::vector<double> v;
    c.vertices(x, y, 0.0, v);
    double lo = INFINITY, hi = -INFINITY;  // angles relative to theta
    for (std::size_t i = 0; i < v.size(); i += 3) {
      const double rho = std::hypot(v[i], v[i + 1]);
      if (rho <= radius_) continue;
      const double phi = std::remainder(std::atan2(v[i + 1], v[i]) - theta, 2.0 * M_PI);
      const double spread = std::acos(radius_ / rho);
      lo = std::min(lo, phi - spread);
      hi = std::max(hi, phi + spread);
    }
    if (lo > hi) return true;  // the cell lies inside the inscribed circle
    const long first = static_cast<long>(std::ceil((theta + lo) / step_));
    const long count = std::min(static_cast<long>(std::floor((theta + hi) / step_)) - first + 1, sides);
    for (long k = first; k < first + count; ++k) {
      if ((k - facing) % sides == 0) continue;  // cut already
      if (!cut_side(c, x, y, k)) return false;
    }
    return true;
  }

  template <class Cell>
  bool cut_side(Cell& c, double x, double y, long k) {
    const long sides = static_cast<long>(normals_.size());
    const Eigen::Vector2d& n = normals_[((k % sides) + sides) % sides];
    const double height = radius_ - n.x() * x - n.y() * y;  // of the side's plane above the centre
    return c.nplane(n.x(), n.y(), 0.0, 2.0 * height, kWallId);
  }

  double radius_, step_;
  std::vector<Eigen::Vector2d> normals_;
};

// Sutherland-Hodgman: `poly` becomes its part with n . X <= h (`scratch` holds the result first).
void clip(Polygon& poly, const Point& n, double h, Polygon& scratch) {
  scratch.clear();
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Point& a = poly[i];
    const Point& b = poly[(i + 1) % poly.size()];
    const double da = n.dot(a) - h, db = n.dot(b) - h;
    if (da <= 0.0) scratch.push_back(a);
    if ((da < 0.0 && db > 0.0) || (da > 0.0 && db < 0.0)) scratch.push_back(a + (da / (da - db)) * (b - a));
  }
  poly.swap(scratch);
}

double area(const Polygon& poly) {
  Point a = Point::Zero();
  for (std::size_t i = 2; i < poly.size(); ++i) a += (poly[i - 1] - poly[0]).cross(poly[i] - poly[0]);
  return 0.5 * a.norm();
}

// Faces of a computed cell relative to its particle: ordered polygons on the planes n . X = h.
struct CellFaces {
  std::vector<Point> vertex;
  std::vector<Polygon> polygon;
  std::vector<Point> normal;
  std::vector<double> height;
};

CellFaces cell_faces(voro::voronoicell& c) {
  std::vector<double> normals, vertices;
  std::vector<int> faces;
  c.normals(normals);
  c.face_vertices(faces);
  c.vertices(vertices);
  CellFaces out;
  for (std::size_t i = 0; i < vertices.size(); i += 3)
    out.vertex.emplace_back(vertices[i], vertices[i + 1], vertices[i + 2]);
  // face_vertices lists each face as (count, vertex ids in order), in the order of normals().
  for (std::size_t f = 0, k = 0; f < normals.size() / 3; ++f, k += faces[k] + 1) {
    Polygon poly;
    for (int j = 1; j <= faces[k]; ++j) poly.push_back(out.vertex[faces[k + j]]);
    const Point n(normals[3 * f], normals[3 * f + 1], normals[3 * f + 2]);
    out.height.push_back(n.dot(poly[0]));
    out.normal.push_back(n);
    out.polygon.push_back(std::move(poly));
  }
  return out;
}

// Volume of the part of the cell beyond triangle t as seen from the particle (the origin): inside
// the cone from the origin through t, past t's plane n . X = h. Its faces facing away from the
// origin are pieces of the cell's faces, and t clipped to the cell faces towards it; each piece
// adds (its plane's distance from the origin) x (area) / 3, the piece of t with a minus sign.
// `piece` and `scratch` are buffers.
double volume_beyond(const CellFaces& cell, const std::array<Point, 3>& t, const Point& n, double h, Polygon& piece,
                     Polygon& scratch) {
  const double s = h > 0.0 ? 1.0 : -1.0;
  // Quick exits: no cell vertex beyond t's plane, or all of t outside one face's plane.
  if (std::none_of(cell.vertex.begin(), cell.vertex.end(), [&](const Point& v) { return s * (n.dot(v) - h) > 0.0; }))
    return 0.0;
  for (std::size_t f = 0; f < cell.normal.size(); ++f) {
    const Point& m = cell.normal[f];
    if (m.dot(t[0]) > cell.height[f] && m.dot(t[1]) > cell.height[f] && m.dot(t[2]) > cell.height[f]) return 0.0;
  }
  piece.assign(t.begin(), t.end());
  for (std::size_t f = 0; f < cell.normal.size() && piece.size() >= 3; ++f)
    clip(piece, cell.normal[f], cell.height[f], scratch);
  if (piece.size() < 3) return 0.0;  // t misses the cell, so no part of the cell lies beyond t
  double sum = -std::abs(h) * area(piece);
  for (std::size_t f = 0; f < cell.normal.size(); ++f) {
    const Polygon& face = cell.polygon[f];
    if (std::none_of(face.begin(), face.end(), [&](const Point& v) { return s * (n.dot(v) - h) > 0.0; })) continue;
    piece = face;
    clip(piece, -s * n, -s * h, scratch);
    for (int i = 0; i < 3 && piece.size() >= 3; ++i) clip(piece, -s * t[i].cross(t[(i + 1) % 3]), 0.0, scratch);
    if (piece.size() >= 3) sum += cell.height[f] * area(piece);
  }
  return sum / 3.0;
}

// One contact-surface triangle and its plane normal . X = height (normal outward, unit).
struct Facet {
  std::array<Point, 3> corner;
  Point normal;
  double height;
  Box box;  // of the corners
};

// Doubled signed area of (a, b, p) projected on (y, z), always evaluated from the same end of the
// edge so that the two facets sharing it see exactly opposite values.
double edge_side(const Point& a, const Point& b, const Point& p) {
  const bool flip = b.y() < a.y() || (b.y() == a.y() && b.z() < a.z());
  const Point& s = flip ? b : a;
  const Point& e = flip ? a : b;
  const double side = (e.y() - s.y()) * (p.z() - s.z()) - (e.z() - s.z()) * (p.y() - s.y());
  return flip ? -side : side;
}

// Whether the ray from p along +x crosses the facet. A ray through an edge or vertex is decided as
// if p were moved by dz >> dy > 0 (a fixed perturbation), so it counts once per sheet it crosses.
bool ray_crosses(const Facet& f, const Point& p) {
  if (f.normal.x() == 0.0) return false;  // edge-on in the projection
  const bool ccw = f.normal.x() > 0.0;    // projected orientation on (y, z)
  const std::array<Point, 3> v = ccw ? f.corner : std::array<Point, 3>{f.corner[0], f.corner[2], f.corner[1]};
  for (int i = 0; i < 3; ++i) {
    const Point& s = v[i];
    const Point& e = v[(i + 1) % 3];
    const double side = edge_side(s, e, p);
    const double du = e.y() - s.y(), dv = e.z() - s.z();
    if (side < 0.0 || (side == 0.0 && !(du > 0.0 || (du == 0.0 && dv < 0.0)))) return false;
  }
  return (f.height - f.normal.y() * p.y() - f.normal.z() * p.z()) / f.normal.x() > p.x();
}

// Membrane closure: the contact surface's facets between the platens, binned in a uniform grid.
// A ray from the particle centre leaves the specimen once more than it enters, each time through a
// facet, so the cell's part inside the surface is the cell less the parts beyond the facets it
// meets, outward-facing ones counted +, inward-facing ones -: exact for a closed surface, convex
// or not (the hexagonal-lattice tube is not: its ring edges are valleys).
class ContactClosure {
 public:
  // Lengths in units of `unit` (m), bottom_z and top_z included.
  ContactClosure(const ContactSurface& m, double bottom_z, double top_z, double unit) {
    const std::vector<Point> moved = offset_surface(m.triangles, m.nodes, m.offset);
    double extent = 0.0;
    for (const auto& t : m.triangles) {
      Facet f{{moved[t[0]] / unit, moved[t[1]] / unit, moved[t[2]] / unit}, Point::Zero(), 0.0, Box()};
      for (const Point& c : f.corner) f.box.extend(c);
      const Point normal = (f.corner[1] - f.corner[0]).cross(f.corner[2] - f.corner[0]);
      if (f.box.max().z() < bottom_z || f.box.min().z() > top_z || normal.norm() == 0.0) continue;
      f.normal = normal.normalized();
      f.height = f.normal.dot(f.corner[0]);
      facets_.push_back(f);
      bounds_.extend(f.box);
      extent += f.box.sizes().maxCoeff();
    }
    if (facets_.empty()) throw Error(kWhat + ": no membrane triangle lies between the platens");
    bounds_.min().z() = std::max(bounds_.min().z(), bottom_z);
    bounds_.max().z() = std::min(bounds_.max().z(), top_z);
    // Bins about one facet wide, at most 2^22 of them.
    bin_ = std::max(extent / facets_.size(), std::cbrt(bounds_.volume() / (1 << 22)));
    for (int d = 0; d < 3; ++d) dims_[d] = std::max(1, static_cast<int>(std::ceil(bounds_.sizes()[d] / bin_)));
    fill_bins();
    stamp_.assign(facets_.size(), 0);
  }

  const Box& bounds() const { return bounds_; }

  // Ray parity along +x; only the bins of p's column lying ahead of it can hold a crossing.
  bool inside(const Point& p) {
    int crossings = 0;
    for_each_facet(p, Point(bounds_.max().x(), p.y(), p.z()), [&](int f) { crossings += ray_crosses(facets_[f], p); });
    return crossings % 2 == 1;
  }

  // Volume of the computed cell of the particle at p that lies inside the contact surface; the
  // planar facets of the triangulated surface stand for the membrane's contact surface.
  double volume_inside(voro::voronoicell& c, const Point& p) {
    std::vector<double> v;
    c.vertices(p.x(), p.y(), p.z(), v);
    Box cell;
    for (std::size_t i = 0; i < v.size(); i += 3) cell.extend(Point(v[i], v[i + 1], v[i + 2]));
    near_.clear();
    for_each_facet(cell.min(), cell.max(), [&](int i) {
      if (facets_[i].box.intersects(cell)) near_.push_back(i);
    });
    double volume = c.volume();
    if (near_.empty()) return volume;
    const CellFaces faces = cell_faces(c);
    for (int i : near_) {
      const Facet& f = facets_[i];
      const double h = f.height - f.normal.dot(p);  // of the facet's plane above the centre
      if (h == 0.0) continue;                       // seen edge-on: nothing lies beyond it
      const std::array<Point, 3> t{f.corner[0] - p, f.corner[1] - p, f.corner[2] - p};
      volume -= (h > 0.0 ? 1.0 : -1.0) * volume_beyond(faces, t, f.normal, h, piece_, scratch_);
    }
    return volume;
  }

 private:
  std::array<int, 3> bin_of(const Point& x) const {
    std::array<int, 3> b;
    for (int d = 0; d < 3; ++d) {
      const int i = static_cast<int>(std::floor((x[d] - bounds_.min()[d]) / bin_));
      b[d] = std::clamp(i, 0, dims_[d] - 1);
    }
    return b;
  }
  int flat(int i, int j, int k) const { return (k * dims_[1] + j) * dims_[0] + i; }

  // Calls visit(facet) once for every facet listed in a bin overlapping the box [lo, hi].
  template <class Visit>
  void for_each_facet(const Point& lo, const Point& hi, Visit visit) {
    const auto a = bin_of(lo), b = bin_of(hi);
    ++visit_;
    for (int k = a[2]; k <= b[2]; ++k)
      for (int j = a[1]; j <= b[1]; ++j)
        for (int i = a[0]; i <= b[0]; ++i) {
          const int bin = flat(i, j, k);
          for (int m = first_[bin]; m < first_[bin + 1]; ++m) {
            const int f = members_[m];
            if (stamp_[f] == visit_) continue;
            stamp_[f] = visit_;
            visit(f);
          }
        }
  }

  // Compressed rows: the facets of bin b are members_[first_[b] .. first_[b + 1]).
  void fill_bins() {
    first_.assign(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2] + 1, 0);
    auto each_bin = [&](const Facet& f, auto&& act) {
      const auto a = bin_of(f.box.min()), b = bin_of(f.box.max());
      for (int k = a[2]; k <= b[2]; ++k)
        for (int j = a[1]; j <= b[1]; ++j)
          for (int i = a[0]; i <= b[0]; ++i) act(flat(i, j, k));
    };
    for (const Facet& f : facets_) each_bin(f, [&](int bin) { ++first_[bin + 1]; });
    for (std::size_t b = 1; b < first_.size(); ++b) first_[b] += first_[b - 1];
    members_.resize(first_.back());
    std::vector<int> next(first_.begin(), first_.end() - 1);
    for (std::size_t f = 0; f < facets_.size(); ++f)
      each_bin(facets_[f], [&](int bin) { members_[next[bin]++] = static_cast<int>(f); });
  }

  std::vector<Facet> facets_;
  Box bounds_;
  double bin_ = 0.0;
  std::array<int, 3> dims_{};
  std::vector<int> first_, members_;
  std::vector<int> stamp_;  // visit_ of the last query that saw each facet, to report it once
  int visit_ = 0;
  std::vector<int> near_;    // facets whose boxes overlap the current cell's
  Polygon piece_, scratch_;  // clipping buffers, kept to spare allocations
};

using Inside = std::function<bool(const Point&)>;                            // point in units
using CellVolume = std::function<double(voro::voronoicell&, const Point&)>;  // cell, centre in units
using MakeCellVolume = std::function<CellVolume()>;                         // one closure per thread

void check_platens(double bottom_z, double top_z) {
  if (!(std::isfinite(bottom_z) && std::isfinite(top_z) && top_z > bottom_z)) {
    throw Error(kWhat + ": top platen z = " + value_text(top_z) +
                " m must lie above the bottom platen z = " + value_text(bottom_z) + " m");
  }
}

// Sizes match, radii are positive; returns the mean radius, the length unit inside: voro++'s
// fixed tolerances (1e-11) assume cells of size about 1.
double check_spheres(const std::vector<Point>& centres, const std::vector<double>& radii) {
  if (centres.size() != radii.size()) {
    throw Error(kWhat + ": " + std::to_string(centres.size()) + " centres but " + std::to_string(radii.size()) +
                " radii");
  }
  if (centres.empty()) throw Error(kWhat + ": no particles");
  double sum = 0.0;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const std::string name = "radius of particle " + std::to_string(i);
    require_positive(kWhat, name.c_str(), radii[i], "m");
    if (!centres[i].allFinite()) throw Error(kWhat + ": centre of particle " + std::to_string(i) + " is not finite");
    sum += radii[i];
  }
  return sum / radii.size();
}

void check_inside(const std::vector<Point>& centres, double bottom_z, double top_z, double unit, const Inside& inside,
                  const std::string& closure) {
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const Point& c = centres[i];
    const std::string where = kWhat + ": particle " + std::to_string(i) + " at " + point_text(c);
    if (!(c.z() > bottom_z && c.z() < top_z)) {
      throw Error(where + " lies outside the platens z = " + value_text(bottom_z) + " .. " + value_text(top_z) + " m");
    }
    if (!inside(c / unit)) throw Error(where + " lies outside " + closure);
  }
}

// The core must lie between the platens, and its side surface (sampled) inside the closure.
void check_core(const CoreRegion& core, double bottom_z, double top_z, double unit, const Inside& inside,
                const std::string& closure) {
  require_positive(kWhat, "core radius", core.radius, "m");
  if (!(core.z_lo < core.z_hi && core.z_lo >= bottom_z && core.z_hi <= top_z)) {
    throw Error(kWhat + ": core z = " + value_text(core.z_lo) + " .. " + value_text(core.z_hi) +
                " m must be an increasing range between the platens z = " + value_text(bottom_z) + " .. " +
                value_text(top_z) + " m");
  }
  constexpr int kAngles = 64, kHeights = 9;
  for (int h = 0; h < kHeights; ++h)
    for (int a = 0; a < kAngles; ++a) {
      const double phi = 2.0 * M_PI * a / kAngles, z = core.z_lo + (core.z_hi - core.z_lo) * h / (kHeights - 1);
      if (!inside(Point(core.radius * std::cos(phi), core.radius * std::sin(phi), z) / unit)) {
        throw Error(kWhat + ": core radius = " + value_text(core.radius) + " m reaches outside " + closure +
                    " (at z = " + value_text(z) + " m)");
      }
    }
}

bool in_core(const CoreRegion& core, const Point& c) {
  return std::hypot(c.x(), c.y()) <= core.radius && c.z() >= core.z_lo && c.z() <= core.z_hi;
}

// Radical tessellation inside `box` (in units; its z range is the platens), each cell closed by
// a closure from make_cell_volume, summed in input order. Each of `threads` threads has its own
// container (voro++'s radical search keeps its scratch there) and closure and computes every
// threads-th cell: a cell does not depend on who computes it, so neither does the result.
// With `core_only` only the cells of the core's particles are computed (the others count 0 in
// `total`): a cell depends on its neighbours, not on which other cells are computed.
VoronoiVolume tessellate(const std::vector<Point>& centres, const std::vector<double>& radii, double unit,
                         const Box& box, const MakeCellVolume& make_cell_volume, const CoreRegion& core,
                         bool with_cell_volumes, int threads, bool core_only = false) {
  const int n = static_cast<int>(centres.size());
  const Point size = box.sizes();
  // About 5.6 particles per block, as voro++'s own pre_container chooses: O(N) neighbour search.
  const double per_length = std::cbrt(n / (5.6 * size.prod()));
  std::array<int, 3> blocks;
  for (int d = 0; d < 3; ++d) blocks[d] = std::clamp(static_cast<int>(size[d] * per_length) + 1, 1, 1024);

  std::vector<double> volume(n, 0.0);
  bool on_edge = false;
  std::exception_ptr failure;
#pragma omp parallel num_threads(std::max(1, threads))
  {
    try {
      voro::container_poly con(box.min().x(), box.max().x(), box.min().y(), box.max().y(), box.min().z(), box.max().z(),
                               blocks[0], blocks[1], blocks[2], false, false, false, 8);
      for (int i = 0; i < n; ++i) {
        const Point c = centres[i] / unit;
        con.put(i, c.x(), c.y(), c.z(), radii[i] / unit);
      }
      if (con.total_particles() != n) {
#pragma omp atomic write
        on_edge = true;
      } else {
        const CellVolume cell_volume = make_cell_volume();
        const int me = omp_get_thread_num(), team = omp_get_num_threads();
        voro::voronoicell cell;
        voro::c_loop_all loop(con);
        // The closure acts on the finished cell, not as a container wall (which would cut the initial
        // whole-box cell first): plane cuts commute, and the finished cell bounds the facets to look at.
        int k = 0;
        if (loop.start()) do {
            if (core_only && !in_core(core, centres[loop.pid()])) continue;
            if (k++ % team != me) continue;
            double x, y, z;
            loop.pos(x, y, z);
            if (con.compute_cell(cell, loop)) volume[loop.pid()] = cell_volume(cell, Point(x, y, z)) * unit * unit * unit;
          } while (loop.inc());
      }
    } catch (...) {
#pragma omp critical(flexmem_voronoi_failure)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
  if (on_edge) throw Error(kWhat + ": a particle lies on the container's edge");

  VoronoiVolume out;
  for (int i = 0; i < n; ++i) {
    out.total += volume[i];
    if (in_core(core, centres[i])) {
      ++out.core_particles;
      out.core_solid += 4.0 / 3.0 * M_PI * radii[i] * radii[i] * radii[i];
      out.core_cells += volume[i];
    }
  }
  if (!core.defined()) {
    out.core_porosity = std::numeric_limits<double>::quiet_NaN();
  } else if (out.core_particles == 0) {
    throw Error(kWhat + ": no particle centre lies in the core (radius " + value_text(core.radius) +
                " m, z = " + value_text(core.z_lo) + " .. " + value_text(core.z_hi) + " m)");
  } else {
    out.core_porosity = 1.0 - out.core_solid / out.core_cells;
  }
  if (with_cell_volumes) out.cell_volumes = std::move(volume);
  return out;
}

}  // namespace

CoreRegion default_core_region(double specimen_radius, double bottom_z, double top_z, double max_diameter) {
  require_positive(kWhat, "max diameter", max_diameter, "m");
  if (!(specimen_radius > 2.0 * max_diameter)) {
    throw Error(kWhat + ": specimen radius = " + value_text(specimen_radius) +
                " m must exceed 2 d_max = " + value_text(2.0 * max_diameter) + " m for a default core");
  }
  check_platens(bottom_z, top_z);
  const double h = top_z - bottom_z;
  return {specimen_radius - 2.0 * max_diameter, bottom_z + 0.25 * h, bottom_z + 0.75 * h};
}

VoronoiVolume voronoi_volume(const std::vector<Point>& centres, const std::vector<double>& radii, double bottom_z,
                             double top_z, const RigidCylinder& wall, const CoreRegion& core, bool with_cell_volumes,
                             int threads) {
  check_platens(bottom_z, top_z);
  const double unit = check_spheres(centres, radii);
  require_positive(kWhat, "wall radius", wall.radius, "m");
  if (wall.sides < 3) reject(kWhat, "wall sides", wall.sides, "", ">= 3");
  PolygonWall polygon(wall.radius / unit, wall.sides);
  const Inside inside = [&](const Point& x) { return polygon.point_inside(x.x(), x.y(), x.z()); };
  const std::string name = "the rigid wall (radius " + value_text(wall.radius) + " m)";
  check_inside(centres, bottom_z, top_z, unit, inside, name);
  if (core.defined()) check_core(core, bottom_z, top_z, unit, inside, name);
  const double corner = wall.radius / std::cos(M_PI / wall.sides) / unit;  // polygon circumradius
  const Box box(Point(-corner, -corner, bottom_z / unit), Point(corner, corner, top_z / unit));
  const MakeCellVolume cut = [&] {  // one wall per thread: cut_cell is not const
    return CellVolume([wall = polygon](voro::voronoicell& c, const Point& p) mutable {
      return wall.cut_cell(c, p.x(), p.y(), p.z()) ? c.volume() : 0.0;
    });
  };
  if (with_cell_volumes) return tessellate(centres, radii, unit, box, cut, core, true, threads);
  // The cells tile the prism, so its volume is their total; the cells at the wall, cut by up to
  // a hundred sides each, were most of the work and are needed for nothing else.
  VoronoiVolume out = tessellate(centres, radii, unit, box, cut, core, false, threads, /*core_only=*/true);
  const double section = wall.sides * wall.radius * wall.radius * std::tan(M_PI / wall.sides);
  out.total = section * (top_z - bottom_z);
  return out;
}

VoronoiVolume voronoi_volume(const std::vector<Point>& centres, const std::vector<double>& radii, double bottom_z,
                             double top_z, const ContactSurface& membrane, const CoreRegion& core,
                             bool with_cell_volumes, int threads) {
  check_platens(bottom_z, top_z);
  const double unit = check_spheres(centres, radii);
  require_non_negative(kWhat, "membrane offset", membrane.offset, "m");
  ContactClosure surface(membrane, bottom_z / unit, top_z / unit, unit);
  const Inside inside = [&](const Point& x) { return surface.inside(x); };
  const std::string name = "the membrane's contact surface";
  check_inside(centres, bottom_z, top_z, unit, inside, name);
  if (core.defined()) check_core(core, bottom_z, top_z, unit, inside, name);
  // The facets' bounding box, a hair wider: voro++ drops a particle on the container's far edge.
  const Box& b = surface.bounds();
  const Point margin(1e-9 * b.sizes().x(), 1e-9 * b.sizes().y(), 0.0);
  const Box box(Point(b.min().x(), b.min().y(), bottom_z / unit) - margin,
                Point(b.max().x(), b.max().y(), top_z / unit) + margin);
  const MakeCellVolume close = [&] {  // one copy of the surface per thread: it keeps clipping scratch
    return CellVolume([mine = surface](voro::voronoicell& c, const Point& p) mutable { return mine.volume_inside(c, p); });
  };
  if (with_cell_volumes) return tessellate(centres, radii, unit, box, close, core, true, threads);
  // The cells tile the region inside the contact surface, so its Eq. 28 volume is their total;
  // clipping the cells at the surface was most of the work and is needed for nothing else.
  VoronoiVolume out = tessellate(centres, radii, unit, box, close, core, false, threads, /*core_only=*/true);
  out.total = specimen_volume(membrane.triangles, membrane.nodes, bottom_z, top_z, membrane.offset).divergence;
  return out;
}

}  // namespace flexmem::triaxial
