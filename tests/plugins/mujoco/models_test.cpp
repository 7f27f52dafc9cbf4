// The shipped MJCF files as MuJoCo compiles them: every body's mass and principal inertia
// against the values documented for the geometry (solid capsules and spheres of the
// stated density; docs/environments.md, "MuJoCo tasks"), and the dimensions each task
// relies on.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "model_file.hpp"

using pois::mujoco_plugin::load_model;

namespace {

constexpr double pi = std::numbers::pi;

struct Inertia {
  double mass, axial, perpendicular;  // about the centre of mass
};

// A solid capsule: cylinder of length h and radius r plus two hemispheres.
Inertia capsule(double r, double h, double rho) {
  const double mc = rho * pi * r * r * h, ms = rho * 4.0 / 3.0 * pi * r * r * r;
  return {mc + ms, mc * r * r / 2.0 + ms * 2.0 * r * r / 5.0,
          mc * (r * r / 4.0 + h * h / 12.0) + ms * (2.0 * r * r / 5.0 + h * h / 4.0 + 3.0 * h * r / 8.0)};
}

// Body `name` is one capsule along the body's own axis: its mass and principal moments
// (MuJoCo sorts none; the axial moment is the smallest for these shapes).
void expect_capsule_body(const mjModel& m, const char* name, Inertia want) {
  const int b = mj_name2id(&m, mjOBJ_BODY, name);
  ASSERT_GE(b, 0) << name;
  std::printf("%-12s mass %.6f kg, inertia (%.6g, %.6g, %.6g) kg m^2\n", name, m.body_mass[b],
              m.body_inertia[3 * b], m.body_inertia[3 * b + 1], m.body_inertia[3 * b + 2]);
  EXPECT_NEAR(m.body_mass[b], want.mass, 1e-9 * want.mass) << name;
  double lo = m.body_inertia[3 * b], hi = m.body_inertia[3 * b];
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    lo = std::fmin(lo, m.body_inertia[3 * b + i]);
    hi = std::fmax(hi, m.body_inertia[3 * b + i]);
    sum += m.body_inertia[3 * b + i];
  }
  EXPECT_NEAR(lo, want.axial, 1e-9 * want.perpendicular) << name;
  EXPECT_NEAR(hi, want.perpendicular, 1e-9 * want.perpendicular) << name;
  EXPECT_NEAR(sum - lo - hi, want.perpendicular, 1e-9 * want.perpendicular) << name;
}

double total_mass(const mjModel& m) {
  double s = 0.0;
  for (int b = 0; b < m.nbody; ++b) s += m.body_mass[b];
  return s;
}

}  // namespace

TEST(MujocoModels, SwimmerThreeCapsulesOfDensity1000) {
  auto m = load_model("swimmer.xml");
  EXPECT_EQ(m->nq, 5);
  EXPECT_EQ(m->nu, 2);
  EXPECT_EQ(m->opt.timestep, 0.001);
  EXPECT_EQ(m->opt.integrator, mjINT_EULER);
  EXPECT_EQ(m->opt.density, 4000.0);
  EXPECT_EQ(m->opt.viscosity, 0.1);
  const Inertia link = capsule(0.1, 1.0, 1000.0);
  EXPECT_NEAR(link.mass, 35.6047, 1e-4);
  for (const char* b : {"torso", "mid", "back"}) expect_capsule_body(*m, b, link);
  for (int i = 0; i < m->nu; ++i) {
    EXPECT_EQ(m->actuator_ctrlrange[2 * i], -50.0);
    EXPECT_EQ(m->actuator_ctrlrange[2 * i + 1], 50.0);
  }
}

TEST(MujocoModels, InvertedDoublePendulumCartAndPoles) {
  auto m = load_model("inverted_double_pendulum.xml");
  EXPECT_EQ(m->nq, 3);
  EXPECT_EQ(m->opt.integrator, mjINT_RK4);
  EXPECT_EQ(m->opt.timestep, 0.01);
  const Inertia cart = capsule(0.1, 0.2, 1000.0), pole = capsule(0.045, 0.6, 1000.0);
  EXPECT_NEAR(cart.mass, 10.472, 1e-3);  // the spec's "about 10.5 kg"
  EXPECT_NEAR(pole.mass, 4.1987, 1e-4);  // "about 4.2 kg"
  expect_capsule_body(*m, "cart", cart);
  expect_capsule_body(*m, "pole", pole);
  expect_capsule_body(*m, "pole2", pole);
  EXPECT_EQ(m->actuator_gear[0], 500.0);
  for (int j = 0; j < m->njnt; ++j) EXPECT_EQ(m->dof_damping[j], 0.05);
  EXPECT_EQ(m->jnt_range[1], 10.0);
}

