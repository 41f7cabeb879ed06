// Work-precision of the transport solver on the prescribed-flow cases T1
// (Pe 20, 100) and T2 of VALIDATION.md: error, steps, DoFs and wall time per
// resolution and degree, one CSV row per run on stdout, for
// scripts/benchmark_transport.py.
#include <deal.II/base/mpi.h>
#include <deal.II/base/timer.h>

#include "common/prescribed_flow_cases.h"

#include <iomanip>
#include <iostream>

int
main(int argc, char **argv)
{
  using namespace grainflow::testing;
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  std::cout << std::setprecision(4)
            << "case,degree,cells,dofs,steps,wall,error,error_kind\n";
  for (const unsigned int degree : {1u, 2u})
  {
    // T1 at phi_0 = 0.5; Pe 100 has a layer of width h/100
    for (const double Pe : {20., 100.})
      for (const unsigned int n : {16u, 32u, 64u, 128u, 256u})
      {
        dealii::Timer timer;
        const auto    r = run_t1(Pe, 0.5, n, degree);
        std::cout << "T1 Pe " << Pe << ',' << degree << ',' << n << ','
                  << n * (degree + 1) * (degree + 1) << ',' << r.steps << ','
                  << timer.wall_time() << ',' << r.l2_error << ",L2\n"
                  << std::flush;
      }
    // T2 at phi_0 = 0.5: before (t = 0.4) and after (t = 1.2) the fronts
    // meet; the wall time is that to reach t = 1.2
    for (const unsigned int n : {25u, 50u, 100u, 200u, 400u})
    {
      dealii::Timer timer;
      const auto    snapshots = run_t2(0.5, n, degree, {0.4, 1.2});
      const double  wall      = timer.wall_time();
      for (const auto &s : snapshots)
        std::cout << "T2 t " << s.time << ',' << degree << ',' << n << ','
                  << n * (degree + 1) * (degree + 1) << ',' << s.steps << ','
                  << wall << ',' << s.l1_error << ",L1\n"
                  << std::flush;
    }
  }
}
