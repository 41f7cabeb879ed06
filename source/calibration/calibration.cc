#include <grainflow/calibration/calibration.h>
#include <grainflow/calibration/layer_profile.h>
#include <grainflow/calibration/nonlocal_fit.h>
#include <grainflow/core/input_error.h>
#include <grainflow/dem/dem_parameters.h>
#include <grainflow/io/atomic_file.h>
#include <grainflow/io/csv_table.h>

#include <deal.II/base/exceptions.h>
#include <deal.II/base/utilities.h>

#include <fstream>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

namespace grainflow
{
  namespace calibration
  {
    void
    CalibrationParameters::declare_parameters(dealii::ParameterHandler &prm)
    {
      using dealii::Patterns::Double;
      using dealii::Patterns::Integer;
      prm.enter_subsection("Calibration");
      prm.declare_entry("DEM runs",
                        "",
                        dealii::Patterns::List(dealii::Patterns::Anything()),
                        "Output directories of `grainflow dem` runs (each "
                        "holds the dem_parameters.prm it ran with); mu(I) "
                        "needs chutes at three or more angles.");
      prm.declare_entry("Tracked species",
                        "0",
                        Integer(0),
                        "The species whose concentration phi the S3 "
                        "constants refer to (the large grains of seed 003), "
                        "by its place in DEM/Mixture.");
      prm.declare_entry("Minimum solids fraction",
                        "0.45",
                        Double(0., 1.),
                        "Slabs of the dense bed: solids fraction at least "
                        "this.");
      prm.declare_entry("Excluded depth",
                        "2",
                        Double(0.),
                        "Slabs within this many of the largest diameters of "
                        "the base or the surface of the dense bed are left "
                        "out (layering at the base, the sparse top; at least "
                        "one slab each).");
      prm.declare_entry("Early-time start",
                        "0",
                        Double(0.),
                        "Windows whose mid time is from this [s] to the "
                        "early-time end give c_D (after the flow has "
                        "developed, before the gradients of phi have).");
      prm.declare_entry("Early-time end",
                        "0.5",
                        Double(0.),
                        "Windows whose mid time is before this [s] give c_D "
                        "from their fluxes (seed 003 section 6.1).");
      prm.declare_entry("Late-time start",
                        "1",
                        Double(0.),
                        "Windows whose mid time is after this [s] give d "
                        "from the balance of segregation and diffusion "
                        "(seed 003 section 6.2).");
      prm.declare_entry("MSD fit start",
                        "0.5",
                        Double(0., 1.),
                        "D is fitted on the lags from this fraction of the "
                        "longest one (past the ballistic start).");
      prm.declare_entry("Drag estimator",
                        "errors in variables",
                        dealii::Patterns::Selection(
                          proportional_estimator_names()),
                        "How c_D is fitted to drive = c_D flux on the early "
                        "windows, both sides noisy: 'errors in variables' "
                        "(Deming, the noise ratio measured from the scatter "
                        "over the windows: unbiased), 'seed 003' least "
                        "squares of the drive on the flux (section 6.1; "
                        "biased low by the flux's noise), 'inverse "
                        "regression' of the flux on the drive (biased high "
                        "by the drive's). All three are reported.");
      prm.declare_entry("Segregation runs",
                        "all",
                        dealii::Patterns::Selection("all|chutes|drums"),
                        "The runs whose profiles give the segregation "
                        "closures (b_k, b_c, K1, K2, c_D, d, c_B); mu(I), "
                        "f(I) and the diffusion come from all runs. 'drums': "
                        "seed 003 sections 6.1-6.2 as written, the late "
                        "windows' fluxes kept (a drum's window does not "
                        "balance); 'all': the drums' late windows are left "
                        "out of the chutes' zero-flux balance.");
      prm.declare_entry("Rheology model",
                        "local",
                        dealii::Patterns::Selection("local|nonlocal"),
                        "'local': mu(I) (R5) fitted to the bulk slabs; "
                        "'nonlocal': mu(I) and the nonlocal fluidity K4 "
                        "(A, and the wall fluidity ratio beta at the rough "
                        "base) fitted together to the chutes' shear rates "
                        "across the whole depth. The closures then enable "
                        "Rheology/Nonlocal fluidity.");
      prm.declare_entry("Contact partition",
                        "fitted",
                        dealii::Patterns::Selection("fitted|concentration"),
                        "'fitted': b_c from the data; 'concentration': "
                        "psi_c = phi, b_c = 0 (seed 003 section 5, its drum), "
                        "the data's b_c reported beside it.");
      prm.declare_entry("Drag coefficient",
                        "0",
                        Double(0.),
                        "With Segregation runs = drums: c_D [1/s] from an "
                        "equal-density calibration, given so that unequal-"
                        "density drums fit their buoyancy drag c_B with it; "
                        "0: c_D fitted.");
      prm.enter_subsection("Drums");
      prm.declare_entry("Excluded depth",
                        "0.5",
                        Double(0.),
                        "The drums' bins within this many of the largest "
                        "diameters of the top of the dense bed are left out "
                        "(seed 003: the flowing layer starts where the "
                        "density plateaus); the bulk ends at the flowing "
                        "layer's bottom.");
      prm.declare_entry("Early-time start",
                        "0.5",
                        Double(0.),
                        "Drum windows whose mid time is from this [s] to "
                        "the early-time end give c_D (seed 003 section 6.1: "
                        "t = 0.5-1 s).");
      prm.declare_entry("Early-time end", "1", Double(0.), "See above [s].");
      prm.declare_entry("Late-time start",
                        "15",
                        Double(0.),
                        "Drum windows whose mid time is after this [s] give "
                        "d (seed 003 section 6.2: the end of the run).");
      prm.leave_subsection();
      prm.declare_entry("Output file",
                        "output/closures.prm",
                        dealii::Patterns::FileName(),
                        "The closures as a parameter file for `grainflow "
                        "run` (include FILE).");
      prm.leave_subsection();
    }



