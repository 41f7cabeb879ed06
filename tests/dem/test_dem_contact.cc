// DEM contact law and integrator (VALIDATION.md M1, M2) and the cell-list
// search against all pairs.
#include <grainflow/core/input_error.h>
#include <grainflow/dem/dem_run.h>
#include <grainflow/dem/dem_system.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>
#include <set>

using namespace grainflow::dem;

namespace
{
  // glass-like grains of seed 001 Tables I-II
  const Material glass{1e8, 0.22, 2520.};

  struct Collision
  {
    double restitution;
    double contact_time;
  };

  // two equal grains head-on at relative speed v; integrate until they
  // separate
  Collision
  head_on(const double restitution, const double v)
  {
    const double radius = 1e-3;
    DemSystem    system({{glass, radius}},
                     glass,
                     {restitution, 0.4, restitution, 0.4},
                     {},
                     Vector3());
    system.particles().add(0,
                           radius,
                           glass.density,
                           {-radius, 0., 0.},
                           {0.5 * v, 0., 0.});
    system.particles().add(0,
                           radius,
                           glass.density,
                           {radius, 0., 0.},
                           {-0.5 * v, 0., 0.});
    const double t_c  = system.pair_constants(0, 1).hertz_contact_time(v);
    const double dt   = t_c / 400.;
    double       time = 0., touched = -1.;
    for (unsigned int k = 0; k < 4000; ++k)
    {
      system.step(dt);
      time += dt;
      const auto  &p       = system.particles();
      const double overlap = 2. * radius - (p.position[1].x - p.position[0].x);
      if (overlap > 0. && touched < 0.)
        touched = time - dt; // they met within the last step
      if (overlap <= 0. && touched >= 0.)
        return {(p.velocity[1].x - p.velocity[0].x) / v, time - touched};
    }
    ADD_FAILURE() << "the grains did not separate";
    return {0., 0.};
  }
} // namespace



TEST(M1, DampingFromRestitution)
{
  // PHYSICS.md section 4: alpha = 0.0750 for e = 0.9 (to three figures;
  // evaluated independently in Python: 0.07494953)
  EXPECT_NEAR(damping_from_restitution(0.9), 0.0749495, 1e-7);
  EXPECT_EQ(damping_from_restitution(1.), 0.);
}



TEST(M1, RestitutionIndependentOfImpactSpeed)
{
  for (const double e : {0.9, 0.5})
    for (const double v : {0.01, 0.03, 0.1, 0.3, 1.})
    {
      const Collision c = head_on(e, v);
      std::cout << "M1: e = " << e << ", v = " << v
                << " m/s: measured e = " << c.restitution << std::endl;
      EXPECT_NEAR(c.restitution, e, 0.005 * e) << "v = " << v;
    }
}



TEST(M1, FrozenGrainActsAsInfiniteMass)
{
  // a grain onto a frozen one (a rough base): e as on a wall, the frozen
  // grain stays put
  const double radius = 1e-3, v = 0.1;
  DemSystem    system({{glass, radius}},
                   glass,
                   {0.9, 0.4, 0.9, 0.4},
                   {},
                   Vector3());
  system.particles().add(0, radius, glass.density, Vector3(), Vector3(), true);
  system.particles().add(0,
                         radius,
                         glass.density,
                         {2.0001 * radius, 0., 0.},
                         {-v, 0., 0.});
  const double dt = system.pair_constants(0, 1).hertz_contact_time(v) / 400.;
  for (unsigned int k = 0; k < 1200; ++k)
    system.step(dt);
  const auto &p = system.particles();
  EXPECT_NEAR(p.velocity[1].x, 0.9 * v, 0.005 * 0.9 * v);
  EXPECT_EQ(p.position[0].x, 0.);
  EXPECT_EQ(p.velocity[0].x, 0.);
}



