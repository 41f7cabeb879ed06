// DEM coarse graining (VALIDATION.md M4): in a static periodic column the
// coarse-grained contact stress sigma_zz equals the overburden weight.
#include <grainflow/dem/coarse_graining.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>

using namespace grainflow::dem;

TEST(M4, StaticColumnCarriesItsOverburden)
{
  // 2 mm grains (10 % polydisperse) of a softened glass (E = 1e7 Pa, seed
  // 002 section 3.1), settled under gravity on a flat floor in a box
  // periodic along x and y
  const Material glass{1e7, 0.22, 2520.};
  const double   d = 2e-3, side = 5 * d, g = 9.81;
  PeriodicBox    box;
  box.upper       = {side, side, 0.};
  box.periodic[0] = true;
  box.periodic[1] = true;
  DemSystem                              system({{glass, 0.5 * d}},
                   glass,
                   {0.5, 0.4, 0.5, 0.4},
                   {Wall::plane(Vector3(), {0., 0., 1.})},
                   {0., 0., -g},
                   box);
  std::mt19937                           random(11);
  std::uniform_real_distribution<double> jitter(-0.05 * d, 0.05 * d),
    size(0.45 * d, 0.55 * d);
  for (unsigned int k = 0; k < 10; ++k)
    for (unsigned int j = 0; j < 5; ++j)
      for (unsigned int i = 0; i < 5; ++i)
        system.particles().add(0,
                               size(random),
                               glass.density,
                               {(i + 0.5) * d + jitter(random),
                                (j + 0.5) * d + jitter(random),
                                (k + 0.6) * 1.1 * d});
  const double dt      = 0.1 * system.rayleigh_time();
  unsigned int steps   = 0;
  double       kinetic = 0., potential_drop = 0.;
  const double start = system.gravitational_energy();
  // settled: the grains' translation at rest (a grain spinning about its
  // vertical contact normal keeps its spin, which Hertz-Mindlin contacts
  // cannot brake: no twisting torque; it carries no load)
  const auto translational_energy = [&system]()
  {
    const auto &q      = system.particles();
    double      energy = 0.;
    for (unsigned int i = 0; i < q.size(); ++i)
      energy += 0.5 * q.mass[i] * dot(q.velocity[i], q.velocity[i]);
    return energy;
  };
  do
  {
    for (unsigned int k = 0; k < 1000; ++k)
      system.step(dt);
    steps += 1000;
    kinetic        = translational_energy();
    potential_drop = start - system.gravitational_energy();
  } while (kinetic > 1e-8 * potential_drop && steps < 400000);
  const auto &p = system.particles();
  std::cout << "M4: settled in " << steps << " steps of " << dt
            << " s, translational kinetic energy " << kinetic / potential_drop
            << " of the potential energy released" << std::endl;
  ASSERT_LT(kinetic, 1e-8 * potential_drop) << "the column did not settle";

  double top = 0.;
  for (unsigned int i = 0; i < p.size(); ++i)
    top = std::max(top, p.position[i].z);
  const Slabs slabs{2, 0., top, 8, side * side};
  const auto  stress
    = partial_contact_stress(system, slabs, 1, ContactSplit::radius_ratio)
        .front();
  const double h = slabs.width();
  // the weight above, by grain centres, averaged over each slab
  for (unsigned int k = 0; k + 1 < slabs.n; ++k)
  {
    const double a          = k * h;
    double       overburden = 0.;
    for (unsigned int i = 0; i < p.size(); ++i)
      overburden += p.mass[i] * g
                    * std::min(std::max(p.position[i].z - a, 0.), h) / h
                    / slabs.area;
    std::cout << "M4: slab " << k << ": sigma_zz " << stress[k][8]
              << " Pa, overburden " << overburden << " Pa" << std::endl;
    EXPECT_NEAR(stress[k][8], overburden, 0.01 * overburden);
  }
  // over the whole column the contact stress is symmetric, because every
  // grain's torques balance (a slab alone is not a closed system, and
  // carries a couple at its faces)
  std::array<double, 9> total{};
  for (const auto &slab : stress)
    for (unsigned int c = 0; c < 9; ++c)
      total[c] += slab[c];
  std::cout << "M4: whole column: sigma_xz " << total[2] << ", sigma_zx "
            << total[6] << ", sigma_yz " << total[5] << ", sigma_zy "
            << total[7] << ", sigma_zz " << total[8] << " (sums over slabs, Pa)"
            << std::endl;
  EXPECT_NEAR(total[2], total[6], 1e-3 * total[8]);
  EXPECT_NEAR(total[5], total[7], 1e-3 * total[8]);
}



