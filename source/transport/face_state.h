#ifndef grainflow_source_transport_face_state_h
#define grainflow_source_transport_face_state_h

#include <deal.II/base/types.h>

#include <grainflow/transport/flow_field.h>
#include <grainflow/transport/segregation_closure.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace grainflow
{
  namespace transport
  {
    namespace internal
    {
      /// The flow state a face flux sees: the mean of its two sides' cached
      /// states (the explicit flux and the implicit advection's matrix
      /// both use it, so A(phi) phi is the explicit residual's terms).
      template <int dim>
      FlowPointState<dim>
      face_state(const FlowPointState<dim> &a, const FlowPointState<dim> &b)
      {
        FlowPointState<dim> m;
        m.velocity          = 0.5 * (a.velocity + b.velocity);
        m.shear_rate        = 0.5 * (a.shear_rate + b.shear_rate);
        m.pressure          = 0.5 * (a.pressure + b.pressure);
        m.pressure_gradient = 0.5 * (a.pressure_gradient + b.pressure_gradient);
        m.divergence        = 0.5 * (a.divergence + b.divergence);
        m.solids_fraction   = 0.5 * (a.solids_fraction + b.solids_fraction);
        return m;
      }

      /// sigma_k and its gradient at face point q, the mean of the two
      /// sides' (CellKineticStress of each side, and the face's index there)
      template <int dim, typename KineticStress>
      std::pair<double, dealii::Tensor<1, dim>>
      face_kinetic_stress(const KineticStress &minus,
                          const unsigned int   f_minus,
                          const KineticStress &plus,
                          const unsigned int   f_plus,
                          const unsigned int   q)
      {
        return {0.5 * (minus.faces[f_minus][q] + plus.faces[f_plus][q]),
                0.5
                  * (minus.faces_gradient[f_minus][q]
                     + plus.faces_gradient[f_plus][q])};
      }

      /// What the local Lax-Friedrichs flux of T1 reads at a face point:
      /// u.n, V.n at each side's phi (with the face's state and sigma_k),
      /// and alpha = |u.n| + max |V.n| >= |dF/dphi . n| on both sides.
      struct FaceSpeeds
      {
        double un, vm, vp, alpha;
      };

      /// `point_at(c)`: the SegregationPoint at concentration c
      template <int dim, typename PointAt>
      FaceSpeeds
      face_speeds(const SegregationClosure<dim> &closure,
                  const FlowPointState<dim>     &state,
                  const dealii::Tensor<1, dim>  &normal,
                  const double                   c_minus,
                  const double                   c_plus,
                  const PointAt                 &point_at)
      {
        FaceSpeeds s;
        s.un    = state.velocity * normal;
        s.vm    = closure.velocity_scale(point_at(c_minus)) * normal;
        s.vp    = closure.velocity_scale(point_at(c_plus)) * normal;
        s.alpha = std::abs(s.un) + std::max(std::abs(s.vm), std::abs(s.vp));
        return s;
      }

      /**
       * visit(k, face, q, flux) at each quadrature point q of the faces the
       * mixture crosses (FaceGeometry::crossed) of the cells `cells`, with
       * flux = u.n omega JxW, u the cached flow there (`flow_cache` and
       * `weight` are TransportSolver's): positive where it leaves.
       */
      template <typename CellGeometry,
                typename CellFlow,
                typename Weight,
                typename Visit>
      void
      for_each_crossing_point(const std::vector<unsigned int> &cells,
                              const std::vector<CellGeometry> &geometry,
                              const std::vector<CellFlow>     &flow_cache,
                              const Weight                    &weight,
                              const Visit                     &visit)
      {
        for (const unsigned int k : cells)
          for (unsigned int f = 0; f < geometry[k].faces.size(); ++f)
          {
            const auto &face = geometry[k].faces[f];
            if (!face.crossed)
              continue;
            const auto &flow = flow_cache[k].faces[f];
            for (unsigned int q = 0; q < face.JxW.size(); ++q)
              visit(k,
                    face,
                    q,
                    flow[q].velocity * face.normals[q] * weight(flow[q])
                      * face.JxW[q]);
          }
      }

      /**
       * visit(f, k_plus, f_plus) for each interior or periodic face f of
       * cell k that k computes (FaceGeometry::computed_here: each face
       * once, on the rank that owns that side), with `face_indices` set to
       * the two cells' DoFs, k's first: the rows and columns of the face's
       * 2n x 2n matrix. `geometry` is TransportSolver's operator geometry.
       */
      template <typename CellGeometry, typename Visit>
      void
      for_each_computed_face(
        const std::vector<CellGeometry>              &geometry,
        const unsigned int                            k,
        std::vector<dealii::types::global_dof_index> &face_indices,
        const Visit                                  &visit)
      {
        const auto        &minus = geometry[k].dof_indices;
        const unsigned int n     = minus.size();
        for (unsigned int f = 0; f < geometry[k].faces.size(); ++f)
        {
          const auto &face = geometry[k].faces[f];
          if (face.neighbor == dealii::numbers::invalid_unsigned_int
              || !face.computed_here)
            continue;
          const auto &plus = geometry[face.neighbor].dof_indices;
          face_indices.resize(2 * n);
          for (unsigned int i = 0; i < n; ++i)
          {
            face_indices[i]     = minus[i];
            face_indices[n + i] = plus[i];
          }
          visit(f, face.neighbor, face.neighbor_face);
        }
      }
    } // namespace internal
  }   // namespace transport
} // namespace grainflow

#endif
