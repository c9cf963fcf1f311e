#include "abstraction/link_model.h"

#include <stdexcept>

namespace hush {
namespace {

class FixedChannel final : public CommChannel {
 public:
  explicit FixedChannel(bool up) : up_(up) {}
  bool LinkUp(int, const PhysicsWorld&, RobotId, RobotId) override { return up_; }

 private:
  bool up_;
};

// One team draw per epoch, shared by every pair.
class BernoulliChannel final : public CommChannel {
 public:
  BernoulliChannel(double q, RandomStream& team) : q_(q), team_(team) {}
  bool LinkUp(int epoch, const PhysicsWorld&, RobotId, RobotId) override {
    if (epoch != drawn_epoch_) {
      up_ = !team_.Bernoulli(q_);
      drawn_epoch_ = epoch;
    }
    return up_;
  }

 private:
  double q_;
  RandomStream& team_;
  int drawn_epoch_ = -1;
  bool up_ = true;
};

class LossChannel final : public CommChannel {
 public:
  explicit LossChannel(int loss_epoch) : loss_epoch_(loss_epoch) {}
  bool LinkUp(int epoch, const PhysicsWorld&, RobotId, RobotId) override {
    return epoch < loss_epoch_;
  }

 private:
  int loss_epoch_;
};

}  // namespace

std::unique_ptr<CommChannel> MakeEpisodeChannel(const LinkModel& model, int max_epochs,
                                                RandomStream& team) {
  CheckLinkModel(model);
  switch (model.kind) {
    case LinkModel::Kind::kPerfect:
      return std::make_unique<FixedChannel>(true);
    case LinkModel::Kind::kNever:
      return std::make_unique<FixedChannel>(false);
    case LinkModel::Kind::kBernoulli:
      return std::make_unique<BernoulliChannel>(model.probability, team);
    case LinkModel::Kind::kGeometricLoss: {
      int loss_epoch = 0;
      while (loss_epoch < max_epochs && !team.Bernoulli(model.probability)) ++loss_epoch;
      return std::make_unique<LossChannel>(loss_epoch);
    }
    case LinkModel::Kind::kLineOfSight:
      return std::make_unique<LineOfSightChannel>(LineOfSightOptions{.range = model.range});
  }
  throw std::invalid_argument("link model: unknown kind");
}

}  // namespace hush
