#include <deal.II/base/qprojector.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <grainflow/core/input_error.h>
#include <grainflow/transport/transport_solver.h>

#include <limits>
#include <set>

namespace grainflow
{
  namespace transport
  {
    namespace
    {
      /// the tensor-product points of the 1D rules `rules[d]` in direction d
      template <int dim>
      void
      add_tensor_points(const std::vector<const dealii::Quadrature<1> *> &rules,
                        std::vector<dealii::Point<dim>> &points)
      {
        unsigned int n_points = 1;
        for (const auto *rule : rules)
          n_points *= rule->size();
        for (unsigned int k = 0; k < n_points; ++k)
        {
          dealii::Point<dim> p;
          unsigned int       index = k;
          for (unsigned int e = 0; e < dim; ++e)
          {
            p[e] = rules[e]->point(index % rules[e]->size())[0];
            index /= rules[e]->size();
          }
          points.push_back(p);
        }
      }

      /**
       * The points where the Zhang-Shu limiter enforces 0 <= phi <= 1:
       * - for each direction d, Gauss-Lobatto in d times Gauss (the face
       *   quadrature) in the others; their union contains every face
       *   quadrature point, which is what the proof of the averages staying
       *   in bounds needs (Zhang & Shu 2010, section 3.1);
       * - the points the output evaluates phi at: the equidistant grid of
       *   each cell's patch subdivisions (2, the flow's degree, and the
       *   transport degree), corners included, so that every value written
       *   lies in [0, 1] too. More points only make the scaling stricter;
       *   the averages, hence mass and the proof, are untouched.
       */
      template <int dim>
      dealii::Quadrature<dim>
      make_limiter_points(const unsigned int degree)
      {
        using namespace dealii;
        if (degree == 0)
          return QGauss<dim>(1);
        const QGauss<1>         gauss(degree + 1);
        const QGaussLobatto<1>  lobatto(degree + 1);
        std::vector<Point<dim>> points;
        for (unsigned int d = 0; d < dim; ++d)
        {
          std::vector<const Quadrature<1> *> rules(dim, &gauss);
          rules[d] = &lobatto;
          add_tensor_points<dim>(rules, points);
        }
        for (const unsigned int subdivisions :
             std::set<unsigned int>{2u, std::max(2u, degree)})
        {
          const QIterated<1> grid(QTrapezoid<1>(), subdivisions);
          add_tensor_points<dim>(std::vector<const Quadrature<1> *>(dim, &grid),
                                 points);
        }
        return Quadrature<dim>(points);
      }



      /// d_mix and rho_mix (R3)-(R4) of a binary mixture at phi_0 = c;
      /// c is clamped to [0, 1] only here, where it sets material properties.
      void
      binary_mixture_properties(const rheology::Mixture &mixture,
                                const double             phi_0,
                                double                  &diameter,
                                double                  &density)
      {
        const double c = std::min(1., std::max(0., phi_0));
        diameter       = c * mixture.species[0].diameter
                   + (1. - c) * mixture.species[1].diameter;
        density = c * mixture.species[0].density
                  + (1. - c) * mixture.species[1].density;
      }
    } // namespace



    template <int dim>
    TransportSolver<dim>::TransportSolver(
      const TransportParameters                               &parameters,
      const dealii::parallel::distributed::Triangulation<dim> &tria,
      const dealii::Mapping<dim>                              &mapping,
      const rheology::Mixture                                 &mixture,
      const SegregationModel<dim>                             &model,
      dealii::TimerOutput                                     &timer)
        : parameters(parameters)
        , triangulation(tria)
        , mapping(mapping)
        , mixture(mixture)
        , model(model)
        , timer(timer)
        , communicator(tria.get_communicator())
        , fe(parameters.degree)
        , dofs(tria)
        , vector_fe(fe, dim)
        , vector_dofs(tria)
        , cell_quadrature(dealii::QGauss<dim>(parameters.degree + 2))
        , face_quadrature(dealii::QGauss<dim - 1>(parameters.degree + 1))
        , limiter_points(make_limiter_points<dim>(parameters.degree))
    {
      require_input(mixture.species.size() == 2,
                    "Mixture/Particle diameters",
                    "segregation transport needs a binary mixture (two "
                    "species); got "
                      + std::to_string(mixture.species.size()));
    }



