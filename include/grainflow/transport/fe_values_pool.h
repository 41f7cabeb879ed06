#ifndef grainflow_transport_fe_values_pool_h
#define grainflow_transport_fe_values_pool_h

#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping.h>

#include <memory>
#include <vector>

namespace grainflow
{
  namespace transport
  {
    /**
     * FEValues kept for each (mapping, element, quadrature, flags) asked
     * for, so that a field evaluated at a cell's volume points and at each
     * of its faces' points, cell after cell, builds its FEValues once per
     * point set instead of at every call. Building one (the mapping's and
     * the element's tables at the points) costs far more than a reinit; the
     * flow cache asks for 1 + 2 dim point sets per cell.
     *
     * The pool holds references to the mapping and the element: both must
     * outlive it. A mapping that moves its points in place (MappingQCache,
     * MappingFEField) is read at each reinit, so the kept objects follow it.
     */
    template <int dim>
    class FEValuesPool
    {
    public:
      dealii::FEValues<dim> &
      get(const dealii::Mapping<dim>       &mapping,
          const dealii::FiniteElement<dim> &fe,
          const dealii::Quadrature<dim>    &quadrature,
          const dealii::UpdateFlags         flags)
      {
        for (Entry &entry : entries)
          if (entry.mapping == &mapping && entry.fe == &fe
              && entry.flags == flags && entry.quadrature == quadrature)
            return *entry.values;
        entries.push_back({&mapping,
                           &fe,
                           flags,
                           quadrature,
                           std::make_unique<dealii::FEValues<dim>>(mapping,
                                                                   fe,
                                                                   quadrature,
                                                                   flags)});
        return *entries.back().values;
      }

    private:
      struct Entry
      {
        const dealii::Mapping<dim>            *mapping;
        const dealii::FiniteElement<dim>      *fe;
        dealii::UpdateFlags                    flags;
        dealii::Quadrature<dim>                quadrature;
        std::unique_ptr<dealii::FEValues<dim>> values;
      };
      std::vector<Entry> entries;
    };
  } // namespace transport
} // namespace grainflow

#endif
