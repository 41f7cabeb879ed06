// The DEM scenes beyond the inclined chute: the 2D grid coarse
// graining, the vertical chute between rough walls (seed 001) and the thin
// rotating drum (seed 003 section 3).
#include <grainflow/dem/dem_run.h>
#include <grainflow/dem/grid_average.h>
#include <grainflow/dem/scenes.h>

#include "../common/dem_case.h"

#include <deal.II/base/hdf5.h>

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

using namespace grainflow;
using namespace grainflow::dem;

TEST(GridAverage, SphereVolumeInColumnAddsUpAndMatchesQuadrature)
{
  const double  r = 0.5;
  const Vector3 c{0.13, 0.4, -0.07};
  // the cells of a grid of side 0.3 add up to the sphere exactly
  double total = 0.;
  for (int i = -4; i < 4; ++i)
    for (int k = -4; k < 4; ++k)
      total += sphere_volume_in_column(c,
                                       r,
                                       0.3 * i,
                                       0.3 * (i + 1),
                                       0.3 * k,
                                       0.3 * (k + 1));
  EXPECT_NEAR(total, 4. / 3. * pi * r * r * r, 1e-14);
  // one cell cut by the sphere on two sides, against the midpoint rule
  // over (x, z) of the chord 2 sqrt(r^2 - dx^2 - dz^2) along y
  const double x0 = 0., x1 = 0.3, z0 = 0., z1 = 0.3;
  const int    n         = 2000;
  double       reference = 0.;
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b)
    {
      const double dx = x0 + (a + 0.5) * (x1 - x0) / n - c.x,
                   dz = z0 + (b + 0.5) * (z1 - z0) / n - c.z,
                   h2 = r * r - dx * dx - dz * dz;
      if (h2 > 0.)
        reference += 2. * std::sqrt(h2) * (x1 - x0) * (z1 - z0) / (n * n);
    }
  const double value = sphere_volume_in_column(c, r, x0, x1, z0, z1);
  std::cout << "grid: cell volume " << value << ", midpoint rule " << reference
            << std::endl;
  EXPECT_NEAR(value, reference, 1e-5 * reference);
}



TEST(GridAverage, PartialStressesSplitAlongTheBranchAndBetweenSpecies)
{
  // a small grain (species 1, r 1 mm) at x = -1 mm and a large one
  // (species 0, r 1.5 mm) at x = 1.49 mm, both at z = 0.5 mm, pressed
  // together along x: the branch from the small grain's centre to the large
  // one's crosses the grid line x = 0, so the contact's F (x) l goes 1/2.49
  // to the cell [-2, 0] mm and 1.49/2.49 to [0, 2] mm (the parts of its
  // length), and in each the large grain takes r_0/(r_0 + r_1) of it (seed
  // 003 (3.6)). Two samples with the pair moving as a block at u_1 and u_2
  // along x: the kinetic stress about the time mean, summed over the cells,
  // is rho V ((u_1 - u_2)/2)^2 per grain (seed 001 (B1)).
  const Material glass{1e7, 0.22, 2500.};
  const double   r0 = 1.5e-3, r1 = 1e-3;
  DemSystem      system({{glass, r0}, {glass, r1}},
                   glass,
                   {0.9, 0.4, 0.9, 0.4},
                   {},
                   {0., 0., 0.});
  auto          &grains = system.particles();
  grains.add(1, r1, glass.density, {-1e-3, 0., 0.5e-3});
  grains.add(0, r0, glass.density, {1.49e-3, 0., 0.5e-3});
  const Grid2D grid{-4e-3, -4e-3, 2e-3, 4, 4, 1e-3};
  GridAverage  average(grid, 2, ContactSplit::radius_ratio);
  const double u1 = 0.3, u2 = 0.1;
  double       tensor_xx = 0.;
  for (const double u : {u1, u2})
  {
    for (unsigned int g = 0; g < 2; ++g)
      grains.velocity[g] = {u, 0., 0.};
    // a step short enough that the grains do not move at this precision
    system.set_contact_recording(true);
    system.step(1e-13);
    ASSERT_EQ(system.contacts().size(), 1u);
    const Contact &c = system.contacts()[0];
    tensor_xx += c.force.x * c.branch.x;
    average.add_sample(system);
  }
  ASSERT_GT(tensor_xx, 0.);
  const GridProfiles p     = average.profiles();
  const double       share = r0 / (r0 + r1);
  // per sample and cell volume
  const double       scale = tensor_xx / (2. * grid.cell_volume());
  const unsigned int left = 1 + 4 * 2, right = 2 + 4 * 2;
  EXPECT_NEAR(p.contact_xx[0][left], share / 2.49 * scale, 1e-9 * scale);
  EXPECT_NEAR(p.contact_xx[1][left], (1. - share) / 2.49 * scale, 1e-9 * scale);
  EXPECT_NEAR(p.contact_xx[0][right],
              share * 1.49 / 2.49 * scale,
              1e-9 * scale);
  EXPECT_NEAR(p.contact_xx[1][right],
              (1. - share) * 1.49 / 2.49 * scale,
              1e-9 * scale);
  double kinetic = 0., contact = 0.;
  for (unsigned int cell = 0; cell < 16; ++cell)
    for (unsigned int s = 0; s < 2; ++s)
    {
      kinetic += p.kinetic_xx[s][cell] * grid.cell_volume();
      contact += p.contact_xx[s][cell] * grid.cell_volume();
      EXPECT_NEAR(p.kinetic_zz[s][cell], 0., 1e-15);
    }
  EXPECT_NEAR(contact, tensor_xx / 2., 1e-9 * tensor_xx);
  const double mass
    = glass.density * 4. / 3. * pi * (r0 * r0 * r0 + r1 * r1 * r1);
  const double expected = mass * 0.25 * (u1 - u2) * (u1 - u2);
  EXPECT_NEAR(kinetic, expected, 1e-9 * expected);
}


