#include "sim/terrain.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <stdexcept>

namespace stride::sim {
namespace {

// Uniform double in [0, 1) from raw generator output (library-independent).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

TerrainParams parse_terrain_params(const config::Section& sim) {
  TerrainParams p;
  const auto t = sim.child("terrain");
  p.width_m = t.number("width_m", 0.05, 2.0);
  const double start = t.number("start_x_m", -100.0, 100.0);
  p.start_x_m = start;
  p.depth_m = t.number("depth_m", 0.005, 0.5);
  const double block_len = t.number("block_length_m", 0.05, 20.0);
  const double connector = t.number("connector_length_m", 0.0, 5.0);
  const int repeat = t.integer("repeat", 1, 1000);

  // The catalogue: every material is read (and validated), whether this track uses it or not.
  const auto cat = t.child("materials");
  for (const auto& name : cat.keys()) {
    const auto m = cat.child(name);
    TerrainMaterial mat;
    mat.name = name;
    mat.friction = m.number("friction", 0.01, 5.0);
    const auto sr = m.numbers("solref", 2, 1e-4, 10.0);
    mat.solref = {sr[0], sr[1]};
    const auto si = m.numbers("solimp", 5, 0.0, 10.0);
    for (int i = 0; i < 5; ++i) mat.solimp[i] = si[i];
    mat.grain_radius_m = m.number("grain_radius_m", 1e-4, 0.1);
    mat.grain_height_m = m.number("grain_height_m", 0.0, 0.1);
    if (mat.grain_height_m > 2.0 * mat.grain_radius_m) {
      m.fail("grain_height_m", "must be at most the grain diameter (2 grain_radius_m)");
    }
    p.materials.push_back(mat);
  }

  std::vector<int> sequence;
  const auto names = t.has("blocks") ? t.strings("blocks") : std::vector<std::string>{};
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto it = std::find_if(p.materials.begin(), p.materials.end(),
                                 [&](const TerrainMaterial& m) { return m.name == names[i]; });
    if (it == p.materials.end()) {
      std::string known;
      for (const auto& m : p.materials) known += (known.empty() ? "" : ", ") + m.name;
      t.fail("blocks",
             "'" + names[i] + "' is not a material of sim.terrain.materials (" + known + ")");
    }
    sequence.push_back(static_cast<int>(it - p.materials.begin()));
  }
  for (const auto& m : p.materials) {
    if (m.grain_height_m > p.depth_m) t.fail("depth_m", "must be at least every grain height");
  }
  double x = start;
  for (int r = 0; r < repeat && !sequence.empty(); ++r) {
    for (int m : sequence) {
      p.blocks.push_back({m, x, x + block_len});
      x += block_len + connector;
    }
  }
  return p;
}

TerrainTrack::TerrainTrack(const TerrainParams& p, std::uint64_t seed) : params_(p) {
  // A level track: the floor plane sinks by depth_m, rigid boxes (start, connectors, end) and
  // the filled blocks have their top at z = 0, grains stand out of the filling.
  auto rigid_box = [&](double x0, double x1) {
    if (x1 > x0) {
      boxes_.push_back({0.5 * (x0 + x1), -0.5 * p.depth_m, 0.5 * (x1 - x0), 0.5 * p.depth_m, -1});
    }
  };
  constexpr double kRigidRun_m = 5.0;  // rigid floor before and after the blocks
  double rigid_from = p.blocks.empty() ? 0.0 : p.start_x_m - kRigidRun_m;
  for (std::size_t i = 0; i < p.blocks.size(); ++i) {
    const TerrainBlock& b = p.blocks[i];
    const TerrainMaterial& m = p.materials[b.material];
    const double half_x = 0.5 * (b.x_end_m - b.x_start_m);
    rigid_box(rigid_from, b.x_start_m);
    rigid_from = b.x_end_m;
    boxes_.push_back({b.x_start_m + half_x, -0.5 * p.depth_m, half_x, 0.5 * p.depth_m, b.material});
    if (m.grain_height_m <= 0.0) continue;
    // Grains one diameter apart with jittered position, size and height: a packed single layer
    // of the filling, different in every block and seed.
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + i + 1);
    const double spacing = 2.0 * m.grain_radius_m;
    for (double gx = b.x_start_m + m.grain_radius_m; gx < b.x_end_m; gx += spacing) {
      const double jitter = (uniform01(rng) - 0.5) * 0.5 * spacing;
      const double r = m.grain_radius_m * (0.8 + 0.4 * uniform01(rng));
      // Jittered, but inside its block: a grain on a connector would give the connector this
      // material's contact while material_at() reports rigid floor.
      const double x = std::clamp(gx + jitter, b.x_start_m + r, b.x_end_m - r);
      const double top = m.grain_height_m * (0.6 + 0.4 * uniform01(rng));
      grains_.push_back({x, top - r, r, 0.0, b.material});
    }
  }
  if (!p.blocks.empty()) rigid_box(rigid_from, rigid_from + kRigidRun_m);
  const auto by_x = [](const TerrainPiece& a, const TerrainPiece& b) { return a.x_m < b.x_m; };
  std::sort(boxes_.begin(), boxes_.end(), by_x);
  std::sort(grains_.begin(), grains_.end(), by_x);
  box_slots_ = pool_size(boxes_);
  grain_slots_ = pool_size(grains_);
}

