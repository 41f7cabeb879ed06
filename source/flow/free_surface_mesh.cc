#include <grainflow/core/linear_algebra.h>
#include <grainflow/flow/free_surface_mesh.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/manifold.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/sparsity_tools.h>

#include <cmath>
#include <limits>
#include <map>

namespace grainflow
{
  namespace flow
  {
    namespace
    {
      /// the outward unit normal of a straight boundary face of `cell`
      template <typename Cell>
      dealii::Tensor<1, 2>
      outward_normal(const Cell &cell, const unsigned int f)
      {
        const auto           face = cell->face(f);
        dealii::Tensor<1, 2> t    = face->vertex(1) - face->vertex(0);
        dealii::Tensor<1, 2> n({t[1], -t[0]});
        if ((face->center() - cell->center()) * n < 0.)
          n = -n;
        return n / n.norm();
      }
    } // namespace



    FreeSurfaceMesh::FreeSurfaceMesh(
      dealii::parallel::distributed::Triangulation<2> &tria,
      const dealii::types::boundary_id                 surface,
      const dealii::types::boundary_id                 wall,
      const dealii::Point<2>                          &centre,
      const double                                     radius)
        : triangulation(tria)
        , surface(surface)
        , wall(wall)
        , centre(centre)
        , radius(radius)
        , fe(dealii::FE_Q<2>(1), 2)
        , dofs(tria)
    {
      // the cells and every face but the wall's become flat: a manifold
      // built from the initial mesh (transfinite interpolation) would not
      // follow the moving vertices; the wall keeps its polar manifold
      for (const auto &cell : triangulation.cell_iterators())
      {
        cell->set_manifold_id(dealii::numbers::flat_manifold_id);
        for (const unsigned int f : cell->face_indices())
          if (!(cell->face(f)->at_boundary()
                && cell->face(f)->boundary_id() == wall))
            cell->face(f)->set_manifold_id(dealii::numbers::flat_manifold_id);
      }
      dofs.distribute_dofs(fe);
    }



    double
    FreeSurfaceMesh::polar_angle(const dealii::Point<2> &x) const
    {
      return std::atan2(x[0] - centre[0], -(x[1] - centre[1]));
    }

    dealii::Point<2>
    FreeSurfaceMesh::on_wall(const double psi) const
    {
      return centre + radius * dealii::Point<2>(std::sin(psi), -std::cos(psi));
    }



    double
    FreeSurfaceMesh::advance(const dealii::Function<2> &velocity,
                             const double               dt)
    {
      std::vector<dealii::Tensor<1, 2>> u(triangulation.n_vertices());
      dealii::Vector<double>            value(2);
      for (const auto &cell : triangulation.active_cell_iterators())
        if (!cell->is_artificial())
          for (const unsigned int v : cell->vertex_indices())
          {
            velocity.vector_value(cell->vertex(v), value);
            u[cell->vertex_index(v)]
              = dealii::Tensor<1, 2>({value[0], value[1]});
          }
      return advance(u, dt);
    }



    double
    FreeSurfaceMesh::advance(const dealii::DoFHandler<2> &flow_dofs,
                             const LA::MPI::BlockVector  &solution,
                             const double                 dt)
    {
      // the velocity DoFs sitting at each vertex (Lagrange elements: the
      // value there)
      const auto                       &flow_fe = flow_dofs.get_fe();
      std::vector<dealii::Tensor<1, 2>> u(triangulation.n_vertices());
      for (const auto &cell : flow_dofs.active_cell_iterators())
        if (!cell->is_artificial())
          for (const unsigned int v : cell->vertex_indices())
            for (unsigned int i = 0; i < flow_fe.n_dofs_per_vertex(); ++i)
            {
              const unsigned int component
                = flow_fe
                    .system_to_component_index(v * flow_fe.n_dofs_per_vertex()
                                               + i)
                    .first;
              if (component < 2)
                u[cell->vertex_index(v)][component]
                  = solution(cell->vertex_dof_index(v, i));
            }
      return advance(u, dt);
    }



