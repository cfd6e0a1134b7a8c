#pragma once
// Hand-built models for engine tests that must not depend on the .qs compiler, and the scenes of
// the collision benchmark (tools/bench_collision.cpp). They follow the filling rules of
// engine/core/model.hpp exactly, as the compiler does.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "engine/core/model.hpp"

namespace qs::toy {

// A fixed-base planar arm of `links` capsule links of length `length` and radius `radius`,
// joints in [-limit, limit]; one level per entry of `keep` (links kept), then the full robot.
Model planar_arm(int links, double length, double radius, double limit, const std::vector<int>& keep);

// A free-floating planar snake: a disk base of radius 0.1 and `links` capsule links; levels
// R2 (position disk 0.1), SE2 (keep 0), SE2 x R^k for each k in `keep`, then the full robot.
Model planar_snake(int links, double length, const std::vector<int>& keep);

// A free-floating spatial snake: a sphere base and `links` capsule links whose joints alternate
// between the z and y axes; levels R3, SE3, SE3 x R^k for k in `keep`, then the full robot.
Model spatial_snake(int links, double length, const std::vector<int>& keep);

// Four links of 0.5 around a box: the straight arm cannot swing from 0 to 1.4 rad, it must fold.
// Levels R1, R2, full; time limit 30 s. The planner tests' standard problem.
Model arm_with_wall();

// A fixed-base 7-dof spatial arm with KUKA iiwa 14 dimensions and limits.
Model spatial_arm7(const std::vector<int>& keep);

// Obstacles.
void add_box(Model& m, Vec3 center, Vec3 size, double yaw = 0);
void add_sphere(Model& m, Vec3 center, double radius);
void add_capsule(Model& m, Vec3 a, Vec3 b, double radius);

// Recomputes the level tables (bodies, pairs, bounds) after editing the chain or bodies.
void add_keep_level(Model& m, const char* name, std::uint16_t links);
void add_position_level(Model& m, const char* name, double radius);
void add_full_level(Model& m);

// Collision-test helpers (col) -------------------------------------------------------------

// Uniform random rotation, and a uniform random configuration of a level (SE3: unit quaternion).
Mat3 random_rotation(std::mt19937_64& rng);
void random_config(const Level& l, std::mt19937_64& rng, double* q);

// `count` boxes, `count` spheres and `count` capsules (every eighth a bare segment), of size up to
// `size` (a half extent or radius), uniform in the world bounds; planar: at z = 0, boxes of z
// size 1 turned about z, capsules in the plane.
void scatter_obstacles(Model& m, int count, double size, std::uint64_t seed);

// Turns every other capsule body into a box of the same reach (planar: z half extent 0.5), so
// that box bodies meet obstacles and each other. Self pairs stay as they are.
void boxify_links(Model& m);

// The differential test's and the collision benchmark's scenes: every toy robot (and box-bodied
// variants) among a few hundred random obstacles, about half of the configurations colliding.
struct NamedModel {
    std::string name;
    Model model;
};
std::vector<NamedModel> collision_scenes();

}  // namespace qs::toy
