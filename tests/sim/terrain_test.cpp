// Modular rough terrain (sim/terrain): the block layout read from sim.terrain, the seeded
// grains of TerrainTrack, the window of pooled geoms it keeps in the MuJoCo model, and that
// model as MujocoBackend builds it from a terrain scenario.
#include "sim/terrain.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "config/config.hpp"
#include "model/robot_description.hpp"
#include "sim/mujoco_backend.hpp"
#include "sim/mujoco_loader.hpp"
#include "world.hpp"

namespace stride::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kSimDefault = fs::path(STRIDE_CONFIG_DIR) / "sim" / "default.yaml";
const fs::path kMaterials = fs::path(STRIDE_CONFIG_DIR) / "terrain" / "materials.yaml";
const fs::path kChickpeas = fs::path(STRIDE_CONFIG_DIR) / "scenarios" / "terrain_chickpeas.yaml";

/// config/sim/default.yaml (the sim tree at its root) with some keys set.
TerrainParams DefaultTerrain(const Sets& sets) {
  config::Config c = config::Config::load_file(kSimDefault);
  for (const auto& [k, v] : sets) c.set(k, v);
  return parse_terrain_params(c.section(""));
}

int MaterialIndex(const TerrainParams& p, const std::string& name) {
  for (std::size_t i = 0; i < p.materials.size(); ++i) {
    if (p.materials[i].name == name) return static_cast<int>(i);
  }
  ADD_FAILURE() << "no material " << name;
  return -1;
}

bool SamePieces(const std::vector<TerrainPiece>& a, const std::vector<TerrainPiece>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].x_m != b[i].x_m || a[i].z_m != b[i].z_m || a[i].half_x_m != b[i].half_x_m ||
        a[i].half_z_m != b[i].half_z_m || a[i].material != b[i].material) {
      return false;
    }
  }
  return true;
}

/// The block that holds x (within `slack` of its ends), nullptr if none.
const TerrainBlock* BlockOf(const TerrainParams& p, double x, double slack = 0.0) {
  for (const auto& b : p.blocks) {
    if (x >= b.x_start_m - slack && x < b.x_end_m + slack) return &b;
  }
  return nullptr;
}

// --- Layout ------------------------------------------------------------------------------------

TEST(TerrainParams, LaysBlocksAndConnectorsFromStart) {
  const TerrainParams p = DefaultTerrain({{"terrain.blocks", "[chickpeas, pebbles]"}});
  EXPECT_DOUBLE_EQ(p.start_x_m, 0.4);
  EXPECT_DOUBLE_EQ(p.depth_m, 0.05);
  EXPECT_DOUBLE_EQ(p.width_m, 0.12);
  ASSERT_EQ(p.materials.size(), 4u);  // the whole catalogue, in file order
  EXPECT_EQ(p.materials[0].name, "poppy_seeds");
  EXPECT_EQ(p.materials[1].name, "pebbles");
  EXPECT_EQ(p.materials[2].name, "clay_pebbles");
  EXPECT_EQ(p.materials[3].name, "chickpeas");
  const int chickpeas = MaterialIndex(p, "chickpeas");
  const int pebbles = MaterialIndex(p, "pebbles");
  // The numbers are config/terrain/materials.yaml's.
  const config::Config raw = config::Config::load_file(kMaterials);
  for (const auto& mat : p.materials) {
    SCOPED_TRACE(mat.name);
    const auto m = raw.section(mat.name);
    EXPECT_DOUBLE_EQ(mat.friction, m.number("friction", 0.0, 10.0));
    EXPECT_DOUBLE_EQ(mat.solref[0], m.numbers("solref", 2, 0.0, 10.0)[0]);
    EXPECT_DOUBLE_EQ(mat.solimp[2], m.numbers("solimp", 5, 0.0, 10.0)[2]);
    EXPECT_DOUBLE_EQ(mat.grain_radius_m, m.number("grain_radius_m", 0.0, 1.0));
    EXPECT_DOUBLE_EQ(mat.grain_height_m, m.number("grain_height_m", 0.0, 1.0));
  }

  ASSERT_EQ(p.blocks.size(), 24u);  // [chickpeas, pebbles] x repeat 12
  EXPECT_FALSE(p.empty());
  for (std::size_t i = 0; i < p.blocks.size(); ++i) {
    const double x0 = 0.4 + static_cast<double>(i) * (0.5 + 0.05);
    EXPECT_EQ(p.blocks[i].material, i % 2 == 0 ? chickpeas : pebbles) << "block " << i;
    EXPECT_NEAR(p.blocks[i].x_start_m, x0, 1e-9) << "block " << i;
    EXPECT_NEAR(p.blocks[i].x_end_m - p.blocks[i].x_start_m, 0.5, 1e-9) << "block " << i;
    if (i > 0) {
      EXPECT_NEAR(p.blocks[i].x_start_m - p.blocks[i - 1].x_end_m, 0.05, 1e-9) << "block " << i;
    }
  }
  EXPECT_NEAR(p.blocks.back().x_end_m, 0.4 + 24 * 0.55 - 0.05, 1e-9);
}

