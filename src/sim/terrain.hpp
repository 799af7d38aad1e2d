// Modular rough terrain (paper §II-A, §V-B): blocks of a filling material along the track,
// separated by rigid connector blocks, on the rigid floor. Each block is a box (the packed layer)
// topped by a seeded row of grains, all with the material's friction and soft-contact parameters
// (solref/solimp); see docs/terrain.md. The robot is planar, so a grain is a capsule lying across
// the track (its sagittal section is the grain's profile): analytic sphere-capsule contacts keep
// a block at a handful of contacts per foot, where a height field gave dozens and ran at 1x.
#pragma once

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "config/config.hpp"

namespace stride::sim {

/// A filling material as contact physics + grain geometry.
struct TerrainMaterial {
  std::string name;
  double friction = 1.0;                    ///< sliding friction against the foot
  std::array<double, 2> solref{0.02, 1.0};  ///< contact time constant (s), damping ratio
  std::array<double, 5> solimp{0.9, 0.95, 0.001, 0.5, 2.0};
  double grain_radius_m = 0.005;  ///< footprint radius of one grain
  double grain_height_m = 0.005;  ///< how far a grain stands above the layer
};

/// One block of the track, [x_start, x_end) along x.
struct TerrainBlock {
  int material = -1;  ///< index into TerrainParams::materials
  double x_start_m = 0.0;
  double x_end_m = 0.0;
};

struct TerrainParams {
  std::vector<TerrainMaterial> materials;  ///< the catalogue
  /// The rigid floor's contact (start area, connectors, after the track): foot friction and the
  /// floor's solref/solimp; filled in by the simulation from the robot and sim.floor.
  TerrainMaterial rigid;
  double start_x_m = 0.0;
  double depth_m = 0.05;             ///< depth of a block (and how far the floor sinks)
  std::vector<TerrainBlock> blocks;  ///< laid out along the track
  double width_m = 0.12;             ///< across the track (both feet walk within it)
  bool empty() const { return blocks.empty(); }
};

/// Reads `sim.terrain` (layout + the materials it names). An empty `blocks` list = rigid floor.
TerrainParams parse_terrain_params(const config::Section& sim);

/// One piece of track geometry: a block's packed layer (box) or one grain (capsule across the
/// track), in world coordinates (x along the track, z up).
struct TerrainPiece {
  double x_m = 0.0;
  double z_m = 0.0;       ///< centre height
  double half_x_m = 0.0;  ///< box: half length; capsule: radius
  double half_z_m = 0.0;  ///< box: half height; capsule: unused
  int material = -1;      ///< -1: rigid
};

/// The generated track and the MuJoCo geoms that stand for it.
///
/// MuJoCo 2.2.2 pays for every geom on every step (frames, broad and mid phase): a 6 m track of
/// chickpeas is ~700 geoms and ran 29x slower than the rigid floor. The robot only ever touches
/// the track within a few decimetres of its pitch axis, so the model holds two small pools of
/// geoms (boxes, capsules) that update() moves onto the pieces inside a window around the robot.
/// A piece keeps its pool slot (index modulo pool size) for as long as it is in the window, so
/// no geom is moved while a foot can touch it.
class TerrainTrack {
 public:
  /// Generates the pieces (seeded: the same seed gives the same track).
  TerrainTrack(const TerrainParams& params, std::uint64_t seed);
  /// <worldbody> XML of the pools (parked below the floor until update()).
  std::string xml() const;
  /// Finds the pool geoms in a model built from xml(); throws std::runtime_error if missing.
  void bind(const mjModel* model);
  /// Places the pieces within window_m of x_center_m into the pools.
  void update(mjModel* model, double x_center_m);
  bool empty() const { return boxes_.empty() && grains_.empty(); }
  std::size_t grain_count() const { return grains_.size(); }
  const std::vector<TerrainPiece>& grains() const { return grains_; }
  const std::vector<TerrainPiece>& boxes() const { return boxes_; }
  /// Half width of the window of pieces kept in the model (m).
  static constexpr double kWindow_m = 0.5;

 private:
  struct Pool {
    std::vector<int> geom;      // geom id per slot
    std::vector<long> holding;  // piece index per slot (-1: parked)
  };
  static int pool_size(const std::vector<TerrainPiece>& pieces);
  void place(mjModel* model, Pool& pool, const std::vector<TerrainPiece>& pieces, bool capsule,
             double x_center_m);

  TerrainParams params_;
  std::vector<TerrainPiece> boxes_;   // sorted by x
  std::vector<TerrainPiece> grains_;  // sorted by x
  Pool box_pool_, grain_pool_;
  int box_slots_ = 0, grain_slots_ = 0;
};

/// Index of the material under x (-1: rigid floor or connector).
int material_at(const TerrainParams& params, double x_m);

}  // namespace stride::sim
