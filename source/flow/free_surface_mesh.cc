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

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <numeric>

namespace grainflow
{
  namespace flow
  {
    namespace
    {
      /// int u . t over a face, t its unit tangent from vertex 0 to 1, u at
      /// the quadrature points of `values`
      double
      integral_along(
        const dealii::TriaIterator<dealii::TriaAccessor<1, 2, 2>> &face,
        const dealii::FEFaceValues<2>                             &values,
        const std::vector<dealii::Tensor<1, 2>>                   &u)
      {
        const dealii::Tensor<1, 2> t
          = (face->vertex(1) - face->vertex(0)) / face->measure();
        double along = 0.;
        for (unsigned int q = 0; q < u.size(); ++q)
          along += u[q] * t * values.JxW(q);
        return along;
      }
    } // namespace



    FreeSurfaceMesh::FreeSurfaceMesh(
      dealii::parallel::distributed::Triangulation<2> &tria,
      const dealii::types::boundary_id                 surface,
      const dealii::types::boundary_id                 wall,
      const dealii::Point<2>                          &centre,
      const double                                     radius,
      const double                                     upwinding)
        : triangulation(tria)
        , surface(surface)
        , wall(wall)
        , centre(centre)
        , radius(radius)
        , upwinding(upwinding)
        , end_reach(0.25 * radius)
        , fe(dealii::FE_Q<2>(1), 2)
        , face_quadrature(3)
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



    FreeSurfaceMesh::SurfaceVelocity
    FreeSurfaceMesh::function_velocity(const dealii::Function<2> &velocity)
    {
      return [&velocity](const dealii::Triangulation<2>::active_cell_iterator &,
                         const unsigned int,
                         const std::vector<dealii::Point<2>> &points,
                         std::vector<dealii::Tensor<1, 2>>   &u)
      {
        dealii::Vector<double> value(2);
        for (unsigned int q = 0; q < points.size(); ++q)
        {
          velocity.vector_value(points[q], value);
          u[q] = dealii::Tensor<1, 2>({value[0], value[1]});
        }
      };
    }



    double
    FreeSurfaceMesh::advance(const dealii::Function<2> &velocity,
                             const double               dt,
                             const unsigned int         substeps)
    {
      return advance(function_velocity(velocity), dt, substeps);
    }



    FreeSurfaceMesh::SurfaceVelocity
    FreeSurfaceMesh::finite_element_velocity(
      const dealii::DoFHandler<2> &flow_dofs,
      const LA::MPI::BlockVector  &solution) const
    {
      // the flow's own velocity at the face's quadrature points (the
      // reference points of a face do not depend on the mapping; the end
      // points are the vertices)
      const auto face_values
        = std::make_shared<dealii::FEFaceValues<2>>(flow_dofs.get_fe(),
                                                    face_quadrature,
                                                    dealii::update_values);
      return [face_values,
              &flow_dofs,
              &solution,
              this](const dealii::Triangulation<2>::active_cell_iterator &cell,
                    const unsigned int                                    f,
                    const std::vector<dealii::Point<2>> &,
                    std::vector<dealii::Tensor<1, 2>> &u)
      {
        face_values->reinit(
          dealii::DoFHandler<2>::active_cell_iterator(&triangulation,
                                                      cell->level(),
                                                      cell->index(),
                                                      &flow_dofs),
          f);
        (*face_values)[dealii::FEValuesExtractors::Vector(0)]
          .get_function_values(solution, u);
      };
    }



    double
    FreeSurfaceMesh::advance(const dealii::DoFHandler<2> &flow_dofs,
                             const LA::MPI::BlockVector  &solution,
                             const double                 dt,
                             const unsigned int           substeps)
    {
      return advance(finite_element_velocity(flow_dofs, solution),
                     dt,
                     substeps);
    }