TEST(TerrainParams, LayoutFollowsItsKeys) {
  const TerrainParams p = DefaultTerrain({{"terrain.blocks", "[clay_pebbles]"},
                                          {"terrain.start_x_m", "-1.0"},
                                          {"terrain.block_length_m", "0.3"},
                                          {"terrain.connector_length_m", "0.0"},
                                          {"terrain.repeat", "3"}});
  ASSERT_EQ(p.blocks.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(p.blocks[i].x_start_m, -1.0 + 0.3 * i, 1e-12);
    EXPECT_NEAR(p.blocks[i].x_end_m, -0.7 + 0.3 * i, 1e-12);
    EXPECT_EQ(p.blocks[i].material, MaterialIndex(p, "clay_pebbles"));
  }
}

TEST(TerrainParams, NoBlocksIsTheRigidFloor) {
  const TerrainParams p = DefaultTerrain({});
  EXPECT_TRUE(p.empty());
  EXPECT_EQ(p.materials.size(), 4u);  // still read and validated
  const TerrainTrack track(p, 1);
  EXPECT_TRUE(track.empty());
  EXPECT_EQ(track.xml(), "");
  EXPECT_EQ(material_at(p, 1.0), -1);
}

TEST(TerrainParams, UnknownMaterialListsTheKnownOnes) {
  try {
    (void)DefaultTerrain({{"terrain.blocks", "[chickpeas, gravel]"}});
    FAIL() << "no ConfigError";
  } catch (const config::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_THAT(m, HasSubstr("terrain.blocks"));
    EXPECT_THAT(m, HasSubstr("gravel"));
    for (const char* known : {"poppy_seeds", "pebbles", "clay_pebbles", "chickpeas"}) {
      EXPECT_THAT(m, HasSubstr(known));
    }
  }
}

TEST(TerrainParams, GrainsMustFitTheBlock) {
  EXPECT_THROW(
      (void)DefaultTerrain({{"terrain.blocks", "[pebbles]"}, {"terrain.depth_m", "0.005"}}),
      config::ConfigError);
  try {
    (void)DefaultTerrain({{"terrain.materials.chickpeas.grain_height_m", "0.01"}});
    FAIL() << "no ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("chickpeas.grain_height_m"));
  }
}

