// The viewer's --script language: one command per line, run in order between frames, for demos
// and tests. This is only the parser (no window needed); the viewer executes the commands.
//
//   open PATH               load a model (the previous one stays if it fails)
//   set OPTION VALUE        a pipeline option (names and values: core/options.h)
//   run-to STAGE            a stage name (core/pipeline.h: bv, ..., decimate, flip, settle, lower,
//                           cage); waits until the pipeline reaches it (or ends)
//   step [N] / back [N]     N steps forward / back through the history (default 1)
//   seek I                  the state at history index I (0: the model), as the slider does
//   play / pause            animate the contraction
//   wait-frames N           let N frames pass
//   show LAYER on|off       model, bv, tree, hull, net, cage
//   view NAME               front, side, top, iso, ... (Camera::set_view); pick: zoom to the
//                           picked vertex and its ring
//   screenshot PATH [--ui] [--size WxH]
//                           PNG of the 3D view (with the panels with --ui), at the window's size
//                           or, drawn offscreen, at WxH (up to 8192x8192)
//   export PATH             .obj/.off: the cage; .json: the report
//   expect-model NAME       fails unless the loaded model's file name (or path) is NAME
//   expect-stage STAGE      fails unless the current state's stage is STAGE
//   expect-error COMMAND    runs COMMAND and fails unless it fails (its error stays on screen)
//   bind mvc|green          deform mode: bind the model to the finished cage (waits for it)
//   select I [J ...]        select cage vertices by index; "select none" clears the selection
//   move DX DY DZ           move the selected cage vertices by a vector (model units): one undo
//   undo                    undo the last cage move
//   reset-deform            the cage back to its rest pose (can be undone)
//   export-deformed PATH    .obj/.off: the deformed model
//   measure-fps N [PATH]    times the next N frames; prints the mean fps and the 5th-percentile
//                           fps (95th-percentile frame time) and, with PATH (.json), writes them
//   expect-fps MIN          fails unless the last measure-fps had a mean of at least MIN fps
//   pick I | pick none      pick vertex I of the net or cage shown: its candidates, ring and the
//                           terms of equation 1 are drawn (see docs/viewer.md); none: unpick
//   overlay NAME on|off [D] distance, energy, refused, tree-depth, voxels, collapse; D: the depth
//                           tree-depth shows
//   record PATH [--fps N] [--size WxH] [--ui]
//                           record every new state shown, one frame each: PATH.mp4 (H.264) or
//                           .gif through ffmpeg, or DIR/ for numbered PNGs; N frames per second
//                           (default 10); the window's size or WxH
//   record stop             finish the recording (waits until every state is in it)
//   figure PATH [--size WxH] the paper's Figure 1 of this run as a PNG (default 1800x1200)
//   quit                    exit (0 unless a command failed)
// '#' starts a comment; blank lines are ignored; a PATH with spaces may be "quoted".
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/pipeline.h"

namespace autocage::app {

enum class CommandKind {
  Open,
  Set,
  RunTo,
  Step,
  Back,
  Seek,
  Play,
  Pause,
  WaitFrames,
  Show,
  View,
  Screenshot,
  Export,
  ExpectModel,
  ExpectStage,
  Quit,
  Bind,
  Select,
  Move,
  Undo,
  ResetDeform,
  ExportDeformed,
  MeasureFps,
  ExpectFps,
  Pick,
  Overlay,
  Record,
  Figure
};

struct ScriptCommand {
  CommandKind kind = CommandKind::Quit;
  int line = 0;                   // 1-based line in the script file
  std::vector<std::string> args;  // the words after the command (flags removed)
  // step, back, wait-frames, measure-fps; seek: the index; pick: the vertex (-1: none); overlay:
  // the tree depth (-1: unchanged); record: 0 to stop
  int count = 1;
  double number = 0;               // expect-fps; record: frames per second
  Stage stage = Stage::Model;      // run-to, expect-stage
  bool on = false;                 // show: on/off; screenshot: --ui
  bool expect_error = false;       // written as "expect-error COMMAND"
  bool green = false;              // bind: green (else mvc)
  std::vector<int> indices;        // select (empty: none)
  std::array<double, 3> vector{};  // move
  int width = 0, height = 0;       // --size WxH (0: the window's)
  int overlay = 0;                 // overlay: its Overlay (app/teach.h)
};

struct Script {
  std::string file;  // for messages: "error: FILE:LINE: message"
  std::vector<ScriptCommand> commands;
};

/// Parses and checks a whole script (command names, argument counts, numbers, stage, layer and
/// option names and values) so that a bad script fails before anything runs. Raises OptionError
/// "FILE:LINE: message".
Script parse_script(const std::string& text, const std::string& file);

/// Reads and parses a script file; raises IoError if it cannot be read.
Script read_script(const std::string& path);

/// "FILE:LINE: message" for a command that failed while running.
std::string script_error(const Script& script, const ScriptCommand& command,
                         const std::string& message);

}  // namespace autocage::app
