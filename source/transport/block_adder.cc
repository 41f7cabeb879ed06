#include <grainflow/transport/block_adder.h>

#if !defined(GRAINFLOW_USE_PETSC)
#  include <deal.II/lac/trilinos_index_access.h>

#  include <Epetra_CrsMatrix.h>
#  include <Epetra_Map.h>
#endif

#include <algorithm>

namespace grainflow
{
  namespace transport
  {
    void
    BlockAdder::start(LA::MPI::SparseMatrix &target)
    {
      matrix   = &target;
      n_blocks = 0;
#if !defined(GRAINFLOW_USE_PETSC)
      // the CSR arrays of the local rows (deal.II fills its matrices with
      // optimised storage); another storage forgets the positions
      int      *offsets = nullptr, *columns = nullptr;
      double   *data  = nullptr;
      const int error = const_cast<Epetra_CrsMatrix &>(target.trilinos_matrix())
                          .ExtractCrsDataPointers(offsets, columns, data);
      if (error != 0)
        data = nullptr;
      if (data != values || &target.trilinos_matrix() != storage)
      {
        index_start.clear();
        position_start.clear();
        indices.clear();
        positions.clear();
      }
      values      = data;
      storage     = &target.trilinos_matrix();
      row_offsets = offsets;
      row_columns = columns;
#endif
    }



    bool
    BlockAdder::is_recorded(
      const std::vector<dealii::types::global_dof_index> &block_indices) const
    {
      if (n_blocks >= index_start.size())
        return false;
      const std::size_t end = n_blocks + 1 < index_start.size()
                                ? index_start[n_blocks + 1]
                                : indices.size();
      return end - index_start[n_blocks] == block_indices.size()
             && std::equal(block_indices.begin(),
                           block_indices.end(),
                           indices.begin() + index_start[n_blocks]);
    }



    void
    BlockAdder::record(
      const std::vector<dealii::types::global_dof_index> &block_indices)
    {
#if !defined(GRAINFLOW_USE_PETSC)
      // this block and every one after it are found again
      if (n_blocks < index_start.size())
      {
        indices.resize(index_start[n_blocks]);
        positions.resize(position_start[n_blocks]);
        index_start.resize(n_blocks);
        position_start.resize(n_blocks);
      }
      index_start.push_back(indices.size());
      position_start.push_back(positions.size());
      indices.insert(indices.end(), block_indices.begin(), block_indices.end());
      using IndexType              = dealii::TrilinosWrappers::types::int_type;
      const Epetra_CrsMatrix &crs  = matrix->trilinos_matrix();
      const unsigned int      n    = block_indices.size();
      const std::size_t       row0 = positions.size();
      positions.resize(row0 + n * n, -1);
      for (unsigned int i = 0; i < n; ++i)
      {
        const int row
          = crs.RowMap().LID(static_cast<IndexType>(block_indices[i]));
        if (row < 0)
          continue; // another rank's row: add() takes it
        const int *begin = row_columns + row_offsets[row];
        const int *end   = row_columns + row_offsets[row + 1];
        bool       found = true;
        for (unsigned int j = 0; j < n && found; ++j)
        {
          const int column
            = crs.ColMap().LID(static_cast<IndexType>(block_indices[j]));
          const int *where            = std::find(begin, end, column);
          found                       = column >= 0 && where != end;
          positions[row0 + i * n + j] = where - row_columns;
        }
        if (!found)
          positions[row0 + i * n] = -1;
      }
#else
      (void)block_indices;
#endif
    }



    void
    BlockAdder::add(
      const std::vector<dealii::types::global_dof_index> &block_indices,
      const dealii::FullMatrix<double>                   &block)
    {
      if (values == nullptr)
      {
        matrix->add(block_indices, block);
        return;
      }
      if (!is_recorded(block_indices))
        record(block_indices);
      const unsigned int n = block_indices.size();
      const long        *p = &positions[position_start[n_blocks]];
      for (unsigned int i = 0; i < n; ++i)
        if (p[i * n] < 0)
          matrix->add(block_indices[i],
                      n,
                      block_indices.data(),
                      &block(i, 0),
                      false,
                      false);
        else
          for (unsigned int j = 0; j < n; ++j)
            values[p[i * n + j]] += block(i, j);
      ++n_blocks;
    }
  } // namespace transport
} // namespace grainflow