TEST(VerticalChute, PlugFlowWhoseWallShearCarriesTheWeight)
{
  // seed 001's chute, smaller: 12 x 8 mm, walls 24 mm apart, <f> = 0.6 of
  // 2 mm grains of 7800 and 2520 kg/m^3; averaged over 0.3-0.5 s
  const DemParameters p
    = grainflow::testing::dem_case("dem_vertical_chute.prm",
                                   {{"Chute", "Length", "0.012"},
                                    {"Chute", "Width", "0.008"},
                                    {"Vertical chute", "Gap", "0.024"},
                                    {"Time stepping", "End time", "0.5"},
                                    {"Time stepping", "Averaging start", "0.3"},
                                    {"Output", "Slabs", "20"},
                                    {"Output", "Window", "0.1"}},
                                   "dem_vertical_chute");
  const DemRunSummary s   = run_dem(p, false);
  const SlabProfiles &pro = s.profiles;
  const unsigned int  n   = pro.height.size();
  // the bulk: slabs 3 .. n - 4, away from the walls' grains
  double sz = 0., szz = 0., sw = 0., szw = 0., m = 0.;
  double normal_min = 1e30, normal_max = 0.;
  for (unsigned int k = 3; k + 3 < n; ++k)
  {
    // the weight per volume: sum of rho_s f_s g
    double weight = 0.;
    for (unsigned int sp = 0; sp < p.species.size(); ++sp)
      weight += p.species[sp].material.density
                * pro.species[sp].solids_fraction[k] * p.gravity;
    const double z = pro.height[k], tau = pro.stress(k, 0, 2);
    sz += z;
    szz += z * z;
    sw += tau;
    szw += z * tau;
    m += weight;
    normal_min = std::min(normal_min, pro.stress(k, 2, 2));
    normal_max = std::max(normal_max, pro.stress(k, 2, 2));
  }
  const double count = n - 6.;
  // least-squares slope of the shear stress across the gap against the
  // mean weight per volume: the steady momentum balance along the flow
  const double slope  = (count * szw - sz * sw) / (count * szz - sz * sz);
  const double weight = m / count;
  std::cout << "vertical chute: " << s.n_grains << " grains; d sigma_xz / dz "
            << slope << " Pa/m against the weight " << weight
            << " N/m^3; sigma_zz " << normal_min << " .. " << normal_max
            << " Pa; u " << pro.velocity[1].x << " (wall) "
            << pro.velocity[n / 2].x << " (centre) m/s" << std::endl;
  EXPECT_NEAR(std::abs(slope), weight, 0.1 * weight);
  // the walls carry the weight; the normal stress across is uniform
  EXPECT_LT(normal_max - normal_min, 0.05 * normal_max);
  // plug flow: the centre half moves as a block, faster than at the walls
  for (unsigned int k = n / 4; k < 3 * n / 4; ++k)
    EXPECT_NEAR(pro.velocity[k].x,
                pro.velocity[n / 2].x,
                0.05 * pro.velocity[n / 2].x);
  EXPECT_LT(pro.velocity[1].x, 0.8 * pro.velocity[n / 2].x);
  EXPECT_LT(pro.velocity[n - 2].x, 0.8 * pro.velocity[n / 2].x);
}



