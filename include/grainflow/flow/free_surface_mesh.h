#ifndef grainflow_flow_free_surface_mesh_h
#define grainflow_flow_free_surface_mesh_h

#include <deal.II/base/function.h>
#include <deal.II/base/point.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/types.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/lac/affine_constraints.h>

#include <grainflow/core/linear_algebra.h>

#include <functional>
#include <utility>
#include <vector>

namespace grainflow
{
  namespace flow
  {
    /// A straight fit to a free surface.
    struct SurfaceLine
    {
      /// to the x axis [rad]
      double angle;
      /// the largest distance of a surface vertex from the line [m]
      double straightness;
      /// the mean of the surface vertices
      dealii::Point<2> centre;
      /// half the extent of the vertices along the line [m]
      double half_length;
      /// the surface itself: its vertices as (xi, eta), xi along the line
      /// from the centre (uphill positive), eta the height above the line,
      /// sorted by xi
      std::vector<std::pair<double, double>> vertices;

      /// the height of the surface above the line at xi [m]: the surface
      /// faces are straight (the ALE mesh's interior manifold is flat), so
      /// linear interpolation between the vertices is exact; constant
      /// beyond the contact points
      double
      height(const double xi) const;
    };

    /**
     * The moving mesh of a drum's granular region under its free surface
     * (ALE): the surface moves with the material, the mesh inside
     * follows by a harmonic extension.
     *
     * One step of length dt with the velocity u at the start of the step:
     *  - a surface vertex moves along the surface's vertex normal n by
     *    dt (u . n): the kinematic condition (the tangential motion of a
     *    surface point is free in ALE, and leaving it out keeps the vertices
     *    evenly spaced); a uniform shift of all surface vertices makes the
     *    area swept dt times the flux of u through the surface (exact
     *    quadrature of the Q2 velocity; zero for a divergence-free one),
     *    which the vertex values alone miss at second order;
     *  - the surface's advection along itself is upwinded (first order,
     *    `upwinding` times kappa = |u . t| L / 2 of diffusion of its shape
     *    per face of length L), which damps the grid-scale waves the central
     *    form lets a fast surface layer grow;
     *  - a contact point (surface meets wall) slides along the wall by the
     *    arc whose displacement normal to the surface is extrapolated
     *    linearly from the two surface vertices next to it (the contact
     *    point is not a material point: at a no-slip wall the grains there
     *    turn with the drum and would drag it round);
     *  - each end region of the surface keeps its mass: the vertices within
     *    `end_reach` of a contact point move by c w more (w the hat that is
     *    1 at the contact point), c such that int w (displacement - dt u .
     *    n) = 0; the vertex values of u . n miss the flux where the layer
     *    meets the wall, and without this the steady shape was one condition
     *    short at each end (its angle depended on the start);
     *  - the wall vertices between the two contact points are redistributed
     *    along the arc by the affine map of their polar angle that carries
     *    the old contact angles to the new ones, so they stay on the circle
     *    and keep their spacing;
     *  - the interior vertices move by the harmonic extension of these
     *    boundary displacements (Q1 per component, -div grad = 0, CG with
     *    AMG), which keeps the cells valid for moderate steps.
     * The triangulation's vertices are moved in place (the interior
     * manifold is made flat, the wall keeps its polar manifold), so every
     * solver on it sees the moved mesh.
     */
    class FreeSurfaceMesh
    {
    public:
      FreeSurfaceMesh(dealii::parallel::distributed::Triangulation<2> &tria,
                      const dealii::types::boundary_id                 surface,
                      const dealii::types::boundary_id                 wall,
                      const dealii::Point<2>                          &centre,
                      const double                                     radius,
                      const double upwinding = 1.);

