#include "study/prism_export.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "base/line_writer.h"
#include "planning/occupancy.h"
#include "planning/transition_kernel.h"

namespace hush {
namespace {

// Closes `file`; throws if it or any earlier write failed (a full disk sets
// the error flag even when the final flush works).
void CloseChecked(std::FILE* file, const std::filesystem::path& path) {
  const bool write_failed = std::ferror(file) != 0;
  const int write_error = errno;  // the reason of the failed write, if one failed
  if (std::fclose(file) != 0 || write_failed) {
    const int error = write_failed ? write_error : errno;
    throw std::runtime_error("cannot write " + path.string() + ": " +
                             (error ? std::strerror(error) : "an I/O error"));
  }
}

std::FILE* OpenChecked(const std::filesystem::path& path) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (!file) {
    throw std::runtime_error("cannot write " + path.string() + ": " + std::strerror(errno));
  }
  return file;
}

}  // namespace

void WritePrismChain(const MarkovGame& game, const ReachAvoidAnalysis& analysis,
                     const Policy& policy, const std::filesystem::path& tra,
                     const std::filesystem::path& lab) {
  // A game whose swaps collide gets one more state: the collision sink that
  // swapping steps enter (labelled avoid, absorbing).
  const int joint_states = game.num_joint_states();
  const int sink = joint_states;
  const int states = joint_states + (game.swaps_collide() ? 1 : 0);
  const PolicyRowFn rows = RowsOf(policy);
  TransitionKernel kernel(game);
  std::vector<double> row(game.num_joint_actions());
  std::vector<double> next;
  // The transitions of state s, in order, to `emit(target, probability)`.
  // Two passes, counting then writing (the header needs the count), so that
  // no chain is held: four agents' pi_MD has 11 million transitions.
  auto for_each_transition = [&](int s, auto&& emit) {
    if (s >= joint_states || !analysis.IsTransient(s)) {
      emit(s, 1.0);
      return;
    }
    rows(s, row);
    kernel.Bind(s);
    next.resize(kernel.num_successors());
    kernel.PushForward(row, next);
    double swapped = 0.0;
    for (int k : kernel.swap_slots()) {
      swapped += next[k];
      next[k] = 0.0;
    }
    for (int k = 0; k < kernel.num_successors(); ++k) {
      if (next[k] > 0.0) emit(kernel.successors()[k], next[k]);
    }
    if (swapped > 0.0) emit(sink, swapped);
  };
  long long transitions = 0;
  for (int s = 0; s < states; ++s) for_each_transition(s, [&](int, double) { ++transitions; });
  std::FILE* out = OpenChecked(tra);
  std::fprintf(out, "%d %lld\n", states, transitions);
  {
    LineWriter line(out);
    for (int s = 0; s < states; ++s) {
      for_each_transition(
          s, [&](int t, double p) { line.Put(s).Put(' ').Put(t).Put(' ').Put(p).Put('\n'); });
    }
  }
  CloseChecked(out, tra);

  out = OpenChecked(lab);
  std::fprintf(out, "0=\"init\" 1=\"deadlock\" 2=\"target\" 3=\"avoid\"\n");
  for (int s = 0; s < states; ++s) {
    std::string labels;
    if (s == game.initial_state()) labels += " 0";
    if (s < joint_states && game.IsTarget(s)) labels += " 2";
    if (s == sink || game.IsAvoid(s)) labels += " 3";
    if (!labels.empty()) std::fprintf(out, "%d:%s\n", s, labels.c_str());
  }
  CloseChecked(out, lab);
}

}  // namespace hush