TEST(Drum, SolidBodyRotationUnderAFlowingLayer)
{
  // seed 003's drum, smaller: R = 20 mm, 10 mm thick, half filled, 16 rpm,
  // grid of 2 mm cells; averaged over 0.3-0.6 s
  const DemParameters p
    = grainflow::testing::dem_case("dem_rotating_drum.prm",
                                   {{"Drum", "Radius", "0.02"},
                                    {"Drum", "Thickness", "0.01"},
                                    {"Drum", "Grid cells", "20"},
                                    {"Time stepping", "End time", "0.6"},
                                    {"Time stepping", "Averaging start", "0.3"},
                                    {"Output", "Window", "0.1"}},
                                   "dem_rotating_drum");
  const DemRunSummary s     = run_dem(p, false);
  const GridProfiles &g     = s.grid;
  const auto          table = g.columns();
  const auto         &x = table[0].second, &z = table[1].second;
  const double        R = p.drum.radius, omega = p.drum.angular_velocity;

  // the grid holds every grain's volume
  double grid_volume = 0., grain_volume = 0.;
  for (const double f : g.solids_fraction)
    grid_volume += f * g.grid.cell_volume();
  // the same scene again: the grains' own volume
  const DemSystem  scene  = build_scene(p);
  const Particles &grains = scene.particles();
  for (unsigned int i = 0; i < grains.size(); ++i)
    if (!grains.frozen[i])
      grain_volume += 4. / 3. * pi * std::pow(grains.radius[i], 3);
  // up to the caps of the grains pressed into the wall, which stick out
  // of the grid's square where the wall touches it (overlaps ~1e-3 r)
  EXPECT_NEAR(grid_volume, grain_volume, 1e-6 * grain_volume);
  EXPECT_NEAR(grid_volume,
              0.6 * p.drum.fill_fraction * pi * R * R * p.drum.thickness,
              0.03 * grid_volume);

  // the dynamic angle over the last 0.2 s
  double angle = 0., samples = 0.;
  for (const DrumState &state : s.drum_series)
    if (state.time > 0.4)
    {
      angle += state.angle;
      samples += 1.;
    }
  angle /= samples;

  // the deep bed (z < -0.6 R, |x| < 0.3 R: below the flowing layer, which
  // reaches z = -0.55 R at x = 0.25 R) turns as a rigid body about the
  // axis: u = Omega (z, -x), Omega fitted by least squares
  double                    num = 0., den = 0.;
  std::vector<unsigned int> deep;
  for (unsigned int c = 0; c < x.size(); ++c)
    if (z[c] < -0.6 * R && std::abs(x[c]) < 0.3 * R
        && g.solids_fraction[c] > 0.4)
    {
      deep.push_back(c);
      num += g.velocity_x[c] * z[c] - g.velocity_z[c] * x[c];
      den += z[c] * z[c] + x[c] * x[c];
    }
  const double rotation = num / den;
  double       misfit   = 0.;
  for (const unsigned int c : deep)
    misfit = std::max(misfit,
                      std::hypot(g.velocity_x[c] - rotation * z[c],
                                 g.velocity_z[c] + rotation * x[c]));
  // the flowing layer: the fastest downhill (+x) velocity of the dense
  // cells across the middle of the surface
  double surface_speed = 0.;
  for (unsigned int c = 0; c < x.size(); ++c)
    if (std::abs(x[c]) < 0.3 * R && g.solids_fraction[c] > 0.3)
      surface_speed = std::max(surface_speed, g.velocity_x[c]);
  std::cout << "drum: " << s.n_grains << " grains, angle " << angle
            << " deg, deep bed turns at " << rotation / omega
            << " of the drum (worst misfit " << misfit / (omega * R)
            << " omega R over " << deep.size() << " cells), surface flows at "
            << surface_speed / (omega * R) << " omega R" << std::endl;
  // seed 003: about 30 deg at 16 rpm (a 72 mm drum)
  EXPECT_GT(angle, 20.);
  EXPECT_LT(angle, 40.);
  // the smooth wall lets the bed slip a little, not much
  EXPECT_GT(rotation, 0.8 * omega);
  EXPECT_LT(rotation, 1.0 * omega);
  EXPECT_LT(misfit, 0.1 * omega * R);
  EXPECT_GT(deep.size(), 10u);
  // the layer runs downhill, against the bed below, faster than the wall
  EXPECT_GT(surface_speed, omega * R);

  // dem_profiles.h5 holds the same grid
  dealii::HDF5::File file(std::string(GRAINFLOW_TEST_OUTPUT)
                            + "/dem_rotating_drum/dem_profiles.h5",
                          dealii::HDF5::File::FileAccessMode::open);
  const auto         f
    = file.open_group("profiles").open_dataset("f").read<std::vector<double>>();
  ASSERT_EQ(f.size(), g.solids_fraction.size());
  for (unsigned int c = 0; c < f.size(); ++c)
    EXPECT_EQ(f[c], g.solids_fraction[c]);
  const auto angles
    = file.open_group("drum").open_dataset("angle").read<std::vector<double>>();
  EXPECT_EQ(angles.size(), s.drum_series.size());
}



