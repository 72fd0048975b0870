#pragma once
// What a site is, independent of how it is solved: the materials, the zones they fill, the rigid
// boundaries, the triggers, the background grid and the list of physics the scene needs. Built from
// a validated config::SiteConfig; the solver (core) is built from a Scene.
#include <limits>
#include <string>
#include <vector>

#include "config/site_config.hpp"
#include "geometry/polygon.hpp"
#include "material/material.hpp"
#include "material/tensor.hpp"

namespace runout::domain {

struct Material {
  std::string name;
  std::string source;
  double density = 0.0;   // kg/m3
  double k0 = 0.0;        // at-rest earth pressure coefficient used for the initial stress
  ConstitutiveModel model;
};

struct Zone {
  std::string name;
  geometry::Polygon polygon;
  int material = 0;       // index into Scene::materials
};

// A rigid straight boundary on a grid line. `axis` is the coordinate it is normal to (0: a wall
// x = position, 1: a base z = position); `material_side` is +1 when the material lies at greater
// coordinates. A mirror wall is exactly free-slip (the grid is extended by the mirror image of the
// material); a contact wall applies Coulomb friction (friction_coefficient, infinite = no slip).
enum class WallKind { mirror, contact };

struct Wall {
  std::string name;
  int axis = 0;
  double position = 0.0;
  int material_side = +1;
  WallKind kind = WallKind::mirror;
  double friction_coefficient = 0.0;
  double normal_velocity = 0.0;   // m/s along the inward normal: a moving wall (tests, triggers)
  double removal_time = std::numeric_limits<double>::infinity();  // s; a gate is removed then
  // Contact walls: the friction goes to every node the normal reaction reaches, in proportion to
  // the normal impulse each took, instead of to the wall's own line of nodes only.
  bool friction_follows_reaction = false;
  // No-slip walls (friction_coefficient infinite): the most shear the wall holds the material with,
  // per unit area, cohesion + tan_friction * sigma_n (the steady-shear strength of the material on
  // it); beyond that the material slips along the wall at that stress. Infinite cohesion: held
  // whatever it takes. Contact walls with Coulomb friction: the friction is at most that strength.
  double holding_cohesion = std::numeric_limits<double>::infinity();  // Pa
  double holding_tan_friction = 0.0;
};

// C2009's base model: below `top` the material's strength is replaced by the weakened one; with
// `carried`, below `top` at release (the material of the layer, wherever it flows since).
struct WeakLayer {
  bool active = false;
  bool carried = false;
  double top = 0.0;                  // m, z of the top of the layer
  std::vector<int> weakened_of;      // material id -> id of its weakened copy
};

struct GridSpec {
  Vec2 origin = Vec2::Zero();
  double cell_size = 0.0;
  int n_cells_x = 0;
  int n_cells_z = 0;
  config::ShapeFunction shape = config::ShapeFunction::bspline2;
  int points_per_cell = 2;
  config::Seeding seeding = config::Seeding::gmsh;
  double split_spacing = 0.0;  // m: a point splits in two where its neighbours lie further apart; 0 = never
};

struct Physics {
  std::vector<std::string> active;                               // what will run
  std::vector<std::pair<std::string, std::string>> left_out;     // what will not, and why
};

struct Scene {
  config::SiteConfig config;          // the validated input, for provenance and solver options
  std::vector<Material> materials;    // indexed by material id
  std::vector<Zone> zones;
  std::vector<Wall> walls;
  WeakLayer weak_layer;
  GridSpec grid;
  Vec2 gravity = Vec2(0.0, -9.81);
  geometry::Polyline terrain;         // the rigid boundary as drawn in outputs
  double height_initial = 0.0;        // H_ini, m (lab scale of the scene)
  double length_initial = 0.0;        // L_ini, m
  Physics physics;
};

// Throws config::ConfigError (naming the site file) when the site is inconsistent.
Scene build_scene(const config::SiteConfig& site);

// The material as the solver sees it, from its file, on a grid of this cell size (m): a softening
// strain given at a reference cell size is scaled to it (docs/theory.md, "Softening").
Material make_material(const config::MaterialConfig& file, double cell_size);

}  // namespace runout::domain
