// ActionClasses: each agent's local actions grouped by their transitions.
// Two local actions of one local state whose rows T^i(s^i, a, .) are equal
// (bit for bit) are duplicates: in a grid, every move into a wall or off the
// map spreads its probability uniformly over the valid moves, so a robot in
// a corridor has 3 distinct actions of its 5 (a dead end 2 or 3). A joint
// state's joint classes are the products of its agents' classes, in mixed
// radix with agent 0 most significant, like joint actions.
//
// What merging duplicates keeps (the large-game CCP, internal/streamed_ccp.h):
// values, reach-avoid probabilities, lengths and Q-values depend on an
// action only through its transitions, so they are the same for every
// member of a class. The policy over actions matters for the entropies, and
// the CCP keeps them exact: within a joint class it splits the class's
// probability as a product of per-agent splits q_i(a^i | s^i, c^i) fixed by
// its start (uniform for the paper's entropy start), and such splits add the
// same entropy to H(X) and to sum_i H(X-bar^i), so C-bar is that of the
// classes; the entropy-regularized programs count a class of m members with
// the entropy of its uniform split, log m.
#pragma once

#include <span>
#include <vector>

#include "planning/markov_game.h"

namespace hush {

class ActionClasses {
 public:
  // merge = false: every action is a class of its own.
  explicit ActionClasses(const MarkovGame& game, bool merge = true);

  int num_agents() const { return static_cast<int>(agents_.size()); }
  // Classes of `agent`'s local `state`.
  int Count(int agent, int state) const {
    const Agent& a = agents_[agent];
    return a.class_start[state + 1] - a.class_start[state];
  }
  // The class of local `action` in local `state`.
  int ClassOf(int agent, int state, int action) const {
    const Agent& a = agents_[agent];
    return a.class_of[static_cast<size_t>(state) * a.num_actions + action];
  }
  // Local actions of class c of local `state`, ascending (the first is the
  // lowest action of the class).
  std::span<const int> Members(int agent, int state, int c) const {
    const Agent& a = agents_[agent];
    const int k = a.class_start[state] + c;
    return {a.members.data() + a.member_start[k], a.members.data() + a.member_start[k + 1]};
  }
  int Multiplicity(int agent, int state, int c) const {
    return static_cast<int>(Members(agent, state, c).size());
  }
  // T^i(s, c, neighbours[k]) as Count x |Neighbours(s)| row major: the rows
  // of LocalMdp::NeighbourBlock of each class's members.
  std::span<const double> Block(int agent, int state) const {
    const Agent& a = agents_[agent];
    return {a.block.data() + a.block_start[state], a.block.data() + a.block_start[state + 1]};
  }
  // The index of class 0 of local `state` among all classes of the agent
  // (class c of the state is Offset + c), and their number.
  int Offset(int agent, int state) const { return agents_[agent].class_start[state]; }
  int Total(int agent) const { return agents_[agent].class_start.back(); }
  // Whether some class has more than one member.
  bool merges() const { return merges_; }

 private:
  struct Agent {
    int num_actions = 0;
    std::vector<int> class_start;   // per local state: first class (global class index)
    std::vector<int> class_of;      // per (local state, action): its class
    std::vector<int> member_start;  // per global class: first member in `members`
    std::vector<int> members;       // local actions, per class ascending
    std::vector<int> block_start;   // per local state: first entry of its block
    std::vector<double> block;      // class rows of the neighbour blocks
  };
  std::vector<Agent> agents_;
  bool merges_ = false;
};

}  // namespace hush