    double
    FreeSurfaceMesh::advance(
      const std::vector<dealii::Tensor<1, 2>> &vertex_velocity,
      const double                             dt)
    {
      const MPI_Comm     comm = triangulation.get_communicator();
      const unsigned int n    = triangulation.n_vertices();
      // the roles of the vertices this rank sees, and the surface normals
      std::vector<char>                 on_surface(n, 0), on_wall_(n, 0);
      std::vector<dealii::Tensor<1, 2>> normal(n);
      std::vector<dealii::Point<2>>     position(n);
      for (const auto &cell : triangulation.active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        for (const unsigned int v : cell->vertex_indices())
          position[cell->vertex_index(v)] = cell->vertex(v);
        for (const unsigned int f : cell->face_indices())
        {
          const auto face = cell->face(f);
          if (!face->at_boundary())
            continue;
          for (const unsigned int v : face->vertex_indices())
          {
            const unsigned int k = face->vertex_index(v);
            if (face->boundary_id() == wall)
              on_wall_[k] = 1;
            if (face->boundary_id() == surface)
            {
              on_surface[k] = 1;
              // each face once per vertex: weighted by its length
              normal[k] += face->measure() * outward_normal(cell, f);
            }
          }
        }
      }
      // a surface face is seen from one cell only, so each face adds once

      // contact points: their old and new polar angles; the left one has
      // the smaller angle
      const double inf      = std::numeric_limits<double>::infinity();
      double       left_old = inf, right_old = -inf;
      std::map<unsigned int, double> contact_new;
      std::map<unsigned int, double> contact_old;
      for (unsigned int k = 0; k < n; ++k)
        if (on_surface[k] && on_wall_[k])
        {
          const dealii::Tensor<1, 2> ns  = normal[k] / normal[k].norm();
          const double               psi = polar_angle(position[k]);
          const dealii::Tensor<1, 2> t({std::cos(psi), std::sin(psi)});
          const double               un = vertex_velocity[k] * ns;
          contact_old[k]                = psi;
          contact_new[k]                = psi + dt * un / (radius * (t * ns));
          left_old                      = std::min(left_old, psi);
          right_old                     = std::max(right_old, psi);
        }
      left_old        = dealii::Utilities::MPI::min(left_old, comm);
      right_old       = dealii::Utilities::MPI::max(right_old, comm);
      double left_new = inf, right_new = inf;
      for (const auto &[k, psi] : contact_old)
      {
        if (psi == left_old)
          left_new = contact_new[k];
        if (psi == right_old)
          right_new = contact_new[k];
      }
      left_new  = dealii::Utilities::MPI::min(left_new, comm);
      right_new = dealii::Utilities::MPI::min(right_new, comm);

      // the boundary displacements as constraints of the Q1 field
      const dealii::IndexSet owned = dofs.locally_owned_dofs();
      dealii::IndexSet       relevant;
      dealii::DoFTools::extract_locally_relevant_dofs(dofs, relevant);
      dealii::AffineConstraints<double> constraints(relevant);
      std::vector<char>                 done(n, 0);
      for (const auto &cell : dofs.active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        for (const unsigned int v : cell->vertex_indices())
        {
          const unsigned int k = cell->vertex_index(v);
          if (done[k] || !(on_surface[k] || on_wall_[k]))
            continue;
          done[k] = 1;
          dealii::Tensor<1, 2> delta;
          if (on_surface[k] && on_wall_[k])
            delta = on_wall(contact_new[k]) - position[k];
          else if (on_surface[k])
          {
            const dealii::Tensor<1, 2> ns = normal[k] / normal[k].norm();
            delta                         = dt * (vertex_velocity[k] * ns) * ns;
          }
          else
          {
            const double psi = polar_angle(position[k]);
            delta            = on_wall(left_new
                            + (psi - left_old) * (right_new - left_new)
                                / (right_old - left_old))
                    - position[k];
          }
          for (unsigned int c = 0; c < 2; ++c)
          {
            const auto dof = cell->vertex_dof_index(v, c);
            if (constraints.is_constrained(dof))
              continue;
            constraints.add_line(dof);
            constraints.set_inhomogeneity(dof, delta[c]);
          }
        }
      }
      constraints.close();

      // the harmonic extension on the current mesh
      dealii::DynamicSparsityPattern pattern(relevant);
      dealii::DoFTools::make_sparsity_pattern(dofs,
                                              pattern,
                                              constraints,
                                              false);
      dealii::SparsityTools::distribute_sparsity_pattern(pattern,
                                                         owned,
                                                         comm,
                                                         relevant);
      LA::MPI::SparseMatrix matrix;
      matrix.reinit(owned, owned, pattern, comm);
      LA::MPI::Vector            rhs(owned, comm), displacement(owned, comm);
      const dealii::QGauss<2>    quadrature(2);
      dealii::FEValues<2>        values(fe,
                                 quadrature,
                                 dealii::update_gradients
                                   | dealii::update_JxW_values);
      const unsigned int         per_cell = fe.n_dofs_per_cell();
      dealii::FullMatrix<double> cell_matrix(per_cell, per_cell);
      dealii::Vector<double>     cell_rhs(per_cell);
      std::vector<dealii::types::global_dof_index> indices(per_cell);
      for (const auto &cell : dofs.active_cell_iterators())
      {
        if (!cell->is_locally_owned())
          continue;
        values.reinit(cell);
        cell_matrix = 0.;
        cell_rhs    = 0.;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          for (unsigned int i = 0; i < per_cell; ++i)
            for (unsigned int j = 0; j < per_cell; ++j)
              if (fe.system_to_component_index(i).first
                  == fe.system_to_component_index(j).first)
                cell_matrix(i, j) += values.shape_grad(i, q)
                                     * values.shape_grad(j, q) * values.JxW(q);
        cell->get_dof_indices(indices);
        constraints.distribute_local_to_global(cell_matrix,
                                               cell_rhs,
                                               indices,
                                               matrix,
                                               rhs);
      }
      matrix.compress(dealii::VectorOperation::add);
      rhs.compress(dealii::VectorOperation::add);
      if (rhs.l2_norm() > 0.)
      {
        LA::MPI::PreconditionAMG amg;
        amg.initialize(matrix);
        dealii::SolverControl             control(1000, 1e-12 * rhs.l2_norm());
        dealii::SolverCG<LA::MPI::Vector> cg(control);
        cg.solve(matrix, displacement, rhs, amg);
      }
      constraints.distribute(displacement);
      LA::MPI::Vector ghosted(owned, relevant, comm);
      ghosted = displacement;
      displacement /= dt;
      velocity_of_mesh.reinit(owned, relevant, comm);
      velocity_of_mesh = displacement;

      // move every vertex this rank sees, once
      std::vector<bool> moved(n, false), owned_moved(n, false);
      double            largest = 0.;
      for (const auto &cell : dofs.active_cell_iterators())
      {
        if (cell->is_artificial())
          continue;
        for (const unsigned int v : cell->vertex_indices())
        {
          const unsigned int k = cell->vertex_index(v);
          if (cell->is_locally_owned())
            owned_moved[k] = true;
          if (moved[k])
            continue;
          moved[k] = true;
          const dealii::Tensor<1, 2> delta(
            {ghosted(cell->vertex_dof_index(v, 0)),
             ghosted(cell->vertex_dof_index(v, 1))});
          cell->vertex(v) += delta;
          largest = std::max(largest, delta.norm());
        }
      }
      triangulation.communicate_locally_moved_vertices(owned_moved);
      return dealii::Utilities::MPI::max(largest, comm);
    }



