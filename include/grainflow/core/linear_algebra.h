#ifndef grainflow_core_linear_algebra_h
#define grainflow_core_linear_algebra_h

#include <deal.II/lac/generic_linear_algebra.h>

// The linear-algebra switch of step-40/55: Trilinos by default, PETSc when
// the project is configured with -DGRAINFLOW_LINEAR_ALGEBRA=PETSc.
namespace grainflow
{
  namespace LA
  {
#if defined(GRAINFLOW_USE_PETSC)
    using namespace dealii::LinearAlgebraPETSc;
#else
    using namespace dealii::LinearAlgebraTrilinos;
#endif
  } // namespace LA
} // namespace grainflow

#endif
