#include <grainflow/calibration/closure_fits.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <sstream>
#include <stdexcept>

namespace grainflow
{
  namespace calibration
  {
    namespace
    {
      FittedConstant
      constant(const std::string         &name,
               const LeastSquaresFit     &fit,
               const unsigned int         j,
               const std::string         &variable,
               const std::vector<double> &x)
      {
        return {name,
                fit.values[j],
                fit.standard_errors[j],
                variable,
                *std::min_element(x.begin(), x.end()),
                *std::max_element(x.begin(), x.end()),
                fit.n_data,
                fit.rms_residual};
      }

      std::vector<double>
      transformed(const std::vector<double>           &x,
                  const std::function<double(double)> &f)
      {
        std::vector<double> out(x.size());
        std::transform(x.begin(), x.end(), out.begin(), f);
        return out;
      }
    } // namespace



    ClosureFit
    fit_friction_law(const Samples &data)
    {
      // R5 as a function of (mu_s, mu_2, I_0)
      const auto model = [](const std::vector<double> &p, const double I)
      {
        return p[0] + (p[1] - p[0]) / (1. + p[2] / I);
      };
      const double mu_min = *std::min_element(data.y.begin(), data.y.end()),
                   mu_max = *std::max_element(data.y.begin(), data.y.end());
      const double I_min  = *std::min_element(data.x.begin(), data.x.end()),
                   I_max  = *std::max_element(data.x.begin(), data.x.end());
      const LeastSquaresFit fit
        = fit_nonlinear(model,
                        data.x,
                        data.y,
                        {mu_min - 0.02, mu_max + 0.1, std::sqrt(I_min * I_max)},
                        "mu(I) (R5)");
      return {"mu(I) (R5)",
              {constant("mu_s", fit, 0, "I", data.x),
               constant("mu_2", fit, 1, "I", data.x),
               constant("I_0", fit, 2, "I", data.x)},
              {}};
    }



    ClosureFit
    fit_dilatancy(const Samples &data)
    {
      // f = f_max + s I, s = f_min - f_max
      const LeastSquaresFit fit
        = fit_linear({std::vector<double>(data.x.size(), 1.), data.x},
                     data.y,
                     "f(I) (R6)");
      LeastSquaresFit f_min = fit;
      f_min.values[1]       = fit.values[0] + fit.values[1];
      f_min.standard_errors[1]
        = std::hypot(fit.standard_errors[0], fit.standard_errors[1]);
      return {"f(I) (R6)",
              {constant("f_max", fit, 0, "I", data.x),
               constant("f_min", f_min, 1, "I", data.x)},
              {}};
    }



    ClosureFit
    fit_partition(const Samples &data, const std::string &name)
    {
      std::vector<double> excess(data.y);
      for (unsigned int i = 0; i < excess.size(); ++i)
        excess[i] -= data.x[i];
      const LeastSquaresFit fit
        = fit_linear({transformed(data.x,
                                  [](const double phi)
                                  {
                                    return phi * (1. - phi);
                                  })},
                     excess,
                     name + " (seed 003 [5.2]-[5.3])");
      return {"partition " + name, {constant(name, fit, 0, "phi", data.x)}, {}};
    }



    ClosureFit
    fit_local_kinetic_stress(const Samples &data)
    {
      // ln F = ln a_k + n_k ln I: least squares of the relative residuals
      for (unsigned int i = 0; i < data.x.size(); ++i)
        if (!(data.x[i] > 0. && data.y[i] > 0.))
          throw std::runtime_error(
            "K1: the inertial number and the fluctuations must be positive");
      const auto log = [](const double v)
      {
        return std::log(v);
      };
      LeastSquaresFit fit  = fit_linear({std::vector<double>(data.x.size(), 1.),
                                         transformed(data.x, log)},
                                       transformed(data.y, log),
                                       "K1 local kinetic stress");
      LeastSquaresFit a    = fit;
      a.values[0]          = std::exp(fit.values[0]);
      a.standard_errors[0] = a.values[0] * fit.standard_errors[0];
      return {"K1 local kinetic stress",
              {constant("a_k", a, 0, "I", data.x),
               constant("n_k", fit, 1, "I", data.x)},
              {}};
    }



