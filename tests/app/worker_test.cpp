// The pipeline worker without a window: requests are done in order, a failed open keeps the
// previous model, the snapshot matches the pipeline's history, and play / pause stop in time.
#include "app/worker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <thread>

#include "app_test_helpers.h"
#include "core/bvh.h"
#include "core/options.h"

namespace autocage::app {
namespace {

using namespace std::chrono_literals;
using test::kBunny;
using test::make;
using test::open_request;
using test::wait_for;

TEST(Worker, OpensAModelAndRunsToTheHull) {
  Worker worker;
  Snapshot s = wait_for(worker, worker.post(open_request(kBunny)));
  ASSERT_TRUE(s.model) << s.error;
  EXPECT_EQ(s.model_path, kBunny);
  EXPECT_EQ(s.state.stage, Stage::Model);
  EXPECT_GT(s.diagonal, 0);
  EXPECT_EQ(s.history_size, 1u);

  Request run = make(Request::Kind::RunTo);
  run.stage = Stage::Hull;
  s = wait_for(worker, worker.post(run));
  EXPECT_EQ(s.error_ticket, 0u) << s.error;
  EXPECT_EQ(s.state.stage, Stage::Hull);
  ASSERT_TRUE(s.state.hull);
  EXPECT_FALSE(s.state.hull->F.empty());
  EXPECT_FALSE(s.busy);
  EXPECT_EQ(s.cursor + 1, s.history_size);
  ASSERT_EQ(s.reports->size(), s.history_size);
  EXPECT_EQ((*s.reports)[s.cursor].stage, Stage::Hull);
  EXPECT_EQ(s.metrics.of, "hull");
  EXPECT_GT(s.metrics.volume_ratio, 1.0);  // the hull holds the model
  EXPECT_TRUE(s.metrics.closed);

  const uint64_t revision = s.revision;
  s = wait_for(worker, worker.post(make(Request::Kind::Back)));
  EXPECT_EQ(s.state.stage, Stage::Tree);
  EXPECT_NE(s.revision, revision);
  Request seek = make(Request::Kind::Seek);
  seek.index = 0;
  s = wait_for(worker, worker.post(seek));
  EXPECT_EQ(s.state.stage, Stage::Model);
  EXPECT_EQ(s.history_size, 4u);  // the history stays for scrubbing
}

TEST(Worker, AFailedOpenKeepsThePreviousModel) {
  const std::string bad = ::testing::TempDir() + "/worker_test_garbage.obj";
  {
    std::ofstream out(bad);
    out << "v 1 2\nf 9 9 9\nnot a mesh at all\n";
  }
  Worker worker;
  Snapshot s = wait_for(worker, worker.post(open_request(kBunny)));
  ASSERT_TRUE(s.model);
  const uint64_t id = s.model_id;
  const size_t faces = s.model->F.size();

  for (const std::string& path : {bad, std::string("/nonexistent/model.off")}) {
    const uint64_t ticket = worker.post(open_request(path));
    s = wait_for(worker, ticket);
    EXPECT_EQ(s.error_ticket, ticket) << path;
    EXPECT_NE(s.error.find(path.substr(path.find_last_of('/') + 1)), std::string::npos) << s.error;
    EXPECT_EQ(s.model_id, id);
    EXPECT_EQ(s.model_path, kBunny);
    EXPECT_EQ(s.model->F.size(), faces);
  }
  std::remove(bad.c_str());
}

TEST(Worker, RefusesWorkWithoutAModelAndInvalidOptions) {
  Worker worker;
  uint64_t ticket = worker.post(make(Request::Kind::Step));
  Snapshot s = wait_for(worker, ticket);
  EXPECT_EQ(s.error_ticket, ticket);
  EXPECT_FALSE(s.model);

  Request bad = make(Request::Kind::SetOptions);
  bad.options.contract.step = 0.001;
  bad.options.contract.min_step = 0.01;  // above the step: validate_options refuses it
  ticket = worker.post(bad);
  s = wait_for(worker, ticket);
  EXPECT_EQ(s.error_ticket, ticket);
  EXPECT_EQ(s.options.contract.min_step, PipelineOptions{}.contract.min_step);
}

TEST(Worker, OptionsDropTheStatesTheyChange) {
  Worker worker;
  Request open = open_request(kBunny);
  wait_for(worker, worker.post(open));
  Request run = make(Request::Kind::RunTo);
  run.stage = Stage::Hull;
  Snapshot s = wait_for(worker, worker.post(run));
  ASSERT_EQ(s.state.stage, Stage::Hull);

  Request change = make(Request::Kind::SetOptions);
  set_option(change.options, "bv", "obb");
  s = wait_for(worker, worker.post(change));
  EXPECT_EQ(s.error_ticket, 0u) << s.error;
  EXPECT_EQ(s.options.bv.type, BvType::Obb);
  EXPECT_EQ(s.state.stage, Stage::Model);
  EXPECT_EQ(s.history_size, 1u);
}

TEST(Worker, PlayStepsByItselfAndPauseStopsIt) {
  Worker worker;
  wait_for(worker, worker.post(open_request(kBunny)));
  Request play = make(Request::Kind::Play);
  play.rate = 200;
  wait_for(worker, worker.post(play));
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (worker.snapshot().state.stage < Stage::Tree &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(2ms);
  }
  Snapshot s = wait_for(worker, worker.post(make(Request::Kind::Pause)));
  EXPECT_GE(s.state.stage, Stage::Tree);
  EXPECT_FALSE(s.playing);
  const size_t history = s.history_size;
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(worker.snapshot().history_size, history);
}

TEST(Worker, ContractingMetricsEqualAFreshMeasurement) {
  // While contracting, the distance to the model comes from the contraction's own closest points
  // (with attraction): it must equal asking the model's tree about every vertex, also after a
  // step back, where the state's positions are older than the ones the contraction left.
  Worker worker;
  wait_for(worker, worker.post(open_request(kBunny)));
  Request run = make(Request::Kind::RunTo);
  run.stage = Stage::Net;
  Snapshot s = wait_for(worker, worker.post(run));
  ASSERT_EQ(s.state.stage, Stage::Net) << s.error;
  Request step = make(Request::Kind::Step);
  step.count = 4;
  s = wait_for(worker, worker.post(step));
  ASSERT_EQ(s.state.stage, Stage::Contract) << s.error;
  ASSERT_GT(contraction_options(s.options).attraction, 0);
  const TriangleBvh bvh(*s.model);
  const auto fresh_distance = [&](const Mesh& mesh) {
    double far_sq = 0;
    for (const Vec3& v : mesh.V) far_sq = std::max(far_sq, bvh.closest_point(v).distance_sq);
    return std::sqrt(far_sq) / s.diagonal;
  };
  ASSERT_TRUE(s.state.cage);
  EXPECT_EQ(s.metrics.of, "cage");
  EXPECT_GT(s.metrics.distance, 0);
  EXPECT_DOUBLE_EQ(s.metrics.distance, fresh_distance(*s.state.cage));
  const double contracted = s.metrics.distance;

  s = wait_for(worker, worker.post(make(Request::Kind::Back)));
  ASSERT_EQ(s.state.stage, Stage::Contract);
  EXPECT_DOUBLE_EQ(s.metrics.distance, fresh_distance(*s.state.cage));
  s = wait_for(worker, worker.post(make(Request::Kind::Back)));
  s = wait_for(worker, worker.post(make(Request::Kind::Back)));
  ASSERT_EQ(s.state.stage, Stage::Contract);
  EXPECT_EQ(s.state.contract.iteration, 1);
  EXPECT_DOUBLE_EQ(s.metrics.distance, fresh_distance(*s.state.cage));
  EXPECT_NE(s.metrics.distance, contracted);
}

}  // namespace
}  // namespace autocage::app
