#ifndef grainflow_geometry_scene_h
#define grainflow_geometry_scene_h

#include <deal.II/base/function.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/distributed/tria.h>

#include <grainflow/core/registry.h>
#include <grainflow/core/slab_window.h>
#include <grainflow/geometry/boundary_conditions.h>
#include <grainflow/rheology/mixture.h>
#include <grainflow/rheology/viscosity.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace grainflow
{
  namespace flow
  {
    class FreeSurfaceMesh;
  }

  namespace geometry
  {
    /// A straight line along which the simulator writes a CSV profile.
    template <int dim>
    struct LineProfile
    {
      std::string        name;
      dealii::Point<dim> start;
      dealii::Point<dim> end;
      unsigned int       n_points;
    };

    /**
     * A flow that a scene prescribes instead of solving (kinematic models):
     * the velocity u = (d psi/dy, -d psi/dx) of a stream function psi that is
     * zero on every wall and free surface, and the pressure (with its
     * gradient) that the closures read.
     */
    template <int dim>
    struct PrescribedFlow
    {
      std::shared_ptr<const dealii::Function<dim>> stream_function;
      std::shared_ptr<const dealii::Function<dim>> pressure;
    };


    /// What a scene may read when it is built.
    struct SceneContext
    {
      const rheology::Mixture          &mixture;
      const rheology::MixtureViscosity &viscosity;
      double                            gravity;
    };

    /**
     * A scene: the domain and its mesh, the role of each boundary, the body
     * force, and (where one exists) the exact solution to measure against.
     * Scenes are registered by name (SceneRegistry) with their own parameter
     * subsection inside "Scene".
     */
    template <int dim>
    class Scene
    {
    public:
      virtual ~Scene() = default;

      /// Build the mesh at the given refinement level (periodicity is set up
      /// before refinement) and return its boundary names. Throws InputError
      /// for unsuitable meshes.
      virtual BoundaryNames
      create_mesh(
        dealii::parallel::distributed::Triangulation<dim> &triangulation,
        const unsigned int refinement_level) const = 0;

      virtual FlowBoundaryConditions<dim>
      flow_boundary_conditions(const BoundaryNames &names) const = 0;

      /// Gravity vector g (points down).
      virtual dealii::Tensor<1, dim>
      gravity() const = 0;

      /// Body force per volume; rho_b g unless the scene says otherwise.
      virtual dealii::Tensor<1, dim>
      body_force(const dealii::Point<dim> &point,
                 const double              bulk_density) const;

      /// Exact (u, p) with dim + 1 components, or nullptr.
      virtual std::shared_ptr<const dealii::Function<dim>>
      exact_flow_solution() const;

      /// The velocity a transient flow starts from (dim components), or
      /// nullptr (the default): rest.
      virtual std::shared_ptr<const dealii::Function<dim>>
      initial_velocity() const;

      /// The prescribed flow of a kinematic mode; none (the default): the
      /// flow is solved.
      virtual std::optional<PrescribedFlow<dim>>
      prescribed_flow() const;

      /// Where S(t) is sampled; none (the default): slabs across y over the
      /// whole mesh.
      virtual std::optional<SlabWindow<dim>>
      segregation_window() const;
      /// Where S(t) is sampled once a free surface lies along the line
      /// through `surface_point` at `surface_angle` [rad] to the x axis; by
      /// default where it is sampled on the fixed mesh.
      virtual std::optional<SlabWindow<dim>>
      segregation_window(const dealii::Point<dim> &surface_point,
                         const double              surface_angle) const;

      /// A direction in which neither the flow nor any field varies (the
      /// periodic strip of a fully developed chute), for the transport to
      /// leave the flow along it out of its step (TransverseFlowField);
      /// none by default.
      virtual std::optional<dealii::Tensor<1, dim>>
      uniform_direction() const;
      /// The axis of a rotating scene, about which the radial moments of the
      /// species are reported; none by default.
      virtual std::optional<dealii::Point<dim>>
      rotation_centre() const;

      /// The mesh motion of a free surface that moves with the grains
      /// (ALE), on the mesh of create_mesh() with its boundary `names`;
      /// `upwinding` is the surface advection's fraction of first-order
      /// upwinding (Flow solver/Free surface upwinding). Null (the
      /// default): the mesh is fixed.
      virtual std::unique_ptr<flow::FreeSurfaceMesh>
      create_mesh_motion(
        dealii::parallel::distributed::Triangulation<dim> &triangulation,
        const BoundaryNames                               &names,
        const double                                       upwinding) const;

      /// Lines along which profiles are written.
      virtual std::vector<LineProfile<dim>>
      profiles() const;

      /// One line for the log.
      virtual std::string
      description() const = 0;
    };

    template <int dim>
    using SceneRegistry = Registry<Scene<dim>, const SceneContext &>;

    /**
     * Declare subsection "Scene": the selector and every registered scene's
     * own subsection.
     */
    template <int dim>
    void
    declare_scene_parameters(dealii::ParameterHandler &prm);

    /// Build the scene chosen in subsection "Scene".
    template <int dim>
    std::unique_ptr<Scene<dim>>
    create_scene(dealii::ParameterHandler &prm, const SceneContext &context);

    /**
     * Identify the periodic boundary pairs of `conditions` on the coarse
     * mesh, before any refinement.
     */
    template <int dim>
    void
    add_periodicity(
      dealii::parallel::distributed::Triangulation<dim> &triangulation,
      const FlowBoundaryConditions<dim>                 &conditions);

    /**
     * A strip or a gmsh mesh for a scene that is uniform along x: builds the
     * built-in strip (one square cell wide, n_cells * 2^level cells across)
     * when `mesh_file` is empty, otherwise reads the file and refines it
     * globally `level` times; then checks the boundary names and sets up
     * periodicity. Returns the boundary names.
     */
    template <int dim>
    BoundaryNames
    create_periodic_strip_mesh(
      dealii::parallel::distributed::Triangulation<dim> &triangulation,
      const double                                       height,
      const unsigned int                                 n_cells,
      const unsigned int                                 level,
      const std::string                                 &mesh_file,
      const std::string                                 &mesh_file_entry,
      const std::vector<std::string>                    &required_names,
      const std::function<FlowBoundaryConditions<dim>(const BoundaryNames &)>
                  &conditions,
      const double cell_aspect_ratio = 1.);

    /// The function "velocity on these components is zero".
    template <int dim>
    typename FlowBoundaryConditions<dim>::Velocity
    no_slip(const dealii::types::boundary_id boundary,
            const std::vector<bool>         &components = {});
  } // namespace geometry
} // namespace grainflow

#endif