    ClosureFit
    fit_geometric_kinetic_stress(const Samples &data)
    {
      // <v'v'> = s X with s = xi_v^2 / 2: xi_v = sqrt(2 s)
      LeastSquaresFit fit
        = fit_linear({data.x}, data.y, "K2 geometric kinetic stress");
      const double s         = fit.values[0];
      fit.values[0]          = std::sqrt(2. * std::max(s, 0.));
      fit.standard_errors[0] = s > 0. ? fit.standard_errors[0] / fit.values[0]
                                      : fit.standard_errors[0];
      return {"K2 geometric kinetic stress",
              {constant("xi_v", fit, 0, "int d gdot^2 dz", data.x)},
              {}};
    }



    namespace
    {
      /// c_D of drive = c_D flux by `estimator`, its bootstrap error; the
      /// other estimates in the notes
      FittedConstant
      drag_constant(const ProportionalData     &data,
                    const ProportionalEstimator estimator,
                    std::vector<std::string>   &notes)
      {
        const ProportionalFit fit
          = fit_proportional(data, "c_D (early-time fluxes, seed 003 6.1)");
        const ProportionalEstimator all[3] = {ProportionalEstimator::y_on_x,
                                              ProportionalEstimator::x_on_y,
                                              ProportionalEstimator::deming};
        unsigned int                chosen = 0;
        std::ostringstream          note;
        note << std::setprecision(4) << "c_D by estimator (bootstrap over "
             << fit.n_samples << " windows):";
        for (unsigned int e = 0; e < 3; ++e)
        {
          if (all[e] == estimator)
            chosen = e;
          note << (e ? "," : "") << ' ' << proportional_estimator_name(all[e])
               << ' ' << fit.values[e] << " +- " << fit.standard_errors[e];
        }
        note << "; noise ratio var(drive)/var(flux) " << fit.noise_ratio
             << " 1/s^2";
        notes.push_back(note.str());
        double rss = 0.;
        for (unsigned int i = 0; i < data.x.size(); ++i)
        {
          const double r = data.y[i] - fit.values[chosen] * data.x[i];
          rss += r * r;
        }
        return {"c_D",
                fit.values[chosen],
                fit.standard_errors[chosen],
                "flux",
                *std::min_element(data.x.begin(), data.x.end()),
                *std::max_element(data.x.begin(), data.x.end()),
                fit.n_data,
                std::sqrt(rss / std::max<std::size_t>(1, data.x.size()))};
      }
    } // namespace



    ClosureFit
    fit_segregation_flux(const Samples              &late,
                         const EarlyFluxes          &early,
                         const ProportionalEstimator estimator)
    {
      const LeastSquaresFit d
        = fit_linear({late.x}, late.y, "d (late-time balance, seed 003 6.2)");
      ProportionalData data;
      for (unsigned int i = 0; i < early.X.size(); ++i)
        data.add(early.flux[i],
                 early.X[i] - d.values[0] * early.G[i],
                 early.window[i],
                 early.place[i]);
      ClosureFit fit{"S3 segregation flux", {}, {}};
      fit.constants = {drag_constant(data, estimator, fit.notes),
                       constant("d", d, 0, "dphi/dz", late.x)};
      return fit;
    }



    ClosureFit
    fit_species_balance_flux(const std::vector<SpeciesBalanceDatum> &late,
                             const std::vector<SpeciesBalanceDatum> &early,
                             const ProportionalEstimator             estimator)
    {
      std::vector<double> G, minus_Xb, Xk;
      for (const auto &datum : late)
      {
        G.push_back(datum.gradient);
        minus_Xb.push_back(-datum.buoyancy_drive);
        Xk.push_back(datum.kinetic_drive);
      }
      const LeastSquaresFit balance
        = fit_linear({G, minus_Xb},
                     Xk,
                     "d and c_D/c_B (late-time balance, seed 003 6.2)");
      const double     d = balance.values[0], r = balance.values[1];
      ProportionalData data;
      for (const auto &datum : early)
        data.add(datum.flux,
                 datum.kinetic_drive + r * datum.buoyancy_drive
                   - d * datum.gradient,
                 datum.window,
                 datum.place);
      ClosureFit           fit{"species-balance segregation flux", {}, {}};
      const FittedConstant c_D = drag_constant(data, estimator, fit.notes);
      // c_B = c_D/r, the errors of c_D and of r propagated to first order
      // (independent: different windows)
      FittedConstant c_B = c_D;
      c_B.name           = "c_B";
      c_B.value          = c_D.value / r;
      c_B.uncertainty    = std::abs(c_B.value)
                        * std::hypot(c_D.uncertainty / c_D.value,
                                     balance.standard_errors[1] / r);
      fit.constants = {c_D, constant("d", balance, 0, "dphi/dz", G), c_B};
      return fit;
    }