TEST(M1, ContactTimeIsHertz)
{
  // e -> 1: no damping; t_c = 2.87 (m_eff^2 / (R_eff E_eff^2 v))^{1/5}
  for (const double v : {0.01, 0.1, 1.})
  {
    const Collision c = head_on(1., v);
    DemSystem       reference({{glass, 1e-3}},
                        glass,
                        {1., 0.4, 1., 0.4},
                        {},
                        Vector3());
    reference.particles().add(0, 1e-3, glass.density, Vector3());
    reference.particles().add(0, 1e-3, glass.density, {1., 0., 0.});
    const double t_c = reference.pair_constants(0, 1).hertz_contact_time(v);
    std::cout << "M1: v = " << v << " m/s: contact time " << c.contact_time
              << " s, Hertz " << t_c << " s, e = " << c.restitution
              << std::endl;
    EXPECT_NEAR(c.contact_time, t_c, 0.02 * t_c);
    EXPECT_NEAR(c.restitution, 1., 1e-4);
  }
}



namespace
{
  struct Rebound
  {
    double tangential_velocity; ///< v_x after
    double spin;                ///< R omega_y after
  };

  // a grain hits the wall z = 0 at normal speed v_n and tangential v_t (along
  // x), not spinning, no gravity
  Rebound
  oblique_impact(const double v_n, const double v_t, const double friction)
  {
    const double radius = 1e-3;
    DemSystem    system({{glass, radius}},
                     glass,
                     {0.9, friction, 0.9, friction},
                     {Wall::plane(Vector3(), {0., 0., 1.})},
                     Vector3());
    system.particles().add(0,
                           radius,
                           glass.density,
                           {0., 0., 1.0001 * radius},
                           {v_t, 0., -v_n});
    const double dt = system.wall_constants(0).hertz_contact_time(v_n) / 400.;
    bool         touched = false;
    for (unsigned int k = 0; k < 4000; ++k)
    {
      system.step(dt);
      const auto &p = system.particles();
      if (p.position[0].z < radius)
        touched = true;
      else if (touched)
        return {p.velocity[0].x, radius * p.angular_velocity[0].y};
    }
    ADD_FAILURE() << "the grain did not rebound";
    return {0., 0.};
  }
} // namespace



TEST(M3, ObliqueImpactSlidesAboveTheRollingLimit)
{
  // rigid-body impact theory: a grain slides through the whole contact when
  // v_t / v_n > (7/2) mu (1 + e); then the friction impulse is mu (1 + e) m
  // v_n, so v_t drops by mu (1 + e) v_n and R omega grows by 5/2 of that.
  // Below the limit the contact sticks before the end and the impulse stays
  // under Coulomb's.
  const double e = 0.9, mu = 0.3, v_n = 0.1;
  const double limit = 3.5 * mu * (1. + e);
  for (const double ratio : {2., 4.})
  {
    const double  v_t = ratio * limit * v_n;
    const Rebound r   = oblique_impact(v_n, v_t, mu);
    std::cout << "M3: v_t/v_n = " << ratio << " x limit: v_t " << v_t << " -> "
              << r.tangential_velocity << " m/s (rigid theory "
              << v_t - mu * (1. + e) * v_n << "), R omega " << r.spin
              << " (theory " << 2.5 * mu * (1. + e) * v_n << ")" << std::endl;
    EXPECT_NEAR(r.tangential_velocity,
                v_t - mu * (1. + e) * v_n,
                0.01 * mu * (1. + e) * v_n);
    EXPECT_NEAR(r.spin,
                2.5 * mu * (1. + e) * v_n,
                0.01 * 2.5 * mu * (1. + e) * v_n);
  }
  const double  v_t = 0.25 * limit * v_n;
  const Rebound r   = oblique_impact(v_n, v_t, mu);
  std::cout << "M3: v_t/v_n = 0.25 x limit: v_t " << v_t << " -> "
            << r.tangential_velocity << " m/s, R omega " << r.spin << std::endl;
  EXPECT_LT(v_t - r.tangential_velocity, 0.9 * mu * (1. + e) * v_n);
  EXPECT_GT(v_t - r.tangential_velocity, 0.);
}



