#include "planning/action_classes.h"

#include <algorithm>

namespace hush {

ActionClasses::ActionClasses(const MarkovGame& game, bool merge) {
  agents_.resize(game.num_agents());
  for (int i = 0; i < game.num_agents(); ++i) {
    const LocalMdp& mdp = game.agent(i);
    Agent& agent = agents_[i];
    agent.num_actions = mdp.num_actions();
    agent.class_start.push_back(0);
    agent.member_start.push_back(0);
    agent.block_start.push_back(0);
    agent.class_of.resize(static_cast<size_t>(mdp.num_states()) * mdp.num_actions());
    for (int s = 0; s < mdp.num_states(); ++s) {
      const std::span<const double> block = mdp.NeighbourBlock(s);
      const size_t width = mdp.Neighbours(s).size();
      auto row = [&](int a) { return block.subspan(a * width, width); };
      // Classes in the order of their lowest action; an action joins the
      // first earlier class whose row equals its own.
      std::vector<int> representative;
      std::vector<std::vector<int>> members;
      for (int a = 0; a < mdp.num_actions(); ++a) {
        int c = 0;
        while (merge && c < static_cast<int>(representative.size()) &&
               !std::ranges::equal(row(representative[c]), row(a))) {
          ++c;
        }
        if (!merge || c == static_cast<int>(representative.size())) {
          c = static_cast<int>(representative.size());
          representative.push_back(a);
          members.emplace_back();
        }
        members[c].push_back(a);
        agent.class_of[static_cast<size_t>(s) * mdp.num_actions() + a] = c;
      }
      for (size_t c = 0; c < representative.size(); ++c) {
        merges_ = merges_ || members[c].size() > 1;
        agent.members.insert(agent.members.end(), members[c].begin(), members[c].end());
        agent.member_start.push_back(static_cast<int>(agent.members.size()));
        const auto r = row(representative[c]);
        agent.block.insert(agent.block.end(), r.begin(), r.end());
      }
      agent.class_start.push_back(agent.class_start.back() +
                                  static_cast<int>(representative.size()));
      agent.block_start.push_back(static_cast<int>(agent.block.size()));
    }
  }
}

}  // namespace hush
