// Every ImGui window of a frame: the left column (model, pipeline, parameters), the right column
// (display, explain, metrics, export), the status line and the keys overlay. The panels only
// read the snapshot and post requests; nothing here waits for the pipeline.
#include <imgui.h>
#include <imgui_stdlib.h>
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "app/viewer.h"
#include "core/errors.h"
#include "core/options.h"

namespace autocage::app {

namespace {

constexpr float kLeftWidth = 340, kRightWidth = 320;
const ImVec4 kRed(1.0f, 0.42f, 0.38f, 1.0f);
const ImVec4 kGreen(0.45f, 0.9f, 0.5f, 1.0f);
const ImVec4 kGrey(0.55f, 0.55f, 0.58f, 1.0f);
const ImVec4 kAccent(0.55f, 0.8f, 1.0f, 1.0f);

void tooltip(const char* text) {
  if (ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 24);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
}

Request make(Request::Kind kind) {
  Request r;
  r.kind = kind;
  return r;
}

std::string file_name(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

// ---------------------------------------------------------------------------------------------
// Left column.

void model_panel(Viewer& v) {
  if (!ImGui::CollapsingHeader("Model", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const Snapshot& s = v.snap;
  if (s.model) {
    ImGui::TextColored(kAccent, "%s", file_name(s.model_path).c_str());
    ImGui::SameLine();
    ImGui::TextDisabled("%zu vertices, %zu faces", s.model->V.size(), s.model->F.size());
  } else {
    ImGui::TextDisabled("no model: type a path, pick a recent file or drop one here");
  }
  ImGui::SetNextItemWidth(-60);
  const bool enter = ImGui::InputTextWithHint("##path", "model.obj / .off / .stl / .ply / .gltf / .glb", &v.path_field,
                                              ImGuiInputTextFlags_EnterReturnsTrue);
  tooltip("Path of an OBJ, OFF, STL, PLY, glTF or GLB file. You can also drop a file on the window.");
  ImGui::SameLine();
  if ((ImGui::Button("Open", ImVec2(-1, 0)) || enter) && !v.path_field.empty()) {
    open_model(v, v.path_field);
  }
  if (!v.recent.empty()) {
    ImGui::SetNextItemWidth(-1);
    if (ImGui::BeginCombo("##recent", "recent files")) {
      for (const std::string& path : v.recent) {
        if (ImGui::Selectable(path.c_str())) {
          v.path_field = path;
          open_model(v, path);
        }
      }
      ImGui::EndCombo();
    }
  }
}

// Seconds spent on each stage, over the whole history (the stages of several steps summed).
std::vector<double> stage_seconds(const Snapshot& s) {
  std::vector<double> seconds(kStageCount, 0.0);
  for (size_t i = 0; s.reports && i < s.reports->size(); ++i) {
    seconds[static_cast<int>((*s.reports)[i].stage)] += (*s.reports)[i].seconds;
  }
  return seconds;
}

void pipeline_panel(Viewer& v) {
  if (!ImGui::CollapsingHeader("Pipeline", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const Snapshot& s = v.snap;
  const Stage current = s.state.stage;
  const std::vector<double> seconds = stage_seconds(s);
  const std::vector<Stage> path = stage_path(s.options);
  const auto at = std::find(path.begin(), path.end(), current);
  const int current_index = static_cast<int>(at - path.begin());

  if (ImGui::BeginTable("stages", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    ImGui::TableSetupColumn("stage", ImGuiTableColumnFlags_WidthStretch, 1.3f);
    ImGui::TableSetupColumn("from", ImGuiTableColumnFlags_WidthStretch, 0.7f);
    ImGui::TableSetupColumn("status", ImGuiTableColumnFlags_WidthStretch, 1.5f);
    ImGui::TableSetupColumn("time", ImGuiTableColumnFlags_WidthStretch, 0.8f);
    for (int i = 0; i < static_cast<int>(path.size()); ++i) {
      const Stage stage = path[i];
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(stage_name(stage));
      ImGui::TableNextColumn();
      ImGui::TextDisabled("%s", is_paper_stage(stage, s.options) ? "paper" : "ours");
      ImGui::TableNextColumn();
      const bool computing = s.busy && i == current_index + 1;
      if (!s.model) {
        ImGui::TextDisabled("-");
      } else if (i < current_index) {
        ImGui::TextColored(kGrey, "done");
      } else if (i == current_index) {
        if (stage == Stage::Contract) {
          ImGui::TextColored(kGreen, "current, it %d", s.state.contract.iteration);
        } else if (stage == Stage::Settle) {
          ImGui::TextColored(kGreen, "current, it %d", s.state.settle.iteration);
        } else if (stage == Stage::Decimate && s.state.cage) {
          ImGui::TextColored(kGreen, "%zu faces", s.state.cage->F.size());
        } else {
          ImGui::TextColored(kGreen, "current");
        }
      } else if (computing) {
        ImGui::TextColored(kAccent, "computing...");
      } else {
        ImGui::TextDisabled("pending");
      }
      ImGui::TableNextColumn();
      if (seconds[static_cast<int>(stage)] > 0) {
        ImGui::Text("%.2f s", seconds[static_cast<int>(stage)]);
      } else {
        ImGui::TextDisabled("-");
      }
    }
    ImGui::EndTable();
  }

  // Progress: which stage is being made and for how long (a stage cannot report finer progress).
  if (s.busy) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - s.busy_since).count();
    const char spinner[] = "|/-\\";
    const float fraction = std::clamp(
        current_index / static_cast<float>(std::max<size_t>(1, path.size() - 1)), 0.0f, 1.0f);
    char overlay[96];
    std::snprintf(overlay, sizeof overlay, "%c %s  %.1f s", spinner[(v.frame / 6) % 4],
                  s.busy_label.c_str(), elapsed);
    ImGui::ProgressBar(fraction, ImVec2(-1, 0), overlay);
  }

  const float w = (ImGui::GetContentRegionAvail().x - 2 * ImGui::GetStyle().ItemSpacing.x) / 3;
  ImGui::BeginDisabled(!s.model);
  if (ImGui::Button("Back", ImVec2(w, 0))) post(v, make(Request::Kind::Back));
  tooltip("One state back through the history (Left arrow).");
  ImGui::SameLine();
  if (ImGui::Button("Step", ImVec2(w, 0))) post(v, make(Request::Kind::Step));
  tooltip(
      "One step forward: a stage, one contraction or settle iteration, or one batch of "
      "collapses (Right arrow).");
  ImGui::SameLine();
  if (ImGui::Button(s.playing ? "Pause" : "Play", ImVec2(w, 0))) {
    Request r = make(s.playing ? Request::Kind::Pause : Request::Kind::Play);
    r.rate = v.play_rate;
    post(v, r);
  }
  tooltip("Animate: step at the rate below until the cage is done (Space).");
  if (ImGui::Button("Run to end", ImVec2(2 * w + ImGui::GetStyle().ItemSpacing.x, 0))) {
    Request r = make(Request::Kind::RunTo);
    r.stage = Stage::Cage;
    post(v, r);
  }
  tooltip("Compute every remaining stage and step; the view follows as it goes.");
  ImGui::SameLine();
  if (ImGui::Button("Reset", ImVec2(w, 0))) post(v, make(Request::Kind::Reset));
  tooltip("Back to the model alone (Home). The history is kept until an option changes.");
  ImGui::SetNextItemWidth(-80);
  if (ImGui::SliderFloat("steps / s", &v.play_rate, 1, 200, "%.0f", ImGuiSliderFlags_Logarithmic)) {
    Request r = make(Request::Kind::SetRate);
    r.rate = v.play_rate;
    post(v, r);
  }
  tooltip("Play speed, in steps per second.");
  ImGui::EndDisabled();

  if (s.history_size > 1) {
    int cursor = static_cast<int>(s.cursor);
    ImGui::SetNextItemWidth(-80);
    if (ImGui::SliderInt("history", &cursor, 0, static_cast<int>(s.history_size) - 1)) {
      Request r = make(Request::Kind::Seek);
      r.index = static_cast<size_t>(cursor);
      post(v, r);
    }
    tooltip("Scrub through every state computed so far (Pipeline::seek).");
  }

  if (s.reports && s.cursor < s.reports->size()) {
    const StepReport& r = (*s.reports)[s.cursor];
    if (!r.summary.empty()) ImGui::TextWrapped("%s", r.summary.c_str());
    if (r.iteration > 0) {
      const double d = s.diagonal > 0 ? s.diagonal : 1;
      ImGui::Text("energy %.5g   moved %d   rejected %d", r.energy, r.moved, r.rejected);
      ImGui::Text("largest move %.3g%%, delta %.3g%% (of diag.)", 100 * r.max_move / d,
                  100 * r.step / d);
    }
  }

  std::vector<float> energies;
  for (size_t i = 1; s.reports && i < s.reports->size(); ++i) {
    const StepReport& r = (*s.reports)[i];
    if (r.stage == Stage::Contract) energies.push_back(static_cast<float>(r.energy));
  }
  if (!energies.empty()) {
    char overlay[64];
    std::snprintf(overlay, sizeof overlay, "energy, %zu iterations", energies.size());
    ImGui::PlotLines("##energy", energies.data(), static_cast<int>(energies.size()), 0, overlay,
                     0.0f, FLT_MAX, ImVec2(ImGui::GetContentRegionAvail().x, 70));
    tooltip("Total energy (equation 1 plus the attraction) after each contraction iteration.");
  }
}

// The widget of one option of the table: its name, its range and its help as the CLI has them;
// every edit goes through set_option, which checks it as it checks a flag. True if it changed.
bool option_widget(Viewer& v, const OptionInfo& info) {
  PipelineOptions& o = v.options;
  const std::string value = get_option(o, info.name);
  const std::string shown = effective_option(o, info.name);
  const std::string help = info.help + " (" + info.allowed + "; default " +
                           get_option(PipelineOptions{}, info.name) + ")";
  std::string edited;  // the new value as text, if any
  ImGui::PushID(info.name.c_str());
  ImGui::BeginDisabled(info.applies && !info.applies(o));
  const bool automatic = info.automatic && value == "auto";
  if (info.automatic) {
    bool on = automatic;
    if (ImGui::Checkbox("auto", &on)) edited = on ? "auto" : shown;
    tooltip("Let the pipeline choose (the value shown is its choice).");
    ImGui::SameLine();
  }
  ImGui::BeginDisabled(automatic);
  ImGui::SetNextItemWidth(-130);
  const char* label = info.name.c_str();
  switch (info.kind) {
    case OptionKind::Real: {
      double x = std::strtod(shown.c_str(), nullptr);
      const bool wide = info.lo >= 0 && info.hi > 100 * std::max(info.lo, 1e-300);
      ImGui::SliderScalar(label, ImGuiDataType_Double, &x, &info.lo, &info.hi, "%.4g",
                          (wide ? ImGuiSliderFlags_Logarithmic : 0) | ImGuiSliderFlags_AlwaysClamp);
      if (ImGui::IsItemDeactivatedAfterEdit()) {
        char text[64];
        std::snprintf(text, sizeof text, "%.17g", x);
        edited = text;
      }
      break;
    }
    case OptionKind::Whole: {
      int x = std::atoi(shown.c_str());
      const int lo = static_cast<int>(info.lo), hi = static_cast<int>(info.hi);
      if (hi - lo <= 200) {
        ImGui::SliderInt(label, &x, lo, hi, "%d", ImGuiSliderFlags_AlwaysClamp);
      } else {
        ImGui::DragInt(label, &x, 1.0f, lo, hi, "%d",
                       ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
      }
      if (ImGui::IsItemDeactivatedAfterEdit()) edited = std::to_string(x);
      break;
    }
    case OptionKind::Choice: {
      if (ImGui::BeginCombo(label, value.c_str())) {
        for (const std::string& c : info.choices) {
          if (ImGui::Selectable(c.c_str(), c == value)) edited = c;
        }
        ImGui::EndCombo();
      }
      break;
    }
    case OptionKind::Toggle: {
      bool on = value == "on";
      if (ImGui::Checkbox(label, &on)) edited = on ? "on" : "off";
      break;
    }
    case OptionKind::Text: {
      std::string& text = v.option_text.try_emplace(info.name, value).first->second;
      if (ImGui::InputText(label, &text)) {
        PipelineOptions scratch = o;
        try {
          set_option(scratch, info.name, text);
          v.option_errors[info.name].clear();
        } catch (const std::exception& e) {
          v.option_errors[info.name] = e.what();
        }
      }
      if (ImGui::IsItemDeactivatedAfterEdit() && v.option_errors[info.name].empty()) edited = text;
      break;
    }
  }
  tooltip(help.c_str());
  ImGui::EndDisabled();
  ImGui::EndDisabled();
  if (info.kind == OptionKind::Text && !v.option_errors[info.name].empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kRed);
    ImGui::TextWrapped("%s", v.option_errors[info.name].c_str());
    ImGui::PopStyleColor();
  }
  ImGui::PopID();
  if (edited.empty() || edited == value) return false;
  try {
    set_option(o, info.name, edited);
  } catch (const std::exception& e) {
    v.options_error = e.what();
    return false;
  }
  return true;
}

void parameters_panel(Viewer& v) {
  if (!ImGui::CollapsingHeader("Parameters", ImGuiTreeNodeFlags_DefaultOpen)) return;
  bool changed = false;
  for (const std::string& section : option_sections()) {
    if (!ImGui::TreeNodeEx(section.c_str(), ImGuiTreeNodeFlags_DefaultOpen)) continue;
    for (const OptionInfo& info : option_list()) {
      if (info.section == section) changed |= option_widget(v, info);
    }
    ImGui::TreePop();
  }
  if (ImGui::Button("Defaults")) {
    v.options = viewer_default_options();
    v.option_text.clear();
    v.option_errors.clear();
    changed = true;
  }
  tooltip("Every parameter back to its default.");
  if (changed) {
    try {
      validate_options(v.options);
      v.options_error.clear();
      apply_options(v);
    } catch (const std::exception& e) {
      v.options_error = e.what();  // not sent: the pipeline keeps the last valid options
    }
  }
  if (!v.options_error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kRed);
    ImGui::TextWrapped("%s", v.options_error.c_str());
    ImGui::PopStyleColor();
  }
}

// ---------------------------------------------------------------------------------------------
// Right column.

// The overlays: what the core computes for the state shown, drawn over it.
void overlays_section(Viewer& v) {
  ImGui::Separator();
  ImGui::TextUnformatted("Overlays");
  static const char* kHelp[kOverlayCount] = {
      "The distance of each vertex of the net or cage to the model, as a colour map (fractions "
      "of the bounding-box diagonal).",
      "The energy of each vertex: equation 1 plus the attraction term, as a colour map.",
      "The vertices whose best move the last iteration refused, coloured by the reason: too near "
      "the model, crossing the model, folding the net, undone by the joint check, or waiting.",
      "The BV tree's boxes at the depth below (0: the bounding volume).",
      "The offset shell's voxels: the cells near the model, and those filled to close it.",
      "The decimation's next collapses: each edge and where its new vertex goes (the next one "
      "bright)."};
  TeachView& t = v.teach;
  for (int i = 0; i < kOverlayCount; ++i) {
    bool on = t.request.overlays[i];
    if (i % 3) ImGui::SameLine();
    if (ImGui::Checkbox(overlay_name(static_cast<Overlay>(i)), &on)) {
      set_overlay(v, static_cast<Overlay>(i), on);
    }
    tooltip(kHelp[i]);
  }
  if (t.request.on(Overlay::TreeDepth) && v.snap.state.tree) {
    int deepest = 0;
    for (const BvNode& node : v.snap.state.tree->nodes) deepest = std::max(deepest, node.depth);
    ImGui::SetNextItemWidth(-70);
    if (ImGui::SliderInt("depth", &t.tree_depth, 0, deepest)) t.built_key.clear();
    tooltip("The depth of the BV tree shown (leaves that stop above it are shown too).");
  }
}

void display_panel(Viewer& v) {
  if (!ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) return;
  static const char* kLabels[render::kLayerCount] = {"model", "BV",  "tree leaves", "hull",
                                                     "shell", "net", "cage"};
  for (int i = 0; i < render::kLayerCount; ++i) {
    render::LayerStyle& style = v.scene.layers[i];
    ImGui::PushID(i);
    if (ImGui::Checkbox("##visible", &style.visible)) v.user_visibility[i] = true;
    tooltip("Show this layer. Until you change it, it follows the stage.");
    ImGui::SameLine();
    ImGui::ColorEdit3("##color", &style.color.x, ImGuiColorEditFlags_NoInputs);
    ImGui::SameLine();
    const bool open = ImGui::TreeNodeEx(kLabels[i], ImGuiTreeNodeFlags_SpanAvailWidth);
    if (open) {
      ImGui::Checkbox("solid", &style.solid);
      ImGui::SameLine();
      ImGui::Checkbox("wire", &style.wire);
      ImGui::SameLine();
      ImGui::ColorEdit3("##wire", &style.wire_color.x, ImGuiColorEditFlags_NoInputs);
      ImGui::SameLine();
      ImGui::Checkbox("points", &style.points);
      ImGui::SetNextItemWidth(-70);
      ImGui::SliderFloat("opacity", &style.opacity, 0.05f, 1.0f, "%.2f");
      if (i == static_cast<int>(render::Layer::Tree)) {
        ImGui::TextDisabled("leaves are coloured by depth; the colour tints them");
      }
      ImGui::TreePop();
    }
    ImGui::PopID();
  }
  ImGui::Separator();
  ImGui::ColorEdit3("background", &v.scene.background.x, ImGuiColorEditFlags_NoInputs);
  ImGui::SameLine();
  ImGui::Checkbox("lighting", &v.scene.lighting);
  ImGui::SameLine();
  ImGui::Checkbox("MSAA", &v.scene.msaa);
  if (ImGui::Button("Stage defaults")) {
    v.scene = render::Scene::for_stage(v.snap.state.stage);
    v.user_visibility.fill(false);
  }
  tooltip("Forget your display changes and show what teaches the current stage.");

  overlays_section(v);

  ImGui::Separator();
  ImGui::TextUnformatted("View");
  ImGui::SameLine();
  const char* views[] = {"front", "side", "top", "iso"};
  for (const char* name : views) {
    ImGui::SameLine();
    if (ImGui::SmallButton(name)) v.camera.set_view(name);
  }
  ImGui::SameLine();
  if (ImGui::SmallButton("frame")) frame_model(v);
  tooltip(
      "Fit the model in the view (F). Left drag orbits, right or middle drag pans, the "
      "wheel zooms.");

  // Refreshed every 30 frames so that the numbers can be read; a sleeping (idle) viewer shows a
  // low rate, which is not slowness.
  if (v.frame % 30 == 0 || v.shown_rate.frames == 0) {
    v.shown_rate = summarize_frames(recent_frames(v.frame_times));
    v.shown_work = summarize_frames(recent_frames(v.frame_work));
  }
  ImGui::TextDisabled("%.1f fps (p5 %.1f), %.1f ms of work a frame", v.shown_rate.mean_fps,
                      v.shown_rate.p5_fps, v.shown_work.mean_ms);
  tooltip(
      "Frame rate over the last 120 frames: the mean and the rate 95% of the frames reach. "
      "The work is the time a frame takes before the loop sleeps to stay near 60 fps.");
}

// What each stage does, for the Explain panel; `options` tells the paper's net from ours.
const char* explanation(Stage stage, const PipelineOptions& options) {
  const bool shell = net_source(options) == NetSource::Shell;
  switch (stage) {
    case Stage::Model:
      return "The input: a dense triangle mesh. The method wraps it in a coarse closed net that "
             "is then contracted elastically onto it, so that the cage stays outside the model "
             "while following its shape. Step to start with its bounding volume.";
    case Stage::Bv:
      return "Stage 1 of the paper, bounding volume. The box around the model's vertices: an "
             "AABB, or an OBB whose axes are the principal axes of the vertices (PCA). It is "
             "cheap to build and to test, and it is the root of the tree of boxes that follows.";
    case Stage::Tree:
      return "Stage 2 of the paper, BV tree. Each box is split by a plane through the centroid "
             "of its vertices, with a normal taken from the split plan (the paper's y,y,x,x "
             "gives 16 leaves), and each half gets its own box refitted to its vertices. Small "
             "leaves hug the model far better than one box does.";
    case Stage::Hull:
      return "Stage 3 of the paper, convex hull. qhull (Barber's Quickhull) of the 8 corners of "
             "every leaf box: few points, so it is fast, and it encloses the model because every "
             "vertex lies in some leaf. It is grown by twice the clearance so the cage never "
             "touches the model.";
    case Stage::Shell:
      return "Ours, beyond the paper: the offset shell. The cells of a voxel grid that may hold "
             "a point within the offset of the model are marked, the inside and every cavity are "
             "filled, and cells are added until the boundary is a 2-manifold. That boundary, "
             "drawn here with its cells' faces, is closed, outward and at least the offset from "
             "the model, whatever the model is (open, self-intersecting, in pieces). With a face "
             "budget, pieces and handles beyond a twenty-fourth of it are joined, the narrowest "
             "gaps first.";
    case Stage::Net:
      if (shell) {
        return "Ours, beyond the paper: the shell decimated to the net. Edge collapses in the "
               "manner of progressive hulls, each new vertex placed outside the planes of the "
               "faces it replaces where it adds the least volume, coarsen the shell to four "
               "times the budget. The net thus starts inside the concavities the hull would "
               "bridge, a little outside the model everywhere.";
      }
      return "Stage 4 of the paper, triangular net. The hull's long triangles are split 1:4 at "
             "their edge midpoints until the edges are short enough, then remeshed (split, "
             "collapse, flip, smooth) toward near-equilateral triangles, still on the hull. "
             "These vertices are what the contraction moves.";
    case Stage::Contract:
      return "Stage 5 of the paper, elastic contraction. Every net vertex x is tied to its ring "
             "v_j by springs with energy E(x) = alpha * sum_i [max_j (p(v_j) - p(x)) . e_i]^2 "
             "over the six axis directions e_i (equation 1); ours adds beta * d(x)^2, a pull "
             "toward the model. Each iteration tries x and its 26 neighbouring positions at "
             "distance delta and keeps the lowest energy; all vertices move together. A move "
             "that would make the net cross, or come closer than the clearance to, the model or "
             "itself is refused. Delta halves when the energy stops falling.";
    case Stage::Decimate:
      return "Ours, beyond the paper: decimation to the face budget. Edges collapse cheapest "
             "first, the cost being the volume a collapse adds: each new vertex lies outside "
             "the planes of the faces it replaces, so the new cage contains the old one and the "
             "model stays inside. A collapse that would break the manifold, meet the rest of "
             "the cage or make a sliver is refused. Each step is a batch of collapses.";
    case Stage::Flip:
      return "Ours, beyond the paper: edge flips. At the budget the cage can still lose volume: "
             "the edge between two faces is flipped, largest gain first, when that removes a "
             "tetrahedron holding no part of the model, and the two new faces keep the "
             "clearance, meet no other face and are no slivers.";
    case Stage::Settle:
      return "Ours, beyond the paper: the coarse cage settles. The contraction runs again on "
             "it for a few iterations with half the step, so that the vertices the decimation "
             "put out come back toward the model.";
    case Stage::Lower:
      return "Ours, beyond the paper: the farthest faces come nearer. The faces farthest from "
             "the model (spanning a groove or a gap) are split at their farthest points, each "
             "new vertex moves down toward the model as far as the cage stays valid, and other "
             "edges collapse back to the budget. A round is kept only if the cage's farthest "
             "point came nearer.";
    case Stage::Cage:
      return "The result, validated: closed, 2-manifold, outward, free of self-intersection, "
             "clear of the model, with every model vertex and surface sample strictly inside. "
             "The Metrics panel gives its measures; the Deform panel binds the model to it.";
  }
  return "";
}

void explain_panel(Viewer& v) {
  if (!ImGui::CollapsingHeader("Explain", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const Stage stage = v.snap.state.stage;
  ImGui::TextColored(kAccent, "%s", stage == Stage::Cage ? "cage (done)" : stage_name(stage));
  ImGui::SameLine();
  ImGui::TextDisabled("(%s)", is_paper_stage(stage, v.snap.options) ? "the paper's" : "ours");
  ImGui::PushTextWrapPos(0);
  ImGui::TextUnformatted(explanation(stage, v.snap.options));
  ImGui::PopTextWrapPos();
}

void metrics_panel(Viewer& v) {
  if (!ImGui::CollapsingHeader("Metrics", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const Metrics& m = v.snap.metrics;
  if (m.of.empty()) {
    ImGui::TextDisabled("measured from the hull on");
    return;
  }
  const auto row = [](const char* name, const char* format, auto value) {
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(name);
    ImGui::TableNextColumn();
    ImGui::Text(format, value);
  };
  if (ImGui::BeginTable("metrics", 2, ImGuiTableFlags_RowBg)) {
    row("of", "%s", m.of.c_str());
    row("faces / vertices", "%s",
        (std::to_string(m.faces) + " / " + std::to_string(m.vertices)).c_str());
    if (v.snap.model) {
      row("face ratio", "%.3f", m.faces / std::max(1.0, double(v.snap.model->F.size())));
    }
    row("volume ratio", "%.3f", m.volume_ratio);
    row("distance to model", "%.4f", m.distance);
    if (m.check) {
      const CageCheck& c = *m.check;
      row("volume / hull", "%.3f", c.hull_volume_ratio);
      row("Hausdorff cage>model", "%.4f", c.hausdorff_cage_to_model);
      row("Hausdorff model>cage", "%.4f", c.hausdorff_model_to_cage);
      row("min angle", "%.1f deg", c.min_angle_deg);
    }
    ImGui::EndTable();
  }
  tooltip(
      "volume ratio: vol(mesh) / vol(model). distance: the largest distance from a vertex "
      "to the model. Distances are over the model's bounding-box diagonal.");
  if (!m.check) {
    ImGui::TextColored(m.closed ? kGreen : kRed, m.closed ? "closed" : "not closed");
    ImGui::SameLine();
    ImGui::TextColored(m.outward ? kGreen : kRed, m.outward ? "outward" : "inside out");
    ImGui::SameLine();
    ImGui::TextDisabled("(full check at the cage)");
    return;
  }
  const CageCheck& c = *m.check;
  if (c.valid()) {
    ImGui::TextColored(kGreen, "valid cage");
  } else {
    ImGui::PushStyleColor(ImGuiCol_Text, kRed);
    ImGui::TextWrapped("invalid: %s", c.reason.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::SameLine();
  ImGui::TextDisabled("(%.2f s)", c.seconds);
  if (ImGui::TreeNode("checks")) {
    for (int i = 0; i < kCheckCount; ++i) {
      const CheckStatus status = c.status[i];
      const ImVec4 colour = status == CheckStatus::Passed   ? kGreen
                            : status == CheckStatus::Failed ? kRed
                                                            : kGrey;
      ImGui::TextColored(colour, "%-8s", check_status_name(status));
      ImGui::SameLine();
      ImGui::TextUnformatted(check_name(static_cast<CheckKind>(i)));
      if (!c.detail[i].empty()) tooltip(c.detail[i].c_str());
    }
    ImGui::TreePop();
  }
}

void export_panel(Viewer& v) {
  if (!ImGui::CollapsingHeader("Export")) return;
  ImGui::SetNextItemWidth(-110);
  ImGui::InputText("##cage", &v.cage_path);
  ImGui::SameLine();
  ImGui::BeginDisabled(!v.snap.state.cage);
  if (ImGui::Button("Export cage", ImVec2(-1, 0))) export_cage(v, v.cage_path);
  ImGui::EndDisabled();
  tooltip("The current cage (or contracting net) as OBJ, OFF, PLY, glTF or GLB, by extension.");
  ImGui::SetNextItemWidth(-110);
  ImGui::InputText("##report", &v.report_path);
  ImGui::SameLine();
  if (ImGui::Button("Export report", ImVec2(-1, 0))) export_report(v, v.report_path);
  tooltip("JSON: the options, every step's report and the metrics.");
  if (v.deform.binding) {
    ImGui::SetNextItemWidth(-110);
    ImGui::InputText("##deformed", &v.deformed_path);
    ImGui::SameLine();
    if (ImGui::Button("Deformed", ImVec2(-1, 0))) export_deformed_model(v, v.deformed_path);
    tooltip("The deformed model (same faces as the model) as OBJ, OFF, PLY, glTF or GLB, by extension.");
    ImGui::SetNextItemWidth(-110);
    ImGui::InputText("##deformed_cage", &v.deformed_cage_path);
    ImGui::SameLine();
    if (ImGui::Button("Deformed cage", ImVec2(-1, 0))) {
      export_deformed_cage(v, v.deformed_cage_path);
    }
    tooltip("The deformed cage (same faces as the cage) as OBJ, OFF, PLY, glTF or GLB, by extension.");
  }
  const float w = (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) / 2;
  if (ImGui::Button("Screenshot", ImVec2(w, 0))) {
    request_screenshot(v, next_screenshot_path(v), false);
  }
  tooltip("PNG of the 3D view, into the current folder (S).");
  ImGui::SameLine();
  if (ImGui::Button("With panels", ImVec2(w, 0))) {
    request_screenshot(v, next_screenshot_path(v), true);
  }
  tooltip("PNG of the whole window (Shift+S).");

  // Stills of any size, recordings and the figure.
  ImGui::SetNextItemWidth(-110);
  ImGui::InputTextWithHint("##size", "WxH (window's)", &v.image_size);
  tooltip(
      "Size of the screenshots above and of recordings, up to 8192x8192: drawn offscreen. "
      "Empty: the window's.");
  int width = 0, height = 0;
  const bool sized = std::sscanf(v.image_size.c_str(), "%dx%d", &width, &height) == 2 &&
                     width >= 1 && height >= 1 && width <= render::kMaxImageSize &&
                     height <= render::kMaxImageSize;
  if (!v.image_size.empty() && !sized) {
    ImGui::SameLine();
    ImGui::TextColored(kRed, "not WxH");
  }
  if (sized && v.screenshot && v.screenshot->width == 0) {
    v.screenshot->width = width;
    v.screenshot->height = height;
  }
  ImGui::SetNextItemWidth(-110);
  ImGui::InputText("##record", &v.record_path);
  ImGui::SameLine();
  const bool recording = v.record.recorder != nullptr;
  if (ImGui::Button(recording ? "Stop" : "Record", ImVec2(-1, 0))) {
    if (recording) {
      request_stop_recording(v);
    } else {
      start_recording(v, v.record_path, v.record_fps, sized ? width : 0, sized ? height : 0, false);
    }
  }
  tooltip(
      "Record every new state shown, one frame each (however it is reached: step, play, "
      "run to, the slider): .mp4 (H.264) or .gif through ffmpeg, or a folder ending in / for "
      "numbered PNG files.");
  if (recording) {
    ImGui::TextColored(kRed, "recording: %d frames", v.record.recorder->frames());
  } else {
    ImGui::SetNextItemWidth(-110);
    ImGui::SliderFloat("frames / s", &v.record_fps, 1, 60, "%.0f");
  }
  ImGui::SetNextItemWidth(-110);
  ImGui::InputText("##figure", &v.figure_path);
  ImGui::SameLine();
  ImGui::BeginDisabled(!v.snap.model || v.figure_ticket != 0);
  if (ImGui::Button("Figure 1", ImVec2(-1, 0))) {
    v.figure_width = sized ? width : 1800;
    v.figure_height = sized ? height : 1200;
    v.figure_ticket = request_figure(v);
  }
  ImGui::EndDisabled();
  tooltip(
      "The paper's Figure 1 of this run, six labelled panels (model, BV, BV tree, hull, net, "
      "cage) seen as the view is, 1800x1200 or the size above. Runs the pipeline to the cage "
      "if it is not there.");
}

// ---------------------------------------------------------------------------------------------
// Overlays.

void status_line(Viewer& v, const ImVec2& display) {
  const float width = std::max(200.0f, display.x - kLeftWidth - kRightWidth);
  ImGui::SetNextWindowPos(ImVec2(kLeftWidth, display.y), ImGuiCond_Always, ImVec2(0, 1));
  ImGui::SetNextWindowSize(ImVec2(width, 0));
  ImGui::SetNextWindowBgAlpha(0.55f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_NoSavedSettings |
                                 ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav |
                                 ImGuiWindowFlags_AlwaysAutoResize;
  if (ImGui::Begin("##status", nullptr, flags)) {
    ImGui::PushTextWrapPos(0);
    if (v.status_is_error) {
      ImGui::TextColored(kRed, "error: %s", v.status.c_str());
    } else if (!v.status.empty()) {
      ImGui::TextUnformatted(v.status.c_str());
    } else {
      ImGui::TextDisabled("H: keys");
    }
    ImGui::PopTextWrapPos();
  }
  ImGui::End();
}

void busy_badge(Viewer& v, const ImVec2& display) {
  if (!v.snap.busy) return;
  ImGui::SetNextWindowPos(ImVec2(display.x * 0.5f + (kLeftWidth - kRightWidth) * 0.5f, 12),
                          ImGuiCond_Always, ImVec2(0.5f, 0));
  ImGui::SetNextWindowBgAlpha(0.6f);
  if (ImGui::Begin("##busy", nullptr,
                   ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize |
                       ImGuiWindowFlags_NoNav | ImGuiWindowFlags_NoFocusOnAppearing)) {
    const char spinner[] = "|/-\\";
    ImGui::TextColored(kAccent, "%c %s", spinner[(v.frame / 6) % 4], v.snap.busy_label.c_str());
  }
  ImGui::End();
}

void help_overlay(Viewer& v, const ImVec2& display) {
  if (!v.show_help) return;
  ImGui::SetNextWindowPos(ImVec2(display.x * 0.5f, display.y * 0.5f), ImGuiCond_Always,
                          ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowBgAlpha(0.9f);
  if (ImGui::Begin("Keys", &v.show_help,
                   ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse)) {
    const char* keys[][2] = {{"Space", "play / pause the contraction"},
                             {"Right / Left", "step / back"},
                             {"Home", "reset to the model"},
                             {"F", "frame the model"},
                             {"S / Shift+S", "screenshot (3D view / with panels)"},
                             {"click a vertex", "pick it: why it moves (away from all: unpick)"},
                             {"Z", "zoom to the picked vertex"},
                             {"H", "this list"},
                             {"deform: click / shift+click", "pick / toggle cage vertices"},
                             {"deform: ctrl+drag", "box select"},
                             {"deform: drag a selected one", "move the selection"},
                             {"deform: X / Y / Z", "constrain the move to an axis"},
                             {"deform: ctrl+Z", "undo a move"},
                             {"left drag", "orbit"},
                             {"right or middle drag", "pan"},
                             {"wheel", "zoom"},
                             {"drop a file", "open it"}};
    if (ImGui::BeginTable("keys", 2)) {
      for (const auto& k : keys) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextColored(kAccent, "%s", k[0]);
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(k[1]);
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
}

void column(const char* name, float x, float width, float height, void (*body)(Viewer&),
            Viewer& v) {
  ImGui::SetNextWindowPos(ImVec2(x, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(width, height), ImGuiCond_Always);
  if (ImGui::Begin(name, nullptr,
                   ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize |
                       ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings)) {
    body(v);
  }
  ImGui::End();
}

}  // namespace

void draw_panels(Viewer& v) {
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  column(
      "autocage", 0, kLeftWidth, display.y,
      [](Viewer& viewer) {
        model_panel(viewer);
        pipeline_panel(viewer);
        parameters_panel(viewer);
      },
      v);
  column(
      "view", display.x - kRightWidth, kRightWidth, display.y,
      [](Viewer& viewer) {
        display_panel(viewer);
        explain_panel(viewer);
        vertex_panel(viewer);
        metrics_panel(viewer);
        deform_panel(viewer);
        export_panel(viewer);
      },
      v);
  status_line(v, display);
  busy_badge(v, display);
  help_overlay(v, display);
}

}  // namespace autocage::app