int TerrainTrack::pool_size(const std::vector<TerrainPiece>& pieces) {
  // The most pieces whose extent can overlap one window, plus one for the edges.
  int best = 0;
  std::size_t lo = 0;
  for (std::size_t hi = 0; hi < pieces.size(); ++hi) {
    while (pieces[hi].x_m - pieces[hi].half_x_m - (pieces[lo].x_m + pieces[lo].half_x_m) >
           2.0 * kWindow_m) {
      ++lo;
    }
    best = std::max(best, static_cast<int>(hi - lo + 1));
  }
  return pieces.empty() ? 0 : best + 1;
}

std::string TerrainTrack::xml() const {
  std::ostringstream w;
  w.precision(10);
  // Parked 10 m below the floor with a non-trivial frame, so MuJoCo keeps their positions in
  // geom_pos (geom_sameframe = 0) and update() can move them.
  for (int k = 0; k < box_slots_; ++k) {
    w << "    <geom name=\"terrain_box_" << k << "\" type=\"box\" pos=\"0 0 -10\" size=\"0.1 "
      << 0.5 * params_.width_m << " 0.01\" contype=\"0\" conaffinity=\"1\" priority=\"1\" "
      << "condim=\"3\" rgba=\"0.45 0.38 0.3 1\"/>\n";
  }
  for (int k = 0; k < grain_slots_; ++k) {
    w << "    <geom name=\"terrain_grain_" << k
      << "\" type=\"capsule\" pos=\"0 0 -10\" size=\"0.01 " << 0.5 * params_.width_m
      << "\" euler=\"1.5707963267948966 0 0\" contype=\"0\" "
      << "conaffinity=\"1\" priority=\"1\" condim=\"3\" rgba=\"0.6 0.5 0.35 1\"/>\n";
  }
  return w.str();
}

void TerrainTrack::bind(const mjModel* model) {
  auto find = [&](Pool& pool, int slots, const char* prefix) {
    pool.geom.assign(slots, -1);
    pool.holding.assign(slots, -1);
    for (int k = 0; k < slots; ++k) {
      const std::string name = prefix + std::to_string(k);
      pool.geom[k] = mj_name2id(model, mjOBJ_GEOM, name.c_str());
      if (pool.geom[k] < 0) throw std::runtime_error("terrain geom " + name + " not in the model");
    }
  };
  find(box_pool_, box_slots_, "terrain_box_");
  find(grain_pool_, grain_slots_, "terrain_grain_");
}

void TerrainTrack::place(mjModel* m, Pool& pool, const std::vector<TerrainPiece>& pieces,
                         bool capsule, double x_center) {
  const std::size_t slots = pool.geom.size();
  if (slots == 0) return;
  auto lo =
      std::lower_bound(pieces.begin(), pieces.end(), x_center - kWindow_m,
                       [](const TerrainPiece& p, double x) { return p.x_m + p.half_x_m < x; });
  // Park what left the window, then load what entered it.
  for (std::size_t k = 0; k < slots; ++k) {
    const long held = pool.holding[k];
    if (held < 0) continue;
    const TerrainPiece& p = pieces[held];
    if (p.x_m + p.half_x_m < x_center - kWindow_m || p.x_m - p.half_x_m > x_center + kWindow_m) {
      m->geom_pos[3 * pool.geom[k] + 2] = -10.0;
      pool.holding[k] = -1;
    }
  }
  for (auto it = lo; it != pieces.end() && it->x_m - it->half_x_m <= x_center + kWindow_m; ++it) {
    const long idx = it - pieces.begin();
    const std::size_t k = static_cast<std::size_t>(idx) % slots;
    if (pool.holding[k] == idx) continue;
    const int g = pool.geom[k];
    const TerrainMaterial& mat = it->material < 0 ? params_.rigid : params_.materials[it->material];
    m->geom_pos[3 * g + 0] = it->x_m;
    m->geom_pos[3 * g + 1] = 0.0;
    m->geom_pos[3 * g + 2] = it->z_m;
    const double half_y = 0.5 * params_.width_m;
    if (capsule) {
      m->geom_size[3 * g + 0] = it->half_x_m;
      m->geom_size[3 * g + 1] = half_y;
      m->geom_rbound[g] = it->half_x_m + half_y;
    } else {
      m->geom_size[3 * g + 0] = it->half_x_m;
      m->geom_size[3 * g + 1] = half_y;
      m->geom_size[3 * g + 2] = it->half_z_m;
      m->geom_rbound[g] =
          std::sqrt(it->half_x_m * it->half_x_m + half_y * half_y + it->half_z_m * it->half_z_m);
    }
    m->geom_friction[3 * g + 0] = mat.friction;
    m->geom_friction[3 * g + 1] = 0.005;
    m->geom_friction[3 * g + 2] = 0.0001;
    for (int j = 0; j < mjNREF; ++j) m->geom_solref[mjNREF * g + j] = mat.solref[j];
    for (int j = 0; j < mjNIMP; ++j) m->geom_solimp[mjNIMP * g + j] = mat.solimp[j];
    pool.holding[k] = idx;
  }
}

void TerrainTrack::update(mjModel* model, double x_center_m) {
  place(model, box_pool_, boxes_, false, x_center_m);
  place(model, grain_pool_, grains_, true, x_center_m);
}

int material_at(const TerrainParams& p, double x) {
  for (const auto& b : p.blocks) {
    if (x >= b.x_start_m && x < b.x_end_m) return b.material;
  }
  return -1;
}

}  // namespace stride::sim
