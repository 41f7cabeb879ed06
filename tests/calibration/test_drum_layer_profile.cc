// The drum's grid seen across its flowing layer (calibration on drum runs):
// a synthetic grid holding the exact stress state of a uniform layer
// inclined at a, binned by drum_layer_profile, gives back the layer's
// normal and shear stress profiles and its velocity along the surface.
#include <grainflow/calibration/layer_profile.h>

#include "../common/dem_case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>

using namespace grainflow;

TEST(DrumLayerProfile, RecoversAnInclinedLayersStresses)
{
  // a layer inclined at a = -28 deg (the default drum turns so), its
  // surface 3 mm above the axis: at depth D below the surface line the
  // normal stress on planes parallel to it is rho g cos(a) D and the shear
  // stress rho g sin(a) D in the (t, n) frame (a uniform layer's balance);
  // the species 0 carries 40 % of each. In x-z components sigma = sigma_nn
  // n n + sigma_tn (t n + n t) + sigma_tt t t with sigma_tt = sigma_nn.
  // The velocity is u_t = 0.2 - 10 D along t, and species 0 moves 1 mm/s
  // faster than the mixture along n.
  const double pi = 3.14159265358979323846;
  const double a = -28. * pi / 180., h = 0.003, rho_g = 1500. * 9.81;
  const double tx = std::cos(a), tz = std::sin(a), nx = -std::sin(a),
               nz       = std::cos(a);
  const auto parameters = grainflow::testing::dem_case("dem_rotating_drum.prm",
                                                       {},
                                                       "drum_layer_profile");
  const std::string dir = "drum_layer_profile_data";
  std::filesystem::create_directories(dir);
  {
    std::ofstream drum(dir + "/dem_drum.csv");
    drum << std::setprecision(17);
    // the angle as dem_drum.csv reports it: positive in the sense of the
    // rotation, so -a for this drum
    drum << "t,angle,surface_offset\n";
    for (unsigned int k = 0; k <= 10; ++k)
      drum << 0.1 * k << ',' << -a * 180. / pi << ',' << h << '\n';
  }
  {
    std::ofstream grid(dir + "/dem_grid.csv");
    grid << std::setprecision(17) << "x,z,f,u_x,u_z";
    for (const std::string suffix : {"", "_0", "_1"})
      grid << ",sigma_c_xx" << suffix << ",sigma_c_xz" << suffix
           << ",sigma_c_zx" << suffix << ",sigma_c_zz" << suffix
           << ",sigma_k_xx" << suffix << ",sigma_k_xz" << suffix
           << ",sigma_k_zz" << suffix;
    grid << ",f_0,f_1,u_x_0,u_z_0,u_x_1,u_z_1\n";
    const double size = 0.001;
    for (int k = -36; k < 36; ++k)
      for (int i = -36; i < 36; ++i)
      {
        const double x = (i + 0.5) * size, z = (k + 0.5) * size;
        const double D   = h - (nx * x + nz * z); // depth below the surface
        const bool   bed = D > 0. && x * x + z * z < 0.036 * 0.036;
        const double f   = bed ? 0.6 : 0.;
        const double nn  = bed ? rho_g * std::cos(a) * D : 0.,
                     tn  = bed ? rho_g * std::sin(a) * D : 0.;
        // the tensor nn (n n + t t) + tn (t n + n t)
        const double xx  = nn * (nx * nx + tx * tx) + 2. * tn * tx * nx,
                     xz  = nn * (nx * nz + tx * tz) + tn * (tx * nz + nx * tz),
                     zz  = nn * (nz * nz + tz * tz) + 2. * tn * tz * nz;
        const double u_t = bed ? 0.2 - 10. * D : 0.;
        grid << x << ',' << z << ',' << f << ',' << u_t * tx << ',' << u_t * tz;
        // contact: all of it, 0.4 and 0.6 of it; kinetic: a tenth of that
        for (const double share : {1., 0.4, 0.6})
          grid << ',' << share * xx << ',' << share * xz << ',' << share * xz
               << ',' << share * zz << ',' << 0.1 * share * xx << ','
               << 0.1 * share * xz << ',' << 0.1 * share * zz;
        const double slip = bed ? 1e-3 : 0.;
        grid << ',' << 0.5 * f << ',' << 0.5 * f << ',' << u_t * tx + slip * nx
             << ',' << u_t * tz + slip * nz << ',' << u_t * tx - slip * nx
             << ',' << u_t * tz - slip * nz << '\n';
      }
  }
  const io::CsvTable grid(dir + "/dem_grid.csv", "test"),
    drum(dir + "/dem_drum.csv", "test");
  const calibration::LayerProfile profile
    = calibration::drum_layer_profile(grid,
                                      0,
                                      grid.n_rows(),
                                      drum,
                                      0.,
                                      1.,
                                      parameters,
                                      0);
  const unsigned int n     = parameters.drum.segregation_bins;
  const double       depth = 0.036 + h;
  ASSERT_EQ(profile.z.size(), n);
  EXPECT_NEAR(profile.gravity_normal, -parameters.gravity * std::cos(a), 1e-12);
  unsigned int checked = 0;
  for (unsigned int b = 1; b < n; ++b) // bin 0 meets the wall
  {
    // the bin's cells are binned by their centres: their mean depth is the
    // bin's middle to within the cells' scatter about it; the stresses are
    // linear in the depth, so the bin mean is theirs at the cells' mean
    // depth, which the velocity (linear too) reports
    const double D = (0.2 - profile.u[b]) / 10.;
    EXPECT_NEAR(D, depth - profile.z[b], 0.25e-3) << "bin " << b;
    const double nn = 1.1 * rho_g * std::cos(a) * D,
                 tn = 1.1 * rho_g * std::sin(a) * D;
    EXPECT_NEAR(profile.sigma_zz[b], nn, 1e-9 * rho_g) << "bin " << b;
    EXPECT_NEAR(profile.sigma_xz[b], tn, 1e-9 * rho_g) << "bin " << b;
    EXPECT_NEAR(profile.sigma_k[b], nn / 11., 1e-9 * rho_g) << "bin " << b;
    EXPECT_NEAR(profile.psi_c[b], 0.4, 1e-12);
    EXPECT_NEAR(profile.psi_k[b], 0.4, 1e-12);
    EXPECT_NEAR(profile.phi[b], 0.5, 1e-12);
    EXPECT_NEAR(profile.flux[b], 0.5 * 1e-3, 1e-12);
    EXPECT_NEAR(profile.f[b], 0.6, 1e-12);
    ++checked;
  }
  EXPECT_EQ(checked, n - 1);
}