    CalibrationParameters
    CalibrationParameters::parse_parameters(dealii::ParameterHandler &prm)
    {
      CalibrationParameters p;
      prm.enter_subsection("Calibration");
      p.runs = dealii::Utilities::split_string_list(prm.get("DEM runs"));
      p.tracked_species         = prm.get_integer("Tracked species");
      p.minimum_solids_fraction = prm.get_double("Minimum solids fraction");
      const auto selection      = [&]
      {
        return CalibrationParameters::Selection{
          prm.get_double("Excluded depth"),
          prm.get_double("Early-time start"),
          prm.get_double("Early-time end"),
          prm.get_double("Late-time start")};
      };
      p.chutes = selection();
      prm.enter_subsection("Drums");
      p.drums = selection();
      prm.leave_subsection();
      p.segregation_runs      = prm.get("Segregation runs");
      p.fit_contact_partition = prm.get("Contact partition") == "fitted";
      p.nonlocal_rheology     = prm.get("Rheology model") == "nonlocal";
      p.known_drag            = prm.get_double("Drag coefficient");
      p.msd_fit_start         = prm.get_double("MSD fit start");
      p.output_file           = prm.get("Output file");
      {
        const auto parent
          = std::filesystem::path(p.output_file).parent_path().string();
        io::require_writable_directory(parent.empty() ? "." : parent,
                                       "Calibration/Output file");
      }
      p.drag_estimator
        = proportional_estimator_from_name(prm.get("Drag estimator"));
      prm.leave_subsection();
      require_input(p.known_drag == 0. || p.segregation_runs == "drums",
                    "Calibration/Drag coefficient",
                    "a given c_D is for Segregation runs = drums");
      require_input(!p.runs.empty(),
                    "Calibration/DEM runs",
                    "name at least one DEM output directory");
      for (const auto &[section, s] :
           {std::pair<std::string, const CalibrationParameters::Selection *>(
              "Calibration/",
              &p.chutes),
            {"Calibration/Drums/", &p.drums}})
      {
        require_input(s->early_time_start < s->early_time_end,
                      section + "Early-time start",
                      "the early times must start before they end");
        require_input(s->early_time_end <= s->late_time_start,
                      section + "Early-time end",
                      "the early times must end before the late ones start");
      }
      return p;
    }



    const FittedConstant &
    CalibrationResult::constant(const std::string &name) const
    {
      for (const ClosureFit &fit : fits)
        for (const FittedConstant &c : fit.constants)
          if (c.name == name)
            return c;
      throw std::runtime_error("no fitted constant " + name);
    }



    namespace
    {
      const std::string runs_entry = "Calibration/DEM runs";

      /// A DEM run's parameters and output tables
      struct Run
      {
        std::string        directory;
        dem::DemParameters parameters;
      };

      Run
      read_run(const std::string &directory)
      {
        const std::string        file = directory + "/dem_parameters.prm";
        dealii::ParameterHandler prm;
        dem::DemParameters::declare_parameters(prm);
        require_input(static_cast<bool>(std::ifstream(file)),
                      runs_entry,
                      "cannot read " + file
                        + " (is it the output directory of a `grainflow "
                          "dem` run?)");
        Run run{directory, {}};
        try
        {
          prm.parse_input(file);
          run.parameters = dem::DemParameters::parse_parameters(prm);
        }
        catch (const dealii::ExceptionBase &e)
        {
          std::ostringstream info;
          e.print_info(info);
          throw InputError(runs_entry, file + ": " + info.str());
        }
        catch (const InputError &e)
        {
          throw InputError(runs_entry,
                           file + ": entry '" + e.entry + "': " + e.what());
        }
        // the fits read layers that flow down a free surface
        require_input(run.parameters.scene == dem::DemScene::inclined_chute
                        || run.parameters.scene == dem::DemScene::rotating_drum,
                      runs_entry,
                      directory + " is a "
                        + dem::scene_name(run.parameters.scene)
                        + " run: the fits read inclined chutes and rotating "
                          "drums");
        return run;
      }