TEST(MaterialAt, BlockMaterialInsideAndRigidOnConnectors) {
  const TerrainParams p = DefaultTerrain({{"terrain.blocks", "[chickpeas, pebbles]"}});
  const int chickpeas = MaterialIndex(p, "chickpeas");
  const int pebbles = MaterialIndex(p, "pebbles");
  EXPECT_EQ(material_at(p, 0.0), -1);  // the start area
  EXPECT_EQ(material_at(p, 0.3999), -1);
  EXPECT_EQ(material_at(p, 0.4), chickpeas);  // [x_start, x_end)
  EXPECT_EQ(material_at(p, 0.65), chickpeas);
  EXPECT_EQ(material_at(p, 0.8999), chickpeas);
  EXPECT_EQ(material_at(p, 0.925), -1);  // connector 0.9 .. 0.95
  EXPECT_EQ(material_at(p, 1.0), pebbles);
  for (std::size_t i = 0; i < p.blocks.size(); ++i) {
    const auto& b = p.blocks[i];
    EXPECT_EQ(material_at(p, 0.5 * (b.x_start_m + b.x_end_m)), b.material) << "block " << i;
    EXPECT_EQ(material_at(p, b.x_end_m + 0.025), -1) << "connector after block " << i;
  }
  EXPECT_EQ(material_at(p, p.blocks.back().x_end_m), -1);
  EXPECT_EQ(material_at(p, 100.0), -1);
  EXPECT_EQ(material_at(p, -3.0), -1);
}

// --- TerrainTrack ------------------------------------------------------------------------------

TEST(TerrainTrack, SameSeedSameTrackOtherSeedOtherGrains) {
  const TerrainParams p = DefaultTerrain({{"terrain.blocks", "[chickpeas, pebbles]"}});
  const TerrainTrack a(p, 42), b(p, 42), c(p, 43), d(p, 0);
  EXPECT_TRUE(SamePieces(a.grains(), b.grains()));
  EXPECT_TRUE(SamePieces(a.boxes(), b.boxes()));
  EXPECT_EQ(a.xml(), b.xml());
  EXPECT_FALSE(SamePieces(a.grains(), c.grains()));
  EXPECT_FALSE(SamePieces(a.grains(), d.grains()));
  EXPECT_FALSE(SamePieces(c.grains(), d.grains()));
  // The blocks themselves do not depend on the seed.
  EXPECT_TRUE(SamePieces(a.boxes(), c.boxes()));
  // ...and neither does the size of the pools (the model).
  EXPECT_EQ(a.xml(), c.xml());
}

TEST(TerrainTrack, EveryBlockGetsItsOwnGrains) {
  const TerrainParams p = DefaultTerrain({{"terrain.blocks", "[chickpeas]"}});
  const TerrainTrack t(p, 5);
  // Grains relative to their block's start: the first two blocks must differ.
  std::map<int, std::vector<double>> rel;
  for (const auto& g : t.grains()) {
    // (with a grain's radius of slack: GrainsStandWithinTheirHeightInsideTheirBlock checks
    // the centres strictly)
    const TerrainBlock* b = BlockOf(p, g.x_m, g.half_x_m);
    ASSERT_NE(b, nullptr) << "grain at x " << g.x_m;
    rel[static_cast<int>(b - p.blocks.data())].push_back(g.x_m - b->x_start_m);
  }
  ASSERT_GE(rel.size(), 2u);
  EXPECT_NE(rel[0], rel[1]);
}

