// Registrations of the analytic plugin's tasks.
#include <pois/plugin.hpp>

#include "acrobot.hpp"
#include "cartpole_classic.hpp"
#include "lqg.hpp"
#include "mountain_car_continuous.hpp"

POIS_ENVIRONMENT(lqg, pois::analytic_plugin::Lqg,
                 "Linear-quadratic Gaussian regulator of any dimension, with closed forms")
POIS_ENVIRONMENT(cartpole_classic, pois::analytic_plugin::CartPoleClassic,
                 "Classic ODE cart-pole balancing (explicit Euler, dt 0.02), reward 1 per step alive")
POIS_ENVIRONMENT(mountain_car_continuous, pois::analytic_plugin::MountainCarContinuous,
                 "Classic continuous mountain car, +100 at the goal minus 0.1 a^2 per step")
POIS_ENVIRONMENT(acrobot, pois::analytic_plugin::Acrobot,
                 "Sutton's acrobot (book dynamics, RK4, dt 0.2) with a continuous torque")
