// The box2d plugin's registrations (rllab's Box2D benchmark tasks).
#include "pois/plugin.hpp"

#include "acrobot.hpp"
#include "cartpole.hpp"
#include "double_inverted_pendulum.hpp"
#include "inverted_pendulum.hpp"
#include "mountain_car.hpp"

POIS_ENVIRONMENT(cartpole, pois::box2d_plugin::CartPole, "Cart-Pole balancing (Box2D, rllab)")
POIS_ENVIRONMENT(inverted_pendulum, pois::box2d_plugin::InvertedPendulum, "Cart-pole swing-up (Box2D, rllab)")
POIS_ENVIRONMENT(mountain_car, pois::box2d_plugin::MountainCar, "Mountain Car on a sine track (Box2D, rllab)")
POIS_ENVIRONMENT(acrobot, pois::box2d_plugin::Acrobot, "Acrobot, rllab's double pendulum (Box2D)")
POIS_ENVIRONMENT(double_inverted_pendulum, pois::box2d_plugin::DoubleInvertedPendulum,
                 "Cart with two poles, rllab's MuJoCo model rebuilt in Box2D")