TEST(TerrainTrack, GrainsStandWithinTheirHeightInsideTheirBlock) {
  for (const char* name : {"chickpeas", "pebbles", "clay_pebbles"}) {
    SCOPED_TRACE(name);
    const TerrainParams p = DefaultTerrain({{"terrain.blocks", std::string("[") + name + "]"}});
    const int mi = MaterialIndex(p, name);
    const TerrainMaterial& m = p.materials[mi];
    for (std::uint64_t seed : {1ull, 2ull, 12345ull}) {
      const TerrainTrack t(p, seed);
      ASSERT_GT(t.grain_count(), 0u);
      EXPECT_EQ(t.grain_count(), t.grains().size());
      std::map<const TerrainBlock*, int> per_block;
      int outside = 0;
      std::string first_outside;
      for (const auto& g : t.grains()) {
        const double top = g.z_m + g.half_x_m;  // a capsule's top: centre + radius
        EXPECT_GT(top, 0.0) << "grain at x " << g.x_m;
        EXPECT_LE(top, m.grain_height_m + 1e-12) << "grain at x " << g.x_m;
        EXPECT_GE(top, 0.6 * m.grain_height_m - 1e-12) << "grain at x " << g.x_m;
        EXPECT_GE(g.half_x_m, 0.8 * m.grain_radius_m - 1e-12);
        EXPECT_LE(g.half_x_m, 1.2 * m.grain_radius_m + 1e-12);
        EXPECT_EQ(g.material, mi);
        // The grain's centre lies in its block (material_at there is the grain's material).
        const TerrainBlock* b = BlockOf(p, g.x_m);
        if (b == nullptr) {
          if (outside++ == 0) {
            const TerrainBlock* near = BlockOf(p, g.x_m, m.grain_radius_m);
            first_outside =
                "x " + std::to_string(g.x_m) + " (block " +
                (near ? std::to_string(near->x_start_m) + ".." + std::to_string(near->x_end_m)
                      : std::string("?")) +
                ")";
          }
          continue;
        }
        EXPECT_EQ(b->material, g.material);
        EXPECT_EQ(material_at(p, g.x_m), g.material);
        ++per_block[b];
      }
      EXPECT_EQ(outside, 0) << "seed " << seed << ": " << outside << " of " << t.grain_count()
                            << " grain centres outside their block, first at " << first_outside;
      // Every block is filled, about one grain per diameter.
      EXPECT_EQ(per_block.size(), p.blocks.size());
      const int expected = static_cast<int>(std::ceil(0.5 / (2.0 * m.grain_radius_m)));
      for (const auto& [b, n] : per_block) EXPECT_NEAR(n, expected, 1);
    }
  }
}

TEST(TerrainTrack, SoftLayerWithoutGrains) {
  const TerrainParams p = DefaultTerrain({{"terrain.blocks", "[poppy_seeds]"}});
  const TerrainTrack t(p, 1);
  EXPECT_FALSE(t.empty());
  EXPECT_EQ(t.grain_count(), 0u);
  EXPECT_EQ(t.boxes().size(), 2 * p.blocks.size() + 1);  // blocks, connectors, start and end
}

TEST(TerrainTrack, BoxesTileTheTrackLevelWithTheFloor) {
  const TerrainParams p = DefaultTerrain({{"terrain.blocks", "[chickpeas, pebbles]"}});
  const TerrainTrack t(p, 1);
  const auto& boxes = t.boxes();
  ASSERT_EQ(boxes.size(), 2 * p.blocks.size() + 1);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const auto& b = boxes[i];
    EXPECT_NEAR(b.z_m + b.half_z_m, 0.0, 1e-12) << "box " << i;  // top level at z = 0
    EXPECT_NEAR(b.z_m - b.half_z_m, -p.depth_m, 1e-12) << "box " << i;
    if (i > 0) {
      const auto& a = boxes[i - 1];
      EXPECT_NEAR(a.x_m + a.half_x_m, b.x_m - b.half_x_m, 1e-9) << "gap before box " << i;
    }
    // Odd boxes are the filled blocks, even ones rigid (start, connectors, end).
    EXPECT_EQ(b.material, i % 2 == 1 ? p.blocks[i / 2].material : -1) << "box " << i;
  }
  EXPECT_LE(boxes.front().x_m - boxes.front().half_x_m, 0.0 - 1.0);  // the robot starts on it
  EXPECT_GE(boxes.back().x_m + boxes.back().half_x_m, p.blocks.back().x_end_m + 1.0);
}

/// A bare model of the pools only (no robot).
struct PoolModel {
  MjModelPtr model;
  std::vector<int> box_geoms, grain_geoms;
  explicit PoolModel(const TerrainTrack& t) {
    model = load_mjcf_string("<mujoco><worldbody>\n" + t.xml() + "</worldbody></mujoco>\n");
    for (int g = 0; g < model->ngeom; ++g) {
      const std::string n = mj_id2name(model.get(), mjOBJ_GEOM, g);
      if (n.rfind("terrain_box_", 0) == 0) box_geoms.push_back(g);
      if (n.rfind("terrain_grain_", 0) == 0) grain_geoms.push_back(g);
    }
  }
};