    double
    FreeSurfaceMesh::advance(const SurfaceVelocity &surface_velocity,
                             const double           dt,
                             const unsigned int     substeps)
    {
      held_flux = std::numeric_limits<double>::quiet_NaN();
      if (substeps <= 1)
        return single_step(surface_velocity, dt);
      // the sub-steps' displacements add up to the step's
      LA::MPI::Vector total(dofs.locally_owned_dofs(),
                            triangulation.get_communicator());
      double          largest = 0.;
      for (unsigned int k = 0; k < substeps; ++k)
      {
        largest
          = std::max(largest, single_step(surface_velocity, dt / substeps));
        LA::MPI::Vector part(total);
        part = last_displacement;
        total += part;
      }
      last_displacement = total;
      total /= dt;
      velocity_of_mesh = total;
      return largest;
    }



    void
    FreeSurfaceMesh::for_each_surface_face(
      const SurfaceVelocity    &surface_velocity,
      const SurfaceFaceVisitor &visit) const
    {
      dealii::FEFaceValues<2>           face_values(fe,
                                          face_quadrature,
                                          dealii::update_quadrature_points
                                            | dealii::update_normal_vectors
                                            | dealii::update_JxW_values);
      std::vector<dealii::Tensor<1, 2>> u(face_quadrature.size());
      for (const auto &cell : dofs.active_cell_iterators())
        if (!cell->is_artificial())
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary()
                && cell->face(f)->boundary_id() == surface)
            {
              face_values.reinit(cell, f);
              surface_velocity(cell, f, face_values.get_quadrature_points(), u);
              visit(cell, f, face_values, u);
            }
    }



    double
    FreeSurfaceMesh::surface_advection_rate(
      const dealii::DoFHandler<2> &flow_dofs,
      const LA::MPI::BlockVector  &solution) const
    {
      return surface_advection_rate(
        finite_element_velocity(flow_dofs, solution));
    }



    double
    FreeSurfaceMesh::surface_advection_rate(
      const dealii::Function<2> &velocity) const
    {
      return surface_advection_rate(function_velocity(velocity));
    }



    double
    FreeSurfaceMesh::surface_advection_rate(
      const SurfaceVelocity &surface_velocity) const
    {
      double rate = 0.;
      for_each_surface_face(
        surface_velocity,
        [&](const dealii::Triangulation<2>::active_cell_iterator &cell,
            const unsigned int                                    f,
            const dealii::FEFaceValues<2>                        &values,
            const std::vector<dealii::Tensor<1, 2>>              &u)
        {
          const auto face = cell->face(f);
          rate
            = std::max(rate,
                       std::abs(integral_along(face, values, u))
                         / dealii::Utilities::fixed_power<2>(face->measure()));
        });
      return dealii::Utilities::MPI::max(rate,
                                         triangulation.get_communicator());
    }