      using Profile = LayerProfile;

      /**
       * K4's view of a steady chute: its dense slabs from the base up (f
       * at least 3/4 of the bulk's median, the base's partial slab
       * included), to the top of the last of them.
       */
      FluidityProfile
      fluidity_profile(const Profile             &profile,
                       const std::vector<double> &shear_rate)
      {
        std::vector<double> bulk_f;
        for (const unsigned int k : profile.bulk)
          bulk_f.push_back(profile.f[k]);
        std::nth_element(bulk_f.begin(),
                         bulk_f.begin() + bulk_f.size() / 2,
                         bulk_f.end());
        const double    dense = 0.75 * bulk_f[bulk_f.size() / 2];
        FluidityProfile result;
        for (unsigned int k = 0; k < profile.z.size(); ++k)
        {
          if (profile.f[k] < dense)
          {
            if (result.z.empty())
              continue;
            break;
          }
          result.z.push_back(profile.z[k]);
          result.friction.push_back(std::abs(profile.sigma_xz[k])
                                    / profile.sigma_zz[k]);
          result.pressure.push_back(profile.sigma_zz[k]);
          result.diameter.push_back(profile.d_mix[k]);
          result.density.push_back(profile.rho_mix[k]);
          result.shear_rate.push_back(shear_rate[k]);
          result.top = profile.z[k] + 0.5 * profile.h();
        }
        return result;
      }

      double
      largest_diameter(const Run &run)
      {
        double largest = 0.;
        for (const auto &s : run.parameters.species)
          largest = std::max(largest, s.diameter);
        return largest;
      }

      /// the bulk of `profile`: the longest run of dense slabs, less the
      /// excluded depth at its ends (and at least one slab each)
      void
      select_bulk(Profile                     &profile,
                  const CalibrationParameters &p,
                  const double                 largest)
      {
        profile.bulk.clear();
        unsigned int best_begin = 0, best_length = 0;
        for (unsigned int k = 0; k < profile.z.size();)
        {
          unsigned int l = k;
          while (l < profile.z.size()
                 && profile.f[l] >= p.minimum_solids_fraction)
            ++l;
          if (l - k > best_length)
          {
            best_begin  = k;
            best_length = l - k;
          }
          k = l + 1;
        }
        const double margin
          = (profile.flowing_layer_only ? p.drums : p.chutes).excluded_depth
            * largest;
        if (best_length > 2)
          for (unsigned int k = best_begin + 1;
               k + 1 < best_begin + best_length;
               ++k)
            if (profile.z[k] - profile.z[best_begin] >= margin
                && profile.z[best_begin + best_length - 1] - profile.z[k]
                     >= margin)
              profile.bulk.push_back(k);
        // a drum's dense bed reaches the wall: keep its flowing layer, from
        // the top down to where the velocity along the surface changes sign
        // (the bed below turns with the drum; seed 003 section 4.1)
        if (profile.flowing_layer_only && !profile.bulk.empty())
        {
          const double top = profile.u[profile.bulk.back()];
          auto         k   = profile.bulk.end();
          while (k != profile.bulk.begin() && profile.u[*(k - 1)] * top > 0.)
            --k;
          profile.bulk.erase(profile.bulk.begin(), k);
        }
      }

      /// the slab-by-slab mean of profiles on the same slabs
      Profile
      average(const std::vector<Profile>  &profiles,
              const CalibrationParameters &p,
              const double                 largest)
      {
        Profile mean = profiles.front();
        for (std::vector<double> Profile::*field : {&Profile::z,
                                                    &Profile::f,
                                                    &Profile::u,
                                                    &Profile::sigma_xz,
                                                    &Profile::sigma_zz,
                                                    &Profile::sigma_k,
                                                    &Profile::phi,
                                                    &Profile::psi_k,
                                                    &Profile::psi_c,
                                                    &Profile::flux,
                                                    &Profile::d_mix,
                                                    &Profile::rho_mix})
          for (unsigned int k = 0; k < (mean.*field).size(); ++k)
          {
            for (unsigned int i = 1; i < profiles.size(); ++i)
              (mean.*field)[k] += (profiles[i].*field)[k];
            (mean.*field)[k] /= profiles.size();
          }
        select_bulk(mean, p, largest);
        return mean;
      }

