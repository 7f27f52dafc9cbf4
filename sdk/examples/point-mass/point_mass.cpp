// A point mass on a plane that must reach the origin: a complete pois plugin in one file.
//
// State (x, y, vx, vy); the action is a force (fx, fy) in [-1, 1]^2 scaled by max_force;
// semi-implicit Euler with time step dt; reward -(distance to the origin) - effort * |f|^2.
#include <algorithm>
#include <cmath>

#include <pois/pois.hpp>

namespace {

class PointMass {
 public:
  static pois::ParamSchema schema() {
    return pois::ParamSchema()
        .real("mass", 1.0, "mass of the point (kg)")
        .greater_than(0)
        .real("dt", 0.05, "integration time step (s)")
        .range(1e-4, 1.0)
        .real("max_force", 2.0, "force at |action| = 1 (N)")
        .greater_than(0)
        .real("start_radius", 1.0, "initial position uniform in [-r, r]^2 (m)")
        .range(0, 100)
        .real("effort", 0.01, "weight of the squared force in the cost")
        .at_least(0);
  }

  explicit PointMass(const pois::Params& p)
      : mass_(p.real("mass")),
        dt_(p.real("dt")),
        max_force_(p.real("max_force")),
        start_radius_(p.real("start_radius")),
        effort_(p.real("effort")) {}

  pois::Box observation_space() const { return pois::Box::unbounded(4); }
  pois::Box action_space() const { return pois::Box::symmetric(2, 1.0); }

  void reset(pois::Rng& rng, double* obs) {
    s_[0] = rng.uniform(-start_radius_, start_radius_);
    s_[1] = rng.uniform(-start_radius_, start_radius_);
    s_[2] = s_[3] = 0.0;
    std::copy(s_, s_ + 4, obs);
  }

  pois::Transition step(const double* action, pois::Rng&, double* obs) {
    const double fx = max_force_ * std::clamp(action[0], -1.0, 1.0);
    const double fy = max_force_ * std::clamp(action[1], -1.0, 1.0);
    s_[2] += dt_ * fx / mass_;
    s_[3] += dt_ * fy / mass_;
    s_[0] += dt_ * s_[2];
    s_[1] += dt_ * s_[3];
    std::copy(s_, s_ + 4, obs);
    const double distance = std::sqrt(s_[0] * s_[0] + s_[1] * s_[1]);
    return {-distance - effort_ * (fx * fx + fy * fy), false};
  }

  // Optional render hook (pois/render.hpp): `pois eval RUN --render episode.svg` asks for
  // these shapes after reset and after every step of the episode it draws.
  void draw(pois::Scene& scene) const {
    const double r = 1.5 * std::max(start_radius_, 0.5);
    scene.window(-r, r, -r, r);  // world coordinates, y up; the host fits the window to the page
    scene.time_step = dt_;       // simulated seconds per step: the animation plays in real time
    scene.hairline({-0.1 * r, 0.0, 0.1 * r, 0.0}, 0xc0392b);  // the target: a cross at the origin
    scene.hairline({0.0, -0.1 * r, 0.0, 0.1 * r}, 0xc0392b);
    scene.bar({s_[0], s_[1], s_[0] + 0.2 * s_[2], s_[1] + 0.2 * s_[3]}, 0.01 * r, 0x888888);  // velocity
    scene.circle(s_[0], s_[1], 0.04 * r, 0x4c78a8);                                           // the point
  }

 private:
  double mass_, dt_, max_force_, start_radius_, effort_;
  double s_[4] = {0, 0, 0, 0};
};

}  // namespace

POIS_ENVIRONMENT(point_mass, PointMass, "Point mass on a plane, pushed to the origin")
