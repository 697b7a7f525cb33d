// The pipeline on its own thread, so that the window never waits for a stage. The UI posts
// requests and reads a Snapshot: a copy of what it needs to draw, cheap because the stage
// products are shared_ptrs to immutable meshes. Only the worker thread touches the Pipeline.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "app/teach.h"
#include "core/check.h"
#include "core/pipeline.h"
#include "render/figure.h"

namespace autocage::app {

/// Simple measures of the newest stage product (the cage, else the net, else the hull).
struct Metrics {
  std::string of;  // "cage", "net", "shell", "hull" or "" when there is nothing to measure
  int faces = 0, vertices = 0;
  double volume_ratio = 0;  // vol(mesh) / vol(model)
  double distance = 0;      // max over its vertices of the distance to the model / diagonal
  bool closed = false;      // every edge in exactly two faces
  bool outward = false;     // positive signed volume
  std::shared_ptr<const CageCheck> check;  // the finished cage's (Stage::Cage), when validated
};

struct Snapshot {
  uint64_t serial = 0;                // grows with every publish
  std::shared_ptr<const Mesh> model;  // nullptr until a model is open
  std::string model_path;
  uint64_t model_id = 0;  // changes when another model is opened
  double diagonal = 0;
  ModelFrame frame;  // of the model and of every state: its to_model() is for files written
  PipelineOptions options;
  PipelineState state;    // at the cursor
  uint64_t revision = 0;  // Pipeline::revision() (0 with no model)
  size_t cursor = 0, history_size = 0;
  std::shared_ptr<const std::vector<StepReport>> reports;  // [i] produced history(i); [0] empty
  Metrics metrics;
  Teach teach;  // for `state`, as the last Request::Kind::Teach asked

  // The states of the paper's Figure 1 (render/figure.h), once a Figure request made them.
  std::shared_ptr<const std::array<PipelineState, render::kFigurePanels>> figure;
  uint64_t figure_serial = 0;  // grows with every figure made
  bool recording = false;      // every new state is queued for the view (Worker::next_snapshot)

  bool busy = false;       // a request is being worked on
  std::string busy_label;  // what ("net", "opening bunny.obj", ...)
  std::chrono::steady_clock::time_point busy_since;
  bool playing = false;
  double rate = 10;  // play: iterations per second

  uint64_t done_ticket = 0;   // every request up to this one is finished
  uint64_t error_ticket = 0;  // the last request that failed...
  std::string error;          // ...and why (one line)
  uint64_t error_serial = 0;  // grows with every error (also those while playing)
  std::string message;        // what the last request did, for the status line
  uint64_t message_serial = 0;
};

struct Request {
  enum class Kind {
    Open,
    SetOptions,
    Step,
    Back,
    Seek,
    RunTo,
    Reset,
    Play,
    Pause,
    SetRate,
    ExportReport,
    Teach,   // what the view shows beyond the state: `teach`
    Record,  // `on`: queue every new state for the view from now on; off: stop
    Figure   // the states of Figure 1 (running the pipeline to the end if needed)
  };
  Kind kind = Kind::Step;
  std::string path;           // Open, ExportReport
  PipelineOptions options;    // SetOptions, and Open (the options a new pipeline starts with)
  Stage stage = Stage::Cage;  // RunTo
  size_t index = 0;           // Seek
  int count = 1;              // Step, Back
  double rate = 10;           // Play, SetRate
  TeachRequest teach;         // Teach
  bool on = false;            // Record
};

class Worker {
 public:
  /// `wake` is called (from the worker thread) after each publish, e.g. glfwPostEmptyEvent.
  explicit Worker(std::function<void()> wake = {});
  ~Worker();  // interrupts any run and joins
  Worker(const Worker&) = delete;
  Worker& operator=(const Worker&) = delete;

  /// Queues a request and returns its ticket. A new request interrupts a running run-to.
  uint64_t post(Request request);
  Snapshot snapshot() const;
  /// While recording: the oldest new state not yet taken (true), else the newest snapshot (false).
  /// Every state the pipeline shows while recording is queued, so the view can show and record
  /// each one, however fast they come; the newest snapshot is never ahead of the queue.
  bool next_snapshot(Snapshot* out);

 private:
  void loop();
  void handle(const Request& request);
  void play_one();
  void publish(bool force);
  void publish_busy();  // only the busy fields, at once
  Snapshot make_snapshot();
  // After anything that may have changed the pipeline's state: queues it while recording.
  void note_state();
  bool interrupted();  // a newer request waits (teach requests are taken at once)

  std::function<void()> wake_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::pair<uint64_t, Request>> queue_;
  uint64_t next_ticket_ = 1;
  bool quit_ = false;
  Snapshot shared_;  // guarded by mutex_

  // Worker-thread only.
  std::unique_ptr<Pipeline> pipeline_;
  std::shared_ptr<const Mesh> model_;
  std::string model_path_;
  uint64_t model_id_ = 0;
  double model_volume_ = 0;  // signed_volume(model): measured once, not per published state
  PipelineOptions options_;
  bool playing_ = false;
  double rate_ = 10;
  std::chrono::steady_clock::time_point next_play_;
  std::chrono::steady_clock::time_point last_publish_;
  bool busy_ = false;
  std::chrono::steady_clock::time_point busy_since_;
  std::string busy_label_;
  uint64_t done_ticket_ = 0, error_ticket_ = 0, error_serial_ = 0;
  std::string error_, message_;
  uint64_t message_serial_ = 0;
  uint64_t metrics_revision_ = 0;
  Metrics metrics_;
  TeachRequest teach_request_;
  uint64_t absorbed_ticket_ = 0;  // the last teach request taken during another one
  Teach teach_;
  uint64_t teach_revision_ = 0, teach_model_ = 0;
  std::shared_ptr<const std::array<PipelineState, render::kFigurePanels>> figure_;
  uint64_t figure_serial_ = 0;
  bool recording_ = false;
  uint64_t noted_revision_ = 0, noted_model_ = 0;
  std::deque<Snapshot> recorded_;  // guarded by mutex_

  std::thread thread_;  // last: starts after everything above exists
};

}  // namespace autocage::app
