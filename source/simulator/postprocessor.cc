#include <deal.II/base/mpi.h>

#include <grainflow/simulator/postprocessor.h>

#include <limits>

namespace grainflow
{
  namespace simulator
  {
    template <int dim>
    std::string
    Postprocessor<dim>::not_applicable(const RunState<dim> &) const
    {
      return "";
    }



    template <int dim>
    void
    Postprocessor<dim>::start(RunState<dim> &)
    {
    }



    template <int dim>
    std::string
    Postprocessor<dim>::flow_step(RunState<dim> &)
    {
      return "";
    }



    template <int dim>
    void
    Postprocessor<dim>::transport_step(RunState<dim> &)
    {
    }



    template <int dim>
    void
    Postprocessor<dim>::concentration_updated(RunState<dim> &)
    {
    }



    template <int dim>
    void
    Postprocessor<dim>::mesh_stage(RunState<dim> &)
    {
    }



    template <int dim>
    void
    Postprocessor<dim>::finish(RunState<dim> &)
    {
    }



    template <int dim>
    void
    Postprocessor<dim>::failure(RunState<dim> &)
    {
    }



    template <int dim>
    std::string
    all_postprocessors()
    {
      std::string list = PostprocessorRegistry<dim>::pattern();
      for (std::size_t at = list.find('|'); at != std::string::npos;
           at             = list.find('|', at))
        list.replace(at, 1, ", ");
      return list;
    }



    template <int dim>
    std::pair<double, double>
    coordinate_range(
      const dealii::parallel::distributed::Triangulation<dim> &triangulation,
      const unsigned int                                       axis)
    {
      double lower = std::numeric_limits<double>::max(), upper = -lower;
      for (const auto &cell : triangulation.active_cell_iterators())
        if (cell->is_locally_owned())
          for (const unsigned int v : cell->vertex_indices())
          {
            lower = std::min(lower, cell->vertex(v)[axis]);
            upper = std::max(upper, cell->vertex(v)[axis]);
          }
      const MPI_Comm communicator = triangulation.get_communicator();
      return {dealii::Utilities::MPI::min(lower, communicator),
              dealii::Utilities::MPI::max(upper, communicator)};
    }



    template class Postprocessor<2>;
    template std::string
    all_postprocessors<2>();
    template std::pair<double, double>
    coordinate_range(const dealii::parallel::distributed::Triangulation<2> &,
                     const unsigned int);
  } // namespace simulator
} // namespace grainflow
