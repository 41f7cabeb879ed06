#ifndef grainflow_geometry_boundary_conditions_h
#define grainflow_geometry_boundary_conditions_h

#include <deal.II/base/function.h>
#include <deal.II/base/types.h>

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace grainflow
{
  namespace geometry
  {
    /// Boundary name (gmsh physical name or generator name) -> boundary id.
    using BoundaryNames = std::map<std::string, dealii::types::boundary_id>;

    /**
     * The flow boundary conditions a scene asks for, in the form the flow
     * solver applies them. A scene maps each named boundary to its role
     * (no-slip or moving wall, Coulomb wall, free surface, confining wall,
     * periodic pair;
     * PHYSICS.md R8) by filling these lists.
     */
    template <int dim>
    struct FlowBoundaryConditions
    {
      /// Velocity prescribed on some components (no-slip, moving wall, the
      /// tangential part of a confining wall).
      struct Velocity
      {
        dealii::types::boundary_id                   boundary;
        std::shared_ptr<const dealii::Function<dim>> velocity; // dim components
        std::vector<bool>                            components;
      };

      /// Prescribed traction sigma n as a function of the point and the
      /// outward normal: -p_w n for a confining pressure; a traction-free
      /// surface needs no entry.
      struct Traction
      {
        dealii::types::boundary_id boundary;
        std::function<dealii::Tensor<1, dim>(const dealii::Point<dim> &,
                                             const dealii::Tensor<1, dim> &)>
          traction;
      };

      /**
       * A wall the grains slide along under Coulomb friction (PHYSICS.md
       * R8): no flow through it, u . n = U_w . n, and the tangential
       * traction -mu_w p s / sqrt(|s|^2 + s_0^2) against the slip s = (I -
       * n n)(u - U_w), which is the Coulomb law |sigma_t| = mu_w p with the
       * slip's direction once |s| >> s_0, and a stiff viscous slip below
       * (a stuck wall creeps at about s_0 times the friction it needs over
       * the friction it has).
       */
      struct FrictionWall
      {
        dealii::types::boundary_id                   boundary;
        std::shared_ptr<const dealii::Function<dim>> velocity; // U_w
        double                                       friction; // mu_w
        double slip_regularisation;                            // s_0, m/s
      };

      struct PeriodicPair
      {
        dealii::types::boundary_id first;
        dealii::types::boundary_id second;
        unsigned int               direction;
      };

      std::vector<Velocity>     velocity;
      std::vector<Traction>     traction;
      std::vector<FrictionWall> friction_wall;
      std::vector<PeriodicPair> periodic;
      /// traction-free boundaries that move with the material (ALE): the
      /// flow solver stabilises them (Kaus et al. 2010)
      std::vector<dealii::types::boundary_id> free_surface;
    };

    /**
     * Throw an InputError naming `entry` (the mesh-file entry) unless every
     * name in `required` is a boundary of the mesh.
     */
    void
    require_boundary_names(const BoundaryNames            &names,
                           const std::vector<std::string> &required,
                           const std::string              &mesh_description,
                           const std::string              &entry);
  } // namespace geometry
} // namespace grainflow

#endif