    ClosureFit
    fit_flowing_layer_flux(const std::vector<SpeciesBalanceDatum> &late,
                           const std::vector<SpeciesBalanceDatum> &early,
                           const ProportionalEstimator             estimator,
                           const double                            known_drag)
    {
      ProportionalData    equal;
      std::vector<double> X_b, excess;
      for (const auto &datum : early)
        if (datum.buoyancy_drive == 0.)
          equal.add(datum.flux, datum.kinetic_drive, datum.window, datum.place);
      ClosureFit fit{"flowing-layer segregation flux", {}, {}};
      if (known_drag <= 0. && equal.x.empty())
        throw std::runtime_error(
          "c_D needs early windows of an equal-density mixture");
      const FittedConstant c_D
        = known_drag > 0.
            ? FittedConstant{"c_D", known_drag, 0., "given", 0., 0., 0, 0.}
            : drag_constant(equal, estimator, fit.notes);
      for (const auto &datum : early)
        if (datum.buoyancy_drive != 0.)
        {
          X_b.push_back(datum.buoyancy_drive);
          excess.push_back(c_D.value * datum.flux - datum.kinetic_drive);
        }
      double r = 0.;
      if (known_drag <= 0.)
        fit.constants.push_back(c_D);
      else
        fit.notes.push_back("c_D = " + std::to_string(known_drag)
                            + " 1/s given (Calibration/Drag coefficient)");
      if (!X_b.empty())
      {
        const LeastSquaresFit ratio
          = fit_linear({X_b}, excess, "c_D/c_B (early fluxes)");
        r                  = ratio.values[0];
        FittedConstant c_B = constant("c_B", ratio, 0, "buoyancy drive", X_b);
        c_B.value          = c_D.value / r;
        c_B.uncertainty    = std::abs(c_B.value)
                          * std::hypot(c_D.uncertainty / c_D.value,
                                       ratio.standard_errors[0] / r);
        fit.constants.push_back(c_B);
      }
      std::vector<double> G, residual;
      for (const auto &datum : late)
      {
        G.push_back(datum.gradient);
        residual.push_back(datum.kinetic_drive + r * datum.buoyancy_drive
                           - c_D.value * datum.flux);
      }
      if (!G.empty())
      {
        const LeastSquaresFit d
          = fit_linear({G}, residual, "d (late fluxes, seed 003 6.3)");
        fit.constants.push_back(constant("d", d, 0, "dphi/dz", G));
      }
      return fit;
    }



    namespace
    {
      /// y = 2 k x + c: the slope's half, the diffusivity of an MSD
      ClosureFit
      half_slope_fit(const Samples     &data,
                     const std::string &what,
                     const std::string &name,
                     const std::string &variable)
      {
        LeastSquaresFit fit
          = fit_linear({data.x, std::vector<double>(data.x.size(), 1.)},
                       data.y,
                       name + " (mean-square displacement)");
        fit.values[0] *= 0.5;
        fit.standard_errors[0] *= 0.5;
        return {what, {constant(name, fit, 0, variable, data.x)}, {}};
      }
    } // namespace



    ClosureFit
    fit_diffusivity(const Samples &data)
    {
      return half_slope_fit(data, "diffusivity from the MSD", "D", "lag");
    }



    ClosureFit
    fit_shear_rate_diffusion(const Samples &data)
    {
      const LeastSquaresFit fit
        = fit_linear({data.x}, data.y, "C of D = C gdot d_mix^2");
      return {"shear-rate diffusion from the MSD",
              {constant("C_gdot", fit, 0, "gdot d_mix^2", data.x)},
              {}};
    }
  } // namespace calibration
} // namespace grainflow
