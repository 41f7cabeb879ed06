#ifndef grainflow_dem_worker_pool_h
#define grainflow_dem_worker_pool_h

#include <atomic>
#include <functional>
#include <thread>
#include <vector>

namespace grainflow
{
  namespace dem
  {
    /**
     * Threads that stay alive between the DEM steps and wait for work by
     * spinning (yielding after a while), so that handing out the contact
     * loop every step costs no wake-up of a sleeping thread (tens of
     * microseconds, as much as a small system's whole step).
     */
    class WorkerPool
    {
    public:
      /// n - 1 worker threads; the caller is thread 0
      explicit WorkerPool(const unsigned int n);
      ~WorkerPool();
      WorkerPool(const WorkerPool &) = delete;
      WorkerPool &
      operator=(const WorkerPool &)
        = delete;

      unsigned int
      size() const
      {
        return workers.size() + 1;
      }

      /// run job(t) for t = 0 .. size() - 1, job(0) on the calling thread;
      /// returns when all have finished
      void
      run(const std::function<void(unsigned int)> &job);

    private:
      void
      work(const unsigned int t);

      std::vector<std::thread>                 workers;
      const std::function<void(unsigned int)> *current = nullptr;
      std::atomic<unsigned long>               generation{0};
      std::atomic<unsigned int>                finished{0};
      std::atomic<bool>                        stop{false};
    };
  } // namespace dem
} // namespace grainflow

#endif