      /// the profile in rows [begin, end) of `table`
      Profile
      read_profile(const io::CsvTable          &table,
                   const unsigned int           begin,
                   const unsigned int           end,
                   const Run                   &run,
                   const CalibrationParameters &p)
      {
        const auto       &species = run.parameters.species;
        const std::string n       = std::to_string(p.tracked_species);
        Profile           profile;
        const auto        slice = [&](const std::string &name)
        {
          const auto &c = table.column(name);
          return std::vector<double>(c.begin() + begin, c.begin() + end);
        };
        profile.z        = slice("z");
        profile.f        = slice("f");
        profile.u        = slice("u_x");
        profile.sigma_xz = slice("sigma_xz");
        profile.sigma_zz = slice("sigma_zz");
        profile.sigma_k  = slice("sigma_k_zz");
        profile.phi      = slice("phi_" + n);
        profile.psi_k    = slice("psi_k_" + n);
        profile.psi_c    = slice("psi_c_" + n);
        profile.flux     = slice("flux_z_" + n);
        profile.d_mix.assign(profile.z.size(), 0.);
        profile.rho_mix.assign(profile.z.size(), 0.);
        // R3, R4: mixture diameter and density by concentration
        for (unsigned int s = 0; s < species.size(); ++s)
        {
          const auto phi = slice("phi_" + std::to_string(s));
          for (unsigned int k = 0; k < phi.size(); ++k)
          {
            profile.d_mix[k] += phi[k] * species[s].diameter;
            profile.rho_mix[k] += phi[k] * species[s].material.density;
          }
        }
        profile.gravity_normal
          = -run.parameters.gravity * std::cos(run.parameters.angle);
        profile.rho_tracked = species[p.tracked_species].material.density;
        profile.rho_other
          = species[species.size() - 1 - p.tracked_species].material.density;
        select_bulk(profile, p, largest_diameter(run));
        return profile;
      }

      /// A run's steady profile and its time windows (mid time, profile),
      /// each with its bulk selected
      struct RunProfiles
      {
        Profile                                 steady;
        std::vector<std::pair<double, Profile>> windows;
      };

      RunProfiles
      run_profiles(const Run &run, const CalibrationParameters &p)
      {
        RunProfiles out;
        const auto &parameters = run.parameters;
        if (parameters.scene != dem::DemScene::rotating_drum)
        {
          const io::CsvTable steady(run.directory + "/dem_profiles.csv",
                                    runs_entry);
          out.steady = read_profile(steady, 0, steady.n_rows(), run, p);
          const io::CsvTable windows(run.directory + "/dem_windows.csv",
                                     runs_entry);
          const auto        &t = windows.column("t");
          for (unsigned int begin = 0; begin < windows.n_rows();)
          {
            unsigned int end = begin;
            while (end < windows.n_rows() && t[end] == t[begin])
              ++end;
            out.windows.emplace_back(t[begin],
                                     read_profile(windows, begin, end, run, p));
            begin = end;
          }
          return out;
        }
        // a drum: its grid binned across the flowing layer about each
        // period's mean surface line
        const io::CsvTable drum(run.directory + "/dem_drum.csv", runs_entry);
        const auto         profile = [&](const io::CsvTable &grid,
                                 const unsigned int  begin,
                                 const unsigned int  end,
                                 const double        start,
                                 const double        stop)
        {
          Profile layer            = drum_layer_profile(grid,
                                             begin,
                                             end,
                                             drum,
                                             start,
                                             stop,
                                             parameters,
                                             p.tracked_species);
          layer.flowing_layer_only = true;
          select_bulk(layer, p, largest_diameter(run));
          return layer;
        };
        const io::CsvTable steady(run.directory + "/dem_grid.csv", runs_entry);
        out.steady = profile(steady,
                             0,
                             steady.n_rows(),
                             parameters.averaging_start,
                             parameters.end_time);
        const io::CsvTable windows(run.directory + "/dem_grid_windows.csv",
                                   runs_entry);
        const auto        &t    = windows.column("t");
        const double       half = 0.5 * parameters.window;
        for (unsigned int begin = 0; begin < windows.n_rows();)
        {
          unsigned int end = begin;
          while (end < windows.n_rows() && t[end] == t[begin])
            ++end;
          out.windows.emplace_back(
            t[begin],
            profile(windows, begin, end, t[begin] - half, t[begin] + half));
          begin = end;
        }
        return out;
      }

      /// what makes runs replicates of one case (all but the random seed and
      /// the output): their slabs or bins are the same places
      std::string
      case_signature(const dem::DemParameters &d)
      {
        std::ostringstream key;
        key << std::setprecision(12) << dem::scene_name(d.scene) << ' '
            << d.angle << ' ' << d.drum.radius << ' ' << d.drum.fill_fraction
            << ' ' << d.drum.angular_velocity << ' ' << d.depth;
        for (const auto &species : d.species)
          key << ' ' << species.diameter << ' ' << species.volume_fraction
              << ' ' << species.material.density;
        return key.str();
      }

      /// a bulk slab of an early window or of the late mean: what the S3
      /// flux depends on
      struct FluxDatum
      {
        /// the time window (counted over all runs) and the place (run and
        /// slab)
        unsigned int window, place;
        bool         late;
        double       phi, phi_gradient, kinetic_stress_gradient, gravity, flux;
        /// rho_mix and the densities of the tracked and the other species
        double rho_mix, rho_tracked, rho_other;
      };