      /// the kinematic condition with velocity u over `time_step`, in
      /// `substeps` equal explicit steps (each stable up to the Courant
      /// number 1 below) with u held; the mesh velocity and undo_last_step()
      /// refer to the whole of it. Returns the largest vertex displacement
      /// of a sub-step.
      double
      advance(const dealii::Function<2> &velocity,
              const double               time_step,
              const unsigned int         substeps = 1);
      /// the same with the velocity of a finite-element field: components
      /// 0 and 1 of `solution` (ghosted) on `flow_dofs`, at the vertices
      /// (the values of the nodes, which move with the mesh)
      double
      advance(const dealii::DoFHandler<2> &flow_dofs,
              const LA::MPI::BlockVector  &solution,
              const double                 time_step,
              const unsigned int           substeps = 1);

      /**
       * The largest |u . t| / L over the surface faces [1/s], u the
       * velocity of the finite-element field (as in advance()), u . t its
       * mean over a face of length L. The step's upwinding is an explicit
       * diffusion of kappa = |u . t| L / 2, stable for dt kappa / L^2 <= 1/2:
       * advance() is stable for Courant numbers dt |u . t| / L up to 1, and
       * beyond it the surface grows grid-scale waves (on the finest D1 mesh
       * at 0.01 s steps, doc/scenes/drum.md).
       */
      double
      surface_advection_rate(const dealii::DoFHandler<2> &flow_dofs,
                             const LA::MPI::BlockVector  &solution) const;
      /// the same with the velocity of a function
      double
      surface_advection_rate(const dealii::Function<2> &velocity) const;

      /// move the vertices back to where they were before the last advance
      /// (a rejected time step); the mesh velocity becomes zero
      void
      undo_last_step();

      /**
       * The triangulation has been refined (mesh sequencing): the new
       * vertices were placed by the manifolds on the moved mesh (the flat
       * interior, the wall's circle), so the refined mesh is the moved one
       * with its cells split; the displacement field is redistributed, and
       * the mesh is at rest until the next advance(). Meant for a
       * triangulation without automatic repartitioning: a cell that moved
       * to another rank would be rebuilt from the coarse mesh's unmoved
       * vertices (a uniform refinement of a balanced mesh keeps the
       * partition anyway: RefinedMeshIsTheMovedMesh passes on 2 ranks with
       * automatic repartitioning too).
       */
      void
      mesh_refined();

      /// the Q1 field of the mesh's displacements and its last step's
      /// displacement divided by the step: the mesh velocity w of the ALE
      /// convective term (u - w) . grad u (ghosted)
      const dealii::DoFHandler<2> &
      dof_handler() const
      {
        return dofs;
      }
      const LA::MPI::Vector &
      mesh_velocity() const
      {
        return velocity_of_mesh;
      }

      /**
       * Set `mapping` (a cache of `base`'s support points) to the mesh at
       * the middle of the last step: every support point moved back by half
       * the step's displacement. An ALE transport step taken there has each
       * cell's volume change over the step equal to the integral of div w
       * (the discrete geometric conservation law): on the new mesh the
       * wall's chords have turned by half the step's rotation, so w . n
       * (the secant's) leaks through the wall at first order.
       */
      void
      mid_step_mapping(dealii::MappingQCache<2> &mapping,
                       const dealii::Mapping<2> &base) const;

      /// the boundary that moves with the grains
      dealii::types::boundary_id
      surface_boundary() const
      {
        return surface;
      }
      /// the circular wall the surface meets at its two ends
      const dealii::Point<2> &
      wall_centre() const
      {
        return centre;
      }
      double
      wall_radius() const
      {
        return radius;
      }

      /// the area of the mesh (MappingQ2: the wall's curvature counts)
      double
      area() const;

      /// the least-squares line through the surface vertices
      SurfaceLine
      surface_line() const;

    private:
      /// u at the quadrature points `points` of face f of a cell (any cell
      /// this rank sees)
      using SurfaceVelocity = std::function<
        void(const dealii::Triangulation<2>::active_cell_iterator &cell,
             const unsigned int                                    f,
             const std::vector<dealii::Point<2>>                  &points,
             std::vector<dealii::Tensor<1, 2>>                    &u)>;