TEST(PartialStress, ContactSplitByRadiusVolumeOrEqually)
{
  // two grains of two species (radii 1.5 and 1 mm) pressed together along
  // z, and the small one on a frozen grain below it: the mixture's contact
  // stress is shared by the split rule, the frozen grain's contact goes
  // wholly to the small grain (PHYSICS.md "Coarse graining")
  const Material glass{1e7, 0.22, 2500.};
  const double   r0 = 1.5e-3, r1 = 1e-3;
  DemSystem      system({{glass, r0}, {glass, r1}, {glass, r1}},
                   glass,
                   {0.9, 0.4, 0.9, 0.4},
                   {},
                   {0., 0., 0.});
  auto          &grains = system.particles();
  grains.add(2, r1, glass.density, {0., 0., 0.}, Vector3(), true);
  grains.add(1, r1, glass.density, {0., 0., 1.99e-3});
  grains.add(0, r0, glass.density, {0., 0., 1.99e-3 + 2.49e-3});
  system.step(1e-9);
  ASSERT_EQ(system.contacts().size(), 2u);
  // one slab holding everything
  const Slabs slabs{2, -2e-3, 8e-3, 1, 1e-4};
  double      grain_pair = 0., with_frozen = 0.;
  for (const Contact &c : system.contacts())
  {
    const bool frozen = grains.frozen[c.i] || grains.frozen[c.j];
    (frozen ? with_frozen : grain_pair)
      += c.force.z * c.branch.z / slabs.volume();
  }
  ASSERT_GT(grain_pair, 0.);
  ASSERT_GT(with_frozen, 0.);
  const std::vector<std::pair<ContactSplit, double>> rules{
    {ContactSplit::radius_ratio, r0 / (r0 + r1)},
    {ContactSplit::volume_ratio, r0 * r0 * r0 / (r0 * r0 * r0 + r1 * r1 * r1)},
    {ContactSplit::equal, 0.5}};
  for (const auto &[split, share] : rules)
  {
    const auto stress = partial_contact_stress(system, slabs, 2, split);
    std::cout << "PartialStress: share of the large grain " << share
              << ": sigma_zz " << stress[0][0][8] << " and " << stress[1][0][8]
              << " Pa" << std::endl;
    EXPECT_NEAR(stress[0][0][8], share * grain_pair, 1e-12 * grain_pair);
    EXPECT_NEAR(stress[1][0][8],
                (1. - share) * grain_pair + with_frozen,
                1e-12 * grain_pair);
  }
}



TEST(MeanSquareDisplacement, RemovesTheSpeciesDriftAndKeepsTheSpread)
{
  // species 0 drifts up as a block (segregation, no spread); species 1
  // spreads, its grains moving up and down alternately at speed v: about
  // the species' drift, <dz^2> = (n_1 / n) (v t)^2
  Particles grains;
  for (unsigned int i = 0; i < 30; ++i)
    grains.add(i < 10 ? 0 : 1, 1e-3, 2500., {0., 0., 0.01});
  grains.add(1, 1e-3, 2500., {0., 0., 0.05}); // starts outside: not tracked
  MeanSquareDisplacement msd(2, 0., 0.02, 0.01, 1e-3, 2);
  const double           v = 0.02;
  for (unsigned int step = 0; step <= 10; ++step)
  {
    const double t = 1e-3 * step;
    for (unsigned int i = 0; i < 30; ++i)
      grains.position[i].z
        = 0.01 + (i < 10 ? 3. * v * t : (i % 2 ? v * t : -v * t));
    grains.position[30].z = 0.05 + 10. * v * t;
    msd.add_sample(grains, t);
  }
  const auto table = msd.table();
  ASSERT_EQ(table.size(), 11u);
  for (const auto &row : table)
    EXPECT_NEAR(row[1], 20. / 30. * v * v * row[0] * row[0], 1e-15);
}



TEST(KineticStress, FluctuationAboutTheTimeAveragedVelocity)
{
  // seed 001 (B1): sigma_k = rho f <(v - v_bar)^2>, v_bar the slab's
  // volume-weighted velocity averaged over the samples. Two well separated
  // grains (one per species) move as a block along x at u_1 in the first
  // sample and u_2 in the second: there is no fluctuation within a sample,
  // and about the time mean (u_1 + u_2)/2 each sample's block is off by
  // (u_1 - u_2)/2, so sigma_k,s,xx = rho_s V_s ((u_1 - u_2)/2)^2 / V_slab
  const Material glass{1e7, 0.22, 2500.}, steel{2e11, 0.3, 7800.};
  const double   r = 1e-3;
  DemSystem      system({{glass, r}, {steel, r}},
                   glass,
                   {0.9, 0.4, 0.9, 0.4},
                   {},
                   {0., 0., 0.});
  auto          &grains = system.particles();
  grains.add(0, r, glass.density, {0., 0., 5e-3});
  grains.add(1, r, steel.density, {0.01, 0., 5e-3});
  const Slabs  slabs{2, 0., 1e-2, 1, 4e-4};
  SlabAverage  average(slabs, 2, ContactSplit::radius_ratio);
  const double u1 = 0.3, u2 = 0.1;
  for (const double u : {u1, u2})
  {
    for (unsigned int i = 0; i < 2; ++i)
      grains.velocity[i] = {u, 0., 0.};
    average.add_sample(system);
  }
  const SlabProfiles profiles = average.profiles();
  const double       V        = 4. / 3. * 3.14159265358979323846 * r * r * r;
  const double       offset2  = 0.25 * (u1 - u2) * (u1 - u2);
  const double       rho[2]   = {glass.density, steel.density};
  for (unsigned int s = 0; s < 2; ++s)
  {
    const double expected = rho[s] * V * offset2 / slabs.volume();
    EXPECT_NEAR(profiles.species[s].kinetic_stress[0][0],
                expected,
                1e-12 * expected);
    // nothing across the flow
    EXPECT_NEAR(profiles.species[s].kinetic_stress[0][8], 0., 1e-12 * expected);
  }
  EXPECT_NEAR(profiles.kinetic_stress[0][0],
              (rho[0] + rho[1]) * V * offset2 / slabs.volume(),
              1e-12 * (rho[0] + rho[1]) * V * offset2 / slabs.volume());
}