    template <int dim>
    void
    TransportSolver<dim>::setup()
    {
      geometric_solver.reset();
      implicit_preconditioner.reset();
      using namespace dealii;
      dofs.distribute_dofs(fe);
      vector_dofs.distribute_dofs(vector_fe);
      owned_dofs = dofs.locally_owned_dofs();
      DoFTools::extract_locally_relevant_dofs(dofs, relevant_dofs);
      phi.reinit(owned_dofs, communicator);
      ghosted_phi.reinit(owned_dofs, relevant_dofs, communicator);
      kinetic_stress_field.reinit(owned_dofs, relevant_dofs, communicator);
      phi_at_kinetic_stress.reinit(owned_dofs, communicator);
      previous_phi.reinit(owned_dofs, communicator);
      previous_step = 0.;

      ones.reinit(owned_dofs, communicator);
      ones = 1.;
      mixed_moments.reinit(owned_dofs, communicator);
      compute_cell_geometry();
      const unsigned int n = fe.n_dofs_per_cell();
      work.assign(12, LA::MPI::Vector(owned_dofs, communicator));
      // the flux-sparsity matrices follow the DoFs
      for (auto *matrix : {&mass_matrix,
                           &diffusion_matrix,
                           &implicit_matrix,
                           &advection_matrix,
                           &advection_system})
        matrix->clear();
      limiter_shape_values.reinit(limiter_points.size(), n);
      for (unsigned int k = 0; k < limiter_points.size(); ++k)
        for (unsigned int j = 0; j < n; ++j)
          limiter_shape_values(k, j)
            = fe.shape_value(j, limiter_points.point(k));

      flow_cache.assign(triangulation.n_active_cells(), CellFlow());
      kinetic_stress_cache.assign(triangulation.n_active_cells(),
                                  CellKineticStress());
      have_flow = false;
    }