      /// what to do with each surface face: the cell, the face's number,
      /// FEFaceValues on it (points, normals, JxW) and u at its points
      using SurfaceFaceVisitor = std::function<
        void(const dealii::Triangulation<2>::active_cell_iterator &cell,
             const unsigned int                                    f,
             const dealii::FEFaceValues<2>                        &values,
             const std::vector<dealii::Tensor<1, 2>>              &u)>;

      /// components 0 and 1 of `solution` (ghosted) on `flow_dofs`, or
      /// the values of a function
      SurfaceVelocity
      finite_element_velocity(const dealii::DoFHandler<2> &flow_dofs,
                              const LA::MPI::BlockVector  &solution) const;
      static SurfaceVelocity
      function_velocity(const dealii::Function<2> &velocity);
      /// the largest |u . t| / L with u from `surface_velocity`
      double
      surface_advection_rate(const SurfaceVelocity &surface_velocity) const;

      /// visit every surface face of the cells this rank sees (owned and
      /// ghost) with the velocity there
      void
      for_each_surface_face(const SurfaceVelocity    &surface_velocity,
                            const SurfaceFaceVisitor &visit) const;

      /// the sub-steps, and one of them, with the velocity on the surface
      /// faces
      double
      advance(const SurfaceVelocity &surface_velocity,
              const double           time_step,
              const unsigned int     substeps);
      double
      single_step(const SurfaceVelocity &surface_velocity,
                  const double           time_step);
      /// the displacement of every vertex: the Laplace equation on the
      /// current mesh with the boundary vertices' displacements as
      /// (inhomogeneous) constraints
      LA::MPI::Vector
      harmonic_extension(const dealii::AffineConstraints<double> &constraints,
                         const dealii::IndexSet                  &owned,
                         const dealii::IndexSet                  &relevant,
                         const double                             time_step);
      /// the net flux of u through the surface at the start of advance()'s
      /// step, which its sub-steps sweep (NaN: not yet taken)
      double held_flux = 0.;

      /// move every vertex by factor times last_displacement; returns the
      /// largest move
      double
      move_vertices(const double factor);

      /// the polar angle of x about the centre, from the bottom of the drum
      /// (0) towards +x: x = centre + R (sin psi, -cos psi)
      double
      polar_angle(const dealii::Point<2> &x) const;
      dealii::Point<2>
      on_wall(const double psi) const;

      dealii::parallel::distributed::Triangulation<2> &triangulation;
      const dealii::types::boundary_id                 surface, wall;
      const dealii::Point<2>                           centre;
      const double                                     radius;
      /// the fraction of first-order upwinding of the surface's advection
      const double upwinding;
      /// the reach l of the mass balance of each end region of the surface
      /// (a quarter of the radius: about the flowing layer's depth, where
      /// the wall's shear reaches the surface)
      const double end_reach;
      /// the vertex displacement of a step, Q1 per component
      const dealii::FESystem<2> fe;
      /// Gauss-Lobatto points on a surface face (the vertices and the
      /// middle: the flux of a Q2 velocity through the face exactly)
      const dealii::QGaussLobatto<1> face_quadrature;
      dealii::DoFHandler<2>          dofs;
      /// the harmonic extension's matrix (its pattern built once per mesh)
      LA::MPI::SparseMatrix extension_matrix;
      bool                  extension_pattern_ready = false;
      /// the last sub-step's extension and its length, CG's first guess
      LA::MPI::Vector extension_guess;
      double          extension_guess_time_step = 0.;
      /// the last step's vertex displacements and their rate (ghosted)
      LA::MPI::Vector last_displacement;
      LA::MPI::Vector velocity_of_mesh;
    };
  } // namespace flow
} // namespace grainflow

#endif
