// One thread owns the Pipeline and works through a queue of requests. Long runs report after every
// step through the pipeline's progress callback, which is also where a newer request (Pause, Back,
// another model) interrupts them; a single stage cannot be cut short, so the UI shows its label
// and elapsed time meanwhile. Snapshots are published at most every 40 ms during a run.
#include "app/worker.h"

#include <omp.h>

#include <algorithm>
#include <filesystem>

#include "core/edge_table.h"
#include "core/errors.h"
#include "core/mesh_io.h"
#include "core/options.h"
#include "core/report.h"

namespace autocage::app {

namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kPublishPeriod = std::chrono::milliseconds(40);
// The pipeline is background work: the frames come first. A contraction step otherwise keeps
// every core busy (OpenMP, whose idle threads also spin between loops), which on a software
// rasteriser took the cores the frame needed and halved the frame rate while playing. So the
// worker's OpenMP team (the setting is per thread: a bind's threads keep theirs) leaves one core
// free whenever there is more than one.
void leave_a_core_to_the_window() {
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  omp_set_num_threads(std::max(1, cores - 1));
}

// The largest distance from a vertex of `mesh` to the model: the state's own figures when the
// step that made it found them (a contraction with attraction), else one query per vertex.
double farthest(const Mesh& mesh, const PipelineState& state, const Pipeline& pipeline) {
  double far = 0;
  if (mesh.V.empty()) return far;
  if (&mesh == state.cage.get() && state.cage_distances) {
    for (double d : *state.cage_distances) far = std::max(far, d);
    return far;
  }
  for (const Vec3& v : mesh.V) {
    far = std::max(far, std::sqrt(pipeline.model_bvh().closest_point(v).distance_sq));
  }
  return far;
}

Metrics measure(const PipelineState& state, const Pipeline& pipeline, double model_volume) {
  Metrics m;
  const Mesh* mesh = nullptr;
  if (state.cage) {
    mesh = state.cage.get();
    m.of = "cage";
  } else if (state.net) {
    mesh = state.net.get();
    m.of = "net";
  } else if (state.shell) {
    mesh = state.shell.get();
    m.of = "shell";
  } else if (state.hull) {
    mesh = state.hull.get();
    m.of = "hull";
  }
  if (!mesh) return m;
  m.faces = static_cast<int>(mesh->F.size());
  m.vertices = static_cast<int>(mesh->V.size());
  const double volume = signed_volume(*mesh);
  m.volume_ratio = model_volume != 0 ? volume / model_volume : 0;
  m.distance = pipeline.diagonal() > 0 ? farthest(*mesh, state, pipeline) / pipeline.diagonal() : 0;
  const EdgeCounts edges = count_edges(*mesh);
  m.closed = !mesh->F.empty() && edges.boundary == 0 && edges.nonmanifold == 0;
  m.outward = volume > 0;
  m.check = state.check;
  return m;
}

// What the step after `stage` will make, for the busy label.
std::string next_label(const PipelineOptions& options, Stage stage) {
  const std::vector<Stage> path = stage_path(options);
  const auto at = std::find(path.begin(), path.end(), stage);
  if (stage == Stage::Contract || stage == Stage::Decimate || stage == Stage::Settle) {
    return std::string(stage_name(stage)) + ", next step";
  }
  if (at == path.end() || at + 1 == path.end()) return "working";
  return std::string("computing ") + stage_name(*(at + 1));
}

std::string file_name(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

}  // namespace

Worker::Worker(std::function<void()> wake) : wake_(std::move(wake)), thread_([this] { loop(); }) {}

Worker::~Worker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    quit_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

uint64_t Worker::post(Request request) {
  uint64_t ticket = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // Dragging the history slider posts a seek per frame: only the newest one matters.
    if (request.kind == Request::Kind::Seek && !queue_.empty() &&
        queue_.back().second.kind == Request::Kind::Seek) {
      queue_.back().second = request;
      return queue_.back().first;
    }
    ticket = next_ticket_++;
    queue_.emplace_back(ticket, std::move(request));
  }
  cv_.notify_all();
  return ticket;
}

Snapshot Worker::snapshot() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return shared_;
}

bool Worker::next_snapshot(Snapshot* out) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (recorded_.empty()) {
    *out = shared_;
    return false;
  }
  *out = std::move(recorded_.front());
  recorded_.pop_front();
  return true;
}

