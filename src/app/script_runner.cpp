// Executes a parsed --script between frames. A command either completes at once (show, view,
// export, expect-*, select, move, undo, reset-deform, export-deformed) or waits: for its worker
// request's ticket (open, set, run-to, step, back, play, pause, pick, overlay, record), for frames
// (wait-frames, measure-fps), for the screenshot taken later in the same frame, for the binding
// (bind), for the figure's states (figure) or for the recording to take every state queued
// before it stopped (record stop).
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/viewer.h"
#include "core/errors.h"
#include "core/mesh_io.h"
#include "core/options.h"

namespace autocage::app {

namespace {

void fail(Viewer& v, const ScriptCommand& cmd, const std::string& message) {
  const std::string line = script_error(v.script.script, cmd, message);
  std::cerr << "error: " << line << "\n";
  set_status(v, line, true);
  v.script.exit_code = 1;
  v.script.active = false;
}

// A command has finished; `error` is "" if it succeeded.
void complete(Viewer& v, const ScriptCommand& cmd, const std::string& error) {
  v.script.running = nullptr;
  if (cmd.expect_error) {
    if (error.empty()) {
      fail(v, cmd, "expected this command to fail, but it succeeded");
    } else {
      std::cerr << "expected error: " << error << "\n";
    }
  } else if (!error.empty()) {
    fail(v, cmd, error);
  }
}

std::string check_expectation(const Viewer& v, const ScriptCommand& cmd) {
  if (cmd.kind == CommandKind::ExpectModel) {
    const std::string& path = v.snap.model_path;
    const std::string name = std::filesystem::path(path).filename().string();
    if (path.empty()) return "expected model '" + cmd.args[0] + "', but no model is open";
    if (name != cmd.args[0] && path != cmd.args[0]) {
      return "expected model '" + cmd.args[0] + "', but the model is '" + name + "'";
    }
    return "";
  }
  if (v.snap.state.stage != cmd.stage) {
    return std::string("expected stage ") + stage_name(cmd.stage) + ", but it is " +
           stage_name(v.snap.state.stage);
  }
  return "";
}

std::string check_fps(const Viewer& v, const ScriptCommand& cmd) {
  char text[160];
  if (!v.script.last_fps) return "expect-fps needs a measure-fps before it";
  if (v.script.last_fps->mean_fps >= cmd.number) return "";
  std::snprintf(text, sizeof text, "expected at least %g fps, but measure-fps gave a mean of %.1f",
                cmd.number, v.script.last_fps->mean_fps);
  return text;
}

// The measured frames are in: prints the summary, writes it if asked, keeps it for expect-fps.
std::string report_fps(Viewer& v, const ScriptCommand& cmd) {
  ScriptRunner& s = v.script;
  const FrameStats stats = summarize_frames(s.measured);
  s.last_fps = stats;
  const std::string line = "fps: " + describe_frames(stats) + ", " +
                           std::to_string(s.measured_playing) + " while playing, " +
                           std::to_string(s.measured_states) + " new states, at " +
                           std::to_string(v.width) + "x" + std::to_string(v.height);
  std::cout << line << std::endl;
  set_status(v, line, false);
  if (cmd.args.size() < 2) return "";
  char json[512];
  std::snprintf(json, sizeof json,
                "{\n  \"frames\": %d,\n  \"playing_frames\": %d,\n  \"new_states\": %d,\n"
                "  \"width\": %d,\n"
                "  \"height\": %d,\n  \"mean_fps\": %.3f,\n  \"mean_ms\": %.3f,\n"
                "  \"p5_fps\": %.3f,\n  \"p95_ms\": %.3f,\n  \"max_ms\": %.3f\n}\n",
                stats.frames, s.measured_playing, s.measured_states, v.width, v.height,
                stats.mean_fps, stats.mean_ms, stats.p5_fps, stats.p95_ms, stats.max_ms);
  try {
    write_file_atomic(cmd.args[1], json);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

void start(Viewer& v, const ScriptCommand& cmd) {
  ScriptRunner& s = v.script;
  s.running = &cmd;
  s.ticket = 0;
  Request r;
  try {
    switch (cmd.kind) {
      case CommandKind::Open:
        s.ticket = open_model(v, cmd.args[0]);
        return;
      case CommandKind::Set:
        set_option(v.options, cmd.args[0], cmd.args[1]);
        v.option_text.erase(cmd.args[0]);
        v.option_errors.erase(cmd.args[0]);
        s.ticket = apply_options(v);
        return;
      case CommandKind::RunTo:
        r.kind = Request::Kind::RunTo;
        r.stage = cmd.stage;
        s.ticket = post(v, r);
        return;
      case CommandKind::Step:
      case CommandKind::Back:
        r.kind = cmd.kind == CommandKind::Step ? Request::Kind::Step : Request::Kind::Back;
        r.count = cmd.count;
        s.ticket = post(v, r);
        return;
      case CommandKind::Seek:
        if (static_cast<size_t>(cmd.count) >= v.snap.history_size) {
          complete(v, cmd,
                   "seek: no state " + std::to_string(cmd.count) + " (the history has " +
                       std::to_string(v.snap.history_size) + ")");
          return;
        }
        r.kind = Request::Kind::Seek;
        r.index = static_cast<size_t>(cmd.count);
        s.ticket = post(v, r);
        return;
      case CommandKind::Play:
      case CommandKind::Pause:
        r.kind = cmd.kind == CommandKind::Play ? Request::Kind::Play : Request::Kind::Pause;
        r.rate = v.play_rate;
        s.ticket = post(v, r);
        return;
      case CommandKind::WaitFrames:
        s.frames_left = cmd.count;
        return;
      case CommandKind::MeasureFps:
        s.measured.clear();
        s.measured.reserve(static_cast<size_t>(cmd.count));
        s.measured_playing = 0;
        s.measured_states = 0;
        s.measured_revision = v.snap.revision;
        return;
      case CommandKind::ExpectFps:
        complete(v, cmd, check_fps(v, cmd));
        return;
      case CommandKind::Screenshot:
        request_screenshot(v, cmd.args[0], cmd.on, cmd.width, cmd.height);
        s.waiting_screenshot = true;
        s.screenshot_error.reset();
        return;
      case CommandKind::Show:
        set_layer_visible(v, render::parse_layer(cmd.args[0]), cmd.on);
        break;
      case CommandKind::View:
        if (cmd.args[0] == "pick") {
          if (!v.snap.teach.picked) {
            complete(v, cmd, "view pick: no vertex is picked in this state");
            return;
          }
          frame_pick(v);
        } else {
          v.camera.set_view(cmd.args[0]);
        }
        break;
      case CommandKind::Export: {
        const std::string& path = cmd.args[0];
        const bool json = path.size() >= 5 && (path.substr(path.size() - 5) == ".json" ||
                                               path.substr(path.size() - 5) == ".JSON");
        if (json) {
          s.ticket = export_report(v, path);  // written by the worker, which owns the pipeline
          return;
        }
        complete(v, cmd, export_cage(v, path));
        return;
      }
      case CommandKind::ExpectModel:
      case CommandKind::ExpectStage:
        complete(v, cmd, check_expectation(v, cmd));
        return;
      case CommandKind::Bind: {
        const std::string error =
            start_bind(v, cmd.green ? CoordinateType::Green : CoordinateType::MeanValue);
        if (!error.empty()) {
          complete(v, cmd, error);
          return;
        }
        s.waiting_bind = true;
        return;
      }
      case CommandKind::Select:
        complete(v, cmd, select_cage_vertices(v, cmd.indices));
        return;
      case CommandKind::Move:
        complete(v, cmd, move_selection(v, Vec3(cmd.vector[0], cmd.vector[1], cmd.vector[2])));
        return;
      case CommandKind::Undo:
        complete(v, cmd, undo_deform(v));
        return;
      case CommandKind::ResetDeform:
        complete(v, cmd, reset_deform(v));
        return;
      case CommandKind::ExportDeformed:
        complete(v, cmd, export_deformed_model(v, cmd.args[0]));
        return;
      case CommandKind::Pick: {
        const std::string error = pick_vertex(v, cmd.count, &s.ticket);
        if (!error.empty()) complete(v, cmd, error);
        return;  // waits for the worker's answer
      }
      case CommandKind::Overlay:
        s.ticket = set_overlay(v, static_cast<Overlay>(cmd.overlay), cmd.on, cmd.count);
        return;
      case CommandKind::Record: {
        const std::string error = cmd.count == 0
                                      ? request_stop_recording(v)
                                      : start_recording(v, cmd.args[0], cmd.number, cmd.width,
                                                        cmd.height, cmd.on, &s.ticket);
        if (!error.empty()) {
          complete(v, cmd, error);
          return;
        }
        s.waiting_record = cmd.count == 0;
        return;
      }
      case CommandKind::Figure:
        s.ticket = request_figure(v);
        s.waiting_figure = true;
        return;
      case CommandKind::Quit:
        v.script.running = nullptr;
        v.script.active = false;
        v.script.exit_code = 0;
        return;
    }
  } catch (const std::exception& e) {
    complete(v, cmd, e.what());
    return;
  }
  complete(v, cmd, "");
}

// Returns true once the running command has finished (successfully or not).
bool finish(Viewer& v) {
  ScriptRunner& s = v.script;
  const ScriptCommand& cmd = *s.running;
  if (s.waiting_screenshot) {
    if (!s.screenshot_error) return false;
    s.waiting_screenshot = false;
    complete(v, cmd, *s.screenshot_error);
    return true;
  }
  if (s.waiting_bind) {
    if (bind_pending(v)) return false;
    s.waiting_bind = false;
    complete(v, cmd, v.deform.bind_error);
    return true;
  }
  if (s.waiting_record) {
    if (v.record.recorder) return false;  // finish_recording ends it once the queue is shown
    s.waiting_record = false;
    complete(v, cmd, v.record.result);
    return true;
  }
  if (s.waiting_figure) {
    if (v.snap.done_ticket < s.ticket) return false;
    s.waiting_figure = false;
    std::string error = v.snap.error_ticket == s.ticket ? v.snap.error : "";
    if (error.empty()) error = write_figure(v, cmd.args[0], cmd.width, cmd.height);
    complete(v, cmd, error);
    return true;
  }
  if (cmd.kind == CommandKind::MeasureFps) {
    if (s.measured.size() < static_cast<size_t>(cmd.count)) return false;
    complete(v, cmd, report_fps(v, cmd));
    return true;
  }
  if (cmd.kind == CommandKind::WaitFrames) {
    if (s.frames_left-- > 0) return false;
    complete(v, cmd, "");
    return true;
  }
  if (v.snap.done_ticket < s.ticket) return false;
  std::string error = v.snap.error_ticket == s.ticket ? v.snap.error : "";
  if (error.empty() && (cmd.kind == CommandKind::Pick || cmd.kind == CommandKind::Overlay)) {
    // Where it is drawn, for a test to look there (and a reader to find it).
    const bool pick = cmd.kind == CommandKind::Pick;
    const bool recolours = !pick && (static_cast<Overlay>(cmd.overlay) == Overlay::Distance ||
                                     static_cast<Overlay>(cmd.overlay) == Overlay::Energy ||
                                     static_cast<Overlay>(cmd.overlay) == Overlay::Refused);
    std::printf("%s %s: drawn in %s\n", pick ? "pick" : "overlay", cmd.args[0].c_str(),
                overlay_screen_rect(v, recolours).c_str());
    std::fflush(stdout);
  }
  if (error.empty() && cmd.kind == CommandKind::RunTo &&
      static_cast<int>(v.snap.state.stage) < static_cast<int>(cmd.stage)) {
    error = std::string("stopped at ") + stage_name(v.snap.state.stage) + " before " +
            stage_name(cmd.stage);
  }
  complete(v, cmd, error);
  return true;
}

}  // namespace

void advance_script(Viewer& v) {
  ScriptRunner& s = v.script;
  if (!s.active) return;
  if (s.running && !finish(v)) return;
  if (!s.active) return;  // the command that finished failed
  if (s.next >= s.script.commands.size()) {
    s.active = false;  // no quit: the window stays open for the user
    return;
  }
  start(v, s.script.commands[s.next++]);
}

void record_script_frame(Viewer& v, double seconds) {
  ScriptRunner& s = v.script;
  if (!s.active || !s.running || s.running->kind != CommandKind::MeasureFps) return;
  if (s.measured.size() >= static_cast<size_t>(s.running->count)) return;
  s.measured.push_back(seconds);
  if (v.snap.playing) ++s.measured_playing;
  if (v.snap.revision != s.measured_revision) ++s.measured_states;
  s.measured_revision = v.snap.revision;
}

}  // namespace autocage::app