TEST(DrumPattern, LargeGrainsGoToThePeriphery)
{
  // the drum above turned for one revolution (3.75 s at 16 rpm): the large
  // grains (species 0) move out from the axis relative to the small ones
  // (seed 003 figure 3: the radial pattern)
  const DemParameters p
    = grainflow::testing::dem_case("dem_rotating_drum.prm",
                                   {{"Drum", "Radius", "0.02"},
                                    {"Drum", "Thickness", "0.01"},
                                    {"Drum", "Grid cells", "20"},
                                    {"Time stepping", "End time", "4"},
                                    {"Time stepping", "Averaging start", "3.5"},
                                    {"Output", "Window", "0.5"},
                                    {"Output", "HDF5", "false"}},
                                   "dem_drum_pattern");
  const DemRunSummary s = run_dem(p, false);
  // (r_large - r_small) / R averaged over a time span
  const auto radial = [&](const double from, const double to)
  {
    double sum = 0., n = 0.;
    for (const DrumState &state : s.drum_series)
      if (state.time >= from && state.time < to)
      {
        sum += (state.radial_distance[0] - state.radial_distance[1])
               / p.drum.radius;
        n += 1.;
      }
    return sum / n;
  };
  const double early = radial(0.3, 0.8), late = radial(3.5, 4.);
  std::cout << "drum pattern: (r_large - r_small)/R " << early
            << " (0.3-0.8 s) -> " << late << " (3.5-4 s); S(t) "
            << s.segregation.front().second << " -> "
            << s.segregation.back().second << std::endl;
  EXPECT_GT(late - early, 0.1);
  EXPECT_GT(late, 0.05);
  // S(t) of the central strip is only reported: in this small drum it
  // holds a few hundred grains and moves by +-0.05 from window to window
  // (0.15 to 0.24 between 3.25 and 3.75 s of an 8 s run)
  EXPECT_EQ(s.segregation.size(), 8u); // 0.5 s windows to 4 s
}
