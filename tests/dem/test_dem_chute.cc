// The DEM periodic chute end to end (VALIDATION.md M6, issue 5): the grains
// are all there, the bed has a dense solids fraction, it flows downslope
// faster at the top, and the large grains rise.
#include <grainflow/dem/dem_run.h>

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <iostream>

using namespace grainflow::dem;

TEST(M6, LargeGrainsRiseInAPeriodicChute)
{
  dealii::ParameterHandler prm;
  DemParameters::declare_parameters(prm);
  prm.parse_input(std::string(GRAINFLOW_SOURCE_DIR)
                  + "/prm/dem_periodic_chute.prm");
  // a smaller chute and 1 s: about a minute
  prm.enter_subsection("DEM");
  prm.enter_subsection("Chute");
  prm.set("Length", "0.02");
  prm.set("Width", "0.012");
  prm.set("Depth", "0.02");
  prm.leave_subsection();
  prm.enter_subsection("Time stepping");
  prm.set("End time", "1");
  prm.set("Averaging start", "0.5");
  prm.leave_subsection();
  prm.enter_subsection("Output");
  prm.set("Directory", std::string(GRAINFLOW_TEST_OUTPUT) + "/dem_chute");
  prm.leave_subsection();
  prm.leave_subsection();
  const DemRunSummary s
    = run_periodic_chute(DemParameters::parse_parameters(prm), false);

  const auto  &first = s.series.front(), &last = s.series.back();
  const double rise_first = first[1] - first[2], rise_last = last[1] - last[2];
  std::cout << "M6: " << s.n_grains << " grains, " << s.n_steps
            << " steps; mean height large - small: " << rise_first
            << " m at t = " << first[0] << " s, " << rise_last
            << " m at t = " << last[0] << " s" << std::endl;
  // the large grains rise relative to the small ones, by more than a
  // tenth of a small grain
  EXPECT_GT(rise_last - rise_first, 2e-4);

  const auto &p             = s.profiles;
  double      bulk_fraction = 0., n_bulk = 0.;
  for (unsigned int k = 0; k < p.height.size(); ++k)
  {
    std::cout << "M6: z = " << p.height[k]
              << " m: f = " << p.solids_fraction[0][k] + p.solids_fraction[1][k]
              << ", u = " << p.velocity[k] << " m/s, -sigma_xz/sigma_zz = "
              << (p.normal_stress[k] > 0.
                    ? -p.shear_stress[k] / p.normal_stress[k]
                    : 0.)
              << std::endl;
    if (p.height[k] > 0.004 && p.height[k] < 0.014)
    {
      bulk_fraction += p.solids_fraction[0][k] + p.solids_fraction[1][k];
      n_bulk += 1.;
    }
  }
  // a dense flowing bed (seed 003: f about 0.6 below the surface)
  EXPECT_GT(bulk_fraction / n_bulk, 0.5);
  EXPECT_LT(bulk_fraction / n_bulk, 0.66);
  // sheared: faster at the top of the bulk than at its base
  EXPECT_GT(p.velocity[7], p.velocity[2]);
}
