#include <deal.II/base/bounding_box.h>
#include <deal.II/base/function_lib.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/boost_adaptors/bounding_box.h>
#include <deal.II/boost_adaptors/point.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/matrix_free/fe_point_evaluation.h>
#include <deal.II/numerics/rtree.h>
#include <deal.II/numerics/vector_tools.h>

#include <grainflow/flow/flow_solver.h>

#include <iterator>
#include <limits>

namespace grainflow
{
  namespace flow
  {
    template <int dim>
    FlowErrors
    FlowSolver<dim>::compute_errors(const dealii::Function<dim> &exact) const
    {
      using namespace dealii;
      const QGauss<dim>                  quadrature(fe.degree + 2);
      const ComponentSelectFunction<dim> velocity_mask(std::make_pair(0, dim),
                                                       dim + 1);
      const ComponentSelectFunction<dim> pressure_mask(dim, dim + 1);
      Vector<float> cellwise(triangulation.n_active_cells());

      auto norm = [&](const VectorTools::NormType         type,
                      const ComponentSelectFunction<dim> &mask)
      {
        VectorTools::integrate_difference(mapping_q,
                                          dofs,
                                          ghosted_solution,
                                          exact,
                                          cellwise,
                                          quadrature,
                                          type,
                                          &mask);
        return VectorTools::compute_global_error(triangulation, cellwise, type);
      };
      return {norm(VectorTools::L2_norm, velocity_mask),
              norm(VectorTools::H1_seminorm, velocity_mask),
              norm(VectorTools::L2_norm, pressure_mask)};
    }



    template <int dim>
    double
    FlowSolver<dim>::mean_wall_slip() const
    {
      using namespace dealii;
      const QGauss<dim - 1>       quadrature(fe.degree + 1);
      FEFaceValues<dim>           face(mapping_q,
                             fe,
                             quadrature,
                             update_values | update_normal_vectors
                               | update_quadrature_points | update_JxW_values);
      std::vector<Tensor<1, dim>> u(quadrature.size());
      double                      slip_integral = 0., length = 0.;
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const auto f : cell->face_indices())
            for (const auto &wall : conditions.friction_wall)
              if (cell->at_boundary(f)
                  && cell->face(f)->boundary_id() == wall.boundary)
              {
                face.reinit(cell, f);
                face[FEValuesExtractors::Vector(0)]
                  .get_function_values(ghosted_solution, u);
                for (unsigned int q = 0; q < quadrature.size(); ++q)
                {
                  Tensor<1, dim> s = u[q];
                  for (unsigned int d = 0; d < dim; ++d)
                    s[d] -= wall.velocity->value(face.quadrature_point(q), d);
                  const Tensor<1, dim> &n = face.normal_vector(q);
                  slip_integral += (s - (s * n) * n).norm() * face.JxW(q);
                  length += face.JxW(q);
                }
              }
      length = Utilities::MPI::sum(length, mpi_communicator);
      return length > 0.
               ? Utilities::MPI::sum(slip_integral, mpi_communicator) / length
               : 0.;
    }



    template <int dim>
    rheology::ViscosityEvaluation
    FlowSolver<dim>::evaluate_viscosity(
      const typename dealii::Triangulation<dim>::active_cell_iterator &cell,
      const dealii::Point<dim>     &unit_point,
      const dealii::Tensor<2, dim> &velocity_gradient,
      const double                  pressure) const
    {
      std::vector<double> diameter, density;
      composition.mixture_properties(cell,
                                     dealii::Quadrature<dim>(unit_point),
                                     diameter,
                                     density);
      const auto          D          = dealii::symmetrize(velocity_gradient);
      const double        shear_rate = std::sqrt(2. * D * D);
      std::vector<double> g(1, 0.);
      if (fluidity != nullptr && fluidity->has_solution())
        fluidity->values(cell, {unit_point}, g);
      return viscosity_at(shear_rate, pressure, diameter[0], density[0], g[0]);
    }



    template <int dim>
    std::vector<FlowPointValues<dim>>
    FlowSolver<dim>::point_values(
      const std::vector<dealii::Point<dim>> &points) const
    {
      std::vector<FlowPointValues<dim>> result;
      for (const auto &found : point_values_where_found(points))
      {
        AssertThrow(found.has_value(),
                    dealii::ExcMessage("a sample point lies outside the mesh"));
        result.push_back(*found);
      }
      return result;
    }