TEST(MujocoModels, HopperCapsules) {
  auto m = load_model("hopper.xml");
  expect_capsule_body(*m, "torso", capsule(0.05, 0.4, 1000.0));
  expect_capsule_body(*m, "thigh", capsule(0.05, 0.45, 1000.0));
  expect_capsule_body(*m, "leg", capsule(0.04, 0.5, 1000.0));
  expect_capsule_body(*m, "foot", capsule(0.06, 0.39, 1000.0));
  EXPECT_EQ(m->qpos0[1], 1.25);  // rootz's ref: qpos[1] is the torso's height
}

TEST(MujocoModels, Walker2dCapsules) {
  auto m = load_model("walker2d.xml");
  expect_capsule_body(*m, "torso", capsule(0.05, 0.4, 1000.0));
  for (const char* side : {"", "_left"}) {
    expect_capsule_body(*m, (std::string("thigh") + side).c_str(), capsule(0.05, 0.45, 1000.0));
    expect_capsule_body(*m, (std::string("leg") + side).c_str(), capsule(0.04, 0.5, 1000.0));
    expect_capsule_body(*m, (std::string("foot") + side).c_str(), capsule(0.06, 0.2, 1000.0));
  }
}

TEST(MujocoModels, HalfCheetahScaledTo14Kilograms) {
  auto m = load_model("half_cheetah.xml");
  EXPECT_NEAR(total_mass(*m), 14.0, 1e-9);
  // settotalmass scales every body alike: the thigh's share is its capsule's share.
  const double rho = 1.0;
  double sum = 0.0;
  const double torso = capsule(0.046, 1.0, rho).mass + capsule(0.046, 0.3, rho).mass;
  const double parts[] = {torso,
                          capsule(0.046, 0.29, rho).mass,
                          capsule(0.046, 0.3, rho).mass,
                          capsule(0.046, 0.188, rho).mass,
                          capsule(0.046, 0.266, rho).mass,
                          capsule(0.046, 0.212, rho).mass,
                          capsule(0.046, 0.14, rho).mass};
  for (double p : parts) sum += p;
  const char* names[] = {"torso", "bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"};
  for (int i = 0; i < 7; ++i) {
    const int b = mj_name2id(m.get(), mjOBJ_BODY, names[i]);
    std::printf("%-8s mass %.6f kg\n", names[i], m->body_mass[b]);
    EXPECT_NEAR(m->body_mass[b], 14.0 * parts[i] / sum, 1e-9) << names[i];
  }
  expect_capsule_body(*m, "bthigh", [&] {
    Inertia c = capsule(0.046, 0.29, 1.0);
    const double k = 14.0 / sum;
    return Inertia{c.mass * k, c.axial * k, c.perpendicular * k};
  }());
}

TEST(MujocoModels, AntDensity5) {
  auto m = load_model("ant.xml");
  const double rho = 5.0, r = 0.08, s2 = std::sqrt(2.0);
  const double torso = rho * 4.0 / 3.0 * pi * 0.25 * 0.25 * 0.25 + 4 * capsule(r, 0.2 * s2, rho).mass;
  const int t = mj_name2id(m.get(), mjOBJ_BODY, "torso");
  std::printf("torso+hips mass %.6f kg, total %.6f kg\n",
              m->body_mass[t] + m->body_mass[t + 1] + m->body_mass[t + 4] + m->body_mass[t + 7] +
                  m->body_mass[t + 10],
              total_mass(*m));
  EXPECT_NEAR(m->body_mass[t], rho * 4.0 / 3.0 * pi * 0.25 * 0.25 * 0.25, 1e-12);
  EXPECT_NEAR(total_mass(*m), torso + 4 * capsule(r, 0.2 * s2, rho).mass + 4 * capsule(r, 0.4 * s2, rho).mass,
              1e-9);
  expect_capsule_body(*m, "aux_1", capsule(r, 0.2 * s2, rho));
}
