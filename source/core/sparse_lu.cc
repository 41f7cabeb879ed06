#include <grainflow/core/sparse_lu.h>

#if !defined(GRAINFLOW_USE_PETSC)
#  include <deal.II/base/exceptions.h>

#  include <Amesos.h>
#  include <Amesos_BaseSolver.h>
#  include <Epetra_LinearProblem.h>

namespace grainflow
{
  SparseLU::SparseLU(const std::string &solver)
      : solver_name(solver)
  {
  }



  SparseLU::~SparseLU() = default;



  void
  SparseLU::reset()
  {
    solver.reset();
    problem.reset();
    matrix       = nullptr;
    have_factors = false;
  }



  bool
  SparseLU::factorised() const
  {
    return have_factors;
  }



  void
  SparseLU::factorise(const LA::MPI::SparseMatrix &A)
  {
    using namespace dealii;
    if (matrix != &A)
      reset();
    if (!solver)
    {
      matrix  = &A;
      problem = std::make_unique<Epetra_LinearProblem>();
      problem->SetOperator(
        const_cast<Epetra_CrsMatrix *>(&A.trilinos_matrix()));
      Amesos factory;
      AssertThrow(factory.Query(solver_name.c_str()),
                  ExcMessage("Trilinos has no " + solver_name));
      solver.reset(factory.Create(solver_name.c_str(), *problem));
      AssertThrow(solver->SymbolicFactorization() == 0,
                  ExcMessage(solver_name + ": symbolic factorisation failed"));
    }
    have_factors = false;
    AssertThrow(solver->NumericFactorization() == 0,
                ExcMessage(solver_name + ": numeric factorisation failed"));
    have_factors = true;
  }



  void
  SparseLU::vmult(LA::MPI::Vector &x, const LA::MPI::Vector &b) const
  {
    solve(x, b);
  }



  void
  SparseLU::solve(LA::MPI::Vector &x, const LA::MPI::Vector &b) const
  {
    using namespace dealii;
    Assert(have_factors, ExcMessage("SparseLU::solve() before factorise()"));
    problem->SetLHS(&x.trilinos_vector());
    problem->SetRHS(const_cast<Epetra_MultiVector *>(
      static_cast<const Epetra_MultiVector *>(&b.trilinos_vector())));
    AssertThrow(solver->Solve() == 0,
                ExcMessage(solver_name + ": solve failed"));
  }
} // namespace grainflow
#endif
