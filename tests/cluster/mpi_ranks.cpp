// Run by ctest under `mpirun -n 2`: the MPI module loads, the ranks see each
// other, and the work queue spreads tasks over them. Rank 0 checks the
// results and exits non-zero when any is wrong. Linked with hush's libraries
// as the hush binary is: Ipopt brings sequential MUMPS and its MPI stubs
// (MPI_Comm_rank answering 0) into the process, which the module must not
// bind to.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "api/hush.h"
#include "cluster/work_queue.h"

int main(int argc, char** argv) {
  try {
    if (!hush::LaunchedByMpi()) {
      std::fprintf(stderr, "mpi_ranks: run me with mpirun\n");
      return 2;
    }
    hush::ParseComm("full");  // keeps hush_api, and with it Ipopt, linked
    auto cluster = hush::ConnectMpi(&argc, &argv);
    const int expected = argc > 1 ? std::stoi(argv[1]) : 2;
    std::vector<std::size_t> order;
    for (std::size_t t = 0; t < 30; ++t) order.push_back(t);
    const auto results =
        hush::RunTasks(*cluster, order, [](std::size_t t) { return std::to_string(3 * t + 1); },
                       {.workers = 2, .on_result = {}});
    if (cluster->rank() != 0) return 0;
    // Every rank but 0 returned above, so one line: two would mean two rank 0s.
    int failures = 0;
    std::vector<int> per_rank(static_cast<std::size_t>(cluster->size()), 0);
    for (std::size_t t = 0; t < order.size(); ++t) {
      if (!results[t].ok || results[t].payload != std::to_string(3 * t + 1)) ++failures;
      ++per_rank.at(static_cast<std::size_t>(results[t].rank));
    }
    std::printf("%s: %zu tasks, %d wrong;", cluster->Description().c_str(), order.size(), failures);
    for (std::size_t r = 0; r < per_rank.size(); ++r)
      std::printf(" rank %zu ran %d", r, per_rank[r]);
    std::printf("\n");
    return failures == 0 && cluster->size() == expected ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "mpi_ranks: %s\n", error.what());
    return 1;
  }
}
