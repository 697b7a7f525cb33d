// The viewer's --script language: one command per line, run in order between frames, for demos
// and tests. This is only the parser (no window needed); the viewer executes the commands.
//
//   open PATH               load a model (the previous one stays if it fails)
//   set OPTION VALUE        a pipeline option (names and values: core/options.h)
//   run-to STAGE            a stage name (core/pipeline.h: bv, ..., decimate, flip, settle,
//                           cage); waits until the pipeline reaches it (or ends)
//   step [N] / back [N]     N steps forward / back through the history (default 1)
//   seek I                  the state at history index I (0: the model), as the slider does
//   play / pause            animate the contraction
//   wait-frames N           let N frames pass
//   show LAYER on|off       model, bv, tree, hull, net, cage
//   view NAME               front, side, top, iso, ... (Camera::set_view)
//   screenshot PATH [--ui]  PNG of the 3D view (with the panels with --ui)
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
  ExpectFps
};

struct ScriptCommand {
  CommandKind kind = CommandKind::Quit;
  int line = 0;                    // 1-based line in the script file
  std::vector<std::string> args;   // the words after the command (flags removed)
  int count = 1;                   // step, back, wait-frames, measure-fps; seek: the index
  double number = 0;               // expect-fps
  Stage stage = Stage::Model;      // run-to, expect-stage
  bool on = false;                 // show: on/off; screenshot: --ui
  bool expect_error = false;       // written as "expect-error COMMAND"
  bool green = false;              // bind: green (else mvc)
  std::vector<int> indices;        // select (empty: none)
  std::array<double, 3> vector{};  // move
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
