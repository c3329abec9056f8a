#pragma once
// What the bonded-ball and the FEM membrane share: the procedure of paper §5.1 around a closed
// membrane mesh. At installation the cell's cylinder goes and the nodes on or beyond the platen
// planes form the clamped bands; at release the rest goes free, the bands move with their platens
// (servo-driven, then at the shearing speed), a platen that passes a free node captures it into
// its band, and the Eq. 27 follower pressure acts on the nodes. Volumes (Eqs. 28-29) and sigma_3
// are measured on the membrane's contact surface.
#include <array>
#include <vector>

#include "triaxial/lateral_boundary.hpp"

namespace flexmem::triaxial {

class MembraneBoundary : public LateralBoundary {
 public:
  void enter_stage(TriaxialStage s) override;
  void before_step(TriaxialStage s, std::int64_t stage_step) override;
  void before_row(TriaxialStage s) override;
  BoundaryVolumes volumes() const override;
  // The consolidated cell's cross-section: the cylinder backs off while the membrane takes over, so
  // its radius then is no longer the specimen's.
  double section_area() const override;
  VoronoiVolume voronoi_cells(const std::vector<Eigen::Vector3d>& centres, const std::vector<double>& radii,
                              const CoreRegion& core) const override;
  double sigma3_measured(const BoundaryVolumes& volumes, double height) const override;
  double unbalanced_ratio() const override;
  bool installed(const HistoryRow& row) const override;
  BoundaryState save() const override;
  void restore(const BoundaryState& state) override;

 protected:
  explicit MembraneBoundary(const BoundaryContext& ctx) : ctx_(ctx) {}

  // ---- what the concrete membrane provides
  virtual int node_count() const = 0;
  virtual Eigen::Vector3d node(int k) const = 0;  // one node, without copying the membrane
  virtual Eigen::Vector3d node_force(int k) const = 0;  // net force on node k at the last step, N
  virtual void free_all_nodes() = 0;
  // A clamped node: fixed radially, moving with its platen at `velocity`.
  virtual void clamp(int k, const Eigen::Vector3d& velocity) = 0;
  virtual void apply_pressure(std::vector<Eigen::Vector3d> forces) = 0;  // N per node, until the next update
  // Outward radial force the specimen exerts on the membrane through contact, N.
  virtual double outward_contact_force() const = 0;
  // The contact surface lies this far inside the node positions (ball radius or t / 2), m.
  virtual double surface_offset() const = 0;
  // The concrete membrane's own state beyond the bands and the mesh.
  virtual void save_own(BoundaryState& state) const = 0;
  virtual void restore_own(const BoundaryState& state) = 0;

  // ---- the shared procedure
  // The membrane replaces the rigid cylinder: the specimen starts at rest, the wall goes.
  void remove_cylinder_wall();
  // membrane.placement = "handover": installed touching, free under pressure while the cylinder's
  // servo hands its load over (install stage); the cylinder goes at release.
  bool handover() const { return ctx_.c.membrane.placement == "handover"; }
  void begin_handover();
  // Bands: nodes on or beyond the platen planes (the rings sit on them up to mesh rounding).
  void find_bands(const std::vector<Eigen::Vector3d>& nodes);
  // Largest distance of a specimen particle's surface from the axis, m (where a touching membrane goes).
  double outermost_particle() const;
  double bottom() const { return bottom_z(ctx_.dem, ctx_.cell); }
  double top() const { return top_z(ctx_.dem, ctx_.cell); }

  BoundaryContext ctx_;
  std::vector<std::array<int, 3>> triangles_;  // the membrane mesh
  std::vector<int> band_;                      // clamped nodes

 private:
  void release();
  void follow_platens();
  void capture_by_platens();
  void update_platen_area();
  void update_pressure(std::int64_t stage_step);
  void hand_over_load();
  // Where Eq. 27 acts: the contact surface (membrane.pressure_surface = "contact") or the nodes.
  std::vector<Eigen::Vector3d> pressure_surface() const;
};

}  // namespace flexmem::triaxial