      FluxDatum
      flux_datum(const Profile     &w,
                 const unsigned int k,
                 const bool         late,
                 const unsigned int window,
                 const unsigned int place)
      {
        return {window,
                place,
                late,
                w.phi[k],
                w.derivative(w.phi, k),
                w.derivative(w.sigma_k, k) / (w.f[k] * w.rho_mix[k]),
                w.gravity_normal,
                w.flux[k],
                w.rho_mix[k],
                w.rho_tracked,
                w.rho_other};
      }

      /// the fit, or an empty fit that says why it could not be made
      ClosureFit
      attempt(const std::string                 &what,
              const std::function<ClosureFit()> &fit,
              std::vector<std::string>          &failures)
      {
        try
        {
          return fit();
        }
        catch (const std::runtime_error &e)
        {
          failures.push_back(what + ": " + e.what());
          return {what, {}, {}};
        }
      }

      /// where each constant goes in a `grainflow run` file
      const std::map<std::string,
                     std::pair<std::vector<std::string>, std::string>> &
      destinations()
      {
        static const std::map<std::string,
                              std::pair<std::vector<std::string>, std::string>>
          table{
            {"mu_s", {{"Rheology"}, "mu_s"}},
            {"mu_2", {{"Rheology"}, "mu_2"}},
            {"I_0", {{"Rheology"}, "I_0"}},
            {"A", {{"Rheology", "Nonlocal fluidity"}, "Amplitude"}},
            {"beta",
             {{"Rheology", "Nonlocal fluidity"}, "Wall fluidity ratio"}},
            {"b_k", {{"Segregation", "Kinetic stress partition"}, "b_k"}},
            {"b_c", {{"Segregation", "Kinetic stress partition"}, "b_c"}},
            {"c_D", {{"Segregation", "Kinetic stress partition"}, "c_D"}},
            {"d", {{"Segregation", "Kinetic stress partition"}, "d"}},
            {"c_B",
             {{"Segregation", "Kinetic stress partition"}, "Density drag"}},
            {"a_k", {{"Segregation", "Kinetic stress", "Local"}, "a_k"}},
            {"n_k", {{"Segregation", "Kinetic stress", "Local"}, "n_k"}},
            {"xi_v", {{"Segregation", "Kinetic stress", "Geometric"}, "xi_v"}},
            {"D", {{"Segregation", "Diffusion", "Constant"}, "Diffusivity"}},
            {"C_gdot",
             {{"Segregation", "Diffusion", "Shear rate"}, "Coefficient"}}};
        return table;
      }

      /// the constants that only make sense positive
      const std::set<std::string> &
      positive_constants()
      {
        static const std::set<std::string> names{"mu_s",
                                                 "A",
                                                 "beta",
                                                 "mu_2",
                                                 "I_0",
                                                 "f_max",
                                                 "f_min",
                                                 "a_k",
                                                 "xi_v",
                                                 "c_B",
                                                 "c_D",
                                                 "d",
                                                 "D",
                                                 "C_gdot"};
        return names;
      }

      /// a standard error above half the value: the data hardly fix it
      bool
      poorly_determined(const FittedConstant &c)
      {
        // n_data 0: a value set by the model, not fitted
        return c.n_data > 0 && !(c.uncertainty < 0.5 * std::abs(c.value));
      }