    double
    FreeSurfaceMesh::single_step(const SurfaceVelocity &surface_velocity,
                                 const double           dt)
    {
      const MPI_Comm     comm = triangulation.get_communicator();
      const unsigned int n    = triangulation.n_vertices();
      // the roles of the vertices this rank sees, the surface normals, the
      // velocity at each surface vertex and W_k = int phi_k over the surface
      // faces (phi_k the hat function)
      std::vector<char>                 on_surface(n, 0), on_wall_(n, 0);
      std::vector<dealii::Tensor<1, 2>> normal(n), vertex_velocity(n);
      std::vector<dealii::Point<2>>     position(n);
      std::vector<double>               weight(n, 0.);
      // the surface faces this rank sees: their vertices and the upwind
      // kappa = alpha |int u . t| / 2 = alpha |mean u . t| L / 2
      struct SurfaceFace
      {
        unsigned int a, b;
        double       kappa;
        bool         owned;
        /// the quadrature points, where they are from a to b (0 to 1), and
        /// their JxW and u . n JxW
        std::vector<dealii::Point<2>> points;
        std::vector<double>           from_a, JxW, flux;
      };
      std::vector<SurfaceFace> faces;
      // the other vertices of a vertex's surface faces (a contact point has
      // one), and whether a contact point's face is this rank's own
      std::vector<std::vector<unsigned int>> neighbours(n);
      std::vector<char>                      contact_face_owned(n, 0);
      for (const auto &cell : dofs.active_cell_iterators())
        if (!cell->is_artificial())
        {
          for (const unsigned int v : cell->vertex_indices())
            position[cell->vertex_index(v)] = cell->vertex(v);
          for (const unsigned int f : cell->face_indices())
            if (cell->face(f)->at_boundary()
                && cell->face(f)->boundary_id() == wall)
              for (const unsigned int v : cell->face(f)->vertex_indices())
                on_wall_[cell->face(f)->vertex_index(v)] = 1;
        }
      // the faces this rank owns: their fluxes, lengths (for the balance)
      double owned_flux = 0., owned_length = 0.;
      for_each_surface_face(
        surface_velocity,
        [&](const dealii::Triangulation<2>::active_cell_iterator &cell,
            const unsigned int                                    f,
            const dealii::FEFaceValues<2>                        &face_values,
            const std::vector<dealii::Tensor<1, 2>>              &u)
        {
          const auto             face = cell->face(f);
          const dealii::Point<2> a = face->vertex(0), b = face->vertex(1);
          SurfaceFace            seen{face->vertex_index(0),
                           face->vertex_index(1),
                           0.,
                           cell->is_locally_owned(),
                           face_values.get_quadrature_points(),
                           {},
                           {},
                           {}};
          for (unsigned int q = 0; q < face_quadrature.size(); ++q)
          {
            const double JxW = face_values.JxW(q);
            seen.from_a.push_back((seen.points[q] - a) * (b - a)
                                  / (b - a).norm_square());
            seen.JxW.push_back(JxW);
            seen.flux.push_back(u[q] * face_values.normal_vector(q) * JxW);
            // the end points of the Gauss-Lobatto rule are the vertices
            for (const unsigned int v : face->vertex_indices())
              if ((face_values.quadrature_point(q) - face->vertex(v)).norm()
                  < 1e-10 * face->measure())
                vertex_velocity[face->vertex_index(v)] = u[q];
          }
          if (cell->is_locally_owned())
          {
            owned_flux
              += std::accumulate(seen.flux.begin(), seen.flux.end(), 0.);
            owned_length += face->measure();
          }
          seen.kappa
            = upwinding * 0.5 * std::abs(integral_along(face, face_values, u));
          faces.push_back(std::move(seen));
          for (const unsigned int v : face->vertex_indices())
          {
            const unsigned int k = face->vertex_index(v);
            on_surface[k]        = 1;
            neighbours[k].push_back(face->vertex_index(1 - v));
            if (cell->is_locally_owned())
              contact_face_owned[k] = 1;
            weight[k] += 0.5 * face->measure();
            normal[k] += face->measure() * face_values.normal_vector(0);
          }
        });
      // a surface face is seen from one cell only, so each face adds once

      // The normal displacement of each surface vertex, dt (u . n) there,
      // plus two corrections. (1) The kinematic condition is an advection
      // of the surface along itself; moving the vertices with their own
      // velocity is its central form, which does not damp grid-scale waves,
      // and the flowing layer grows them. First-order upwinding of it is a
      // diffusion of the surface's shape with kappa = |u . t| L / 2 per
      // face (`upwinding` of it): vertex a moves along n_a by
      // dt kappa (x_b - x_a) . n_a / (L W_a), towards the line through its
      // neighbours (nothing on a straight surface). (2) A uniform shift,
      // below, makes the area swept, sum_k W_k delta_k, dt times the flux of
      // u through the surface (zero for the flow's divergence-free
      // velocity): the vertex values alone miss the flux of a Q2 field
      // between them at second order.
      std::vector<double> delta(n, 0.);
      for (unsigned int k = 0; k < n; ++k)
        if (on_surface[k])
        {
          normal[k] /= normal[k].norm();
          delta[k] = dt * (vertex_velocity[k] * normal[k]);
        }
      for (const auto &face : faces)
      {
        const dealii::Tensor<1, 2> ab   = position[face.b] - position[face.a];
        const double               rate = dt * face.kappa / ab.norm_square();
        delta[face.a]
          += rate * (ab * normal[face.a]) * ab.norm() / weight[face.a];
        delta[face.b]
          -= rate * (ab * normal[face.b]) * ab.norm() / weight[face.b];
      }
      // The contact point is where the surface meets the wall, not a
      // material point: at a no-slip wall the grains there turn with the
      // drum, and its own velocity would drag it round. Its normal
      // displacement is extrapolated linearly from the two surface vertices
      // next to it (exact for a rigid rotation). The rank that owns the
      // contact's face sees both (the second is on a ghost cell at worst).
      for (unsigned int k = 0; k < n; ++k)
        if (on_surface[k] && on_wall_[k] && contact_face_owned[k])
        {
          const unsigned int j  = neighbours[k][0];
          unsigned int       jj = j;
          for (const unsigned int m : neighbours[j])
            if (m != k)
              jj = m;
          const double reach = (position[k] - position[j]).norm()
                               / std::max((position[j] - position[jj]).norm(),
                                          std::numeric_limits<double>::min());
          delta[k] = delta[j] + (jj == j ? 0. : reach * (delta[j] - delta[jj]));
        }
      // That alone leaves the steady shape one condition short at each end
      // (the vertices' u . n = 0 do not see the flux where the layer meets
      // the wall, and the steady angle depended on the start by 0.3-0.5 deg
      // at every mesh level). So each end region also keeps its mass: with
      // the hat w_e = max(0, 1 - |x - x_e| / l) about contact point x_e, the
      // vertices move by c_e w_e more, c_e such that
      // int w_e (delta - dt u . n) = 0 over the surface. A steady surface
      // then has int w_e u . n = 0 near each wall; l is fixed in space, so
      // the correction's response time does not shrink with the faces.
      const double inf      = std::numeric_limits<double>::infinity();
      double       left_old = inf, right_old = -inf;
      std::map<unsigned int, double> contact_old;
      for (unsigned int k = 0; k < n; ++k)
        if (on_surface[k] && on_wall_[k])
        {
          contact_old[k] = polar_angle(position[k]);
          left_old       = std::min(left_old, contact_old[k]);
          right_old      = std::max(right_old, contact_old[k]);
        }
      left_old  = dealii::Utilities::MPI::min(left_old, comm);
      right_old = dealii::Utilities::MPI::max(right_old, comm);
      const std::array<dealii::Point<2>, 2> ends{
        {on_wall(left_old), on_wall(right_old)}};
      const auto hat = [&](const unsigned int e, const dealii::Point<2> &x)
      {
        return std::max(0., 1. - (x - ends[e]).norm() / end_reach);
      };
      // int w_e delta, int w_e u . n, int w_e^2 for e = 0, 1
      std::vector<double> end_sums(6, 0.);
      for (const auto &face : faces)
        if (face.owned)
          for (unsigned int q = 0; q < face.points.size(); ++q)
          {
            const double delta_q = (1. - face.from_a[q]) * delta[face.a]
                                   + face.from_a[q] * delta[face.b];
            for (unsigned int e = 0; e < 2; ++e)
            {
              const double w = hat(e, face.points[q]);
              end_sums[3 * e] += w * delta_q * face.JxW[q];
              end_sums[3 * e + 1] += w * face.flux[q];
              end_sums[3 * e + 2] += w * w * face.JxW[q];
            }
          }
      MPI_Allreduce(MPI_IN_PLACE,
                    end_sums.data(),
                    end_sums.size(),
                    MPI_DOUBLE,
                    MPI_SUM,
                    comm);
      for (unsigned int k = 0; k < n; ++k)
        if (on_surface[k])
          for (unsigned int e = 0; e < 2; ++e)
            delta[k] += hat(e, position[k])
                        * (dt * end_sums[3 * e + 1] - end_sums[3 * e])
                        / end_sums[3 * e + 2];
      double owned_swept = 0.;
      for (const auto &face : faces)
        if (face.owned)
          owned_swept += 0.5 * (position[face.b] - position[face.a]).norm()
                         * (delta[face.a] + delta[face.b]);
      // a sub-step after the first sweeps the flux of the step's start,
      // where u was solved (and is divergence-free); held, the same nodal u
      // on the moved surface has a net flux of the order of its motion
      if (std::isnan(held_flux))
        held_flux = dealii::Utilities::MPI::sum(owned_flux, comm);
      const double shift
        = (dt * held_flux - dealii::Utilities::MPI::sum(owned_swept, comm))
          / dealii::Utilities::MPI::sum(owned_length, comm);
      for (unsigned int k = 0; k < n; ++k)
        if (on_surface[k])
          delta[k] += shift;

      // the contact points' new polar angles
      std::map<unsigned int, double> contact_new;
      for (const auto &[k, psi] : contact_old)
        if (contact_face_owned[k])
        {
          // where on the circle the contact's displacement along n is delta
          // (Newton from the tangent's estimate): the tangent's own error,
          // R dpsi^2 / 2 along n, would take L R dpsi^2 / 4 of area at
          // every step, the same sign whichever way the contact point goes
          const auto tangent = [](const double angle)
          {
            return dealii::Tensor<1, 2>({std::cos(angle), std::sin(angle)});
          };
          double moved = psi + delta[k] / (radius * (tangent(psi) * normal[k]));
          for (unsigned int it = 0; it < 4; ++it)
            moved -= ((on_wall(moved) - position[k]) * normal[k] - delta[k])
                     / (radius * (tangent(moved) * normal[k]));
          contact_new[k] = moved;
        }
      // from the owner of each contact's face to every rank
      double left_new = inf, right_new = inf;
      for (const auto &[k, psi] : contact_new)
      {
        if (contact_old[k] == left_old)
          left_new = psi;
        if (contact_old[k] == right_old)
          right_new = psi;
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
          dealii::Tensor<1, 2> displacement_k;
          if (on_surface[k] && on_wall_[k])
            displacement_k
              = on_wall(contact_old[k] == left_old ? left_new : right_new)
                - position[k];
          else if (on_surface[k])
            displacement_k = delta[k] * normal[k];
          else
          {
            const double psi = polar_angle(position[k]);
            displacement_k   = on_wall(left_new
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
            constraints.set_inhomogeneity(dof, displacement_k[c]);
          }
        }
      }
      constraints.close();

      LA::MPI::Vector displacement
        = harmonic_extension(constraints, owned, relevant, dt);
      constraints.distribute(displacement);
      last_displacement.reinit(owned, relevant, comm);
      last_displacement = displacement;
      displacement /= dt;
      velocity_of_mesh.reinit(owned, relevant, comm);
      velocity_of_mesh = displacement;
      return move_vertices(1.);
    }



