// my_peglab: peglab's command line with one more task, registered in code.
#include "peglab/builtin/catalog.hpp"
#include "peglab/commands/cli.hpp"

namespace {

// a box on a frictionless table, pushed from the origin to x = 1
class Slide final : public peglab::Task {
 public:
  Slide() {
    episode_.goal << 1.0, 0.0, 0.0, 0.0, 0.0, 0.0;
    episode_.horizon = 200;
  }
  const peglab::EpisodeSpec& episode() const override { return episode_; }
  peglab::BodyId build(peglab::World& world) const override {
    peglab::BodyDef box;
    box.name = "box";
    box.shape = peglab::BoxShape{0.2, 0.2};
    return world.add_body(box);
  }
  bool success(const peglab::Trajectory& rollout) const override {
    return pose_distance(rollout.final_state()) < 0.05;
  }

 private:
  peglab::EpisodeSpec episode_;
};

}  // namespace

int main(int argc, char** argv) {
  peglab::Catalog catalog = peglab::builtin_catalog();
  peglab::TaskEntry slide;
  slide.name = "slide";
  slide.description = "a box slid to x = 1 (examples/custom_cli)";
  slide.make = [](const peglab::ParamSet&) -> std::unique_ptr<peglab::Task> {
    return std::make_unique<Slide>();
  };
  catalog.tasks.add(std::move(slide), "my_peglab");
  return peglab::run_cli(argc, argv, catalog);
}
