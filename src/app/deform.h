// Deform mode: bind the model to the finished cage (mean value or Green coordinates), pick and
// drag cage vertices in the 3D view, and show the model following live. The binding is computed
// off the UI thread (std::async); deforming is a dense product of a few milliseconds, done on the
// UI thread whenever the cage moves. Only the display changes: the pipeline never sees it.
#pragma once

#include <cstdint>
#include <future>
#include <memory>
#include <string>
#include <vector>

#include "core/coordinates.h"
#include "core/mesh.h"

namespace autocage::app {

struct Viewer;

/// What a left-button press in the 3D view turned into.
enum class DeformGesture {
  None,   // no press in deform mode, or one that orbits
  Click,  // pressed away from the selection: a click selects, a drag orbits as usual
  Move,   // pressed near a selected vertex: the drag moves the selection
  Box     // Ctrl + press: the drag draws a selection rectangle
};

struct DeformSession {
  bool enabled = false;  // the panel's checkbox; a script's bind turns it on
  CoordinateType type = CoordinateType::MeanValue;

  // The binding and what it was made from; a different model or pipeline revision drops it.
  std::shared_ptr<const CageBinding> binding;
  std::shared_ptr<const Mesh> model;  // the undeformed model the binding is for
  uint64_t model_id = 0, revision = 0;

  // A binding being computed, and the state it was asked for (stale results are dropped).
  std::future<std::shared_ptr<const CageBinding>> pending;
  CoordinateType pending_type = CoordinateType::MeanValue;
  uint64_t pending_model_id = 0, pending_revision = 0;
  std::shared_ptr<const Mesh> pending_model;
  std::string bind_error;  // why the last bind failed ("" if it did not)

  std::vector<Vec3> cage;               // the deformed cage's vertices (rest cage's faces)
  std::vector<std::vector<Vec3>> undo;  // earlier cage poses, newest last
  std::vector<int> selected;            // cage vertex indices, sorted, unique
  bool dirty = false;                   // the cage moved: deform and upload this frame
  bool showing = false;                 // the renderer shows the deformed model and cage
  Mesh shown_model, shown_cage;         // what was last uploaded

  // The drag in progress.
  DeformGesture gesture = DeformGesture::None;
  float press_x = 0, press_y = 0;  // screen position of the press (ImGui display units)
  std::vector<Vec3> drag_start;    // the cage when a Move began
  bool drag_moved = false;
  int axis = -1;  // -1: move in the view plane; 0, 1, 2: along x, y, z only
};

// Actions shared by the panel, the mouse and keys and the script. Those returning a string
// return the error ("" on success) and also put it on the status line.

/// Starts binding the model to the finished cage (Stage::Cage) in the background.
std::string start_bind(Viewer& v, CoordinateType type);
/// True while a bind started by start_bind is being computed.
bool bind_pending(const Viewer& v);
/// Replaces the selection (an empty list clears it); fails for an index outside the cage.
std::string select_cage_vertices(Viewer& v, const std::vector<int>& indices);
/// Moves the selected vertices by `delta` (model units) as one undo step.
std::string move_selection(Viewer& v, const Vec3& delta);
std::string undo_deform(Viewer& v);
/// The cage back to its rest pose (one undo step).
std::string reset_deform(Viewer& v);
std::string export_deformed_model(Viewer& v, const std::string& path);
std::string export_deformed_cage(Viewer& v, const std::string& path);

/// Forgets the binding if the model or the pipeline state changed since it was made (and shows
/// the undeformed model again). Called as soon as a new snapshot arrives, before any action.
void drop_stale_binding(Viewer& v);
/// Once a frame, before the 3D view: drops a stale binding, collects a finished one, restores
/// the undeformed model when deform mode is left, and deforms and uploads when the cage moved.
void update_deform(Viewer& v);
/// Mouse and keys of deform mode; returns true if the left button is taken (no orbit).
bool handle_deform_input(Viewer& v);
/// The selected vertices and the selection rectangle, drawn over the 3D view.
void draw_deform_overlay(Viewer& v);
/// The "Deform" section of the right column.
void deform_panel(Viewer& v);

}  // namespace autocage::app