    template <int dim>
    std::vector<std::optional<FlowPointValues<dim>>>
    FlowSolver<dim>::point_values_where_found(
      const std::vector<dealii::Point<dim>> &points) const
    {
      using namespace dealii;
      const unsigned int my_rank
        = Utilities::MPI::this_mpi_process(mpi_communicator);
      const unsigned int               n_values = dim + 5;
      std::vector<double>              values(points.size() * n_values, 0.);
      std::vector<unsigned int>        owner(points.size(),
                                      std::numeric_limits<unsigned int>::max());
      std::vector<std::vector<double>> local(points.size());
      // tensor-product evaluation at arbitrary reference points, without an
      // FEValues object per point
      FEPointEvaluation<dim, dim> velocity(mapping_q,
                                           fe,
                                           update_values | update_gradients,
                                           0);
      FEPointEvaluation<1, dim>   pressure(mapping_q, fe, update_values, dim);
      Vector<double>              cell_values(fe.n_dofs_per_cell());

      // Only this rank's cells are searched, through an R-tree of their
      // bounding boxes (extended: a curved cell may bulge past its support
      // points). GridTools::find_active_cell_around_point walks the whole
      // mesh, and for a point in another rank's (artificial) cells it falls
      // back to trying every cell, which made the surface profile of a drum
      // on 2 ranks cost as much as its flow solve (doc/flow_solver.md).
      using CellBox = std::pair<BoundingBox<dim>,
                                typename DoFHandler<dim>::active_cell_iterator>;
      std::vector<CellBox> boxes;
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          BoundingBox<dim> box = mapping_q.get_bounding_box(cell);
          box.extend(0.1
                     * box.get_boundary_points().first.distance(
                       box.get_boundary_points().second));
          boxes.emplace_back(box, cell);
        }
      const auto tree = pack_rtree(boxes);

      for (unsigned int k = 0; k < points.size(); ++k)
      {
        std::vector<CellBox> candidates;
        tree.query(boost::geometry::index::intersects(points[k]),
                   std::back_inserter(candidates));
        std::pair<typename DoFHandler<dim>::active_cell_iterator, Point<dim>>
          found;
        for (const auto &candidate : candidates)
        {
          try
          {
            const Point<dim> unit
              = mapping_q.transform_real_to_unit_cell(candidate.second,
                                                      points[k]);
            if (GeometryInfo<dim>::is_inside_unit_cell(unit, 1e-10))
            {
              found = {candidate.second, unit};
              break;
            }
          }
          catch (const typename Mapping<dim>::ExcTransformationFailed &)
          {
          }
        }
        if (found.first.state() != IteratorState::valid)
          continue;
        const Point<dim> unit
          = GeometryInfo<dim>::project_to_unit_cell(found.second);
        found.first->get_dof_values(ghosted_solution, cell_values);
        velocity.reinit(found.first, ArrayView<const Point<dim>>(unit));
        velocity.evaluate(make_array_view(cell_values),
                          EvaluationFlags::values | EvaluationFlags::gradients);
        pressure.reinit(found.first, ArrayView<const Point<dim>>(unit));
        pressure.evaluate(make_array_view(cell_values),
                          EvaluationFlags::values);
        const Tensor<1, dim> u      = velocity.get_value(0);
        const Tensor<2, dim> grad_u = velocity.get_gradient(0);
        const double         p      = pressure.get_value(0);
        const auto eval = evaluate_viscosity(found.first, unit, grad_u, p);
        const auto D    = symmetrize(grad_u);
        local[k]        = {std::sqrt(2. * D * D),
                           eval.inertial_number,
                           eval.viscosity,
                           eval.friction,
                           p};
        for (unsigned int d = 0; d < dim; ++d)
          local[k].push_back(u[d]);
        owner[k] = my_rank;
      }

      // a point on a partition boundary belongs to the lowest owning rank
      MPI_Allreduce(MPI_IN_PLACE,
                    owner.data(),
                    owner.size(),
                    MPI_UNSIGNED,
                    MPI_MIN,
                    mpi_communicator);
      for (unsigned int k = 0; k < points.size(); ++k)
        if (owner[k] == my_rank)
          std::copy(local[k].begin(),
                    local[k].end(),
                    values.begin() + k * n_values);
      MPI_Allreduce(MPI_IN_PLACE,
                    values.data(),
                    values.size(),
                    MPI_DOUBLE,
                    MPI_SUM,
                    mpi_communicator);

      std::vector<std::optional<FlowPointValues<dim>>> result(points.size());
      for (unsigned int k = 0; k < points.size(); ++k)
        if (owner[k] != std::numeric_limits<unsigned int>::max())
        {
          const double        *v = &values[k * n_values];
          FlowPointValues<dim> found;
          found.shear_rate      = v[0];
          found.inertial_number = v[1];
          found.viscosity       = v[2];
          found.friction        = v[3];
          found.pressure        = v[4];
          for (unsigned int d = 0; d < dim; ++d)
            found.velocity[d] = v[5 + d];
          result[k] = found;
        }
      return result;
    }



    template FlowErrors
    FlowSolver<2>::compute_errors(const dealii::Function<2> &) const;
    template double
    FlowSolver<2>::mean_wall_slip() const;
    template rheology::ViscosityEvaluation
    FlowSolver<2>::evaluate_viscosity(
      const dealii::Triangulation<2>::active_cell_iterator &,
      const dealii::Point<2> &,
      const dealii::Tensor<2, 2> &,
      const double) const;
    template std::vector<FlowPointValues<2>>
    FlowSolver<2>::point_values(const std::vector<dealii::Point<2>> &) const;
    template std::vector<std::optional<FlowPointValues<2>>>
    FlowSolver<2>::point_values_where_found(
      const std::vector<dealii::Point<2>> &) const;
  } // namespace flow
} // namespace grainflow