namespace
{
  // 27 grains in a closed box under gravity, e = 1, mu = 0, 1e5 steps of
  // t_Rayleigh / steps_per_rayleigh_time: the relative drift of kinetic +
  // elastic + gravitational energy (scaled by the kinetic energy)
  double
  energy_drift(const double steps_per_rayleigh_time)
  {
    const double      radius = 1e-3, L = 8e-3;
    std::vector<Wall> box;
    for (unsigned int d = 0; d < 3; ++d)
    {
      Vector3 n;
      n[d] = 1.;
      box.push_back(Wall::plane(Vector3(), n));
      Vector3 far;
      far[d] = L;
      box.push_back(Wall::plane(far, -n));
    }
    DemSystem                              system({{glass, radius}},
                     glass,
                     {1., 0., 1., 0.},
                     box,
                     {0., 0., -9.81});
    std::mt19937                           random(7);
    std::uniform_real_distribution<double> speed(-0.2, 0.2);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        for (unsigned int k = 0; k < 3; ++k)
          system.particles().add(0,
                                 radius,
                                 glass.density,
                                 {(1.5 + 2.5 * i) * radius,
                                  (1.5 + 2.5 * j) * radius,
                                  (1.5 + 2.5 * k) * radius},
                                 {speed(random), speed(random), speed(random)});
    const double dt     = system.rayleigh_time() / steps_per_rayleigh_time;
    const auto   energy = [&]()
    {
      return system.kinetic_energy() + system.elastic_energy()
             + system.gravitational_energy();
    };
    system.step(dt);
    const double initial = energy(), scale = system.kinetic_energy();
    unsigned int contacts_seen = 0;
    for (unsigned int step = 1; step < 100000; ++step)
    {
      system.step(dt);
      contacts_seen += system.elastic_energy() > 0.;
    }
    const double drift = std::abs(energy() - initial) / scale;
    std::cout << "M2: 1e5 steps of t_R/" << steps_per_rayleigh_time << " = "
              << dt << " s, steps with contacts " << contacts_seen
              << ", energy drift " << drift << " of the kinetic energy"
              << std::endl;
    EXPECT_GT(contacts_seen, 10000u); // the grains did collide
    return drift;
  }
} // namespace



TEST(M2, EnergyConservedWithoutDampingOrFriction)
{
  // Velocity Verlet has no secular drift for a smooth force; the Hertz
  // force is only C^1 where a contact opens or closes, and the error made
  // there shrinks faster than dt^2 (the drift itself is chaotic: a change
  // in the last bit of dt changes it by 2x). At t_R/80 the drift is below
  // 1e-6 (M2); from t_R/20 it falls by more than 16.
  const double coarse = energy_drift(20.), fine = energy_drift(80.);
  EXPECT_LT(fine, coarse / 16.);
  EXPECT_LT(fine, 1e-6);
}



TEST(CellList, FindsTheSamePairsAsAllPairs)
{
  std::mt19937                           random(3);
  std::uniform_real_distribution<double> coordinate(0., 0.02),
    size(0.4e-3, 0.6e-3);
  std::vector<Vector3> x;
  std::vector<double>  r;
  for (unsigned int i = 0; i < 2000; ++i)
  {
    x.push_back(
      {coordinate(random), coordinate(random), 0.3 * coordinate(random)});
    r.push_back(size(random));
  }
  CellList    search;
  const auto &found = search.find_pairs(x, r, 1e-4);
  const std::set<std::pair<unsigned int, unsigned int>> cells(found.begin(),
                                                              found.end());
  std::set<std::pair<unsigned int, unsigned int>>       all;
  for (unsigned int i = 0; i < x.size(); ++i)
    for (unsigned int j = i + 1; j < x.size(); ++j)
      if (norm(x[i] - x[j]) < r[i] + r[j] + 1e-4)
        all.emplace(i, j);
  EXPECT_EQ(cells.size(), found.size()); // no pair twice
  EXPECT_EQ(cells, all);
  EXPECT_GT(all.size(), 100u);
}



