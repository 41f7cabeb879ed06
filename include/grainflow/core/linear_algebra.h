#ifndef grainflow_core_linear_algebra_h
#define grainflow_core_linear_algebra_h

#include <deal.II/lac/generic_linear_algebra.h>

#if defined(GRAINFLOW_USE_PETSC)
#  include <deal.II/lac/petsc_precondition.h>
#else
#  include <deal.II/lac/trilinos_precondition.h>
#endif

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

    // ILU(0); PETSc has no parallel ILU, so there it is block Jacobi with
    // ILU(0) on each rank's block (the same on one rank).
#if defined(GRAINFLOW_USE_PETSC)
    using PreconditionIncompleteLU
      = dealii::PETScWrappers::PreconditionBlockJacobi;
#else
    using PreconditionIncompleteLU = dealii::TrilinosWrappers::PreconditionILU;
#endif
  } // namespace LA
} // namespace grainflow

#endif
