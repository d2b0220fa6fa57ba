// A benign second plugin: one policy, so that a run can differ from another only in the
// set of plugins it loaded (tests/cli/plugin_test.sh: resume refuses such a change).
#include "peglab/plugin/plugin.hpp"

namespace {
class Idle final : public peglab::Policy {
 public:
  void begin_episode(const peglab::EpisodeSpec&) override {}
  peglab::Action act(int, const peglab::State&, peglab::RandomStream&, double*) override {
    return peglab::Action::Zero();
  }
};
}  // namespace

PEGLAB_PLUGIN(catalog) {
  peglab::PolicyEntry idle;
  idle.name = "idle";
  idle.description = "no action at all (test plugin)";
  idle.make = [](const peglab::ParamSet&) -> std::unique_ptr<peglab::Policy> {
    return std::make_unique<Idle>();
  };
  catalog.policies.add(std::move(idle));
}
