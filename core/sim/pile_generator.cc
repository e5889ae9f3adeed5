#include "core/sim/pile_generator.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>
#include <variant>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/collision/overlapping_pairs.h"
#include "core/common/input_error.h"
#include "core/scene/container.h"
#include "core/sim/removal_oracle.h"

namespace pilesafe {
namespace {

struct Draw {
  std::mt19937_64 rng;
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  Eigen::Quaterniond Rotation() {
    std::normal_distribution<double> g;
    return Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized();
  }
};

SceneObject RandomObject(const std::string& kind, int index, double friction_max, Draw& draw) {
  std::string chosen = kind;
  if (kind == "mix") {
    static const char* kKinds[] = {"box", "cylinder", "barrel"};
    chosen = kKinds[std::uniform_int_distribution<int>(0, 2)(draw.rng)];
  }
  SceneObject o;
  double density = 0.0;
  if (chosen == "box") {
    o.shape = Box{{draw.Uniform(0.2, 0.8), draw.Uniform(0.2, 0.8), draw.Uniform(0.2, 0.8)}};
    density = draw.Uniform(50, 250);
    o.surface = "carton";
  } else if (chosen == "cylinder") {
    o.shape = Cylinder{draw.Uniform(0.1, 0.4), draw.Uniform(0.2, 1.0), 36};
    density = draw.Uniform(150, 600);
    o.surface = draw.Uniform(0, 3) < 1 ? "rubber" : "metal";
  } else if (chosen == "carton") {
    // The thesis' carton boxes, all alike.
    o.shape = Box{{0.59, 0.57, 0.55}};
    density = draw.Uniform(50, 250);
    o.surface = "carton";
  } else if (chosen == "tire") {
    // P205/55R16: 0.632 m across, 0.205 m wide, about 9 kg.
    o.shape = Cylinder{0.316, 0.205, 36};
    density = draw.Uniform(130, 150);
    o.surface = "rubber";
    o.object_class = "tire";
  } else {
    const double end = draw.Uniform(0.1, 0.35);
    o.shape = Barrel{end, end * draw.Uniform(1.05, 1.25), draw.Uniform(0.3, 1.0), 36};
    density = draw.Uniform(150, 600);
    o.surface = "metal";
  }
  o.id = fmt::format("{}{}",
                     chosen == "box" || chosen == "carton" ? "B"
                     : chosen == "cylinder"                ? "C"
                     : chosen == "tire"                    ? "T"
                                                           : "R",
                     index);
  o.mass = density * ConvexPolyhedron::FromShape(o.shape, Pose{}).volume();
  o.friction = friction_max * draw.Uniform(0.75, 1.0);
  return o;
}

// Objects are dropped from up to here, with the ceiling off and the walls raised to match.
constexpr double kDropHeight = Container::kHeight + 1.5;

// The container as it is while objects are dropped: no ceiling, walls and gate raised.
std::vector<SceneObject> DropWalls() {
  std::vector<SceneObject> walls;
  for (SceneObject wall : Container::Walls()) {
    if (wall.id == "ceiling") continue;
    if (wall.id == "left" || wall.id == "right" || wall.id == "back") {
      std::get<Box>(wall.shape).size.z() = kDropHeight;
      wall.pose.p_WB.z() = kDropHeight / 2;
    }
    walls.push_back(wall);
  }
  return walls;
}

SceneObject Gate() {
  SceneObject gate = Container::Walls().front();
  gate.id = "gate";
  gate.shape = Box{{Container::kWall, Container::kWidth + 2 * Container::kWall, kDropHeight}};
  gate.pose.p_WB = {Container::kWall / 2, 0, kDropHeight / 2};
  return gate;
}

// How many free drop positions are drawn for each object; it goes to the lowest.
constexpr int kDropCandidates = 16;

// Drops `pending` into the drop region, a few at a time, each just above what already lies
// (or falls) under it, at the lowest of a few random positions: so the pile fills the floor
// evenly instead of heaping up where objects happened to land. False when the container has
// no room left.
bool DropAll(std::vector<SceneObject>& pending, double depth, Draw& draw, PhysicsWorld& world,
             std::vector<SceneObject>* placed, std::vector<int>* body) {
  for (int stalls = 0; !pending.empty();) {
    int added = 0;
    for (auto it = pending.begin(); it != pending.end();) {
      it->pose.q_WB = draw.Rotation();
      it->pose.p_WB.setZero();
      const Eigen::AlignedBox3d local = ConvexPolyhedron::FromShape(it->shape, it->pose).bounding_box();
      const Eigen::Vector3d half = local.sizes() / 2 + Eigen::Vector3d::Constant(0.01);
      const Eigen::Vector2d lo(-depth + half.x(), -Container::kWidth / 2 + half.y());
      const Eigen::Vector2d hi(-0.4 - half.x(), Container::kWidth / 2 - half.y());
      std::optional<Eigen::Vector3d> best;
      if ((lo.array() <= hi.array()).all()) {
        std::vector<Eigen::AlignedBox3d> others;  // what lies or falls in the container now
        for (int k : *body) {
          if (world.present(k)) others.push_back(world.bounding_box(k));
        }
        for (int candidate = 0; candidate < kDropCandidates; ++candidate) {
          const Eigen::Vector2d xy(draw.Uniform(lo.x(), hi.x()), draw.Uniform(lo.y(), hi.y()));
          const Eigen::AlignedBox2d footprint(xy - half.head<2>(), xy + half.head<2>());
          double below = 0.0;  // the floor
          for (const auto& other : others) {
            if (Eigen::AlignedBox2d(other.min().head<2>(), other.max().head<2>()).intersects(footprint)) {
              below = std::max(below, other.max().z());
            }
          }
          const Eigen::Vector3d p(xy.x(), xy.y(), below + half.z());
          if (p.z() <= kDropHeight - half.z() && (!best || p.z() < best->z())) best = p;
        }
      }
      if (!best) {
        ++it;
        continue;
      }
      it->pose.p_WB = *best;
      body->push_back(world.Add(*it));
      placed->push_back(std::move(*it));
      it = pending.erase(it);
      ++added;
    }
    world.Step(0.5);  // let them fall, making room for the next ones
    if (added == 0 && ++stalls > 20) return false;
  }
  return true;
}

// While the pile forms, a body counts as calm below the speeds at which Bullet lets it sleep:
// at the generator's 240 Hz a loaded pile creeps at a few cm/s, and waiting for it to creep
// below 5 mm/s took most of the time. Bodies that have left over the open end (rolling away
// over the ground) do not count; the drop region reaches above the container.
const SettleCriteria kForming{0.05, 0.3,
                              Eigen::AlignedBox3d(Eigen::Vector3d(-Container::kLength, -Container::kWidth / 2, -1.0),
                                                  Eigen::Vector3d(0.0, Container::kWidth / 2, kDropHeight + 1.0))};

// Rounds of dropping what rolled out or stood above the ceiling, before the try is redone.
constexpr int kDropRounds = 6;

// Rest checks of the finished pile before the try is redone.
constexpr int kRestChecks = 8;

// One attempt: the scene, or why it failed.
std::variant<SceneFile, std::string> TryPile(const PileOptions& options, std::uint64_t seed) {
  Draw draw{std::mt19937_64(seed)};
  const std::vector<SceneObject> walls = Container::Walls();
  std::vector<SceneObject> pending;
  for (int i = 0; i < options.objects; ++i)
    pending.push_back(RandomObject(options.kind, i + 1, options.friction_max, draw));
  // The drop region deepens with the number of objects, from the open end inwards.
  const double depth = std::clamp(1.0 + 0.08 * options.objects, 1.4, Container::kLength - 0.05);

  PhysicsOptions physics = options.physics;
  physics.allow_sleep = true;
  physics.angular_damping = std::max(physics.angular_damping, 0.3);
  PhysicsWorld world(DropWalls(), physics);
  std::vector<SceneObject> placed;
  std::vector<int> body;
  // A gate closes the open end while objects fall and settle, then is taken away; what
  // rolls out is dropped in again.
  double top = 0.0;  // of the objects in the container, metres
  for (int round = 0; round < kDropRounds && !pending.empty(); ++round) {
    const int gate = world.Add(Gate());
    if (!DropAll(pending, depth, draw, world, &placed, &body)) return "no room left to drop objects";
    // Whether or not every body comes below the settling speeds within the bound, what counts
    // is the rest check below, on displacements: the speeds only say when to look.
    SettleDamped(world, options.max_settle_seconds, physics, kForming);
    world.Remove(gate);
    SettleDamped(world, options.max_settle_seconds, physics, kForming);
    // What rolled out over the front, or stands above the ceiling, is dropped again: into a
    // lower place if the pile has one.
    top = 0.0;
    for (size_t k = 0; k < placed.size();) {
      const Pose pose = world.pose(body[k]);
      const double object_top = ConvexPolyhedron::FromShape(placed[k].shape, pose).bounding_box().max().z();
      const bool inside = Container::Contains(pose.p_WB);
      if (inside) top = std::max(top, object_top);
      if (inside && object_top <= Container::kHeight) {
        ++k;
        continue;
      }
      world.Remove(body[k]);
      pending.push_back(std::move(placed[k]));
      placed.erase(placed.begin() + static_cast<std::ptrdiff_t>(k));
      body.erase(body.begin() + static_cast<std::ptrdiff_t>(k));
    }
  }
  if (!pending.empty()) {
    return top > Container::kHeight ? fmt::format("the pile does not fit under the ceiling (its top at {:.2f} m)", top)
                                    : std::string("objects kept rolling out of the open end");
  }

  SceneFile file;
  Scene& scene = file.scene;
  scene.friction_max = options.friction_max;
  scene.contact_tolerance = options.contact_tolerance;
  scene.objects = walls;
  for (size_t k = 0; k < placed.size(); ++k) {
    placed[k].pose = world.pose(body[k]);
    scene.objects.push_back(placed[k]);
  }
  // Objects in the order of their ids, whatever order they were dropped in.
  std::sort(
      scene.objects.begin() + static_cast<std::ptrdiff_t>(walls.size()), scene.objects.end(),
      [](const SceneObject& a, const SceneObject& b) { return std::stoi(a.id.substr(1)) < std::stoi(b.id.substr(1)); });
  // Sleeping bodies and loose speeds can hide a pile that is not at rest. With every body
  // awake and the oracle's physics, as the oracle and the simulated cell run it, nothing may
  // move in 2 s, looked at every 10 ms: a barrel that rocks past the thresholds and back is
  // not at rest, and at the end of the 2 s alone it can look so. When something moves, the
  // check's own end poses are checked again, from rest: a body in a slow fall goes on falling,
  // one caught mid-creep stops.
  const OracleOptions rest_check;
  constexpr double kLook = 0.01;  // seconds between looks
  for (int round = 0;; ++round) {
    PhysicsWorld check(scene.objects, rest_check.physics);
    bool moved = false;
    for (int look = 0; look < static_cast<int>(std::lround(rest_check.seconds / kLook)); ++look) {
      check.Step(kLook);
      moved = moved || !MovedObjects(scene.objects, check, -1, rest_check).empty();
    }
    if (!moved) break;
    if (round + 1 == kRestChecks) return "keeps moving with every body awake";
    for (size_t i = walls.size(); i < scene.objects.size(); ++i)
      scene.objects[i].pose = check.pose(static_cast<int>(i));
  }
  const double max_penetration = MaxPenetration(scene.objects);
  if (max_penetration >= options.contact_tolerance / 2.0) {
    return fmt::format("penetration {:.2e} m is not below ε/2", max_penetration);
  }
  file.generator = GeneratorInfo{
      .seed = options.seed, .max_penetration = max_penetration, .kind = options.kind, .objects = options.objects};
  return file;
}

}  // namespace

double MaxPenetration(const std::vector<SceneObject>& objects) {
  double worst = 0.0;
  for (const auto& pair : FindOverlappingPairs(BuildBodies(objects, "pile"), 0.0)) {
    worst = std::max(worst, pair.penetration.depth);
  }
  return worst;
}

SceneFile GeneratePile(const PileOptions& options) {
  if (options.kind != "box" && options.kind != "cylinder" && options.kind != "barrel" && options.kind != "tire" &&
      options.kind != "carton" && options.kind != "mix") {
    throw InputError(fmt::format("kind \"{}\" is not one of box, cylinder, barrel, carton, tire, mix", options.kind));
  }
  if (options.objects < 1 || options.objects > 100) {
    throw InputError(fmt::format("{} objects: a pile has 1 to 100", options.objects));
  }
  std::vector<std::string> failures;
  for (int attempt = 1; attempt <= options.max_tries; ++attempt) {
    // Each try has its own stream, so a pile is reproducible from (seed, tries) alone.
    const std::uint64_t seed = options.seed * 1000003ULL + static_cast<std::uint64_t>(attempt - 1);
    auto result = TryPile(options, seed);
    if (auto* file = std::get_if<SceneFile>(&result)) {
      file->scene.name = fmt::format("{}-{}-seed{}", options.kind, options.objects, options.seed);
      file->generator->tries = attempt;
      return std::move(*file);
    }
    failures.push_back(std::get<std::string>(result));
  }
  throw NoSettledPile(fmt::format("no settled pile of {} {} objects in {} tries (seed {}): {}", options.objects,
                                  options.kind, options.max_tries, options.seed, fmt::join(failures, "; ")));
}

}  // namespace pilesafe