      void
      write_closures(std::ostream                   &out,
                     const CalibrationResult        &result,
                     const std::vector<Run>         &runs,
                     const std::vector<std::string> &failures)
      {
        out << "# Closures calibrated by `grainflow calibrate` from the DEM "
               "runs\n";
        for (const Run &run : runs)
          out << "#   " << run.directory << " ("
              << run.parameters.angle * 180. / dem::pi << " deg)\n";
        out << "# (PHYSICS.md \"Calibration\"). Each value: its standard "
               "error, the range\n# it was fitted on, the number of data, "
               "the rms residual. Use it from a\n# `grainflow run` file "
               "with: include THIS_FILE\n# POORLY DETERMINED: a standard "
               "error above half the value.\n";
        for (const std::string &f : failures)
          out << "# not determined: " << f << '\n';
        for (const ClosureFit &fit : result.fits)
          for (const std::string &note : fit.notes)
            out << "# " << fit.what << ": " << note << '\n';
        out << std::setprecision(6);
        // one block per section, in the order of the destinations
        std::vector<std::string> open;
        const auto move_to = [&](const std::vector<std::string> &path)
        {
          unsigned int common = 0;
          while (common < open.size() && common < path.size()
                 && open[common] == path[common])
            ++common;
          while (open.size() > common)
          {
            open.pop_back();
            out << std::string(2 * open.size(), ' ') << "end\n";
          }
          for (unsigned int l = common; l < path.size(); ++l)
          {
            out << std::string(2 * open.size(), ' ') << "subsection " << path[l]
                << '\n';
            open.push_back(path[l]);
          }
        };
        for (const std::string section : {"Rheology", "Segregation"})
          for (const ClosureFit &fit : result.fits)
            for (const FittedConstant &c : fit.constants)
            {
              const auto it = destinations().find(c.name);
              if (it == destinations().end()
                  || it->second.first.front() != section)
                continue;
              move_to(it->second.first);
              const std::string indent(2 * open.size(), ' ');
              out << indent << "# " << fit.what << ": +- " << c.uncertainty
                  << ", " << c.variable << " in [" << c.lower << ", " << c.upper
                  << "], " << c.n_data << " data, rms residual "
                  << c.rms_residual
                  << (poorly_determined(c) ? "; POORLY DETERMINED" : "") << '\n'
                  << indent << "set " << it->second.second << " = " << c.value
                  << '\n';
              if (c.name == "A")
                out << indent << "set Enabled = true\n";
            }
        move_to({"Mixture"});
        out << "  # the bulk mean; grainflow run's momentum equations are "
               "incompressible\n";
        for (const ClosureFit &fit : result.fits)
          for (const FittedConstant &c : fit.constants)
            if (c.name == "f_max" || c.name == "f_min")
              out << "  # f(I) (R6): " << c.name << " = " << c.value << " +- "
                  << c.uncertainty << ", I in [" << c.lower << ", " << c.upper
                  << "]; used with Solids fraction model = dilatancy "
                     "(fully developed chutes)\n"
                  << (c.value > 0. && c.value < 1. ? "  set " : "  # set ")
                  << (c.name == "f_max" ? "Maximum" : "Minimum")
                  << " solids fraction = " << c.value << '\n';
        out << "  set Solids fraction = " << result.mean_solids_fraction
            << '\n';
        move_to({});
      }
    } // namespace



