#ifndef grainflow_flow_surface_flow_profile_h
#define grainflow_flow_surface_flow_profile_h

#include <deal.II/base/point.h>

#include <grainflow/flow/flow_solver.h>
#include <grainflow/flow/free_surface_mesh.h>

#include <vector>

namespace grainflow
{
  namespace flow
  {
    /**
     * The flowing layer of a rotating drum seen from its surface
     * (VALIDATION.md D1): at stations xi along the fitted surface line, the
     * downhill speed at the surface and the depth of the flowing layer,
     * where the velocity along the surface changes sign (the interface
     * between the layer running downhill and the bed turning uphill with
     * the drum, the definition of seed 003 fig. 1 and of the continuum drum
     * models).
     */
    struct SurfaceFlowProfile
    {
      /// xi [m] along the line from its centre, uphill positive
      std::vector<double> along;
      /// -u . t just under the surface (1e-3 R below it, along the line's
      /// normal) [m/s]
      std::vector<double> surface_speed;
      /// the layer depth below the surface, normal to the line [m]; 0
      /// where nothing runs downhill
      std::vector<double> layer_thickness;

      /// the largest surface speed [m/s]
      double
      peak_surface_speed() const;
      /// the layer depth at the station nearest the middle [m]
      double
      middle_layer_thickness() const;
    };

    /**
     * Sample `flow` (collective: every rank gets the whole profile) at
     * `n_stations` stations spread over the central `span` of the surface
     * line, each down to the wall of the drum (axis `centre`, `radius`) in
     * `n_depths` points. A station with a point outside the mesh (a
     * surface that has folded over its line) is left out of the profile,
     * and the diagnostics come from the others.
     */
    SurfaceFlowProfile
    surface_flow_profile(const FlowSolver<2>    &flow,
                         const SurfaceLine      &line,
                         const dealii::Point<2> &centre,
                         const double            radius,
                         const unsigned int      n_stations = 17,
                         const double            span       = 0.8,
                         const unsigned int      n_depths   = 80);
  } // namespace flow
} // namespace grainflow

#endif