TEST(M3, RotatingCylinderDragsAGrain)
{
  // a grain resting on the inside of a slowly rotating drum of 1 m radius
  // (locally a moving belt): friction brings its contact point to the
  // wall's velocity (rolling without slip), the centre to 2/7 of it (a solid
  // sphere, I = 2/5 m r^2)
  const double radius = 1e-3, R = 1., omega = 0.1;
  const Wall   drum = Wall::cylinder(Vector3(), {0., 1., 0.}, R, omega);
  Vector3      normal;
  EXPECT_NEAR(drum.distance({0., 5., -0.25}, normal), 0.75, 1e-15);
  EXPECT_NEAR(normal.z, 1., 1e-15);
  DemSystem system({{glass, radius}},
                   glass,
                   {0.9, 0.4, 0.9, 0.4},
                   {drum},
                   {0., 0., -9.81});
  system.particles().add(0, radius, glass.density, {0., 0., -R + radius});
  const double dt = 0.1 * system.rayleigh_time();
  // sliding ends after 7 ms (the contact point gains (1 + 5/2) mu g per
  // second); by 30 ms the rise up the wall has slowed the grain by 0.3 %
  for (double t = 0.; t < 0.03; t += dt)
    system.step(dt);
  const auto   &p       = system.particles();
  const Vector3 contact = p.position[0] + Vector3{0., 0., -radius};
  const Vector3 wall    = drum.velocity({0., 0., -R});
  // the bottom of the drum moves along -x for a rotation about +y
  EXPECT_NEAR(wall.x, -omega * R, 1e-12);
  const Vector3 slip = p.velocity[0]
                       + cross(p.angular_velocity[0], contact - p.position[0])
                       - wall;
  std::cout << "M3: on the rotating drum the contact slips at "
            << norm(slip) / (omega * R) << " of the wall speed, the centre at "
            << p.velocity[0].x / wall.x << " of it (2/7 = " << 2. / 7. << ")"
            << std::endl;
  EXPECT_LT(norm(slip), 0.01 * omega * R);
  EXPECT_NEAR(p.velocity[0].x, 2. / 7. * wall.x, 0.01 * omega * R);
}



TEST(DemState, ABlowUpStopsNamingTheGrains)
{
  // two grains pressed into each other by 0.6 of their radius (beyond
  // overlap_bound, 0.5), then a grain whose velocity is NaN: each stops
  // the run with NumericalFailure naming the grains, and writes their state
  const std::string directory
    = std::string(GRAINFLOW_TEST_OUTPUT) + "/dem_state_check";
  std::filesystem::create_directories(directory);
  const double radius = 1e-3;
  DemSystem    system({{glass, radius}},
                   glass,
                   {0.9, 0.4, 0.9, 0.4},
                   {},
                   {0., 0., 0.});
  system.particles().add(0, radius, glass.density, {0., 0., 0.});
  system.particles().add(0, radius, glass.density, {1.4 * radius, 0., 0.});
  system.set_contact_recording(true);
  system.step(1e-9);
  double largest = 0.;
  try
  {
    check_dem_state(system, 0.5, 7, directory, "two grains", largest);
    ADD_FAILURE() << "an overlap of 0.6 r passed";
  }
  catch (const grainflow::NumericalFailure &e)
  {
    const std::string what = e.what();
    EXPECT_NE(what.find("grains 0 and 1 overlap by 0.6"), std::string::npos)
      << what;
    EXPECT_NE(what.find("at t = 0.5 s (step 7)"), std::string::npos) << what;
  }
  EXPECT_NEAR(largest, 0.6, 1e-6);
  EXPECT_TRUE(std::filesystem::exists(directory + "/dem_failed.csv"));

  // apart: within the bound, then a velocity that is not finite
  system.particles().position[1] = {2.5 * radius, 0., 0.};
  system.step(1e-9);
  EXPECT_NO_THROW(
    check_dem_state(system, 0.5, 8, directory, "two grains", largest));
  system.particles().velocity[1].y = std::nan("");
  EXPECT_THROW(
    check_dem_state(system, 0.5, 9, directory, "two grains", largest),
    grainflow::NumericalFailure);
}