    template <int dim>
    void
    TransportSolver<dim>::compute_cell_geometry()
    {
      using namespace dealii;
      compute_operator_geometry();
      // The mass matrix of discontinuous elements is block diagonal: keep
      // each owned cell's block and its inverse.
      cell_mass.assign(triangulation.n_active_cells(), FullMatrix<double>());
      inverse_mass.assign(triangulation.n_active_cells(), FullMatrix<double>());
      shape_integrals.assign(triangulation.n_active_cells(), Vector<double>());
      cell_volumes.assign(triangulation.n_active_cells(), 0.);
      FEValues<dim>                        fe_values(mapping,
                              fe,
                              cell_quadrature,
                              update_values | update_JxW_values);
      const unsigned int                   n = fe.n_dofs_per_cell();
      std::vector<types::global_dof_index> indices(n);
      shape_masses = ones;
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          const unsigned int  index = cell->active_cell_index();
          FullMatrix<double> &local = cell_mass[index];
          local.reinit(n, n);
          shape_integrals[index].reinit(n);
          for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
          {
            cell_volumes[index] += fe_values.JxW(q);
            for (unsigned int i = 0; i < n; ++i)
            {
              shape_integrals[index](i)
                += fe_values.shape_value(i, q) * fe_values.JxW(q);
              for (unsigned int j = 0; j < n; ++j)
                local(i, j) += fe_values.shape_value(i, q)
                               * fe_values.shape_value(j, q) * fe_values.JxW(q);
            }
          }
          inverse_mass[index].reinit(n, n);
          inverse_mass[index].invert(local);
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < n; ++i)
            shape_masses(indices[i]) = shape_integrals[index](i);
        }
      shape_masses.compress(VectorOperation::insert);
      // omega = 1 until a flow gives f(I)
      weighted_inverse_mass    = inverse_mass;
      weighted_shape_integrals = shape_integrals;
      weighted_volumes         = cell_volumes;
    }



    template <int dim>
    double
    TransportSolver<dim>::weight(const FlowPointState<dim> &flow) const
    {
      return flow.solids_fraction / mixture.solids_fraction;
    }



    template <int dim>
    void
    TransportSolver<dim>::update_solids_fraction()
    {
      using namespace dealii;
      // f at each cached point from I = gdot d_mix / sqrt(p / rho_mix) (R2)
      // with the phi there (this cell's side on faces; the face fluxes
      // average the two sides)
      const auto set = [&](const double c, FlowPointState<dim> &state)
      {
        double d, rho;
        binary_mixture_properties(mixture, c, d, rho);
        const double I
          = state.pressure > 0.
              ? state.shear_rate * d / std::sqrt(state.pressure / rho)
              : std::numeric_limits<double>::infinity();
        state.solids_fraction = mixture.local_solids_fraction(I);
      };
      FEValues<dim>       fe_values(mapping,
                              fe,
                              cell_quadrature,
                              update_values | update_JxW_values);
      FEFaceValues<dim>   fe_face_values(mapping,
                                       fe,
                                       face_quadrature,
                                       update_values);
      std::vector<double> values(cell_quadrature.size()),
        face_values(face_quadrature.size());
      const unsigned int                   n = fe.n_dofs_per_cell();
      std::vector<types::global_dof_index> indices(n);
      FullMatrix<double>                   local(n, n);
      for (const auto &cell : dofs.active_cell_iterators())
        if (!cell->is_artificial())
        {
          CellFlow &data = flow_cache[cell->active_cell_index()];
          fe_values.reinit(cell);
          fe_values.get_function_values(ghosted_phi, values);
          for (unsigned int q = 0; q < values.size(); ++q)
            set(values[q], data.volume[q]);
          for (const unsigned int f : cell->face_indices())
          {
            fe_face_values.reinit(cell, f);
            fe_face_values.get_function_values(ghosted_phi, face_values);
            for (unsigned int q = 0; q < face_values.size(); ++q)
              set(face_values[q], data.faces[f][q]);
          }
          if (!mixture.dilatancy || !cell->is_locally_owned())
            continue;
          // the omega-weighted mass of this cell
          const unsigned int index        = cell->active_cell_index();
          local                           = 0.;
          weighted_shape_integrals[index] = 0.;
          weighted_volumes[index]         = 0.;
          for (unsigned int q = 0; q < values.size(); ++q)
          {
            const double wJxW = weight(data.volume[q]) * fe_values.JxW(q);
            weighted_volumes[index] += wJxW;
            for (unsigned int i = 0; i < n; ++i)
            {
              weighted_shape_integrals[index](i)
                += fe_values.shape_value(i, q) * wJxW;
              for (unsigned int j = 0; j < n; ++j)
                local(i, j) += fe_values.shape_value(i, q)
                               * fe_values.shape_value(j, q) * wJxW;
            }
          }
          weighted_inverse_mass[index].invert(local);
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < n; ++i)
            shape_masses(indices[i]) = weighted_shape_integrals[index](i);
        }
      if (mixture.dilatancy)
        shape_masses.compress(VectorOperation::insert);
      ++stats.solids_fraction_updates;
    }



    template <int dim>
    void
    TransportSolver<dim>::set_mixture_boundaries(
      const std::vector<dealii::types::boundary_id> &boundaries)
    {
      mixture_boundaries = boundaries;
      if (!operator_geometry.empty())
        compute_operator_geometry();
    }



    template <int dim>
    void
    TransportSolver<dim>::project_cellwise(const CellValue &value,
                                           LA::MPI::Vector &result) const
    {
      using namespace dealii;
      FEValues<dim>                        fe_values(mapping,
                              fe,
                              cell_quadrature,
                              update_values | update_quadrature_points
                                | update_JxW_values);
      const unsigned int                   n = fe.n_dofs_per_cell();
      Vector<double>                       rhs(n), local(n);
      std::vector<types::global_dof_index> indices(n);
      LA::MPI::Vector                      owned(owned_dofs, communicator);
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          rhs = 0.;
          for (unsigned int q = 0; q < cell_quadrature.size(); ++q)
          {
            const double v = value(cell, q, fe_values) * fe_values.JxW(q);
            for (unsigned int i = 0; i < n; ++i)
              rhs(i) += v * fe_values.shape_value(i, q);
          }
          inverse_mass[cell->active_cell_index()].vmult(local, rhs);
          cell->get_dof_indices(indices);
          for (unsigned int i = 0; i < n; ++i)
            owned(indices[i]) = local(i);
        }
      owned.compress(dealii::VectorOperation::insert);
      result = owned;
    }



    template <int dim>
    void
    TransportSolver<dim>::set_concentration(const dealii::Function<dim> &phi_0)
    {
      // Cellwise L2 projection (the mass matrix is block diagonal), so the
      // cell averages are those of phi_0 up to quadrature.
      project_cellwise(
        [&](const auto &, const unsigned int q, const auto &fe_values)
        {
          return phi_0.value(fe_values.quadrature_point(q));
        },
        phi);
      update_ghosts();
      previous_step = 0.;
      // what depends on phi is re-read (when a flow is there to read)
      if (have_flow)
      {
        update_solids_fraction();
        update_kinetic_stress();
        assemble_diffusion();
      }
    }



    template <int dim>
    void
    TransportSolver<dim>::reinit_flux_matrix(
      LA::MPI::SparseMatrix &matrix) const
    {
      using namespace dealii;
      DynamicSparsityPattern dsp(relevant_dofs);
      DoFTools::make_flux_sparsity_pattern(dofs, dsp);
      SparsityTools::distribute_sparsity_pattern(dsp,
                                                 owned_dofs,
                                                 communicator,
                                                 relevant_dofs);
      matrix.reinit(owned_dofs, owned_dofs, dsp, communicator);
    }



    template <int dim>
    void
    TransportSolver<dim>::update_ghosts()
    {
      ghosted_phi = phi;
    }



    template <int dim>
    void
    TransportSolver<dim>::set_flow(const FlowField<dim> &flow)
    {
      geometric_solver.reset();
      using namespace dealii;
      // the section times the cache alone: sigma_k and D have their own
      TimerOutput::Scope scope(timer, "transport: flow cache");
      const auto         reference_cell = ReferenceCells::get_hypercube<dim>();
      FEValues<dim>      fe_values(mapping,
                              fe,
                              cell_quadrature,
                              update_quadrature_points);
      FEFaceValues<dim>  fe_face_values(mapping,
                                       fe,
                                       face_quadrature,
                                       update_quadrature_points);
      std::vector<Quadrature<dim>> reference_faces;
      for (const unsigned int f : GeometryInfo<dim>::face_indices())
        reference_faces.push_back(
          QProjector<dim>::project_to_face(reference_cell, face_quadrature, f));

      for (const auto &cell : dofs.active_cell_iterators())
        if (!cell->is_artificial())
        {
          CellFlow &data = flow_cache[cell->active_cell_index()];
          fe_values.reinit(cell);
          data.volume.resize(cell_quadrature.size());
          flow.evaluate(cell,
                        cell_quadrature,
                        fe_values.get_quadrature_points(),
                        data.volume);
          for (const unsigned int f : cell->face_indices())
          {
            fe_face_values.reinit(cell, f);
            data.faces[f].resize(face_quadrature.size());
            flow.evaluate(cell,
                          reference_faces[f],
                          fe_face_values.get_quadrature_points(),
                          data.faces[f]);
          }
        }
      have_flow = true;
      update_solids_fraction();
      scope.stop();
      update_kinetic_stress();
      assemble_diffusion();
    }



    template <int dim>
    void
    TransportSolver<dim>::set_source(dealii::Function<dim> *s)
    {
      source = s;
    }



    template <int dim>
    SegregationPoint<dim>
    TransportSolver<dim>::make_point(
      const double                  phi_value,
      const FlowPointState<dim>    &flow,
      const double                  sigma_k,
      const dealii::Tensor<1, dim> &grad_sigma_k) const
    {
      SegregationPoint<dim> point;
      point.concentration = phi_value;
      point.flow          = flow;
      binary_mixture_properties(mixture,
                                phi_value,
                                point.diameter,
                                point.particle_density);
      point.bulk_density   = flow.solids_fraction * point.particle_density;
      point.kinetic_stress = sigma_k;
      point.kinetic_stress_gradient = grad_sigma_k;
      return point;
    }



    template <int dim>
    void
    TransportSolver<dim>::for_each_point(const PointVisitor &visit) const
    {
      using namespace dealii;
      FEValues<dim>       fe_values(mapping,
                              fe,
                              cell_quadrature,
                              update_values | update_quadrature_points
                                | update_JxW_values);
      std::vector<double> values(cell_quadrature.size());
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_values(ghosted_phi, values);
          for (unsigned int q = 0; q < values.size(); ++q)
            visit(fe_values.quadrature_point(q), values[q], fe_values.JxW(q));
        }
    }



    template <int dim>
    double
    TransportSolver<dim>::total_mass() const
    {
      using namespace dealii;
      if (!(have_flow && mixture.dilatancy))
      {
        double mass = 0.;
        for_each_point(
          [&](const auto &, const double phi_q, const double JxW)
          {
            mass += phi_q * JxW;
          });
        return Utilities::MPI::sum(mass, communicator);
      }
      // the integral of omega phi, omega at the cached flow points
      FEValues<dim>       fe_values(mapping,
                              fe,
                              cell_quadrature,
                              update_values | update_JxW_values);
      std::vector<double> values(cell_quadrature.size());
      double              mass = 0.;
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_values(ghosted_phi, values);
          const auto &flow = flow_cache[cell->active_cell_index()].volume;
          for (unsigned int q = 0; q < values.size(); ++q)
            mass += weight(flow[q]) * values[q] * fe_values.JxW(q);
        }
      return Utilities::MPI::sum(mass, communicator);
    }



    template <int dim>
    std::pair<double, double>
    TransportSolver<dim>::bounds() const
    {
      using namespace dealii;
      FEValues<dim>       fe_values(mapping, fe, limiter_points, update_values);
      std::vector<double> values(limiter_points.size());
      double lower = std::numeric_limits<double>::max(), upper = -lower;
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          fe_values.reinit(cell);
          fe_values.get_function_values(ghosted_phi, values);
          for (const double v : values)
          {
            lower = std::min(lower, v);
            upper = std::max(upper, v);
          }
        }
      return {Utilities::MPI::min(lower, communicator),
              Utilities::MPI::max(upper, communicator)};
    }



    template <int dim>
    double
    TransportSolver<dim>::l2_error(const dealii::Function<dim> &exact) const
    {
      using namespace dealii;
      Vector<float> cellwise(triangulation.n_active_cells());
      VectorTools::integrate_difference(mapping,
                                        dofs,
                                        ghosted_phi,
                                        exact,
                                        cellwise,
                                        QGauss<dim>(fe.degree + 3),
                                        VectorTools::L2_norm);
      return VectorTools::compute_global_error(triangulation,
                                               cellwise,
                                               VectorTools::L2_norm);
    }



    template <int dim>
    std::pair<std::vector<double>, std::vector<double>>
    TransportSolver<dim>::bin_integrals(const SlabWindow<dim> &window,
                                        const unsigned int     n_slabs) const
    {
      std::vector<double> mass(n_slabs, 0.), volume(n_slabs, 0.);
      for_each_point(
        [&](const dealii::Point<dim> &x, const double phi_q, const double JxW)
        {
          const unsigned int slab = window.slab(x, n_slabs);
          if (slab == n_slabs)
            return;
          mass[slab] += phi_q * JxW;
          volume[slab] += JxW;
        });
      dealii::Utilities::MPI::sum(mass, communicator, mass);
      dealii::Utilities::MPI::sum(volume, communicator, volume);
      return {mass, volume};
    }



    template <int dim>
    std::pair<double, double>
    TransportSolver<dim>::species_means(
      const std::function<double(const dealii::Point<dim> &)> &f) const
    {
      // sums of phi f, phi, (1 - phi) f, (1 - phi)
      std::vector<double> sums(4, 0.);
      for_each_point(
        [&](const dealii::Point<dim> &x, const double phi_q, const double JxW)
        {
          const double value = f(x);
          sums[0] += phi_q * value * JxW;
          sums[1] += phi_q * JxW;
          sums[2] += (1. - phi_q) * value * JxW;
          sums[3] += (1. - phi_q) * JxW;
        });
      dealii::Utilities::MPI::sum(sums, communicator, sums);
      return {sums[0] / sums[1], sums[2] / sums[3]};
    }



    template <int dim>
    std::pair<double, double>
    TransportSolver<dim>::centres_of_mass(const unsigned int axis) const
    {
      return species_means(
        [axis](const dealii::Point<dim> &x)
        {
          return x[axis];
        });
    }



    template <int dim>
    const dealii::Mapping<dim> &
    TransportSolver<dim>::get_mapping() const
    {
      return mapping;
    }



    template <int dim>
    const LA::MPI::Vector &
    TransportSolver<dim>::kinetic_stress() const
    {
      return kinetic_stress_field;
    }



    template <int dim>
    std::vector<double>
    TransportSolver<dim>::point_values(
      const std::vector<dealii::Point<dim>> &points) const
    {
      using namespace dealii;
      // Each rank evaluates the points in its own cells; a point on a face
      // between two cells takes the value of the first cell found, so the
      // result does not depend on the partition only up to the jump there.
      std::vector<double> values(points.size(), 0.);
      std::vector<double> found(points.size(), 0.);
      for (unsigned int k = 0; k < points.size(); ++k)
      {
        try
        {
          const auto cell_and_point
            = GridTools::find_active_cell_around_point(mapping,
                                                       dofs,
                                                       points[k]);
          if (cell_and_point.first.state() == IteratorState::valid
              && cell_and_point.first->is_locally_owned())
          {
            const Quadrature<dim> here(cell_and_point.second);
            FEValues<dim>         fe_values(mapping, fe, here, update_values);
            fe_values.reinit(cell_and_point.first);
            std::vector<double> v(1);
            fe_values.get_function_values(ghosted_phi, v);
            values[k] = v[0];
            found[k]  = 1.;
          }
        }
        catch (...) // not in this rank's part of the mesh
        {
        }
      }
      Utilities::MPI::sum(values, communicator, values);
      Utilities::MPI::sum(found, communicator, found);
      for (unsigned int k = 0; k < points.size(); ++k)
        if (found[k] > 0.)
          values[k] /= found[k];
      return values;
    }



    template <int dim>
    void
    TransportSolver<dim>::concentration_values(
      const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
      const dealii::Quadrature<dim> &quadrature,
      std::vector<double>           &values) const
    {
      using namespace dealii;
      const typename DoFHandler<dim>::active_cell_iterator
        dof_cell(&triangulation, cell->level(), cell->index(), &dofs);
      // the values of a scalar Lagrange element at reference points do not
      // depend on the mapping: no FEValues, whose set-up is the dominant
      // cost of a call made for every cell of every flow assembly
      Vector<double> local(fe.n_dofs_per_cell());
      dof_cell->get_dof_values(ghosted_phi, local);
      values.assign(quadrature.size(), 0.);
      for (unsigned int q = 0; q < quadrature.size(); ++q)
        for (unsigned int i = 0; i < local.size(); ++i)
          values[q] += local[i] * fe.shape_value(i, quadrature.point(q));
    }



    template <int dim>
    const LA::MPI::Vector &
    TransportSolver<dim>::solution() const
    {
      return ghosted_phi;
    }

    template <int dim>
    const dealii::DoFHandler<dim> &
    TransportSolver<dim>::dof_handler() const
    {
      return dofs;
    }

    template <int dim>
    dealii::types::global_dof_index
    TransportSolver<dim>::n_dofs() const
    {
      return dofs.n_dofs();
    }

    template <int dim>
    const TransportStatistics &
    TransportSolver<dim>::statistics() const
    {
      return stats;
    }



    template <int dim>
    TransportedComposition<dim>::TransportedComposition(
      const rheology::Mixture    &mixture,
      const TransportSolver<dim> &transport)
        : mixture(mixture)
        , transport(transport)
    {
    }



    template <int dim>
    bool
    TransportedComposition<dim>::depends_on_concentration() const
    {
      const auto &s = mixture.species;
      return s[0].diameter != s[1].diameter || s[0].density != s[1].density;
    }



    template <int dim>
    void
    TransportedComposition<dim>::mixture_properties(
      const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
      const dealii::Quadrature<dim> &quadrature,
      std::vector<double>           &diameter,
      std::vector<double>           &density) const
    {
      std::vector<double> phi;
      transport.concentration_values(cell, quadrature, phi);
      diameter.resize(phi.size());
      density.resize(phi.size());
      for (unsigned int q = 0; q < phi.size(); ++q)
        binary_mixture_properties(mixture, phi[q], diameter[q], density[q]);
    }



    template class TransportSolver<2>;
    template class TransportedComposition<2>;
  } // namespace transport
} // namespace grainflow
