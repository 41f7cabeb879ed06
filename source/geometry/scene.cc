#include <deal.II/grid/grid_tools.h>

#include <grainflow/core/resource_limits.h>
#include <grainflow/flow/free_surface_mesh.h>
#include <grainflow/geometry/mesh.h>
#include <grainflow/geometry/scene.h>

namespace grainflow
{
  namespace geometry
  {
    template <int dim>
    dealii::Tensor<1, dim>
    Scene<dim>::body_force(const dealii::Point<dim> &,
                           const double bulk_density) const
    {
      return bulk_density * gravity();
    }



    template <int dim>
    std::shared_ptr<const dealii::Function<dim>>
    Scene<dim>::exact_flow_solution() const
    {
      return nullptr;
    }



    template <int dim>
    std::shared_ptr<const dealii::Function<dim>>
    Scene<dim>::initial_velocity() const
    {
      return nullptr;
    }



    template <int dim>
    std::optional<PrescribedFlow<dim>>
    Scene<dim>::prescribed_flow() const
    {
      return std::nullopt;
    }



    template <int dim>
    std::optional<SlabWindow<dim>>
    Scene<dim>::segregation_window() const
    {
      return std::nullopt;
    }



    template <int dim>
    std::optional<SlabWindow<dim>>
    Scene<dim>::segregation_window(const dealii::Point<dim> &,
                                   const double) const
    {
      return segregation_window();
    }



    template <int dim>
    std::optional<dealii::Tensor<1, dim>>
    Scene<dim>::uniform_direction() const
    {
      return std::nullopt;
    }



    template <int dim>
    std::optional<dealii::Point<dim>>
    Scene<dim>::rotation_centre() const
    {
      return std::nullopt;
    }



    template <int dim>
    std::unique_ptr<flow::FreeSurfaceMesh>
    Scene<dim>::create_mesh_motion(
      dealii::parallel::distributed::Triangulation<dim> &,
      const BoundaryNames &,
      const double) const
    {
      return nullptr;
    }



    template <int dim>
    std::vector<LineProfile<dim>>
    Scene<dim>::profiles() const
    {
      return {};
    }



    template <int dim>
    void
    declare_scene_parameters(dealii::ParameterHandler &prm)
    {
      prm.enter_subsection("Scene");
      prm.declare_entry(
        "Name",
        "inclined chute",
        dealii::Patterns::Selection(SceneRegistry<dim>::pattern()),
        "The scene to run. " + SceneRegistry<dim>::descriptions());
      prm.declare_entry("Refinement level",
                        "0",
                        dealii::Patterns::Integer(0, 20),
                        "Uniform refinement level of the scene's mesh.");
      SceneRegistry<dim>::declare_all(prm);
      prm.leave_subsection();
    }



    template <int dim>
    std::unique_ptr<Scene<dim>>
    create_scene(dealii::ParameterHandler &prm, const SceneContext &context)
    {
      prm.enter_subsection("Scene");
      auto scene = SceneRegistry<dim>::create(prm.get("Name"),
                                              "Scene/Name",
                                              prm,
                                              context);
      prm.leave_subsection();
      return scene;
    }



    template <int dim>
    void
    add_periodicity(
      dealii::parallel::distributed::Triangulation<dim> &triangulation,
      const FlowBoundaryConditions<dim>                 &conditions)
    {
      std::vector<dealii::GridTools::PeriodicFacePair<
        typename dealii::parallel::distributed::Triangulation<
          dim>::cell_iterator>>
        pairs;
      for (const auto &periodic : conditions.periodic)
        dealii::GridTools::collect_periodic_faces(triangulation,
                                                  periodic.first,
                                                  periodic.second,
                                                  periodic.direction,
                                                  pairs);
      if (!pairs.empty())
        triangulation.add_periodicity(pairs);
    }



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
      const double cell_aspect_ratio)
    {
      BoundaryNames names;
      if (mesh_file.empty())
      {
        require_mesh_fits_memory(n_cells * std::pow(2., level),
                                 "Scene/Refinement level");
        names = make_strip(height,
                           n_cells << level,
                           triangulation,
                           cell_aspect_ratio);
      }
      else
      {
        // Read into a serial mesh first so that a bad file is reported
        // before the distributed mesh is touched.
        dealii::Triangulation<dim> serial;
        names = read_gmsh_mesh(mesh_file, mesh_file_entry, serial);
        require_boundary_names(names,
                               required_names,
                               "mesh '" + mesh_file + "'",
                               mesh_file_entry);
        triangulation.copy_triangulation(serial);
      }
      require_boundary_names(names,
                             required_names,
                             "the mesh",
                             mesh_file_entry);
      add_periodicity(triangulation, conditions(names));
      if (!mesh_file.empty())
      {
        require_mesh_fits_memory(triangulation.n_global_active_cells()
                                   * std::pow(2., dim * level),
                                 "Scene/Refinement level");
        triangulation.refine_global(level);
      }
      return names;
    }



    template <int dim>
    typename FlowBoundaryConditions<dim>::Velocity
    no_slip(const dealii::types::boundary_id boundary,
            const std::vector<bool>         &components)
    {
      return {boundary,
              std::make_shared<dealii::Functions::ZeroFunction<dim>>(dim),
              components.empty() ? std::vector<bool>(dim, true) : components};
    }



    template class Scene<2>;
    template void
    declare_scene_parameters<2>(dealii::ParameterHandler &);
    template std::unique_ptr<Scene<2>>
    create_scene<2>(dealii::ParameterHandler &, const SceneContext &);
    template void
    add_periodicity<2>(dealii::parallel::distributed::Triangulation<2> &,
                       const FlowBoundaryConditions<2> &);
    template BoundaryNames
    create_periodic_strip_mesh<2>(
      dealii::parallel::distributed::Triangulation<2> &,
      const double,
      const unsigned int,
      const unsigned int,
      const std::string &,
      const std::string &,
      const std::vector<std::string> &,
      const std::function<FlowBoundaryConditions<2>(const BoundaryNames &)> &,
      const double);
    template FlowBoundaryConditions<2>::Velocity
    no_slip<2>(const dealii::types::boundary_id, const std::vector<bool> &);
  } // namespace geometry
} // namespace grainflow