    LA::MPI::Vector
    FreeSurfaceMesh::harmonic_extension(
      const dealii::AffineConstraints<double> &constraints,
      const dealii::IndexSet                  &owned,
      const dealii::IndexSet                  &relevant,
      const double                             time_step)
    {
      const MPI_Comm comm = triangulation.get_communicator();
      // the constrained DoFs (the surface's and the wall's vertices) are
      // the same on a mesh: the matrix's pattern is built once per mesh
      if (!extension_pattern_ready)
      {
        dealii::DynamicSparsityPattern pattern(relevant);
        dealii::DoFTools::make_sparsity_pattern(dofs,
                                                pattern,
                                                constraints,
                                                false);
        dealii::SparsityTools::distribute_sparsity_pattern(pattern,
                                                           owned,
                                                           comm,
                                                           relevant);
        extension_matrix.reinit(owned, owned, pattern, comm);
        extension_pattern_ready = true;
      }
      else
        extension_matrix = 0.;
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
                                               extension_matrix,
                                               rhs);
      }
      extension_matrix.compress(dealii::VectorOperation::add);
      rhs.compress(dealii::VectorOperation::add);
      // a Laplacian on a mesh that changes at every sub-step: Jacobi CG,
      // which needs no set-up, from the last sub-step's displacement scaled
      // to this sub-step's length (the surface moves at nearly the same
      // rate); doc/scenes/drum.md has what an AMG per sub-step cost
      if (rhs.l2_norm() > 0.)
      {
        if (extension_guess.size() == displacement.size()
            && extension_guess_time_step > 0.)
        {
          displacement = extension_guess;
          displacement *= time_step / extension_guess_time_step;
        }
        LA::MPI::PreconditionJacobi jacobi;
        jacobi.initialize(extension_matrix);
        dealii::SolverControl             control(10000, 1e-12 * rhs.l2_norm());
        dealii::SolverCG<LA::MPI::Vector> cg(control);
        cg.solve(extension_matrix, displacement, rhs, jacobi);
        extension_guess           = displacement;
        extension_guess_time_step = time_step;
      }
      return displacement;
    }



    void
    FreeSurfaceMesh::undo_last_step()
    {
      move_vertices(-1.);
      last_displacement = 0.;
      velocity_of_mesh  = 0.;
    }



    void
    FreeSurfaceMesh::mesh_refined()
    {
      dofs.distribute_dofs(fe);
      extension_pattern_ready   = false;
      extension_guess_time_step = 0.;
      last_displacement.reinit(dofs.locally_owned_dofs(),
                               dealii::DoFTools::extract_locally_relevant_dofs(
                                 dofs),
                               triangulation.get_communicator());
      velocity_of_mesh.reinit(last_displacement);
    }



    double
    FreeSurfaceMesh::move_vertices(const double factor)
    {
      // every vertex this rank sees, once
      const unsigned int n = triangulation.n_vertices();
      std::vector<bool>  moved(n, false), owned_moved(n, false);
      double             largest = 0.;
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
            {factor * last_displacement(cell->vertex_dof_index(v, 0)),
             factor * last_displacement(cell->vertex_dof_index(v, 1))});
          cell->vertex(v) += delta;
          largest = std::max(largest, delta.norm());
        }
      }
      triangulation.communicate_locally_moved_vertices(owned_moved);
      return dealii::Utilities::MPI::max(largest,
                                         triangulation.get_communicator());
    }



    void
    FreeSurfaceMesh::mid_step_mapping(dealii::MappingQCache<2> &mapping,
                                      const dealii::Mapping<2> &base) const
    {
      // (MappingQCache imports the ghosts itself from an owned vector)
      LA::MPI::Vector back(dofs.locally_owned_dofs(),
                           triangulation.get_communicator());
      back = last_displacement;
      back *= -0.5;
      mapping.initialize(base, dofs, back, true);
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



    SurfaceLine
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
      const double angle = std::atan(slope);
      SurfaceLine  line{angle, 0., dealii::Point<2>(mx, my), 0., {}};
      for (unsigned int k = 0; k + 1 < all.size(); k += 2)
      {
        const double dx = all[k] - mx, dy = all[k + 1] - my;
        line.vertices.emplace_back(dx * std::cos(angle) + dy * std::sin(angle),
                                   dy * std::cos(angle) - dx * std::sin(angle));
      }
      // a vertex between two surface faces came twice
      std::sort(line.vertices.begin(), line.vertices.end());
      const double same = 1e-12 * radius;
      line.vertices.erase(std::unique(line.vertices.begin(),
                                      line.vertices.end(),
                                      [same](const auto &a, const auto &b)
                                      {
                                        return std::abs(a.first - b.first)
                                                 < same
                                               && std::abs(a.second - b.second)
                                                    < same;
                                      }),
                          line.vertices.end());
      for (const auto &[xi, eta] : line.vertices)
        line.straightness = std::max(line.straightness, std::abs(eta));
      line.half_length
        = 0.5 * (line.vertices.back().first - line.vertices.front().first);
      return line;
    }



    double
    SurfaceLine::height(const double xi) const
    {
      const auto above = std::lower_bound(vertices.begin(),
                                          vertices.end(),
                                          xi,
                                          [](const auto &v, const double x)
                                          {
                                            return v.first < x;
                                          });
      if (above == vertices.begin())
        return vertices.front().second;
      if (above == vertices.end())
        return vertices.back().second;
      const auto   below = std::prev(above);
      const double w     = (xi - below->first) / (above->first - below->first);
      return (1. - w) * below->second + w * above->second;
    }
  } // namespace flow
} // namespace grainflow
