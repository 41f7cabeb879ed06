#include <grainflow/dem/worker_pool.h>

namespace grainflow
{
  namespace dem
  {
    namespace
    {
      /// spin on `condition`, yielding the core after a while
      template <typename Condition>
      void
      spin_until(const Condition &condition)
      {
        for (unsigned long spins = 0; !condition(); ++spins)
          if (spins > 20000)
            std::this_thread::yield();
      }
    } // namespace



    WorkerPool::WorkerPool(const unsigned int n)
    {
      for (unsigned int t = 1; t < n; ++t)
        workers.emplace_back(
          [this, t]()
          {
            work(t);
          });
    }



    WorkerPool::~WorkerPool()
    {
      stop = true;
      generation.fetch_add(1, std::memory_order_release);
      for (std::thread &w : workers)
        w.join();
    }



    void
    WorkerPool::run(const std::function<void(unsigned int)> &job)
    {
      current = &job;
      finished.store(0, std::memory_order_relaxed);
      generation.fetch_add(1, std::memory_order_release);
      job(0);
      spin_until(
        [&]()
        {
          return finished.load(std::memory_order_acquire) == workers.size();
        });
      current = nullptr;
    }



    void
    WorkerPool::work(const unsigned int t)
    {
      unsigned long seen = 0;
      while (true)
      {
        spin_until(
          [&]()
          {
            return generation.load(std::memory_order_acquire) != seen;
          });
        seen = generation.load(std::memory_order_acquire);
        if (stop)
          return;
        (*current)(t);
        finished.fetch_add(1, std::memory_order_release);
      }
    }
  } // namespace dem
} // namespace grainflow
