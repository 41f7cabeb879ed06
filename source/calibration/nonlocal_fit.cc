#include <grainflow/calibration/least_squares.h>
#include <grainflow/calibration/nonlocal_fit.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

namespace grainflow
{
  namespace calibration
  {
    namespace
    {
      /// v at z, linear between the slab centres, constant beyond them
      double
      interpolate(const std::vector<double> &z,
                  const std::vector<double> &v,
                  const double               at)
      {
        if (at <= z.front())
          return v.front();
        if (at >= z.back())
          return v.back();
        const auto   k = std::upper_bound(z.begin(), z.end(), at) - z.begin();
        const double w = (at - z[k - 1]) / (z[k] - z[k - 1]);
        return (1. - w) * v[k - 1] + w * v[k];
      }
    } // namespace



    std::vector<double>
    nonlocal_shear_rate(const FluidityProfile         &profile,
                        const rheology::LocalFluidity &fluidity,
                        const unsigned int             n_nodes)
    {
      const unsigned int  n = std::max(n_nodes, 3u);
      const double        h = profile.top / (n - 1);
      std::vector<double> mu(n), g_loc(n), xi2(n);
      for (unsigned int i = 0; i < n; ++i)
      {
        const double z   = i * h;
        mu[i]            = interpolate(profile.z, profile.friction, z);
        const double p   = interpolate(profile.z, profile.pressure, z);
        const double d   = interpolate(profile.z, profile.diameter, z);
        const double rho = interpolate(profile.z, profile.density, z);
        g_loc[i]         = fluidity.local_fluidity(mu[i], p, d, rho);
        const double xi  = fluidity.cooperativity_length(mu[i], d);
        xi2[i]           = xi * xi;
      }
      // tridiagonal a_i g_(i-1) + b_i g_i + c_i g_(i+1) = r_i; node 0 the
      // wall value, node n-1 the free surface by a mirrored ghost node
      std::vector<double> a(n, 0.), b(n, 1.), c(n, 0.), r(g_loc);
      const double        beta = fluidity.parameters.wall_fluidity_ratio;
      if (beta >= 0.)
        r[0] = beta * g_loc[0];
      else
      {
        b[0] = 1. + 2. * xi2[0] / (h * h);
        c[0] = -2. * xi2[0] / (h * h);
      }
      for (unsigned int i = 1; i < n; ++i)
      {
        const double k = xi2[i] / (h * h);
        b[i]           = 1. + 2. * k;
        a[i]           = i + 1 < n ? -k : -2. * k;
        c[i]           = i + 1 < n ? -k : 0.;
      }
      // Thomas algorithm (the matrix is diagonally dominant)
      for (unsigned int i = 1; i < n; ++i)
      {
        const double m = a[i] / b[i - 1];
        b[i] -= m * c[i - 1];
        r[i] -= m * r[i - 1];
      }
      std::vector<double> g(n);
      g[n - 1] = r[n - 1] / b[n - 1];
      for (unsigned int i = n - 1; i-- > 0;)
        g[i] = (r[i] - c[i] * g[i + 1]) / b[i];

      std::vector<double> z(n), gdot(n);
      for (unsigned int i = 0; i < n; ++i)
      {
        z[i]    = i * h;
        gdot[i] = mu[i] * g[i]; // gdot = mu g (K4)
      }
      std::vector<double> result;
      for (const double at : profile.z)
        result.push_back(interpolate(z, gdot, at));
      return result;
    }



    ClosureFit
    fit_nonlocal_rheology(const std::vector<FluidityProfile> &profiles,
                          const std::vector<double>          &local_guess)
    {
      if (profiles.empty())
        throw std::runtime_error("no chute profiles for the nonlocal fit");
      std::vector<double>                                x, y;
      std::vector<std::pair<unsigned int, unsigned int>> datum;
      std::vector<double>                                scale;
      double I_lo = 1e300, I_hi = 0.;
      for (unsigned int r = 0; r < profiles.size(); ++r)
      {
        double mean = 0.;
        for (const double s : profiles[r].shear_rate)
          mean += s / profiles[r].shear_rate.size();
        scale.push_back(mean);
        for (unsigned int k = 0; k < profiles[r].z.size(); ++k)
        {
          x.push_back(datum.size());
          datum.emplace_back(r, k);
          y.push_back(profiles[r].shear_rate[k] / mean);
          const double I
            = profiles[r].shear_rate[k] * profiles[r].diameter[k]
              / std::sqrt(profiles[r].pressure[k] / profiles[r].density[k]);
          I_lo = std::min(I_lo, I);
          I_hi = std::max(I_hi, I);
        }
      }
      // the model of all data at once for one parameter vector (the
      // Jacobian's differences ask for each datum in turn)
      std::vector<double>              cached_parameters;
      std::vector<std::vector<double>> cached;
      const auto model = [&](const std::vector<double> &q, const double xi)
      {
        if (q != cached_parameters)
        {
          cached_parameters = q;
          cached.clear();
          const rheology::JopFrictionLaw       law(q[0], q[1], q[2]);
          rheology::NonlocalFluidityParameters k;
          k.enabled             = true;
          k.amplitude           = q[3];
          k.wall_fluidity_ratio = q[4];
          const rheology::LocalFluidity fluidity(law, k, 1e-3);
          for (const auto &profile : profiles)
            cached.push_back(nonlocal_shear_rate(profile, fluidity));
        }
        const auto [r, k] = datum[static_cast<unsigned int>(xi)];
        return cached[r][k] / scale[r];
      };
      std::vector<double> guess = local_guess;
      guess.push_back(0.48);
      guess.push_back(2.);
      const LeastSquaresFit fit
        = fit_nonlinear(model, x, y, guess, "mu(I) (R5) with K4");
      const char *names[] = {"mu_s", "mu_2", "I_0", "A", "beta"};
      ClosureFit  result{"mu(I) (R5) with K4", {}, {}};
      for (unsigned int j = 0; j < 5; ++j)
        result.constants.push_back({names[j],
                                    fit.values[j],
                                    fit.standard_errors[j],
                                    "I",
                                    I_lo,
                                    I_hi,
                                    fit.n_data,
                                    fit.rms_residual});
      result.notes.push_back(
        "fitted to the chutes' shear rates across the depth, each relative "
        "to its mean: "
        + std::to_string(profiles.size()) + " chutes");
      return result;
    }
  } // namespace calibration
} // namespace grainflow
