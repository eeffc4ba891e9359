// A VLP-16 ray-cast of a generated indoor scene, for tests and benchmarks (sim/lidar_sim.h): over
// a floor, the walls of a hall, shelves (boxes) and people (vertical cylinders), in the sensor
// frame. The ground truth is each person's box.
#pragma once

#include <vector>

#include "perception/lidar/lidar_types.h"
#include "sim/lidar_sim.h"

namespace cleanmap::testing {

struct ScenePerson {
  float x, y;            // foot position in the sensor frame, metres
  float radius = 0.25f;  // body as a cylinder
  float height = 1.75f;
};

struct SceneBox {  // axis-aligned: shelves, counters, trolleys
  Eigen::Vector3f min, max;
  float intensity = 70.0f;
};

struct SceneConfig {
  float sensor_height = 0.8f;  // lidar above the floor (the paper's mount)
  float hall_half_x = 20.0f, hall_half_y = 12.0f, hall_height = 5.0f;
  std::vector<ScenePerson> people;
  std::vector<SceneBox> boxes;
  float range_noise = 0.01f;  // metres, 1 sigma
  float azimuth_step_deg = 0.2f;
  unsigned seed = 1;
};

// The scene through the simulator's ray-caster: the hall becomes four walls and a ceiling, and
// the sensor stands at sensor_height above the floor, facing +x.
inline perception::LidarCloud RenderVlp16(const SceneConfig& scene) {
  sim::World world;
  const double h = scene.sensor_height;
  const double hx = scene.hall_half_x, hy = scene.hall_half_y, top = scene.hall_height;
  const double t = 0.2;
  world.boxes.push_back({{-hx - t, -hy - t, 0}, {hx + t, -hy, top}, 90.0f, true});
  world.boxes.push_back({{-hx - t, hy, 0}, {hx + t, hy + t, top}, 90.0f, true});
  world.boxes.push_back({{-hx - t, -hy, 0}, {-hx, hy, top}, 90.0f, true});
  world.boxes.push_back({{hx, -hy, 0}, {hx + t, hy, top}, 90.0f, true});
  world.boxes.push_back({{-hx - t, -hy - t, top}, {hx + t, hy + t, top + t}, 90.0f, true});
  for (const SceneBox& b : scene.boxes) {
    world.boxes.push_back({b.min.cast<double>() + Eigen::Vector3d(0, 0, h),
                           b.max.cast<double>() + Eigen::Vector3d(0, 0, h), b.intensity, false});
  }
  int id = 0;
  for (const ScenePerson& p : scene.people)
    world.people.push_back({++id, p.x, p.y, p.radius, p.height});
  sim::Vlp16Config config;
  config.azimuth_step_deg = scene.azimuth_step_deg;
  config.range_noise_m = scene.range_noise;
  Eigen::Isometry3d map_from_sensor = Eigen::Isometry3d::Identity();
  map_from_sensor.translation() = Eigen::Vector3d(0, 0, h);
  return sim::RenderVlp16(world, map_from_sensor, config, scene.seed);
}

// A supermarket-like scene: shelf rows, wall shelves, a trolley, and eight people, none hiding
// another, at oblique bearings and at ranges inside the rings. (The reference volume filter asks
// for 0.2 m of box extent along both sensor axes; a person straight down an axis at range shows
// less depth than that, so such people are left to scenes that test the filter itself.)
inline SceneConfig SupermarketScene(unsigned seed = 1) {
  SceneConfig scene;
  scene.seed = seed;
  scene.hall_half_y = 16.0f;
  const float floor_z = -scene.sensor_height;
  // Shelf rows with a cross aisle (|y| < 1.5 m) through them, and shelves along two walls.
  for (float x : {-14.0f, 14.0f}) {
    for (float y0 : {-9.0f, 1.5f}) {
      scene.boxes.push_back({Eigen::Vector3f(x - 0.5f, y0, floor_z),
                             Eigen::Vector3f(x + 0.5f, y0 + 7.5f, floor_z + 1.8f), 70.0f});
    }
  }
  for (float y : {-10.5f, 10.5f}) {
    scene.boxes.push_back({Eigen::Vector3f(-6.0f, y - 0.3f, floor_z),
                           Eigen::Vector3f(6.0f, y + 0.3f, floor_z + 1.8f), 70.0f});
  }
  scene.boxes.push_back({Eigen::Vector3f(-3.5f, -1.5f, floor_z),
                         Eigen::Vector3f(-2.6f, -0.9f, floor_z + 1.0f), 120.0f});  // trolley
  scene.people = {{2.2f, 2.0f}, {-2.5f, 2.6f}, {4.5f, -4.5f}, {-4.6f, -4.8f},
                  {5.0f, 8.2f}, {-8.0f, 5.0f}, {7.0f, -9.5f}, {12.5f, -8.0f}};
  return scene;
}

}  // namespace cleanmap::testing