bool Worker::interrupted() {
  std::lock_guard<std::mutex> lock(mutex_);
  // A teach request changes only what is shown beside the states: taken at once, it does not stop
  // a run (a vertex picked during "run to end").
  while (!queue_.empty() && queue_.front().second.kind == Request::Kind::Teach) {
    teach_request_ = queue_.front().second.teach;
    absorbed_ticket_ = queue_.front().first;
    queue_.pop_front();
  }
  return quit_ || !queue_.empty();
}

void Worker::loop() {
  leave_a_core_to_the_window();
  for (;;) {
    uint64_t ticket = 0;
    Request request;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      const auto ready = [this] { return quit_ || !queue_.empty(); };
      if (playing_) {
        cv_.wait_until(lock, next_play_, ready);
      } else {
        cv_.wait(lock, ready);
      }
      if (quit_) return;
      if (!queue_.empty()) {
        ticket = queue_.front().first;
        request = std::move(queue_.front().second);
        queue_.pop_front();
      }
    }
    if (ticket == 0) {
      play_one();
      continue;
    }
    busy_ = true;
    busy_since_ = Clock::now();
    busy_label_ = "working";
    publish_busy();
    try {
      handle(request);
    } catch (const std::exception& e) {
      error_ticket_ = ticket;
      error_ = e.what();
      ++error_serial_;
    }
    busy_ = false;
    // Published together with the state it produced; teach requests taken during it are done too.
    done_ticket_ = std::max(ticket, absorbed_ticket_);
    publish(true);
  }
}

void Worker::publish_busy() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shared_.busy = busy_;
    shared_.busy_label = busy_label_;
    shared_.busy_since = busy_since_;
  }
  if (wake_) wake_();
}

void Worker::handle(const Request& request) {
  const auto set_label = [this](const std::string& label) {
    busy_label_ = label;
    publish_busy();
  };
  const auto message = [this](const std::string& text) {
    message_ = text;
    ++message_serial_;
  };
  // Publishing here shows each state of a run as it is made; a newer request stops the run.
  const auto progress = [this](const StepReport& report) {
    busy_label_ = report.iteration > 0 ? std::string(stage_name(report.stage)) + ", iteration " +
                                             std::to_string(report.iteration)
                                       : next_label(options_, report.stage);
    note_state();
    publish(false);
    return !interrupted();
  };

  if (request.kind == Request::Kind::Open) {
    set_label("opening " + file_name(request.path));
    auto pipeline = std::make_unique<Pipeline>(read_mesh(request.path), request.options);
    // Shown as the pipeline has it (its surface, in its frame), like every state.
    auto shared = std::make_shared<const Mesh>(pipeline->model());
    pipeline_ = std::move(pipeline);  // only now: a failure above keeps the previous model
    model_ = std::move(shared);
    model_path_ = request.path;
    options_ = request.options;
    ++model_id_;
    model_volume_ = signed_volume(pipeline_->model());
    playing_ = false;
    metrics_ = Metrics{};
    metrics_revision_ = 0;
    const std::string dropped = pipeline_->preparation().summary();
    message("opened " + file_name(request.path) + ": " + std::to_string(model_->V.size()) +
            " vertices, " + std::to_string(model_->F.size()) + " faces" +
            (dropped.empty() ? "" : " (" + dropped + ")"));
    note_state();
    return;
  }
  if (request.kind == Request::Kind::SetOptions) {
    validate_options(request.options);
    options_ = request.options;
    if (pipeline_) pipeline_->set_options(options_);
    note_state();
    return;
  }
  if (request.kind == Request::Kind::Teach) {
    teach_request_ = request.teach;
    return;
  }
  if (request.kind == Request::Kind::Record) {
    recording_ = request.on;
    noted_revision_ = pipeline_ ? pipeline_->revision() : 0;  // from the next new state on
    noted_model_ = model_id_;
    return;
  }
  if (request.kind == Request::Kind::SetRate) {
    rate_ = std::clamp(request.rate, 0.1, 1000.0);
    return;
  }
  if (request.kind == Request::Kind::Pause) {
    playing_ = false;
    return;
  }
  if (!pipeline_) throw Error("no model is open");

  switch (request.kind) {
    case Request::Kind::Step:
      for (int i = 0; i < request.count && !pipeline_->done(); ++i) {
        set_label(next_label(options_, pipeline_->state().stage));
        const StepReport report = pipeline_->step();
        if (!report.summary.empty()) message(report.summary);
        note_state();
        publish(false);
        if (interrupted()) break;
      }
      break;
    case Request::Kind::Back:
      for (int i = 0; i < request.count; ++i) {
        if (!pipeline_->back()) break;
        note_state();
      }
      break;
    case Request::Kind::Seek:
      pipeline_->seek(std::min(request.index, pipeline_->history_size() - 1));
      note_state();
      break;
    case Request::Kind::RunTo:
      set_label(next_label(options_, pipeline_->state().stage));
      pipeline_->run_to(request.stage, progress);
      if (static_cast<int>(pipeline_->state().stage) < static_cast<int>(request.stage) &&
          !interrupted()) {
        throw Error(std::string("the pipeline stopped before ") + stage_name(request.stage));
      }
      message(std::string("reached ") + stage_name(pipeline_->state().stage));
      break;
    case Request::Kind::ExportReport: {
      nlohmann::json report = pipeline_report(*pipeline_);
      report["model"]["path"] = model_path_;
      write_file_atomic(request.path, report.dump(2) + "\n");
      message("wrote the report to " + request.path);
      break;
    }
    case Request::Kind::Reset:
      playing_ = false;
      pipeline_->reset();
      note_state();
      break;
    case Request::Kind::Figure:
      set_label("figure 1: running to the cage");
      figure_ = std::make_shared<const std::array<PipelineState, render::kFigurePanels>>(
          render::figure_states(*pipeline_));
      ++figure_serial_;
      break;
    case Request::Kind::Play:
      playing_ = !pipeline_->done();
      rate_ = std::clamp(request.rate, 0.1, 1000.0);
      next_play_ = Clock::now();
      break;
    default:
      break;
  }
}