    double
    FreeSurfaceMesh::area() const
    {
      const dealii::MappingQ<2> mapping(2);
      const dealii::QGauss<2>   quadrature(4);
      dealii::FEValues<2>       values(mapping,
                                 fe,
                                 quadrature,
                                 dealii::update_JxW_values);
      double                    sum = 0.;
      for (const auto &cell : dofs.active_cell_iterators())
        if (cell->is_locally_owned())
        {
          values.reinit(cell);
          for (unsigned int q = 0; q < quadrature.size(); ++q)
            sum += values.JxW(q);
        }
      return dealii::Utilities::MPI::sum(sum, triangulation.get_communicator());
    }



    std::pair<double, double>
    FreeSurfaceMesh::surface_line() const
    {
      // each owned surface face adds its two vertices with weight 1/2, so
      // every surface vertex counts once (the contact points half)
      const MPI_Comm      comm = triangulation.get_communicator();
      std::vector<double> points;
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary()
                && cell->face(f)->boundary_id() == surface)
              for (const unsigned int v : cell->face(f)->vertex_indices())
              {
                points.push_back(cell->face(f)->vertex(v)[0]);
                points.push_back(cell->face(f)->vertex(v)[1]);
              }
      std::vector<double> all;
      for (const auto &part : dealii::Utilities::MPI::all_gather(comm, points))
        all.insert(all.end(), part.begin(), part.end());
      double w = 0., sx = 0., sy = 0., sxx = 0., sxy = 0.;
      for (unsigned int k = 0; k + 1 < all.size(); k += 2)
      {
        w += 0.5;
        sx += 0.5 * all[k];
        sy += 0.5 * all[k + 1];
        sxx += 0.5 * all[k] * all[k];
        sxy += 0.5 * all[k] * all[k + 1];
      }
      const double mx = sx / w, my = sy / w;
      const double slope = (sxy / w - mx * my) / (sxx / w - mx * mx);
      double       worst = 0.;
      for (unsigned int k = 0; k + 1 < all.size(); k += 2)
        worst = std::max(worst,
                         std::abs(all[k + 1] - my - slope * (all[k] - mx))
                           / std::sqrt(1. + slope * slope));
      return {std::atan(slope), worst};
    }
  } // namespace flow
} // namespace grainflow
