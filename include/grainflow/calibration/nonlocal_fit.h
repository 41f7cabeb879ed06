#ifndef grainflow_calibration_nonlocal_fit_h
#define grainflow_calibration_nonlocal_fit_h

#include <grainflow/calibration/closure_fits.h>
#include <grainflow/rheology/local_fluidity.h>

#include <vector>

namespace grainflow
{
  namespace calibration
  {
    /**
     * A steady chute's dense slabs from the base up, as K4 reads them: the
     * DEM's stress ratio, pressure and mixture at each slab centre, and
     * its shear rate to fit; the bed ends at `top`.
     */
    struct FluidityProfile
    {
      std::vector<double> z, friction, pressure, diameter, density, shear_rate;
      double              top = 0.;
    };

    /**
     * K4 across the depth of a fully developed chute (PHYSICS.md K4), the
     * DEM's mu, p and d given: xi^2 g'' = g - g_loc on [0, top] by second
     * order differences on `n_nodes` nodes, g = beta g_loc at the base
     * (z = 0), g' = 0 at the free surface; returns gdot = mu g at the
     * slab centres.
     */
    std::vector<double>
    nonlocal_shear_rate(const FluidityProfile         &profile,
                        const rheology::LocalFluidity &fluidity,
                        const unsigned int             n_nodes = 400);

    /**
     * mu(I) (R5) and K4's A and beta fitted together to the chutes' shear
     * rates (each relative to its own mean), by Levenberg-Marquardt from
     * the local law `local_guess` (mu_s, mu_2, I_0), A = 0.48 and
     * beta = 2. Constants mu_s, mu_2, I_0, A, beta.
     */
    ClosureFit
    fit_nonlocal_rheology(const std::vector<FluidityProfile> &profiles,
                          const std::vector<double>          &local_guess);
  } // namespace calibration
} // namespace grainflow

#endif