/// Which piece each pool geom holds (by matching position), -1 if parked; checks the geometry.
std::vector<long> Held(const mjModel* m, const std::vector<int>& geoms,
                       const std::vector<TerrainPiece>& pieces, bool capsule) {
  std::vector<long> held;
  for (int g : geoms) {
    const double* pos = m->geom_pos + 3 * g;
    if (pos[2] < -5.0) {
      held.push_back(-1);
      continue;
    }
    long found = -1;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      if (pieces[i].x_m == pos[0] && pieces[i].z_m == pos[2]) found = static_cast<long>(i);
    }
    EXPECT_GE(found, 0) << "geom " << g << " at x " << pos[0] << " holds no piece";
    if (found >= 0) {
      EXPECT_DOUBLE_EQ(m->geom_size[3 * g], pieces[found].half_x_m);
      if (!capsule) {
        EXPECT_DOUBLE_EQ(m->geom_size[3 * g + 2], pieces[found].half_z_m);
      }
    }
    held.push_back(found);
  }
  return held;
}

TEST(TerrainTrack, PoolsFollowTheWindowAndNeverMoveAReachablePiece) {
  const TerrainParams p =
      DefaultTerrain({{"terrain.blocks", "[chickpeas, pebbles]"}, {"terrain.repeat", "4"}});
  TerrainTrack t(p, 3);
  PoolModel pm(t);
  ASSERT_FALSE(pm.grain_geoms.empty());
  ASSERT_FALSE(pm.box_geoms.empty());
  t.bind(pm.model.get());
  mjModel* m = pm.model.get();
  const double w = TerrainTrack::kWindow_m;
  std::vector<long> prev_grains(pm.grain_geoms.size(), -1), prev_boxes(pm.box_geoms.size(), -1);
  for (double x = -0.5; x < p.blocks.back().x_end_m + 1.0; x += 0.01) {
    t.update(m, x);
    const auto grains = Held(m, pm.grain_geoms, t.grains(), true);
    const auto boxes = Held(m, pm.box_geoms, t.boxes(), false);
    for (auto [held, pieces, prev] : {std::tuple(&grains, &t.grains(), &prev_grains),
                                      std::tuple(&boxes, &t.boxes(), &prev_boxes)}) {
      std::set<long> in_model(held->begin(), held->end());
      in_model.erase(-1);
      // Every piece that reaches into the window is in the model, once.
      for (std::size_t i = 0; i < pieces->size(); ++i) {
        const auto& pc = (*pieces)[i];
        const bool near =
            pc.x_m + pc.half_x_m >= x - w + 1e-9 && pc.x_m - pc.half_x_m <= x + w - 1e-9;
        if (near) {
          EXPECT_EQ(in_model.count(static_cast<long>(i)), 1u) << "x " << x << " piece " << i;
        }
      }
      EXPECT_EQ(in_model.size(), static_cast<std::size_t>(std::count_if(
                                     held->begin(), held->end(), [](long h) { return h >= 0; })));
      // A piece within 0.3 m of the centre (where a foot can be) keeps its geom.
      for (std::size_t k = 0; k < held->size(); ++k) {
        const long before = (*prev)[k];
        if (before < 0) continue;
        const auto& pc = (*pieces)[before];
        if (std::abs(pc.x_m - x) < 0.3) {
          EXPECT_EQ((*held)[k], before) << "x " << x << ": piece " << before << " moved";
        }
      }
      *prev = *held;
    }
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(TerrainTrack, BindFailsOnAModelWithoutThePools) {
  const TerrainParams p = DefaultTerrain({{"terrain.blocks", "[chickpeas]"}});
  TerrainTrack t(p, 1);
  const MjModelPtr m = load_mjcf_string(
      "<mujoco><worldbody><geom type=\"plane\" size=\"1 1 1\"/></worldbody>"
      "</mujoco>\n");
  EXPECT_THROW(t.bind(m.get()), std::runtime_error);
}

// --- In the simulation -------------------------------------------------------------------------

std::vector<int> GeomsNamed(const mjModel* m, const std::string& prefix) {
  std::vector<int> out;
  for (int g = 0; g < m->ngeom; ++g) {
    const char* n = mj_id2name(m, mjOBJ_GEOM, g);
    if (n != nullptr && std::string(n).rfind(prefix, 0) == 0) out.push_back(g);
  }
  return out;
}

TEST(TerrainInSimulation, ModelSizeIndependentOfTrackLength) {
  const World shorter = LoadWorld(kChickpeas, {{"sim.terrain.repeat", "2"}});
  const World longer = LoadWorld(kChickpeas, {{"sim.terrain.repeat", "40"}});
  const World longest = LoadWorld(kChickpeas, {{"sim.terrain.repeat", "400"}});
  const World rigid = LoadWorld(kChickpeas, {{"sim.terrain.blocks", "[]"}});
  ASSERT_EQ(longer.sim.terrain.blocks.size(), 40u);
  const MujocoBackend a(shorter.robot, shorter.rig, shorter.sim, shorter.seed);
  const MujocoBackend b(longer.robot, longer.rig, longer.sim, longer.seed);
  const MujocoBackend c(longest.robot, longest.rig, longest.sim, longest.seed);
  const MujocoBackend r(rigid.robot, rigid.rig, rigid.sim, rigid.seed);
  // The pools are sized by the most pieces any 1 m window of the generated track holds, so the
  // count can differ by a grain or two with the track's random layout, never grow with it.
  EXPECT_LE(std::abs(a.model()->ngeom - b.model()->ngeom), 2)
      << "repeat 2: " << a.model()->ngeom << ", repeat 40: " << b.model()->ngeom;
  EXPECT_LE(std::abs(a.model()->ngeom - c.model()->ngeom), 2)
      << "repeat 2: " << a.model()->ngeom << ", repeat 400: " << c.model()->ngeom;
  const TerrainTrack full(longer.sim.terrain, 1);
  EXPECT_GT(full.grain_count(), 2000u);  // 40 blocks of 0.5 m chickpeas
  const int pool = b.model()->ngeom - r.model()->ngeom;
  EXPECT_LT(pool, 200) << "the pools should cover about a metre of track";
  EXPECT_LT(static_cast<std::size_t>(pool), full.grain_count() / 10);
  EXPECT_TRUE(GeomsNamed(r.model(), "terrain_").empty());
  EXPECT_EQ(
      GeomsNamed(b.model(), "terrain_grain_").size() + GeomsNamed(b.model(), "terrain_box_").size(),
      static_cast<std::size_t>(pool));
}

TEST(TerrainInSimulation, PlacedGeomsAreTheTrackAroundTheRobot) {
  const World w = LoadWorld(kChickpeas);
  MujocoBackend backend(w.robot, w.rig, w.sim, w.seed);
  // Held in the air by the start sequence (hold_s 0.5 s), x = 0; motors off.
  const JointCommand zero{};
  for (int i = 0; i < 300; ++i) {
    (void)backend.read();
    backend.write(zero);
  }
  ASSERT_FALSE(backend.released());
  const mjModel* m = backend.model();
  const mjData* d = backend.data();
  ASSERT_NEAR(d->qpos[0], 0.0, 1e-6);  // the boom's x slide, held

  TerrainParams tp = w.sim.terrain;
  const TerrainTrack& track = backend.terrain_track();
  const auto grain_geoms = GeomsNamed(m, "terrain_grain_");
  ASSERT_FALSE(grain_geoms.empty());
  const int slots = static_cast<int>(grain_geoms.size());
  const int chickpeas = MaterialIndex(tp, "chickpeas");
  const TerrainMaterial& mat = tp.materials[chickpeas];
  const double win = TerrainTrack::kWindow_m;
  std::set<int> used;
  int near = 0;
  for (std::size_t i = 0; i < track.grains().size(); ++i) {
    const auto& g = track.grains()[i];
    if (g.x_m - g.half_x_m > win || g.x_m + g.half_x_m < -win) continue;
    ++near;
    const std::string name = "terrain_grain_" + std::to_string(i % slots);
    const int id = mj_name2id(m, mjOBJ_GEOM, name.c_str());
    ASSERT_GE(id, 0) << name;
    used.insert(id);
    EXPECT_NEAR(d->geom_xpos[3 * id + 0], g.x_m, 1e-12) << "grain " << i;
    EXPECT_NEAR(d->geom_xpos[3 * id + 1], 0.0, 1e-12) << "grain " << i;
    EXPECT_NEAR(d->geom_xpos[3 * id + 2], g.z_m, 1e-12) << "grain " << i;
    EXPECT_DOUBLE_EQ(m->geom_size[3 * id + 0], g.half_x_m);
    EXPECT_DOUBLE_EQ(m->geom_size[3 * id + 1], 0.5 * tp.width_m);
    EXPECT_DOUBLE_EQ(m->geom_friction[3 * id], mat.friction);
    EXPECT_DOUBLE_EQ(m->geom_solref[mjNREF * id], mat.solref[0]);
    EXPECT_DOUBLE_EQ(m->geom_solimp[mjNIMP * id + 2], mat.solimp[2]);
    // Lying across the track: the capsule's axis (local z) along world y.
    EXPECT_NEAR(std::abs(d->geom_xmat[9 * id + 5]), 1.0, 1e-9) << "grain " << i;
  }
  // chickpeas start at x = 0.4: 0.4..0.5 of them reach into the window.
  EXPECT_GE(near, 8);
  EXPECT_LE(near, 16);
  for (int g : grain_geoms) {
    if (!used.count(g)) {
      EXPECT_LT(d->geom_xpos[3 * g + 2], -5.0) << "geom " << g << " not parked";
    }
  }

  // The box under the robot is rigid floor (foot friction, the floor's contact).
  const auto box_geoms = GeomsNamed(m, "terrain_box_");
  int under = -1;
  for (int g : box_geoms) {
    const double x = d->geom_xpos[3 * g], hx = m->geom_size[3 * g];
    if (d->geom_xpos[3 * g + 2] > -5.0 && x - hx <= 0.0 && x + hx >= 0.0) under = g;
  }
  ASSERT_GE(under, 0) << "no terrain box under x = 0";
  EXPECT_NEAR(d->geom_xpos[3 * under + 2] + m->geom_size[3 * under + 2], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * under], w.robot.foot_friction);
  EXPECT_DOUBLE_EQ(m->geom_solref[mjNREF * under], w.sim.mjcf.contact_solref[0]);
}

TEST(TerrainInSimulation, MaterialUnderFootIsReported) {
  const World w = LoadWorld(kChickpeas, {{"sim.terrain.start_x_m", "-0.3"}});
  MujocoBackend backend(w.robot, w.rig, w.sim, w.seed);
  const JointCommand zero{};
  (void)backend.read();
  backend.write(zero);
  const Diagnostics* diag = backend.diagnostics();
  ASSERT_NE(diag, nullptr);
  for (int s = 0; s < 2; ++s) {
    // The simulation reports it as its telemetry, per foot.
    const double under = backend.telemetry()[kTelTerrainRight + s];
    EXPECT_EQ(backend.telemetry_names()[kTelTerrainRight + s],
              s == 0 ? "terrain_right" : "terrain_left");
    EXPECT_EQ(under, material_at(backend.terrain(), diag->foot_x_m[s]));
    EXPECT_EQ(under, MaterialIndex(w.sim.terrain, "chickpeas"));
  }
}

}  // namespace
}  // namespace stride::sim
