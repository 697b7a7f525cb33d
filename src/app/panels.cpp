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
  const bool enter = ImGui::InputTextWithHint("##path", "model.obj / .off / .stl", &v.path_field,
                                              ImGuiInputTextFlags_EnterReturnsTrue);
  tooltip("Path of an OBJ, OFF or STL file. You can also drop a file on the window.");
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

// Seconds spent on each stage, over the whole history (the contraction summed over iterations).
std::vector<double> stage_seconds(const Snapshot& s) {
  std::vector<double> seconds(kStageCount, 0.0);
  for (size_t i = 1; s.reports && i < s.reports->size(); ++i) {
    seconds[static_cast<int>((*s.reports)[i].stage)] += (*s.reports)[i].seconds;
  }
  return seconds;
}

void pipeline_panel(Viewer& v) {
  if (!ImGui::CollapsingHeader("Pipeline", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const Snapshot& s = v.snap;
  const int current = static_cast<int>(s.state.stage);
  const std::vector<double> seconds = stage_seconds(s);

  if (ImGui::BeginTable("stages", 3, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingStretchProp)) {
    ImGui::TableSetupColumn("stage", ImGuiTableColumnFlags_WidthStretch, 1.6f);
    ImGui::TableSetupColumn("status", ImGuiTableColumnFlags_WidthStretch, 1.4f);
    ImGui::TableSetupColumn("time", ImGuiTableColumnFlags_WidthStretch, 0.8f);
    for (int i = 0; i < kStageCount; ++i) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(stage_name(static_cast<Stage>(i)));
      ImGui::TableNextColumn();
      const bool computing = s.busy && i == current + 1;
      if (!s.model) {
        ImGui::TextDisabled("-");
      } else if (i < current) {
        ImGui::TextColored(kGrey, "done");
      } else if (i == current) {
        if (i == static_cast<int>(Stage::Contract)) {
          ImGui::TextColored(kGreen, "current, it %d", s.state.contract.iteration);
        } else {
          ImGui::TextColored(kGreen, "current");
        }
      } else if (computing) {
        ImGui::TextColored(kAccent, "computing...");
      } else {
        ImGui::TextDisabled("pending");
      }
      ImGui::TableNextColumn();
      if (i > 0 && seconds[i] > 0) {
        ImGui::Text("%.2f s", seconds[i]);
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
    const float fraction =
        std::clamp((current + (s.state.stage == Stage::Contract
                                   ? std::min(1.0f, s.state.contract.iteration / 200.0f)
                                   : 0.0f)) /
                       static_cast<float>(kStageCount - 1),
                   0.0f, 1.0f);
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
  tooltip("One stage forward, or one contraction iteration (Right arrow).");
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
  tooltip("Compute every remaining stage and iteration; the view follows as it goes.");
  ImGui::SameLine();
  if (ImGui::Button("Reset", ImVec2(w, 0))) post(v, make(Request::Kind::Reset));
  tooltip("Back to the model alone (Home). The history is kept until an option changes.");
  ImGui::SetNextItemWidth(-80);
  if (ImGui::SliderFloat("it / s", &v.play_rate, 1, 200, "%.0f", ImGuiSliderFlags_Logarithmic)) {
    Request r = make(Request::Kind::SetRate);
    r.rate = v.play_rate;
    post(v, r);
  }
  tooltip("Play speed, in steps (contraction iterations) per second.");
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

  if (s.reports && s.cursor >= 1 && s.cursor < s.reports->size()) {
    const StepReport& r = (*s.reports)[s.cursor];
    if (!r.summary.empty()) ImGui::TextWrapped("%s", r.summary.c_str());
    if (r.stage == Stage::Contract) {
      const double d = s.diagonal > 0 ? s.diagonal : 1;
      ImGui::Text("energy %.5g   moved %d   rejected %d", r.energy, r.moved, r.rejected);
      ImGui::Text("largest move %.3g%%, delta %.3g%% (of diag.)", 100 * r.max_move / d,
                  100 * r.step / d);
    } else if (r.stage == Stage::Cage) {
      ImGui::Text("energy %.5g", r.energy);
    }
  }

  std::vector<float> energies;
  for (size_t i = 1; s.reports && i < s.reports->size(); ++i) {
    const StepReport& r = (*s.reports)[i];
    if (r.stage >= Stage::Contract) energies.push_back(static_cast<float>(r.energy));
  }
  if (!energies.empty()) {
    char overlay[64];
    std::snprintf(overlay, sizeof overlay, "energy, %zu iterations", energies.size());
    ImGui::PlotLines("##energy", energies.data(), static_cast<int>(energies.size()), 0, overlay,
                     0.0f, FLT_MAX, ImVec2(ImGui::GetContentRegionAvail().x, 70));
    tooltip("Total energy of equation 1 after each contraction iteration.");
  }
}

bool edit_double(const char* label, double* value, double lo, double hi, const char* format,
                 bool logarithmic, const char* help) {
  ImGui::SetNextItemWidth(-110);
  ImGui::SliderScalar(label, ImGuiDataType_Double, value, &lo, &hi, format,
                      logarithmic ? ImGuiSliderFlags_Logarithmic : 0);
  tooltip(help);
  return ImGui::IsItemDeactivatedAfterEdit();  // one restart per drag, not one per frame
}

bool edit_int(const char* label, int* value, int lo, int hi, const char* help) {
  ImGui::SetNextItemWidth(-110);
  ImGui::SliderInt(label, value, lo, hi);
  tooltip(help);
  return ImGui::IsItemDeactivatedAfterEdit();
}

void parameters_panel(Viewer& v) {
  if (!ImGui::CollapsingHeader("Parameters", ImGuiTreeNodeFlags_DefaultOpen)) return;
  PipelineOptions& o = v.options;
  bool changed = false;

  if (ImGui::TreeNodeEx("Bounding volume and tree", ImGuiTreeNodeFlags_DefaultOpen)) {
    int type = o.bv.type == BvType::Obb ? 1 : 0;
    ImGui::SetNextItemWidth(-110);
    if (ImGui::Combo("BV type", &type, "AABB\0OBB (PCA)\0")) {
      o.bv.type = type == 1 ? BvType::Obb : BvType::Aabb;
      changed = true;
    }
    tooltip("AABB: the axis-aligned box. OBB: a box along the principal axes of the vertices.");
    ImGui::SetNextItemWidth(-110);
    ImGui::InputText("split plan", &v.split_text);
    tooltip(
        "How the tree splits its nodes by planes through their centroid: one axis per level "
        "(\"y,y,x,x\", the paper's 16 leaves), \"octree:2\" or \"longest:4\".");
    if (ImGui::IsItemEdited()) {
      try {
        SplitPlan::parse(v.split_text);
        v.split_error.clear();
      } catch (const std::exception& e) {
        v.split_error = e.what();
      }
    }
    if (ImGui::IsItemDeactivatedAfterEdit() && v.split_error.empty()) {
      o.tree.split = SplitPlan::parse(v.split_text);
      changed = true;
    }
    if (!v.split_error.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, kRed);
      ImGui::TextWrapped("%s", v.split_error.c_str());
      ImGui::PopStyleColor();
    }
    ImGui::TreePop();
  }

  if (ImGui::TreeNodeEx("Triangular net", ImGuiTreeNodeFlags_DefaultOpen)) {
    int source = static_cast<int>(o.source);
    ImGui::SetNextItemWidth(-110);
    if (ImGui::Combo("net from", &source, "auto\0hull (paper)\0offset shell\0")) {
      o.source = static_cast<NetSource>(source);
      changed = true;
    }
    tooltip(
        "hull: the paper's net, the convex hull of the tree's leaves subdivided and remeshed. "
        "shell: the boundary of the voxels near the model, decimated to a net, so that it starts "
        "inside the concavities. auto: the hull without a face budget, the shell with one.");
    const bool shell = net_source(o) == NetSource::Shell;
    ImGui::BeginDisabled(!shell);
    changed |= edit_double("shell cell", &o.shell.cell, 0.002, 0.1, "%.4f", true,
                           "Voxel size of the offset shell, as a fraction of the diagonal.");
    changed |= edit_double("shell offset", &o.shell.offset, 0.0, 0.1, "%.4f", false,
                           "Least distance of the shell from the model, as a fraction of the "
                           "diagonal (at least 1.5 x the clearance is used).");
    changed |= edit_int("shell net faces", &o.shell_faces, 0, 20000,
                        "Faces of the net decimated from the shell (0: 4 x the face budget, at "
                        "least 1200).");
    ImGui::EndDisabled();
    ImGui::BeginDisabled(shell);
    changed |= edit_int("subdiv levels", &o.net.subdiv_levels, -1, 6,
                        "1:4 midpoint subdivisions of the hull. -1: as many as it takes for "
                        "the longest edge to fall below the target edge.");
    ImGui::BeginDisabled(o.net.subdiv_levels >= 0 && !o.net.remesh);
    changed |= edit_double("target edge", &o.net.target_edge, 0.005, 0.5, "%.3f", true,
                           "Target edge length of the net, as a fraction of the model's "
                           "bounding-box diagonal.");
    ImGui::EndDisabled();
    if (ImGui::Checkbox("remesh", &o.net.remesh)) changed = true;
    tooltip(
        "Split, collapse, flip and smooth the subdivided hull toward near-equilateral "
        "triangles, keeping every vertex on the hull.");
    ImGui::SameLine();
    ImGui::BeginDisabled(!o.net.remesh);
    ImGui::SetNextItemWidth(-110);
    ImGui::SliderInt("rounds", &o.net.remesh_iterations, 0, 20);
    tooltip("Rounds of remeshing.");
    changed |= ImGui::IsItemDeactivatedAfterEdit();
    ImGui::EndDisabled();
    ImGui::EndDisabled();
    ImGui::TreePop();
  }

  if (ImGui::TreeNodeEx("Elastic contraction", ImGuiTreeNodeFlags_DefaultOpen)) {
    ContractOptions& c = o.contract;
    changed |= edit_double("delta", &c.step, 0.0005, 0.05, "%.4f", true,
                           "Length of a move to one of the 26 neighbouring grid positions, as a "
                           "fraction of the diagonal.");
    changed |= edit_double("min delta", &c.min_step, 0.0001, 0.01, "%.4f", true,
                           "Delta is halved when the energy stops falling, until it is below "
                           "this.");
    changed |= edit_double("threshold", &c.threshold, 1e-7, 0.5, "%.1e", true,
                           "A delta ends when E falls below threshold * E(start), or falls by "
                           "less than that over `patience` iterations.");
    changed |= edit_int("patience", &c.patience, 1, 50,
                        "Iterations without enough progress before delta is halved.");
    changed |= edit_double("alpha", &c.alpha, 0.01, 100, "%.3g", true,
                           "Spring constant of equation 1. It scales the energy, not where it "
                           "is lowest.");
    if (ImGui::Checkbox("auto##attraction", &o.auto_attraction)) {
      if (!o.auto_attraction) c.attraction = contraction_options(o).attraction;
      changed = true;
    }
    tooltip("Let the net choose the attraction: 1 on the hull's net, 10 on the shell's.");
    ImGui::SameLine();
    ImGui::BeginDisabled(o.auto_attraction);
    double shown = contraction_options(o).attraction;
    if (edit_double("attraction", &shown, 0, 100, "%.3g", false,
                    "beta: adds beta * d(x)^2 to a vertex's energy, d its distance to the "
                    "model, so that the net is also drawn toward the model (0: the "
                    "paper's energy alone).")) {
      c.attraction = shown;
      changed = true;
    }
    ImGui::EndDisabled();
    changed |= edit_double("clearance", &c.clearance, 0.0001, 0.05, "%.4f", true,
                           "Smallest allowed cage-model distance, as a fraction of the diagonal. "
                           "The hull is inflated by it too.");
    if (ImGui::Checkbox("auto##max_iter", &o.auto_max_iter)) {
      if (!o.auto_max_iter) c.max_iter = contraction_options(o).max_iter;
      changed = true;
    }
    tooltip(("Let the net choose the cap: " + std::to_string(kSettleIterations) +
             " on the shell's net when a face budget decimates it afterwards, " +
             std::to_string(ContractOptions{}.max_iter) + " otherwise.")
                .c_str());
    ImGui::SameLine();
    ImGui::BeginDisabled(o.auto_max_iter);
    int cap = contraction_options(o).max_iter;
    if (edit_int("iteration cap", &cap, 10, 20000,
                 "Most contraction iterations, over all deltas.")) {
      c.max_iter = cap;
      changed = true;
    }
    ImGui::EndDisabled();
    int mode = c.collision == Collision::Paper ? 1 : 0;
    ImGui::SetNextItemWidth(-110);
    if (ImGui::Combo("collision", &mode, "strict\0paper\0")) {
      c.collision = mode == 1 ? Collision::Paper : Collision::Strict;
      changed = true;
    }
    tooltip(
        "strict: no cage triangle nearer the model than the clearance, no self-intersection. "
        "paper: only refuse a move whose net edges would cross a model face.");
    ImGui::TreePop();
  }

  if (ImGui::TreeNodeEx("Face budget", ImGuiTreeNodeFlags_DefaultOpen)) {
    changed |= edit_int("faces", &o.decimate.faces, 0, 2000,
                        "Coarsen the contracted net to at most this many faces by edge "
                        "collapses that keep it valid (0: keep the net as it is).");
    ImGui::BeginDisabled(o.decimate.faces == 0);
    changed |= edit_int("refine iterations", &o.decimate.refine_iterations, 0, 2000,
                        "Contraction iterations after the coarsening, to tighten it again.");
    ImGui::EndDisabled();
    ImGui::TreePop();
  }
  if (ImGui::Button("Defaults")) {
    o = PipelineOptions{};
    v.split_text = o.tree.split.str();
    v.split_error.clear();
    changed = true;
  }
  tooltip("Every parameter back to its default.");
  if (changed) {
    try {
      validate_options(o);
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

void display_panel(Viewer& v) {
  if (!ImGui::CollapsingHeader("Display", ImGuiTreeNodeFlags_DefaultOpen)) return;
  static const char* kLabels[render::kLayerCount] = {"model", "BV",  "tree leaves",
                                                     "hull",  "net", "cage"};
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

const char* explanation(Stage stage, NetSource source) {
  if (stage == Stage::Net && source == NetSource::Shell) {
    return "Stage 4, triangular net, from the offset shell (beyond the paper). The cells of a "
           "voxel grid that come within the offset of the model are marked, the inside and any "
           "cavity are filled, and cells are added until the boundary is a manifold; that "
           "boundary is closed, outward and at least the offset from the model, whatever the "
           "model is. Edge collapses that only ever grow it (progressive hulls) coarsen it to "
           "the net, which thus starts inside the concavities the hull would bridge.";
  }
  switch (stage) {
    case Stage::Model:
      return "The input: a dense triangle mesh. The method wraps it in a coarse closed net that "
             "is then contracted elastically onto it, so that the cage stays outside the model "
             "while following its shape. Step to start with its bounding volume.";
    case Stage::Bv:
      return "Stage 1, bounding volume. The box around the model's vertices: an AABB, or an OBB "
             "whose axes are the principal axes of the vertices (PCA). It is cheap to build and "
             "to test, and it is the root of the tree of boxes that follows.";
    case Stage::Tree:
      return "Stage 2, BV tree. Each box is split by a plane through the centroid of its "
             "vertices, with a normal taken from the split plan (the paper's y,y,x,x gives 16 "
             "leaves), and each half gets its own box refitted to its vertices. Small leaves "
             "hug the model far better than one box does.";
    case Stage::Hull:
      return "Stage 3, convex hull. qhull (Barber's Quickhull) of the 8 corners of every leaf "
             "box: few points, so it is fast, and it encloses the model because every vertex "
             "lies in some leaf. It is grown by the clearance so the cage never touches the "
             "model.";
    case Stage::Net:
      return "Stage 4, triangular net. The hull's long triangles are split 1:4 at their edge "
             "midpoints until the edges are short enough, then remeshed (split, collapse, flip, "
             "smooth) toward near-equilateral triangles, still on the hull. These vertices are "
             "what the contraction moves.";
    case Stage::Contract:
    case Stage::Cage:
      return "Stage 5, elastic contraction. Every net vertex x is tied to its ring v_j by "
             "springs with energy E(x) = alpha * sum_i [max_j (p(v_j) - p(x)) . e_i]^2 over the "
             "six axis directions e_i. Each iteration tries x and its 26 neighbouring positions "
             "at distance delta and keeps the lowest energy; all vertices move together. A move "
             "that would make the net cross (or come closer than the clearance to) the model is "
             "refused: collision detection keeps the model inside. Delta halves when the energy "
             "stops falling; at the end the net is the cage.";
  }
  return "";
}

void explain_panel(Viewer& v) {
  if (!ImGui::CollapsingHeader("Explain", ImGuiTreeNodeFlags_DefaultOpen)) return;
  const Stage stage = v.snap.state.stage;
  ImGui::TextColored(kAccent, "%s", stage == Stage::Cage ? "cage (done)" : stage_name(stage));
  ImGui::PushTextWrapPos(0);
  ImGui::TextUnformatted(explanation(stage, net_source(v.options)));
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
  tooltip("The current cage (or contracting net) as OBJ or OFF, by extension.");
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
    tooltip("The deformed model (same faces as the model) as OBJ or OFF, by extension.");
    ImGui::SetNextItemWidth(-110);
    ImGui::InputText("##deformed_cage", &v.deformed_cage_path);
    ImGui::SameLine();
    if (ImGui::Button("Deformed cage", ImVec2(-1, 0))) {
      export_deformed_cage(v, v.deformed_cage_path);
    }
    tooltip("The deformed cage (same faces as the cage) as OBJ or OFF, by extension.");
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