void Worker::play_one() {
  if (!pipeline_ || pipeline_->done()) {
    playing_ = false;
    publish(true);
    return;
  }
  try {
    pipeline_->step();
  } catch (const std::exception& e) {
    playing_ = false;
    error_ = e.what();
    ++error_serial_;
  }
  note_state();
  if (pipeline_->done()) playing_ = false;
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_));
  next_play_ = std::max(next_play_ + period, Clock::now());
  publish(true);
}

void Worker::note_state() {
  if (!recording_ || !pipeline_) return;
  if (pipeline_->revision() == noted_revision_ && model_id_ == noted_model_) return;
  noted_revision_ = pipeline_->revision();
  noted_model_ = model_id_;
  Snapshot s = make_snapshot();
  std::lock_guard<std::mutex> lock(mutex_);
  recorded_.push_back(std::move(s));
}

Snapshot Worker::make_snapshot() {
  Snapshot s;
  if (pipeline_) {
    if (pipeline_->revision() != metrics_revision_) {
      metrics_ = measure(pipeline_->state(), *pipeline_, model_volume_);
      metrics_revision_ = pipeline_->revision();
    }
    if (pipeline_->revision() != teach_revision_ || model_id_ != teach_model_ ||
        teach_request_ != teach_.request) {
      teach_ = teach_state(*pipeline_, teach_request_);
      teach_revision_ = pipeline_->revision();
      teach_model_ = model_id_;
    }
    auto reports = std::make_shared<std::vector<StepReport>>(pipeline_->history_size());
    for (size_t i = 1; i < reports->size(); ++i) (*reports)[i] = pipeline_->report(i);
    s.reports = std::move(reports);
    s.state = pipeline_->state();
    s.revision = pipeline_->revision();
    s.cursor = pipeline_->cursor();
    s.history_size = pipeline_->history_size();
    s.diagonal = pipeline_->diagonal();
    s.frame = pipeline_->preparation().frame;
    s.metrics = metrics_;
    s.teach = teach_;
  } else {
    s.reports = std::make_shared<std::vector<StepReport>>();
  }
  s.figure = figure_;
  s.figure_serial = figure_serial_;
  s.recording = recording_;
  std::lock_guard<std::mutex> lock(mutex_);
  s.serial = shared_.serial + 1;
  s.model = model_;
  s.model_path = model_path_;
  s.model_id = model_id_;
  s.options = options_;
  s.playing = playing_;
  s.rate = rate_;
  s.busy = busy_;
  s.busy_label = busy_label_;
  s.busy_since = busy_since_;
  s.done_ticket = done_ticket_;
  s.error_ticket = error_ticket_;
  s.error = error_;
  s.error_serial = error_serial_;
  s.message = message_;
  s.message_serial = message_serial_;
  return s;
}

void Worker::publish(bool force) {
  const auto now = Clock::now();
  if (!force && now - last_publish_ < kPublishPeriod) return;
  last_publish_ = now;
  Snapshot s = make_snapshot();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shared_ = std::move(s);
  }
  if (wake_) wake_();
}

}  // namespace autocage::app
