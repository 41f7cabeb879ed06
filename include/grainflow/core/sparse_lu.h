#ifndef grainflow_core_sparse_lu_h
#define grainflow_core_sparse_lu_h

#include <grainflow/core/linear_algebra.h>

#include <memory>
#include <string>

#if !defined(GRAINFLOW_USE_PETSC)
class Amesos_BaseSolver;
class Epetra_LinearProblem;

namespace grainflow
{
  /**
   * A sparse LU (Trilinos Amesos) that keeps its symbolic factorisation
   * (ordering and fill pattern) while the matrix keeps its sparsity
   * pattern: factorise() redoes only the numeric factorisation.
   * deal.II's TrilinosWrappers::SolverDirect redoes both at every
   * initialize().
   */
  class SparseLU
  {
  public:
    /// `solver`: an Amesos solver name (Amesos_Klu, Amesos_Mumps)
    explicit SparseLU(const std::string &solver = "Amesos_Klu");
    ~SparseLU();

    /// the numeric factors of `matrix`; the symbolic ones are kept from
    /// the last call if it was the same matrix object and reset() was not
    /// called since
    void
    factorise(const LA::MPI::SparseMatrix &matrix);
    /// x = A^{-1} b with the last factors
    void
    solve(LA::MPI::Vector &x, const LA::MPI::Vector &b) const;
    /// the same as a preconditioner (the factors of an earlier matrix
    /// precondition a Krylov solver on a later one)
    void
    vmult(LA::MPI::Vector &x, const LA::MPI::Vector &b) const;
    /// the matrix's pattern changed: the next factorise() starts afresh
    void
    reset();
    bool
    factorised() const;

  private:
    std::string                           solver_name;
    const LA::MPI::SparseMatrix          *matrix = nullptr;
    std::unique_ptr<Epetra_LinearProblem> problem;
    std::unique_ptr<Amesos_BaseSolver>    solver;
    bool                                  have_factors = false;
  };
} // namespace grainflow
#endif

#endif
