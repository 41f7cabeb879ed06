#ifndef grainflow_transport_block_adder_h
#define grainflow_transport_block_adder_h

#include <deal.II/base/types.h>
#include <deal.II/lac/full_matrix.h>

#include <grainflow/core/linear_algebra.h>

#include <cstddef>
#include <vector>

namespace grainflow
{
  namespace transport
  {
    /**
     * Adds the cell and face blocks of a DG assembly to a Trilinos matrix
     * by their positions in its values. SparseMatrix::add looks every
     * entry's row and column up in Epetra's maps and searches the row for
     * it; a DG assembly adds the same blocks in the same order every time,
     * so the positions are found on the first assembly after the matrix was
     * (re)initialised and reused after that. A block whose indices differ
     * from the recorded ones (another mesh, another order) is recorded
     * again from there. Rows another rank owns (a face to a ghost cell) go
     * through SparseMatrix::add and compress(add), as before. Trilinos
     * builds only: with PETSc every block goes through add().
     */
    class BlockAdder
    {
    public:
      /// The next add() is the assembly's first block of `matrix`, which
      /// has been zeroed.
      void
      start(LA::MPI::SparseMatrix &matrix);

      /// matrix(indices, indices) += block
      void
      add(const std::vector<dealii::types::global_dof_index> &indices,
          const dealii::FullMatrix<double>                   &block);

    private:
      /// true if the next block was recorded with these indices
      bool
      is_recorded(
        const std::vector<dealii::types::global_dof_index> &indices) const;
      /// finds the positions of the next block, and forgets the blocks
      /// recorded after it
      void
      record(const std::vector<dealii::types::global_dof_index> &indices);

      LA::MPI::SparseMatrix *matrix = nullptr;
      /// the matrix's values, and what identifies its storage: when either
      /// changes, the positions are found again
      double     *values      = nullptr;
      const void *storage     = nullptr;
      const int  *row_offsets = nullptr;
      const int  *row_columns = nullptr;
      std::size_t n_blocks    = 0;
      /// per recorded block: where its indices and positions start
      std::vector<std::size_t>                     index_start;
      std::vector<std::size_t>                     position_start;
      std::vector<dealii::types::global_dof_index> indices;
      /// offset of each entry in the values, row by row; -1: a row of
      /// another rank
      std::vector<long> positions;
    };
  } // namespace transport
} // namespace grainflow

#endif
