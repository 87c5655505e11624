// Transformation checkers: iteration cap, smoothed convergence, bounds, non-finite estimates, parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "robicp/checkers/bound_checker.hpp"
#include "robicp/checkers/counter_checker.hpp"
#include "robicp/checkers/differential_checker.hpp"
#include "robicp/checkers/error_change_checker.hpp"
#include "robicp/checkers/motion.hpp"

namespace robicp {
namespace {

Eigen::Isometry3d make_T(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

// Feeds `current = step * previous` to the checker, composing and counting iterations as the ICP loop does.
struct Trace {
  const TransformationChecker& checker;
  CheckerState state;
  Eigen::Isometry3d T;
  explicit Trace(const TransformationChecker& c, Eigen::Isometry3d initial = Eigen::Isometry3d::Identity())
      : checker(c), T(initial) {
    state.initial = initial;
  }
  CheckStatus step(const Eigen::Isometry3d& delta) {
    const Eigen::Isometry3d previous = T;
    T = delta * T;
    ++state.iteration;
    return checker.check(previous, T, state);
  }
};

const Eigen::Isometry3d kNaN = [] {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = std::numeric_limits<double>::quiet_NaN();
  return T;
}();

TEST(Motion, RotationChangeIsTheAngleOfTheRelativeRotation) {
  const Eigen::Isometry3d a = make_T({1, 2, 3}, 2.5, {1, 2, 3});
  const Eigen::Isometry3d b = a * make_T({-1, 0, 2}, 1e-6, {0, 0, 0});
  EXPECT_NEAR(rotation_change(a, b), 1e-6, 1e-12);  // accurate for tiny angles (acos would not be)
  EXPECT_NEAR(rotation_change(a, a * make_T({0, 1, 0}, 3.0, {0, 0, 0})), 3.0, 1e-12);
  EXPECT_NEAR(translation_change(a, b * make_T({0, 0, 1}, 0, {0, 0.3, 0.4})), 0.5, 1e-12);
}

TEST(CounterTransformationChecker, StopsAtExactlyN) {
  const CounterTransformationChecker c(5);
  Trace run(c);
  for (int i = 1; i < 5; ++i) EXPECT_EQ(run.step(Eigen::Isometry3d::Identity()), CheckStatus::Continue) << i;
  EXPECT_EQ(run.step(Eigen::Isometry3d::Identity()), CheckStatus::MaxIterations);
  EXPECT_EQ(run.state.iteration, 5);
  EXPECT_NE(run.state.message.find("5"), std::string::npos);
}

TEST(CounterTransformationChecker, DefaultIsForty) {
  Registry<TransformationChecker> reg("transformation checker");
  register_transformation_checkers(reg);
  const auto c = reg.create("CounterTransformationChecker");
  Trace run(*c);
  int n = 0;
  while (run.step(Eigen::Isometry3d::Identity()) == CheckStatus::Continue) ++n;
  EXPECT_EQ(n + 1, 40);
}

TEST(DifferentialTransformationChecker, ConvergesAfterSmoothLengthSmallStepsAndNotBefore) {
  const DifferentialTransformationChecker c(0.001, 0.001, 3);
  Trace run(c, make_T({0, 0, 1}, 0.3, {1, 2, 3}));
  const Eigen::Isometry3d big = make_T({1, 0, 0}, 0.01, {0.01, 0, 0});
  const Eigen::Isometry3d small = make_T({0, 1, 0}, 2e-4, {0, 2e-4, 0});
  for (int i = 0; i < 4; ++i) EXPECT_EQ(run.step(big), CheckStatus::Continue);
  EXPECT_EQ(run.step(small), CheckStatus::Continue);  // window: big big small
  EXPECT_EQ(run.step(small), CheckStatus::Continue);  // window: big small small (mean still > 1e-3)
  EXPECT_EQ(run.step(small), CheckStatus::Converged);
  EXPECT_EQ(run.state.deltas.size(), 3);  // the window keeps smoothLength changes
  EXPECT_NEAR(run.state.deltas.newest().x(), 2e-4, 1e-12);
  EXPECT_FALSE(run.state.message.empty());
}

// Over a long registration the window stays smoothLength long and averages the last changes only.
TEST(DifferentialTransformationChecker, KeepsAFixedWindowOfTheLastChanges) {
  const DifferentialTransformationChecker c(0.001, 0.001, 4);
  Trace run(c);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(run.step(make_T({0, 0, 1}, 0.01, {0, 0, 0})), CheckStatus::Continue);
  EXPECT_EQ(run.state.deltas.size(), 4);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(run.step(Eigen::Isometry3d::Identity()), CheckStatus::Continue);
  EXPECT_NEAR(run.state.deltas.mean().x(), 0.01 / 4, 1e-12);
  EXPECT_EQ(run.step(Eigen::Isometry3d::Identity()), CheckStatus::Converged);
}

// restart empties the window: smoothLength more iterations before it converges again.
TEST(DifferentialTransformationChecker, RestartStartsTheWindowOver) {
  const DifferentialTransformationChecker c(0.001, 0.001, 3);
  Trace run(c);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(run.step(Eigen::Isometry3d::Identity()), CheckStatus::Continue);
  c.restart(run.state);
  EXPECT_EQ(run.state.deltas.size(), 0);
  EXPECT_EQ(run.state.iteration, 2);  // the count goes on
  for (int i = 0; i < 2; ++i) EXPECT_EQ(run.step(Eigen::Isometry3d::Identity()), CheckStatus::Continue);
  EXPECT_EQ(run.step(Eigen::Isometry3d::Identity()), CheckStatus::Converged);
}

TEST(DifferentialTransformationChecker, NeedsSmoothLengthIterations) {
  const DifferentialTransformationChecker c(0.001, 0.001, 3);
  Trace run(c);
  EXPECT_EQ(run.step(Eigen::Isometry3d::Identity()), CheckStatus::Continue);
  EXPECT_EQ(run.step(Eigen::Isometry3d::Identity()), CheckStatus::Continue);
  EXPECT_EQ(run.step(Eigen::Isometry3d::Identity()), CheckStatus::Converged);
}

TEST(DifferentialTransformationChecker, RotationAloneKeepsItGoing) {
  const DifferentialTransformationChecker c(0.001, 0.001, 2);
  Trace run(c, make_T({1, 1, 0}, 2.0, {5, 0, 0}));  // a large absolute pose: only the change counts
  const Eigen::Isometry3d turn = make_T({0, 0, 1}, 0.002, {0, 0, 0});
  for (int i = 0; i < 10; ++i) EXPECT_EQ(run.step(turn), CheckStatus::Continue);
  const Eigen::Isometry3d slight = make_T({0, 0, 1}, 0.0005, {0, 0, 0});
  EXPECT_EQ(run.step(slight), CheckStatus::Continue);  // mean (0.002 + 0.0005) / 2 > 0.001
  EXPECT_EQ(run.step(slight), CheckStatus::Converged);
}

TEST(DifferentialTransformationChecker, TranslationAloneKeepsItGoing) {
  const DifferentialTransformationChecker c(0.001, 0.001, 1);
  Trace run(c);
  EXPECT_EQ(run.step(make_T({0, 0, 1}, 0, {0, 0, 0.0011})), CheckStatus::Continue);
  EXPECT_EQ(run.step(make_T({0, 0, 1}, 0, {0, 0.0009, 0})), CheckStatus::Converged);
}

// Feeds the matches' statistics of each iteration, as the ICP loop sets them before checking.
CheckStatus step_with(Trace& run, double fitness, double rmse) {
  run.state.fitness = fitness;
  run.state.rmse = rmse;
  return run.step(Eigen::Isometry3d::Identity());
}

TEST(ErrorChangeTransformationChecker, ConvergesWhenBothStatisticsStopChanging) {
  const ErrorChangeTransformationChecker c(1e-6, 1e-6);
  Trace run(c);
  EXPECT_EQ(step_with(run, 0.8, 0.05), CheckStatus::Continue);        // nothing to compare with yet
  EXPECT_EQ(step_with(run, 0.9, 0.04), CheckStatus::Continue);
  EXPECT_EQ(step_with(run, 0.9, 0.04 - 2e-6), CheckStatus::Continue);  // the RMS distance still moves
  EXPECT_EQ(step_with(run, 0.9 + 2e-6, 0.04 - 2e-6), CheckStatus::Continue);  // the fraction moves
  EXPECT_EQ(step_with(run, 0.9 + 2e-6, 0.04 - 2.5e-6), CheckStatus::Converged);
  EXPECT_NE(run.state.message.find("RMS distance"), std::string::npos) << run.state.message;
}

// restart forgets the previous statistics: the next iteration has nothing to compare with.
TEST(ErrorChangeTransformationChecker, RestartForgetsThePreviousStatistics) {
  const ErrorChangeTransformationChecker c(1e-6, 1e-6);
  Trace run(c);
  EXPECT_EQ(step_with(run, 0.9, 0.04), CheckStatus::Continue);
  c.restart(run.state);
  EXPECT_EQ(step_with(run, 0.9, 0.04), CheckStatus::Continue);
  EXPECT_EQ(step_with(run, 0.9, 0.04), CheckStatus::Converged);
}

// Checkers that keep nothing between iterations have nothing to restart: the iteration cap goes on.
TEST(CounterTransformationChecker, RestartKeepsTheCount) {
  const CounterTransformationChecker c(3);
  Trace run(c);
  for (int i = 0; i < 2; ++i) EXPECT_EQ(run.step(Eigen::Isometry3d::Identity()), CheckStatus::Continue);
  c.restart(run.state);
  EXPECT_EQ(run.step(Eigen::Isometry3d::Identity()), CheckStatus::MaxIterations);
}

TEST(ErrorChangeTransformationChecker, ThresholdsAreStrictAndFromTheRegistry) {
  Registry<TransformationChecker> reg("transformation checker");
  register_transformation_checkers(reg);
  const auto c = reg.create("ErrorChangeTransformationChecker", {{"maxFitnessChange", "0.015625"}, {"maxRmseChange", "0.001"}});
  Trace run(*c);
  EXPECT_EQ(step_with(run, 0.5, 0.1), CheckStatus::Continue);
  EXPECT_EQ(step_with(run, 0.515625, 0.1), CheckStatus::Continue);  // a change equal to the threshold (2^-6) is not below it
  EXPECT_EQ(step_with(run, 0.53, 0.1005), CheckStatus::Converged);
  const auto d = reg.create("ErrorChangeTransformationChecker", {});
  Trace defaults(*d);
  EXPECT_EQ(step_with(defaults, 0.5, 0.1), CheckStatus::Continue);
  EXPECT_EQ(step_with(defaults, 0.5, 0.1 + 5e-7), CheckStatus::Converged);  // Open3D's defaults, 1e-6
}

TEST(BoundTransformationChecker, FailsOnATooLargeTranslationSayingByHowMuch) {
  const BoundTransformationChecker c(1.0, 1.0);
  const Eigen::Isometry3d initial = make_T({0, 1, 0}, 0.7, {10, -4, 2});
  Trace run(c, initial);
  // Within both bounds: the motion since the start (applied after it, as the loop does) turns 0.5 rad and moves
  // 0.6 m, although the start's own translation turns with it.
  run.T = make_T({0, 0, 1}, 0.5, {0.6, 0, 0}) * initial;
  EXPECT_EQ(c.check(initial, run.T, run.state), CheckStatus::Continue);
  run.T = make_T({0, 0, 1}, 0, {1.5, 0, 0}) * initial;  // 1.5 m away
  EXPECT_EQ(c.check(initial, run.T, run.state), CheckStatus::Failed);
  EXPECT_NE(run.state.message.find("maxTranslationNorm"), std::string::npos) << run.state.message;
  EXPECT_NE(run.state.message.find("by 0.5 m"), std::string::npos) << run.state.message;
  EXPECT_EQ(run.state.message.find("maxRotationNorm"), std::string::npos) << run.state.message;
}

TEST(BoundTransformationChecker, FailsOnATooLargeRotation) {
  const BoundTransformationChecker c(1.0, 1.0);
  const Eigen::Isometry3d initial = make_T({1, 0, 0}, -0.4, {1, 2, 3});
  CheckerState state;
  state.initial = initial;
  const Eigen::Isometry3d current = initial * make_T({1, 2, 2}, 1.2, {0, 0, 0});
  EXPECT_EQ(c.check(initial, current, state), CheckStatus::Failed);
  EXPECT_NE(state.message.find("maxRotationNorm"), std::string::npos) << state.message;
  EXPECT_NE(state.message.find("by 0.2 rad"), std::string::npos) << state.message;
}

TEST(Checkers, NonFiniteEstimateFails) {
  const CounterTransformationChecker counter(10);
  const DifferentialTransformationChecker diff(0.001, 0.001, 3);
  const BoundTransformationChecker bound(1, 1);
  const ErrorChangeTransformationChecker change(1e-6, 1e-6);
  for (const TransformationChecker* c : {static_cast<const TransformationChecker*>(&counter),
                                         static_cast<const TransformationChecker*>(&diff),
                                         static_cast<const TransformationChecker*>(&change),
                                         static_cast<const TransformationChecker*>(&bound)}) {
    CheckerState state;
    state.iteration = 1;
    EXPECT_EQ(c->check(Eigen::Isometry3d::Identity(), kNaN, state), CheckStatus::Failed) << c->name();
    EXPECT_NE(state.message.find("not finite"), std::string::npos) << c->name();
  }
}

TEST(Checkers, OutOfRangeParametersAreNamed) {
  Registry<TransformationChecker> reg("transformation checker");
  register_transformation_checkers(reg);
  const std::pair<const char*, const char*> bad[] = {
      {"CounterTransformationChecker", "maxIterationCount"}, {"DifferentialTransformationChecker", "smoothLength"},
      {"DifferentialTransformationChecker", "minDiffRotErr"}, {"DifferentialTransformationChecker", "minDiffTransErr"},
      {"BoundTransformationChecker", "maxRotationNorm"},     {"BoundTransformationChecker", "maxTranslationNorm"},
      {"ErrorChangeTransformationChecker", "maxFitnessChange"}, {"ErrorChangeTransformationChecker", "maxRmseChange"}};
  for (const auto& [module, param] : bad) {
    const std::string value = std::string(param).find("Count") != std::string::npos ||
                                      std::string(param) == "smoothLength" ? "0" : "-0.5";
    try {
      reg.create(module, {{param, value}});
      ADD_FAILURE() << module << "." << param << " = " << value << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(param), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(reg.create("DifferentialTransformationChecker", {{"minDiffRotErr", "0"}, {"smoothLength", "1"}}));
  for (const auto& spec : reg.modules()) {
    EXPECT_FALSE(spec.doc.empty());
    for (const auto& p : spec.params) EXPECT_FALSE(p.doc.empty()) << p.name;
  }
}

}  // namespace
}  // namespace robicp