    CalibrationResult
    calibrate(const CalibrationParameters &p, const bool verbose)
    {
      std::vector<Run> runs;
      for (const std::string &directory : p.runs)
        runs.push_back(read_run(directory));

      Samples mu, f, local, geometric, psi_k, psi_c, msd, diffusion_scale;
      std::vector<FluidityProfile> fluidity_profiles;
      /// a bulk slab of a time window: what the S3 flux depends on
      std::vector<FluxDatum>              flux_data;
      double                              f_sum     = 0.;
      unsigned int                        n_windows = 0;
      std::map<std::string, unsigned int> cases;
      for (const Run &run : runs)
      {
        // a place is a slab (or drum bin) of one case: its replicates with
        // other random seeds measure the same place
        const unsigned int case_index
          = cases.emplace(case_signature(run.parameters), cases.size())
              .first->second;
        const auto place = [&](const unsigned int k)
        {
          return case_index * 100000 + k;
        };
        require_input(p.tracked_species < run.parameters.species.size(),
                      "Calibration/Tracked species",
                      "the runs have "
                        + std::to_string(run.parameters.species.size())
                        + " species");
        const auto partitions = [&](const Profile &profile)
        {
          for (const unsigned int k : profile.bulk)
          {
            psi_k.add(profile.phi[k], profile.psi_k[k]);
            psi_c.add(profile.phi[k], profile.psi_c[k]);
          }
        };
        const RunProfiles profiles = run_profiles(run, p);
        const bool  drum = run.parameters.scene == dem::DemScene::rotating_drum;
        const auto &times = drum ? p.drums : p.chutes;
        // whether the run gives the segregation closures
        const bool segregation = p.segregation_runs == "all"
                                 || (p.segregation_runs == "drums") == drum;

        // the steady profiles: rheology and kinetic stress
        const Profile      &profile = profiles.steady;
        std::vector<double> shear_rate(profile.z.size()),
          integral(profile.z.size());
        double sum = 0.;
        for (unsigned int k = 0; k < profile.z.size(); ++k)
        {
          shear_rate[k] = std::abs(profile.derivative(profile.u, k));
          // K2: int_0^z d_mix gdot^2 dz' by the midpoint rule
          const double layer
            = profile.d_mix[k] * shear_rate[k] * shear_rate[k] * profile.h();
          integral[k] = sum + 0.5 * layer;
          sum += layer;
        }
        if (!drum)
          fluidity_profiles.push_back(fluidity_profile(profile, shear_rate));
        for (const unsigned int k : profile.bulk)
        {
          const double pressure = profile.sigma_zz[k];
          const double I        = shear_rate[k] * profile.d_mix[k]
                           / std::sqrt(pressure / profile.rho_mix[k]); // R2
          mu.add(I, std::abs(profile.sigma_xz[k]) / pressure);
          f.add(I, profile.f[k]);
          f_sum += profile.f[k];
          if (!segregation)
            continue;
          // <v'v'> rho_p / p = sigma_k / (f p) (K1)
          local.add(I, profile.sigma_k[k] / (profile.f[k] * pressure));
          geometric.add(integral[k],
                        profile.sigma_k[k]
                          / (profile.f[k] * profile.rho_mix[k]));
        }
        // gdot d_mix^2 over the middle half of the bed, where the MSD's
        // grains start (dem_run.cc)
        double       scale    = 0.;
        unsigned int n_middle = 0;
        for (unsigned int k = 0; k < profile.z.size(); ++k)
          if (profile.z[k] > 0.25 * run.parameters.depth
              && profile.z[k] < 0.75 * run.parameters.depth)
          {
            scale += shear_rate[k] * profile.d_mix[k] * profile.d_mix[k];
            ++n_middle;
          }
        scale /= std::max(n_middle, 1u);

        // the time windows: partitions and the segregation flux (S3)
        std::vector<Profile> late_windows;
        if (segregation)
        {
          partitions(profile);
          for (const auto &[t, w] : profiles.windows)
          {
            partitions(w);
            if (t >= times.early_time_start && t <= times.early_time_end)
              for (const unsigned int k : w.bulk)
                flux_data.push_back(
                  flux_datum(w, k, false, n_windows, place(k)));
            ++n_windows;
            if (t >= times.late_time_start)
              late_windows.push_back(w);
          }
          // the late-time balance on the mean of the late windows: the
          // gradients of single windows are noise. A drum's window is not in
          // balance: only a drums-only fit keeps its fluxes.
          if (!late_windows.empty() && (!drum || p.segregation_runs == "drums"))
          {
            const Profile mean
              = average(late_windows, p, largest_diameter(run));
            for (const unsigned int k : mean.bulk)
              flux_data.push_back(
                flux_datum(mean, k, true, n_windows, place(k)));
            ++n_windows;
          }
        }

        // the mean-square displacement past the ballistic start (the chutes)
        if (run.parameters.scene == dem::DemScene::rotating_drum)
          continue;
        const io::CsvTable displacement(run.directory + "/dem_msd.csv",
                                        runs_entry);
        const auto        &lag     = displacement.column("lag");
        const double       longest = lag.empty() ? 0. : lag.back();
        Samples            own;
        for (unsigned int r = 0; r < displacement.n_rows(); ++r)
          if (lag[r] >= p.msd_fit_start * longest)
          {
            msd.add(lag[r], displacement.column("msd")[r]);
            own.add(lag[r], displacement.column("msd")[r]);
          }
        if (scale > 0. && own.x.size() > 2)
          diffusion_scale.add(scale, fit_diffusivity(own).constants[0].value);
      }

      CalibrationResult        result;
      std::vector<std::string> failures;
      result.mean_solids_fraction = mu.x.empty() ? 0. : f_sum / mu.x.size();
      require_input(!mu.x.empty(),
                    "Calibration/Minimum solids fraction",
                    "no slab of the runs is dense enough");
      const auto partition = [&](const std::string &name, const Samples &data)
      {
        return attempt(
          name,
          [&]
          {
            return fit_partition(data, name);
          },
          failures);
      };
      const ClosureFit b_k = partition("b_k", psi_k);
      ClosureFit       b_c = partition("b_c", psi_c);
      if (!p.fit_contact_partition)
      {
        // seed 003 section 5: psi_c = phi, a model choice (n_data 0)
        std::ostringstream note;
        if (!b_c.constants.empty())
          note << "the data's b_c " << b_c.constants[0].value << " +- "
               << b_c.constants[0].uncertainty << ", ";
        note << "b_c = 0 set (Contact partition = concentration)";
        b_c = {"partition b_c (seed 003 section 5: psi_c = phi)",
               {{"b_c", 0., 0., "phi", 0., 1., 0, 0.}},
               {note.str()}};
      }
      // the S3 driving term with the fitted partitions, as the continuum
      // model has it (seed 003 [2.11], [5.4]): psi_c - psi_k = (b_c - b_k)
      // phi (1 - phi), phi - psi_c = -b_c phi (1 - phi). The measured
      // partitions of single slabs and windows are too noisy for it: g
      // multiplies their scatter.
      const auto segregation_flux = [&]
      {
        if (b_k.constants.empty() || b_c.constants.empty())
          throw std::runtime_error("needs b_k and b_c");
        const double bk = b_k.constants[0].value, bc = b_c.constants[0].value;
        const bool   equal_densities
          = std::all_of(flux_data.begin(),
                        flux_data.end(),
                        [](const FluxDatum &d)
                        {
                          return d.rho_tracked == d.rho_other;
                        });
        if (!equal_densities || p.segregation_runs == "drums")
        {
          // the species balance with the species' own densities (PHYSICS.md
          // S3, "Unequal densities"), in the DEM's volume-averaged frame
          // (for equal densities the drive of the equal-density fit)
          std::vector<SpeciesBalanceDatum> late, early;
          for (const FluxDatum &datum : flux_data)
          {
            const double mixing  = datum.phi * (1. - datum.phi);
            const double rho_mix = datum.rho_mix;
            const double frame
              = rho_mix / (datum.rho_tracked * datum.rho_other);
            const SpeciesBalanceDatum balance{
              frame * rho_mix * mixing
                * ((bc - bk) * datum.kinetic_stress_gradient
                   - bc * datum.gravity),
              frame * (datum.rho_tracked - datum.rho_other) * mixing
                * datum.gravity,
              frame * rho_mix * datum.phi_gradient,
              datum.flux,
              datum.window,
              datum.place};
            (datum.late ? late : early).push_back(balance);
          }
          return p.segregation_runs == "drums"
                   ? fit_flowing_layer_flux(late,
                                            early,
                                            p.drag_estimator,
                                            p.known_drag)
                   : fit_species_balance_flux(late, early, p.drag_estimator);
        }
        Samples     late;
        EarlyFluxes early;
        for (const FluxDatum &datum : flux_data)
        {
          const double mixing = datum.phi * (1. - datum.phi);
          const double X = (bc - bk) * mixing * datum.kinetic_stress_gradient
                           - bc * mixing * datum.gravity;
          if (!datum.late)
          {
            early.X.push_back(X);
            early.G.push_back(datum.phi_gradient);
            early.flux.push_back(datum.flux);
            early.window.push_back(datum.window);
            early.place.push_back(datum.place);
          }
          else
            late.add(datum.phi_gradient, X);
        }
        return fit_segregation_flux(late, early, p.drag_estimator);
      };
      const auto fit = [&](const std::string &what, const auto &f)
      {
        return attempt(what, f, failures);
      };
      result.fits
        = {fit("mu(I) (R5)",
               [&]
               {
                 const ClosureFit local = fit_friction_law(mu);
                 if (!p.nonlocal_rheology)
                   return local;
                 std::vector<double> guess;
                 for (const auto &c : local.constants)
                   guess.push_back(c.value);
                 return fit_nonlocal_rheology(fluidity_profiles, guess);
               }),
           fit("f(I) (R6)",
               [&]
               {
                 return fit_dilatancy(f);
               }),
           fit("K1",
               [&]
               {
                 return fit_local_kinetic_stress(local);
               }),
           fit("K2",
               [&]
               {
                 return fit_geometric_kinetic_stress(geometric);
               }),
           b_k,
           b_c,
           fit("S3 c_D, d (and c_B)", segregation_flux),
           fit("D",
               [&]
               {
                 return fit_diffusivity(msd);
               }),
           fit("D = C gdot d^2",
               [&]
               {
                 return fit_shear_rate_diffusion(diffusion_scale);
               })};
      // a constant the continuum needs positive is not written when the
      // data give it the wrong sign (e.g. d before the late windows reach
      // the balance)
      for (ClosureFit &fit : result.fits)
        for (auto c = fit.constants.begin(); c != fit.constants.end();)
          if (positive_constants().count(c->name) && !(c->value > 0.))
          {
            std::ostringstream why;
            why << c->name << " = " << c->value << " +- " << c->uncertainty
                << " is not positive";
            failures.push_back(fit.what + ": " + why.str());
            c = fit.constants.erase(c);
          }
          else
            ++c;

      const std::string directory
        = std::filesystem::path(p.output_file).parent_path().string();
      if (!directory.empty())
        io::create_directories(directory);
      io::write_atomically(p.output_file,
                           [&](std::ostream &out)
                           {
                             write_closures(out, result, runs, failures);
                           });
      if (verbose)
      {
        std::cout << "grainflow calibrate: " << runs.size() << " DEM run(s), "
                  << mu.x.size() << " bulk slabs\n"
                  << "  segregation closures from "
                  << (p.segregation_runs == "all" ? "all runs"
                                                  : "the " + p.segregation_runs)
                  << (p.segregation_runs == "drums"
                        ? " (seed 003 6.1-6.2, the late fluxes kept)"
                        : "")
                  << (p.fit_contact_partition
                        ? ""
                        : "; psi_c = phi (seed 003 section 5)")
                  << (p.known_drag > 0. ? "; c_D given" : "") << '\n';
        for (const ClosureFit &fit : result.fits)
          for (const FittedConstant &c : fit.constants)
            std::cout << "  " << std::setw(6) << c.name << " = "
                      << std::setw(12) << c.value << " +- " << std::setw(10)
                      << c.uncertainty << "  (" << fit.what << ", "
                      << c.variable << " in [" << c.lower << ", " << c.upper
                      << "], " << c.n_data << " data)"
                      << (poorly_determined(c) ? " POORLY DETERMINED" : "")
                      << '\n';
        for (const ClosureFit &fit : result.fits)
          for (const std::string &note : fit.notes)
            std::cout << "  " << fit.what << ": " << note << '\n';
        for (const std::string &f : failures)
          std::cout << "  not determined: " << f << '\n';
        std::cout << "  written to " << p.output_file << std::endl;
      }
      return result;
    }
  } // namespace calibration
} // namespace grainflow
